// SPDX-License-Identifier: GPL-2.0-or-later
// Bare Bullet Panda world: the baseline step of issue 7 part 2 (see vpBenchBareBullet.h).
// The multibody is set up as src/sim/vpRobotPandaSim.cpp does (Impl::build), minus the colliders.
#include "vpBenchBareBullet.h"

#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <BulletDynamics/Featherstone/btMultiBodyMLCPConstraintSolver.h>
#include <BulletDynamics/MLCPSolvers/btDantzigSolver.h>

namespace
{
btTransform toBt(const Eigen::Matrix3d &R, const Eigen::Vector3d &t)
{
  return btTransform(btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                     btVector3(t(0), t(1), t(2)));
}
// A rotation whose z axis is the unit vector a (capsule axis).
Eigen::Matrix3d zTo(const Eigen::Vector3d &a)
{
  Eigen::Vector3d x = (std::fabs(a.x()) < 0.9) ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  x = (x - x.dot(a) * a).normalized();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = a.cross(x);
  R.col(2) = a;
  return R;
}
}  // namespace

struct vpBenchBareBullet::Impl {
  double dt{1e-3};
  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btDantzigSolver> dantzig;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::unique_ptr<btMultiBody> mb;
  std::array<std::unique_ptr<btMultiBodyJointMotor>, 7> motors;
  std::array<std::unique_ptr<btMultiBodyJointLimitConstraint>, 7> limits;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;

  ~Impl()
  {
    if (!world) return;
    for (auto &c : colliders) world->removeCollisionObject(c.get());
    for (auto &c : limits)
      if (c) world->removeMultiBodyConstraint(c.get());
    for (auto &c : motors)
      if (c) world->removeMultiBodyConstraint(c.get());
    if (mb) world->removeMultiBody(mb.get());
  }
};

vpBenchBareBullet::vpBenchBareBullet(const vpPandaModel &model, int solverIterations, bool jointLimits,
                                     vpBareSolver solverKind, double dt, double gravity)
  : m_impl(std::make_unique<Impl>())
{
  Impl &I = *m_impl;
  I.dt = dt;
  const vpPandaModelData &d = model.data();
  I.config = std::make_unique<btDefaultCollisionConfiguration>();
  I.dispatcher = std::make_unique<btCollisionDispatcher>(I.config.get());
  I.broadphase = std::make_unique<btDbvtBroadphase>();
  if (solverKind == vpBareSolver::MLCP_Dantzig) {
    I.dantzig = std::make_unique<btDantzigSolver>();
    I.solver = std::make_unique<btMultiBodyMLCPConstraintSolver>(I.dantzig.get());
  } else {
    I.solver = std::make_unique<btMultiBodyConstraintSolver>();
  }
  I.world = std::make_unique<btMultiBodyDynamicsWorld>(I.dispatcher.get(), I.broadphase.get(), I.solver.get(),
                                                       I.config.get());
  I.world->setGravity(btVector3(0, 0, -gravity));
  I.world->getSolverInfo().m_numIterations = solverIterations;

  I.mb = std::make_unique<btMultiBody>(7, 0.0, btVector3(0, 0, 0), true, false);
  I.mb->setBaseWorldTransform(btTransform::getIdentity());
  const double qzero[7] = {0, 0, 0, 0, 0, 0, 0};
  vpPandaPoses P0;
  model.computePoses(qzero, P0);
  std::array<Eigen::Matrix3d, 8> Rc;  // world rotation of each Bullet (principal-axes COM) frame at q = 0
  std::array<Eigen::Vector3d, 8> tc;
  std::array<btTransform, 7> comMdh;  // DH frame of link i+1 in the COM frame of Bullet link i
  Rc[0].setIdentity();
  tc[0].setZero();
  for (int i = 0; i < 7; ++i) {
    const vpPandaLinkInertia &L = d.links[static_cast<std::size_t>(i)];
    Eigen::Matrix3d In;
    In << L.inertia[0], L.inertia[3], L.inertia[4], L.inertia[3], L.inertia[1], L.inertia[5], L.inertia[4],
        L.inertia[5], L.inertia[2];
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(In);
    Eigen::Matrix3d dhRcom = es.eigenvectors();
    if (dhRcom.determinant() < 0) dhRcom.col(2) = -dhRcom.col(2);
    const Eigen::Vector3d principal = es.eigenvalues();
    const Eigen::Vector3d dhTcom(L.com[0], L.com[1], L.com[2]);
    const std::size_t k = static_cast<std::size_t>(i) + 1;
    Rc[k] = P0.R[k] * dhRcom;
    tc[k] = P0.t[k] + P0.R[k] * dhTcom;
    comMdh[k - 1] = toBt(dhRcom, dhTcom).inverse();
    const Eigen::Matrix3d Rp = Rc[k].transpose() * Rc[k - 1];  // parent -> this
    btQuaternion quat;
    btMatrix3x3(Rp(0, 0), Rp(0, 1), Rp(0, 2), Rp(1, 0), Rp(1, 1), Rp(1, 2), Rp(2, 0), Rp(2, 1), Rp(2, 2))
        .getRotation(quat);
    const Eigen::Vector3d axis = dhRcom.transpose() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d parentComToPivot = Rc[k - 1].transpose() * (P0.t[k] - tc[k - 1]);
    const Eigen::Vector3d pivotToCom = dhRcom.transpose() * dhTcom;
    I.mb->setupRevolute(i, L.mass, btVector3(principal(0), principal(1), principal(2)), i - 1, quat,
                        btVector3(axis(0), axis(1), axis(2)),
                        btVector3(parentComToPivot(0), parentComToPivot(1), parentComToPivot(2)),
                        btVector3(pivotToCom(0), pivotToCom(1), pivotToCom(2)), true);
  }
  I.mb->finalizeMultiDof();
  I.mb->setLinearDamping(0.0);
  I.mb->setAngularDamping(0.0);
  I.mb->setUseGyroTerm(true);
  I.mb->setHasSelfCollision(false);
  I.mb->setCanSleep(false);
  I.world->addMultiBody(I.mb.get());
  // The arm's capsules, as in the simulator. They are not optional: without colliders the
  // multibody belongs to no simulation island and Bullet silently skips its motor and limit
  // constraints (the arm then falls under gravity; checked by bareTrackingError()).
  for (int link = 0; link <= 7; ++link) {
    auto compound = std::make_unique<btCompoundShape>();
    for (const vpPandaCapsule &c : d.capsules) {
      if (c.link != link) continue;
      auto cap = std::make_unique<btCapsuleShapeZ>(c.radius, c.length);
      const btTransform dhMcap = toBt(zTo(Eigen::Vector3d(c.axis[0], c.axis[1], c.axis[2])),
                                      Eigen::Vector3d(c.center[0], c.center[1], c.center[2]));
      compound->addChildShape(link == 0 ? dhMcap : comMdh[static_cast<std::size_t>(link - 1)] * dhMcap, cap.get());
      I.shapes.push_back(std::move(cap));
    }
    if (compound->getNumChildShapes() == 0) continue;
    auto col = std::make_unique<btMultiBodyLinkCollider>(I.mb.get(), link - 1);
    col->setCollisionShape(compound.get());
    if (link == 0) {
      col->setWorldTransform(btTransform::getIdentity());
      I.mb->setBaseCollider(col.get());
    } else {
      I.mb->getLink(link - 1).m_collider = col.get();
    }
    I.world->addCollisionObject(col.get(), 1, 0);  // collides with nothing (no target in this world)
    I.shapes.push_back(std::move(compound));
    I.colliders.push_back(std::move(col));
  }
  for (int i = 0; i < 7; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    I.motors[k] = std::make_unique<btMultiBodyJointMotor>(I.mb.get(), i, 0.0, d.tauMax[k] * dt);
    I.world->addMultiBodyConstraint(I.motors[k].get());
    if (!jointLimits) continue;
    I.limits[k] = std::make_unique<btMultiBodyJointLimitConstraint>(I.mb.get(), i, d.qMin[k], d.qMax[k]);
    I.world->addMultiBodyConstraint(I.limits[k].get());
  }
}

vpBenchBareBullet::~vpBenchBareBullet() = default;

void vpBenchBareBullet::setPosition(const double *q)
{
  for (int i = 0; i < 7; ++i) {
    m_impl->mb->setJointPos(i, q[i]);
    m_impl->mb->setJointVel(i, 0.0);
  }
  btAlignedObjectArray<btQuaternion> sq;
  btAlignedObjectArray<btVector3> sm;
  m_impl->mb->forwardKinematics(sq, sm);
  m_impl->mb->updateCollisionObjectWorldTransforms(sq, sm);
  m_impl->world->updateAabbs();
}

void vpBenchBareBullet::setVelocityTargets(const double *qdot)
{
  for (std::size_t i = 0; i < 7; ++i) m_impl->motors[i]->setVelocityTarget(qdot[i], 1.0);
}

void vpBenchBareBullet::step() { m_impl->world->stepSimulation(m_impl->dt, 0, m_impl->dt); }

void vpBenchBareBullet::getJoints(double *q, double *qdot) const
{
  for (int i = 0; i < 7; ++i) {
    q[i] = m_impl->mb->getJointPos(i);
    if (qdot) qdot[i] = m_impl->mb->getJointVel(i);
  }
}
