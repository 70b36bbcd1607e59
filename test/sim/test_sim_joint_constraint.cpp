// SPDX-License-Identifier: GPL-2.0-or-later
// vpSimJointConstraint (src/sim, internal) against what it replaces: seven btMultiBodyJointMotor and
// seven joint-limit constraints (Bullet's, with the upper-bound row's -1 on side A as the simulator
// had them), added to the world motor, limit, motor, ... It must give the solver the same rows
// in the same order with the same numbers, so the two worlds must stay equal to the bit, step
// after step: joint positions, velocities and the motors' impulses. A 7-link chain under gravity
// with a weak joint that sags onto its limit and a strong one driven into its limit, so that the
// limit rows are in the LCP with the motor rows, with the direct MLCP solver and with PGS.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <BulletDynamics/Featherstone/btMultiBodyMLCPConstraintSolver.h>
#include <BulletDynamics/MLCPSolvers/btDantzigSolver.h>

#include "vpSimJointConstraint.h"

namespace
{
constexpr int kN = 7;
constexpr double kDt = 1e-3;

// The former simulator's limit constraint: Bullet's, with both rows' Jacobians on side A.
class LimitOnSideA : public btMultiBodyJointLimitConstraint
{
public:
  using btMultiBodyJointLimitConstraint::btMultiBodyJointLimitConstraint;
  void finalizeMultiDof() override
  {
    btMultiBodyJointLimitConstraint::finalizeMultiDof();
    const int dof = 6 + m_bodyA->getLink(m_linkA).m_dofOffset;
    jacobianB(1)[dof] = 0.0;
    jacobianA(1)[dof] = -1.0;
  }
};

struct Chain {
  std::unique_ptr<btDefaultCollisionConfiguration> config{std::make_unique<btDefaultCollisionConfiguration>()};
  std::unique_ptr<btCollisionDispatcher> dispatcher{std::make_unique<btCollisionDispatcher>(config.get())};
  std::unique_ptr<btDbvtBroadphase> broadphase{std::make_unique<btDbvtBroadphase>()};
  std::unique_ptr<btDantzigSolver> dantzig;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::unique_ptr<btMultiBody> mb;
  std::unique_ptr<btSphereShape> sphere{std::make_unique<btSphereShape>(0.03)};
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;  // Bullet's motors and limits, or one vpSimJointConstraint
  std::array<btMultiBodyJointMotor *, kN> motors{};
  vpSimJointConstraint *joints{nullptr};
  double qMin[kN], qMax[kN], maxImpulse[kN];

  Chain(bool ours, bool mlcp, bool limits)
  {
    if (mlcp) {
      dantzig = std::make_unique<btDantzigSolver>();
      solver = std::make_unique<btMultiBodyMLCPConstraintSolver>(dantzig.get());
    } else {
      solver = std::make_unique<btMultiBodyConstraintSolver>();
    }
    world = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher.get(), broadphase.get(), solver.get(), config.get());
    world->setGravity(btVector3(0, 0, -9.81));
    world->getSolverInfo().m_numIterations = 50;
    mb = std::make_unique<btMultiBody>(kN, 0.0, btVector3(0, 0, 0), true, false);
    for (int i = 0; i < kN; ++i) {
      // Axes alternate y, z; links 0.3 m along z; a little asymmetry so that the dofs couple.
      const btVector3 axis = (i % 2 == 0) ? btVector3(0, 1, 0) : btVector3(0, 0, 1);
      mb->setupRevolute(i, 1.0 + 0.1 * i, btVector3(0.02, 0.03 + 0.002 * i, 0.01), i - 1,
                        btQuaternion(btVector3(1, 0, 0), 0.1 * i), axis, btVector3(0.01, 0.0, 0.3),
                        btVector3(0.02, 0.01, 0.15), true);
      qMin[i] = -1.0 - 0.05 * i;
      qMax[i] = 0.8 + 0.05 * i;
      maxImpulse[i] = (i == 1 ? 2.0 : 60.0) * kDt;  // joint 1 too weak to hold the chain up
    }
    mb->finalizeMultiDof();
    mb->setLinearDamping(0.0);
    mb->setAngularDamping(0.0);
    mb->setHasSelfCollision(false);
    mb->setCanSleep(false);
    world->addMultiBody(mb.get());
    for (int link = -1; link < kN; ++link) {  // a collider per link: one island, as the simulator's arm
      auto col = std::make_unique<btMultiBodyLinkCollider>(mb.get(), link);
      col->setCollisionShape(sphere.get());
      if (link < 0)
        mb->setBaseCollider(col.get());
      else
        mb->getLink(link).m_collider = col.get();
      world->addCollisionObject(col.get(), 1, 0);
      colliders.push_back(std::move(col));
    }
    if (ours) {
      auto c = std::make_unique<vpSimJointConstraint>(mb.get(), maxImpulse, qMin, qMax, limits);
      joints = c.get();
      constraints.push_back(std::move(c));
    } else {
      for (int i = 0; i < kN; ++i) {
        auto m = std::make_unique<btMultiBodyJointMotor>(mb.get(), i, 0.0, maxImpulse[i]);
        motors[static_cast<std::size_t>(i)] = m.get();
        constraints.push_back(std::move(m));
        if (limits)
          constraints.push_back(std::make_unique<LimitOnSideA>(mb.get(), i, qMin[i], qMax[i]));
      }
    }
    for (auto &c : constraints)
      world->addMultiBodyConstraint(c.get());
    const double q0[kN] = {0.2, 0.7, -0.3, 0.75, 0.1, -0.4, 0.3};
    for (int i = 0; i < kN; ++i)
      mb->setJointPos(i, q0[i]);
  }
  ~Chain()
  {
    for (auto &c : constraints)
      world->removeMultiBodyConstraint(c.get());
    for (auto &c : colliders)
      world->removeCollisionObject(c.get());
    world->removeMultiBody(mb.get());
  }
  void setTarget(int i, double v)
  {
    if (joints)
      joints->setVelocityTarget(i, v);
    else
      motors[static_cast<std::size_t>(i)]->setVelocityTarget(v, 1.0);
  }
  double motorImpulse(int i) const
  {
    return joints ? joints->getAppliedImpulse(i) : motors[static_cast<std::size_t>(i)]->getAppliedImpulse(0);
  }
  void step() { world->stepSimulation(kDt, 0, kDt); }
};

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void compareWorlds(bool mlcp, bool limits)
{
  Chain ref(false, mlcp, limits), ours(true, mlcp, limits);
  int stepsOnALimit = 0, firstDifference = -1;
  for (int k = 0; k < 3000 && firstDifference < 0; ++k) {
    for (int i = 0; i < kN; ++i) {
      // Smooth targets; joint 3 driven into its upper limit from 1 s on; joint 1 left at 0 (it sags).
      double v = (i == 1) ? 0.0 : 0.8 * std::sin(0.004 * k * (i + 1) + i);
      if (i == 3 && k >= 1000)
        v = 1.5;
      ref.setTarget(i, v);
      ours.setTarget(i, v);
    }
    ref.step();
    ours.step();
    bool onLimit = false;
    for (int i = 0; i < kN; ++i) {
      const double q = ref.mb->getJointPos(i);
      onLimit = onLimit || q <= ref.qMin[i] || q >= ref.qMax[i];
      if (!sameBits(q, ours.mb->getJointPos(i)) || !sameBits(ref.mb->getJointVel(i), ours.mb->getJointVel(i)) ||
          !sameBits(ref.motorImpulse(i), ours.motorImpulse(i)))
        firstDifference = k;
    }
    stepsOnALimit += onLimit ? 1 : 0;
  }
  std::printf("%s, limits %s: %d of 3000 steps with a joint on or past a limit; first difference at step %d (-1: none)\n",
              mlcp ? "MLCP" : "PGS ", limits ? "on" : "off", stepsOnALimit, firstDifference);
  EXPECT_EQ(firstDifference, -1) << "the two worlds must be equal to the bit";
  if (limits) {
    EXPECT_GT(stepsOnALimit, 500) << "the test must put limit rows in the solver";
  }
}
}  // namespace

TEST(SimJointConstraint, SameBitsAsBulletsMotorsAndLimitsMLCP) { compareWorlds(true, true); }
TEST(SimJointConstraint, SameBitsAsBulletsMotorsAndLimitsPGS) { compareWorlds(false, true); }
TEST(SimJointConstraint, SameBitsAsBulletsMotorsAloneMLCP) { compareWorlds(true, false); }

// The comparison can fail: a velocity target 1e-12 rad/s apart shows after one step.
TEST(SimJointConstraint, ComparisonDetectsADifferentRow)
{
  Chain ref(false, true, true), ours(true, true, true);
  ours.joints->setVelocityTarget(0, 1e-12);
  ref.setTarget(0, 0.0);
  ref.step();
  ours.step();
  EXPECT_FALSE(sameBits(ref.mb->getJointVel(0), ours.mb->getJointVel(0)));
}
