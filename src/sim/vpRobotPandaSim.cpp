// SPDX-License-Identifier: GPL-2.0-or-later
#include <visp_proximity/sim/vpRobotPandaSim.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include <Eigen/Eigenvalues>

#include <btBulletCollisionCommon.h>
#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <BulletDynamics/Featherstone/btMultiBodyMLCPConstraintSolver.h>
#include <BulletDynamics/MLCPSolvers/btDantzigSolver.h>

#include <visp3/core/vpPoseVector.h>
#include <visp3/core/vpVelocityTwistMatrix.h>
#include <visp3/robot/vpRobotException.h>

#include <visp_proximity/sim/vpPandaCommandResolver.h>
#include <visp_proximity/sim/vpSimException.h>

#include "vpSimCollisionGroups.h"
#include "vpSimDetail.h"
#include "vpSimJointConstraint.h"

namespace
{
using vpSimDetail::num;
using vpSimDetail::fillPose;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Vec7 = Eigen::Matrix<double, 7, 1>;

btTransform toBt(const Eigen::Matrix3d &R, const Eigen::Vector3d &t)
{
  return btTransform(btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                     btVector3(t(0), t(1), t(2)));
}

btTransform toBt(const vpHomogeneousMatrix &M)
{
  return btTransform(btMatrix3x3(M[0][0], M[0][1], M[0][2], M[1][0], M[1][1], M[1][2], M[2][0], M[2][1], M[2][2]),
                     btVector3(M[0][3], M[1][3], M[2][3]));
}

vpHomogeneousMatrix toVp(const btTransform &T)
{
  vpHomogeneousMatrix M;
  const btMatrix3x3 &R = T.getBasis();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      M[i][j] = R[i][j];
    M[i][3] = T.getOrigin()[i];
  }
  return M;
}

vpHomogeneousMatrix toVp(const Eigen::Matrix3d &R, const Eigen::Vector3d &t)
{
  vpHomogeneousMatrix M;
  fillPose(R, t, M);
  return M;
}

// Rotation whose z axis is the unit vector a.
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

/*! Bullet's multibody world, less the two parts of a step that only serve collisions when no
    collision pair can form: with arm-board contact off, the arm's colliders accept only the
    validation rays and the board only the sensor rays (their filters), so the broadphase never
    makes a pair and the narrow phase has nothing to do. Then the step skips
    - the collision detection (AABB update, broadphase, narrow phase): it would find nothing; the
      validation rays of castRay(..., true) update the AABBs themselves before their ray test;
    - the prediction of the link transforms (predictMultiBodyTransforms: the colliders'
      interpolation transforms, which only continuous collision detection of a pair reads),
      except what it does for a sleeping multibody (velocities cleared), kept as it was.
    The dynamics are the same operations on the same numbers. With contact on, nothing is skipped. */
class vpSimWorld : public btMultiBodyDynamicsWorld
{
public:
  vpSimWorld(btDispatcher *dispatcher, btBroadphaseInterface *broadphase, btMultiBodyConstraintSolver *solver,
             btCollisionConfiguration *config, bool collisions)
    : btMultiBodyDynamicsWorld(dispatcher, broadphase, solver, config), m_collisions(collisions)
  {
  }
  void performDiscreteCollisionDetection() override
  {
    if (m_collisions)
      btMultiBodyDynamicsWorld::performDiscreteCollisionDetection();
  }

protected:
  void predictUnconstraintMotion(btScalar timeStep) override
  {
    if (m_collisions) {
      btMultiBodyDynamicsWorld::predictUnconstraintMotion(timeStep);
      return;
    }
    btDiscreteDynamicsWorld::predictUnconstraintMotion(timeStep);  // rigid bodies (there are none)
    for (int b = 0; b < m_multiBodies.size(); ++b) {
      btMultiBody *body = m_multiBodies[b];
      bool sleeping = body->getBaseCollider() && body->getBaseCollider()->getActivationState() == ISLAND_SLEEPING;
      for (int l = 0; l < body->getNumLinks(); ++l)
        if (body->getLink(l).m_collider && body->getLink(l).m_collider->getActivationState() == ISLAND_SLEEPING)
          sleeping = true;
      if (sleeping)
        body->clearVelocities();
    }
  }

private:
  bool m_collisions;
};

// Group of the validation rays of castRay(..., seeRobot = true) only: the arm's colliders accept
// it whether or not they collide with the target (sensor rays, kRay, still never see the arm).
constexpr int kValidationRay = 1 << 11;

// setVelocity() calls in a row without a physics step after which a sampling time of 0 is taken
// for a frozen loop (vpRobotPandaSim::setVelocity).
constexpr unsigned int kFrozenCalls = 1000;
// The default sampling time (s): the case study's control period, 100 Hz.
constexpr double kDefaultSamplingTime = 0.01;

void checkFinite(const vpColVector &v, unsigned size, const std::string &what)
{
  if (v.size() != size)
    throw vpSimException(vpSimException::badDimension,
                         what + " has size " + std::to_string(v.size()) + ", expected " + std::to_string(size));
  for (unsigned i = 0; i < size; ++i)
    if (!std::isfinite(v[i]))
      throw vpSimException(vpSimException::badParameter, what + "[" + std::to_string(i) + "] = " + num(v[i]) + " is not finite");
}
}  // namespace

struct vpRobotPandaSim::Impl {
  vpPandaModel model;
  vpRobotPandaSimParams params;
  vpPandaCommandResolver command;  // steps 1-3 of the class description (uses model: declared after it)

  // Bullet objects, declared in construction order (destroyed in reverse after removal from the world).
  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btMLCPSolverInterface> mlcpSolver;  // used by solver (MLCP only): outlives it
  std::unique_ptr<btMultiBodyConstraintSolver> solver;  // used by world: outlives it
  btMultiBodyMLCPConstraintSolver *mlcp{nullptr};       // solver.get() when MLCP, else null
  std::unique_ptr<vpSimWorld> world;
  std::unique_ptr<btMultiBody> mb;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::unique_ptr<vpSimJointConstraint> joints;  // the 7 motors and, if enabled, the 7 joint limits
  std::array<btTransform, 7> comMdh;  // DH frame i+1 in the COM frame of Bullet link i
  // target
  std::unique_ptr<btTriangleMesh> targetMesh;
  std::unique_ptr<btCollisionShape> targetShape;
  std::unique_ptr<btCollisionObject> targetObject;
  vpHomogeneousMatrix fMt;
  double targetW{0.0}, targetH{0.0};

  // state and command
  vpHomogeneousMatrix flMe;
  Eigen::Matrix3d flRe{Eigen::Matrix3d::Identity()};
  Eigen::Vector3d flTe{Eigen::Vector3d::Zero()};
  vpHomogeneousMatrix eMc;  // tool frame F_C in F_E
  double samplingTime{0.0};         // s, the control period of setVelocity() (set in the constructor)
  unsigned int samplingSteps{0};    // physics steps per setVelocity()
  // setVelocity() calls in a row with no physics step between them (sampling time 0): a loop that
  // never advances the simulation is refused after kFrozenCalls of them.
  unsigned long long stepsAtLastCommand{~0ULL};
  unsigned int frozenCalls{0};
  vpColVector qDisplacementRef;     // joints at the previous getDisplacement()
  Vec7 lastTargets{Vec7::Zero()};
  unsigned long long steps{0};

  Impl(const vpPandaModel &m, const vpRobotPandaSimParams &p)
    : model(m), params(p), command(model, p.dt, p.singularValueThreshold, p.maxDamping)
  {
  }

  ~Impl()
  {
    if (!world)
      return;
    removeTarget();
    if (joints)
      world->removeMultiBodyConstraint(joints.get());
    for (auto &c : colliders)
      world->removeCollisionObject(c.get());
    if (mb)
      world->removeMultiBody(mb.get());
  }

  void removeTarget()
  {
    if (targetObject)
      world->removeCollisionObject(targetObject.get());
    targetObject.reset();
    targetShape.reset();
    targetMesh.reset();
  }

  void readJoints(double *q, double *qd) const
  {
    for (int i = 0; i < 7; ++i) {
      q[i] = mb->getJointPos(i);
      if (qd)
        qd[i] = mb->getJointVel(i);
    }
  }

  //! Model FK at the current joint positions.
  void currentPoses(vpPandaPoses &P) const
  {
    double q[7];
    readJoints(q, nullptr);
    model.computePoses(q, P);
  }

  void build();
  void updateTransforms()
  {
    btAlignedObjectArray<btQuaternion> scratchQ;
    btAlignedObjectArray<btVector3> scratchM;
    mb->forwardKinematics(scratchQ, scratchM);
    mb->updateCollisionObjectWorldTransforms(scratchQ, scratchM);
    world->updateAabbs();
  }
};

void vpRobotPandaSim::Impl::build()
{
  const vpPandaModelData &d = model.data();
  config = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher = std::make_unique<btCollisionDispatcher>(config.get());
  broadphase = std::make_unique<btDbvtBroadphase>();
  if (params.solver == vpSimSolver::MLCP_Dantzig) {
    mlcpSolver = std::make_unique<btDantzigSolver>();
    auto s = std::make_unique<btMultiBodyMLCPConstraintSolver>(mlcpSolver.get());
    mlcp = s.get();
    solver = std::move(s);
  } else {
    solver = std::make_unique<btMultiBodyConstraintSolver>();
  }
  world = std::make_unique<vpSimWorld>(dispatcher.get(), broadphase.get(), solver.get(), config.get(), params.robotTargetContact);
  world->setGravity(btVector3(0, 0, -params.gravity));
  world->getSolverInfo().m_numIterations = params.solverIterations;
  world->getSolverInfo().m_leastSquaresResidualThreshold = params.solverResidualThreshold;

  mb = std::make_unique<btMultiBody>(7, 0.0, btVector3(0, 0, 0), true, false);
  mb->setBaseWorldTransform(btTransform::getIdentity());

  // Zero-configuration DH frames (F_0 .. F_7) in F_0.
  const double qzero[7] = {0, 0, 0, 0, 0, 0, 0};
  vpPandaPoses P0;
  model.computePoses(qzero, P0);

  // COM frames: principal axes of each link's inertia (Bullet needs a diagonal inertia).
  std::array<Eigen::Matrix3d, 8> Rc;  // world rotation of the Bullet frame at q = 0 (0 = base)
  std::array<Eigen::Vector3d, 8> tc;
  Rc[0].setIdentity();
  tc[0].setZero();
  for (int i = 0; i < 7; ++i) {
    const vpPandaLinkInertia &L = d.links[i];
    Eigen::Matrix3d I;
    I << L.inertia[0], L.inertia[3], L.inertia[4], L.inertia[3], L.inertia[1], L.inertia[5], L.inertia[4], L.inertia[5],
        L.inertia[2];
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
    Eigen::Matrix3d dhRcom = es.eigenvectors();
    if (dhRcom.determinant() < 0)
      dhRcom.col(2) = -dhRcom.col(2);
    const Eigen::Vector3d principal = es.eigenvalues();
    const Eigen::Vector3d dhTcom(L.com[0], L.com[1], L.com[2]);
    Rc[i + 1] = P0.R[i + 1] * dhRcom;
    tc[i + 1] = P0.t[i + 1] + P0.R[i + 1] * dhTcom;
    comMdh[i] = toBt(dhRcom, dhTcom).inverse();

    const Eigen::Matrix3d rotParentToThis = Rc[i + 1].transpose() * Rc[i];
    btQuaternion quat;
    toBt(rotParentToThis, Eigen::Vector3d::Zero()).getBasis().getRotation(quat);
    const Eigen::Vector3d axis = dhRcom.transpose() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d pivot = P0.t[i + 1];  // on joint i's axis
    const Eigen::Vector3d parentComToPivot = Rc[i].transpose() * (pivot - tc[i]);
    const Eigen::Vector3d pivotToCom = dhRcom.transpose() * dhTcom;
    mb->setupRevolute(i, L.mass, btVector3(principal(0), principal(1), principal(2)), i - 1, quat,
                      btVector3(axis(0), axis(1), axis(2)),
                      btVector3(parentComToPivot(0), parentComToPivot(1), parentComToPivot(2)),
                      btVector3(pivotToCom(0), pivotToCom(1), pivotToCom(2)), true);
  }
  mb->finalizeMultiDof();
  mb->setLinearDamping(0.0);  // Bullet's default 0.04 would act as an unmodelled friction
  mb->setAngularDamping(0.0);
  mb->setUseGyroTerm(true);
  mb->setHasSelfCollision(false);
  mb->setCanSleep(false);
  world->addMultiBody(mb.get());

  // Colliders: capsules per link in the link's Bullet (COM) frame.
  const int robotMask = (params.robotTargetContact ? vpSimCollision::kTarget : 0) | kValidationRay;
  for (int link = 0; link <= 7; ++link) {
    auto compound = std::make_unique<btCompoundShape>();
    for (const vpPandaCapsule &c : d.capsules) {
      if (c.link != link)
        continue;
      auto cap = std::make_unique<btCapsuleShapeZ>(c.radius, c.length);
      const Eigen::Vector3d a(c.axis[0], c.axis[1], c.axis[2]);
      const btTransform dhMcap = toBt(zTo(a), Eigen::Vector3d(c.center[0], c.center[1], c.center[2]));
      const btTransform local = (link == 0) ? dhMcap : comMdh[link - 1] * dhMcap;
      compound->addChildShape(local, cap.get());
      shapes.push_back(std::move(cap));
    }
    if (compound->getNumChildShapes() == 0)
      continue;
    auto col = std::make_unique<btMultiBodyLinkCollider>(mb.get(), link - 1);
    col->setCollisionShape(compound.get());
    if (link == 0) {
      col->setWorldTransform(btTransform::getIdentity());
      mb->setBaseCollider(col.get());
    } else {
      mb->getLink(link - 1).m_collider = col.get();
    }
    world->addCollisionObject(col.get(), vpSimCollision::kRobot, robotMask);
    shapes.push_back(std::move(compound));
    colliders.push_back(std::move(col));
  }

  // The row order of vpSimJointConstraint assumes the arm's constraints in one island: every link
  // has a collider (the capsules of data/panda.yaml), which merges them.
  for (int i = 0; i < 7; ++i)
    if (!mb->getLink(i).m_collider)
      throw vpSimException(vpSimException::badState, "vpRobotPandaSim: link " + std::to_string(i + 1) + " has no collision capsule");
  double maxImpulse[7];
  for (int i = 0; i < 7; ++i)
    maxImpulse[i] = d.tauMax[i] * params.dt;
  joints = std::make_unique<vpSimJointConstraint>(mb.get(), maxImpulse, d.qMin.data(), d.qMax.data(), params.jointLimitConstraints);
  world->addMultiBodyConstraint(joints.get());
}

vpRobotPandaSim::vpRobotPandaSim(const vpPandaModel &model, const vpRobotPandaSimParams &params)
  : m_impl(std::make_unique<Impl>(model, params))
{
  if (!(std::isfinite(params.dt) && params.dt > 0.0 && params.dt <= 0.01))
    throw vpSimException(vpSimException::badParameter, "vpRobotPandaSimParams::dt = " + num(params.dt) + " s, allowed (0, 0.01]");
  if (params.solverIterations < 1 || params.solverIterations > 10000)
    throw vpSimException(vpSimException::badParameter, "vpRobotPandaSimParams::solverIterations = " +
                                                           std::to_string(params.solverIterations) + ", allowed [1, 10000]");
  if (params.solver != vpSimSolver::MLCP_Dantzig && params.solver != vpSimSolver::PGS)
    throw vpSimException(vpSimException::badParameter, "vpRobotPandaSimParams::solver = " +
                                                           std::to_string(static_cast<int>(params.solver)) +
                                                           ", allowed MLCP_Dantzig (0) or PGS (1)");
  if (!(std::isfinite(params.solverResidualThreshold) && params.solverResidualThreshold >= 0.0))
    throw vpSimException(vpSimException::badParameter, "vpRobotPandaSimParams::solverResidualThreshold = " +
                                                           num(params.solverResidualThreshold) + ", must be finite and >= 0");
  if (!(std::isfinite(params.gravity) && params.gravity >= 0.0))
    throw vpSimException(vpSimException::badParameter, "vpRobotPandaSimParams::gravity = " + num(params.gravity) + ", must be finite and >= 0");
  if (!(std::isfinite(params.singularValueThreshold) && params.singularValueThreshold > 0.0))
    throw vpSimException(vpSimException::badParameter, "vpRobotPandaSimParams::singularValueThreshold = " +
                                                           num(params.singularValueThreshold) + ", must be finite and > 0");
  if (!(std::isfinite(params.maxDamping) && params.maxDamping >= 0.0))
    throw vpSimException(vpSimException::badParameter, "vpRobotPandaSimParams::maxDamping = " + num(params.maxDamping) + ", must be finite and >= 0");
  if (!(std::isfinite(params.targetThickness) && params.targetThickness > 0.0))
    throw vpSimException(vpSimException::badParameter, "vpRobotPandaSimParams::targetThickness = " + num(params.targetThickness) + ", must be > 0");
  m_impl->build();
  // vpRobot's Cartesian limits start at the model's (the saturation uses the smaller of the two).
  maxTranslationVelocity = model.data().vMax;
  maxRotationVelocity = model.data().wMax;
  setPosition(vpPandaModel::getQNeutral());
  vpRobotPandaSim::init();
  // As ViSP's simulators: each setVelocity() moves the robot by one sampling time. The multiple
  // of dt nearest kDefaultSamplingTime (exactly 10 ms at the default 1 ms step), at least dt.
  setSamplingTime(std::max(1.0, std::round(kDefaultSamplingTime / params.dt)) * params.dt);
}

void vpRobotPandaSim::init()
{
  nDof = static_cast<int>(vpPandaModel::kDof);
  eJeAvailable = 1;
  fJeAvailable = 1;
  stopCommand();
  vpRobot::setRobotState(vpRobot::STATE_STOP);
}

void vpRobotPandaSim::stopCommand() { m_impl->command.stop(); }

vpRobot::vpRobotStateType vpRobotPandaSim::setRobotState(const vpRobot::vpRobotStateType newState)
{
  switch (newState) {
  case vpRobot::STATE_STOP:
  case vpRobot::STATE_POSITION_CONTROL:
    stopCommand();
    break;
  case vpRobot::STATE_VELOCITY_CONTROL:
    if (getRobotState() != vpRobot::STATE_VELOCITY_CONTROL)
      stopCommand();
    break;
  default:
    throw vpRobotException(vpRobotException::wrongStateError,
                           "vpRobotPandaSim::setRobotState: state " + std::to_string(static_cast<int>(newState)) +
                               " is not simulated (STATE_STOP, STATE_VELOCITY_CONTROL, STATE_POSITION_CONTROL)");
  }
  return vpRobot::setRobotState(newState);
}

void vpRobotPandaSim::setSamplingTime(const double &delta_t)
{
  const double dt = m_impl->params.dt;
  const double n = std::round(delta_t / dt);
  if (!(std::isfinite(delta_t) && delta_t >= 0.0) || std::fabs(delta_t - n * dt) > 1e-9 * dt || n > 1e9)
    throw vpSimException(vpSimException::badParameter, "vpRobotPandaSim::setSamplingTime delta_t = " + num(delta_t) +
                                                           " s, allowed: >= 0 and a multiple of the physics step " + num(dt) + " s");
  m_impl->samplingTime = delta_t;
  m_impl->samplingSteps = static_cast<unsigned int>(n);
}

double vpRobotPandaSim::getSamplingTime() const { return m_impl->samplingTime; }

void vpRobotPandaSim::checkVelocityState() const
{
  if (getRobotState() != vpRobot::STATE_VELOCITY_CONTROL)
    throw vpRobotException(vpRobotException::wrongStateError, "vpRobotPandaSim: cannot send a velocity to the robot. "
                                                              "Use setRobotState(vpRobot::STATE_VELOCITY_CONTROL) first.");
}

vpRobotPandaSim::~vpRobotPandaSim() = default;

const vpPandaModel &vpRobotPandaSim::getModel() const { return m_impl->model; }
const vpRobotPandaSimParams &vpRobotPandaSim::getParams() const { return m_impl->params; }

void vpRobotPandaSim::setPosition(const vpColVector &q)
{
  vpPandaModel::checkJoints(q, "vpRobotPandaSim::setPosition q");
  const vpPandaModelData &d = m_impl->model.data();
  for (unsigned i = 0; i < 7; ++i)
    if (q[i] < d.qMin[i] || q[i] > d.qMax[i])
      throw vpSimException(vpSimException::badParameter, "vpRobotPandaSim::setPosition q[" + std::to_string(i) + "] = " +
                                                             num(q[i]) + " rad, allowed [" + num(d.qMin[i]) + ", " + num(d.qMax[i]) + "]");
  for (int i = 0; i < 7; ++i) {
    m_impl->mb->setJointPos(i, q[i]);
    m_impl->mb->setJointVel(i, 0.0);
  }
  m_impl->command.stop();
  m_impl->command.clearJointLimit();
  m_impl->updateTransforms();
  m_impl->qDisplacementRef = q;
}

void vpRobotPandaSim::setPosition(const vpRobot::vpControlFrameType frame, const vpColVector &position)
{
  vpColVector q;
  switch (frame) {
  case vpRobot::JOINT_STATE:
    q = position;
    break;
  case vpRobot::END_EFFECTOR_FRAME:
  case vpRobot::REFERENCE_FRAME:
  case vpRobot::TOOL_FRAME: {
    checkFinite(position, 6, "vpRobotPandaSim::setPosition pose");
    vpHomogeneousMatrix fMe(vpPoseVector(position[0], position[1], position[2], position[3], position[4], position[5]));
    if (frame == vpRobot::TOOL_FRAME)
      fMe = fMe * m_impl->eMc.inverse();
    vpColVector qNow;
    getPosition(vpRobot::JOINT_STATE, qNow);
    if (!m_impl->model.inverseKinematics(m_impl->flMe, fMe, qNow, q))
      throw vpSimException(vpSimException::badState, "vpRobotPandaSim::setPosition: pose (" + num(position[0]) + ", " +
                                                         num(position[1]) + ", " + num(position[2]) + " m) not reachable "
                                                         "within the joint limits (inverse kinematics did not converge)");
    break;
  }
  default:
    throw vpSimException(vpSimException::badParameter, "vpRobotPandaSim::setPosition: frame " + std::to_string(static_cast<int>(frame)) +
                                                           " not supported (JOINT_STATE, END_EFFECTOR_FRAME, TOOL_FRAME, REFERENCE_FRAME)");
  }
  setPosition(q);
  vpRobot::setRobotState(vpRobot::STATE_POSITION_CONTROL);
}

void vpRobotPandaSim::set_eMc(const vpHomogeneousMatrix &eMc)
{
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 4; ++j)
      if (!std::isfinite(eMc[i][j]))
        throw vpSimException(vpSimException::badParameter, "vpRobotPandaSim::set_eMc: entry (" + std::to_string(i) + "," +
                                                               std::to_string(j) + ") is not finite");
  if (!eMc.isAnHomogeneousMatrix(1e-9))
    throw vpSimException(vpSimException::badParameter, "vpRobotPandaSim::set_eMc: not a rigid transform (rotation not orthonormal)");
  m_impl->eMc = eMc;
}

vpHomogeneousMatrix vpRobotPandaSim::get_eMc() const { return m_impl->eMc; }
vpColVector vpRobotPandaSim::getJointMin() const { return m_impl->model.getQMin(); }
vpColVector vpRobotPandaSim::getJointMax() const { return m_impl->model.getQMax(); }

void vpRobotPandaSim::set_flMe(const vpHomogeneousMatrix &flMe)
{
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 4; ++j)
      if (!std::isfinite(flMe[i][j]))
        throw vpSimException(vpSimException::badParameter, "vpRobotPandaSim::set_flMe: entry (" + std::to_string(i) + "," +
                                                               std::to_string(j) + ") is not finite");
  if (!flMe.isAnHomogeneousMatrix(1e-9))
    throw vpSimException(vpSimException::badParameter, "vpRobotPandaSim::set_flMe: not a rigid transform (rotation not orthonormal)");
  m_impl->flMe = flMe;
  for (unsigned i = 0; i < 3; ++i) {
    for (unsigned j = 0; j < 3; ++j)
      m_impl->flRe(i, j) = flMe[i][j];
    m_impl->flTe(i) = flMe[i][3];
  }
  m_impl->command.set_flMe(flMe);
}

const vpHomogeneousMatrix &vpRobotPandaSim::get_flMe() const { return m_impl->flMe; }

void vpRobotPandaSim::setVelocity(const vpRobot::vpControlFrameType frame, const vpColVector &vel)
{
  checkVelocityState();
  Impl &I = *m_impl;
  const vpPandaModelData &d = I.model.data();
  const double vMax = std::min(getMaxTranslationVelocity(), d.vMax), wMax = std::min(getMaxRotationVelocity(), d.wMax);
  switch (frame) {
  case vpRobot::JOINT_STATE:
    checkFinite(vel, 7, "vpRobotPandaSim::setVelocity(JOINT_STATE) qdot");
    I.command.setJointVelocity(vel.data);
    break;
  case vpRobot::END_EFFECTOR_FRAME:
  case vpRobot::TOOL_FRAME:
  case vpRobot::REFERENCE_FRAME: {
    checkFinite(vel, 6, frame == vpRobot::END_EFFECTOR_FRAME ? "vpRobotPandaSim::setVelocity(END_EFFECTOR_FRAME) v"
                        : frame == vpRobot::TOOL_FRAME       ? "vpRobotPandaSim::setVelocity(TOOL_FRAME) v"
                                                             : "vpRobotPandaSim::setVelocity(REFERENCE_FRAME) v");
    Vec6 v;
    for (int i = 0; i < 6; ++i)
      v(i) = vel[static_cast<unsigned>(i)];
    const double s = vpPandaCommandResolver::twistScale(v.data(), vMax, wMax);
    Vec6 twist = s * v;
    if (frame == vpRobot::TOOL_FRAME) {
      // The twist of F_C in F_C as the twist of F_E in F_E: eVc v_c (F_C is fixed on F_E).
      const vpVelocityTwistMatrix eVc(I.eMc);
      for (int r = 0; r < 6; ++r) {
        twist(r) = 0.0;
        for (int c = 0; c < 6; ++c)
          twist(r) += eVc[static_cast<unsigned>(r)][static_cast<unsigned>(c)] * s * v(c);
      }
    }
    I.command.setTwist(frame == vpRobot::REFERENCE_FRAME ? vpPandaCommandResolver::Frame::Reference
                                                         : vpPandaCommandResolver::Frame::EndEffector,
                       twist, s);
    break;
  }
  default:
    throw vpSimException(vpSimException::badParameter, "vpRobotPandaSim::setVelocity: frame " + std::to_string(static_cast<int>(frame)) +
                                                           " not supported (JOINT_STATE, END_EFFECTOR_FRAME, TOOL_FRAME, REFERENCE_FRAME)");
  }
  if (I.samplingSteps > 0) {
    step(I.samplingSteps);
    return;
  }
  // Sampling time 0: the caller steps. A loop that only sends velocities would never move.
  const unsigned long long n = getStepCount();
  I.frozenCalls = (n == I.stepsAtLastCommand) ? I.frozenCalls + 1 : 0;
  I.stepsAtLastCommand = n;
  if (I.frozenCalls >= kFrozenCalls) {
    I.frozenCalls = 0;
    throw vpSimException(vpSimException::badState,
                         "vpRobotPandaSim::setVelocity: " + std::to_string(kFrozenCalls) +
                             " calls in a row with no physics step between them: the sampling time is 0, so "
                             "setVelocity() does not advance the simulation. Call setSamplingTime(T > 0) (each "
                             "setVelocity() then moves the robot by T, as ViSP's simulators) or step() after each command");
  }
}

double vpRobotPandaSim::getCommandScale() const { return m_impl->command.getCommandScale(); }

vpColVector vpRobotPandaSim::getJointVelocityCommand() const
{
  vpColVector v(7);
  for (unsigned i = 0; i < 7; ++i)
    v[i] = m_impl->lastTargets(static_cast<int>(i));
  return v;
}

void vpRobotPandaSim::step()
{
  Impl &I = *m_impl;
  double q[7];
  I.readJoints(q, nullptr);
  I.command.resolve(q, I.lastTargets);
  for (int i = 0; i < 7; ++i)
    I.joints->setVelocityTarget(i, I.lastTargets(i));
  I.world->stepSimulation(I.params.dt, 0, I.params.dt);
  ++I.steps;
}

void vpRobotPandaSim::step(unsigned int n)
{
  for (unsigned int k = 0; k < n; ++k)
    step();
}

double vpRobotPandaSim::getTime() const { return static_cast<double>(m_impl->steps) * m_impl->params.dt; }
unsigned long long vpRobotPandaSim::getStepCount() const { return m_impl->steps; }

void vpRobotPandaSim::getPosition(const vpRobot::vpControlFrameType frame, vpColVector &position) const
{
  if (frame == vpRobot::JOINT_STATE) {
    position.resize(7, false);
    m_impl->readJoints(position.data, nullptr);
  } else {
    vpPoseVector p;
    getPosition(frame, p);
    position = vpColVector(p);
  }
}

void vpRobotPandaSim::getPosition(const vpRobot::vpControlFrameType frame, vpColVector &position)
{
  static_cast<const vpRobotPandaSim &>(*this).getPosition(frame, position);
}

void vpRobotPandaSim::getPosition(const vpRobot::vpControlFrameType frame, vpPoseVector &pose) const
{
  if (frame == vpRobot::END_EFFECTOR_FRAME || frame == vpRobot::REFERENCE_FRAME)
    pose.buildFrom(get_fMe());
  else if (frame == vpRobot::TOOL_FRAME)
    pose.buildFrom(get_fMe() * m_impl->eMc);
  else
    throw vpSimException(vpSimException::badParameter, "vpRobotPandaSim::getPosition(vpPoseVector): frame " +
                                                           std::to_string(static_cast<int>(frame)) +
                                                           " not supported (END_EFFECTOR_FRAME, TOOL_FRAME, REFERENCE_FRAME)");
}

void vpRobotPandaSim::getDisplacement(const vpRobot::vpControlFrameType frame, vpColVector &displacement)
{
  vpColVector q;
  getPosition(vpRobot::JOINT_STATE, q);
  const vpColVector &q0 = m_impl->qDisplacementRef;
  if (frame == vpRobot::JOINT_STATE) {
    displacement = q - q0;
  } else if (frame == vpRobot::END_EFFECTOR_FRAME || frame == vpRobot::TOOL_FRAME) {
    const vpHomogeneousMatrix eMc = frame == vpRobot::TOOL_FRAME ? m_impl->eMc : vpHomogeneousMatrix();
    displacement = vpColVector(vpPoseVector((get_fMe(q0) * eMc).inverse() * get_fMe(q) * eMc));
  } else {
    throw vpSimException(vpSimException::badParameter, "vpRobotPandaSim::getDisplacement: frame " +
                                                           std::to_string(static_cast<int>(frame)) +
                                                           " not supported (JOINT_STATE, END_EFFECTOR_FRAME, TOOL_FRAME)");
  }
  m_impl->qDisplacementRef = q;
}

vpHomogeneousMatrix vpRobotPandaSim::get_fMe() const
{
  vpHomogeneousMatrix fMe;
  get_fMe(fMe);
  return fMe;
}

void vpRobotPandaSim::getMountPose(vpSimMountFrame frame, vpHomogeneousMatrix &fMx) const
{
  if (frame == vpSimMountFrame::Flange) {
    vpPandaPoses P;
    m_impl->currentPoses(P);
    fillPose(P.R[8], P.t[8], fMx);
    return;
  }
  get_fMe(fMx);
  if (frame != vpSimMountFrame::Tool)
    return;
  // fMc = fMe eMc in place, row by row (a row of the product needs only the same row of fMe), without
  // temporaries: the sensors sample at every physics step.
  const vpHomogeneousMatrix &eMc = m_impl->eMc;
  for (unsigned r = 0; r < 3; ++r) {
    double row[4];
    for (unsigned c = 0; c < 4; ++c) {
      double acc = (c == 3) ? fMx[r][3] : 0.0;
      for (unsigned k = 0; k < 3; ++k)
        acc += fMx[r][k] * eMc[k][c];
      row[c] = acc;
    }
    for (unsigned c = 0; c < 4; ++c)
      fMx[r][c] = row[c];
  }
}

void vpRobotPandaSim::get_fMe(vpHomogeneousMatrix &fMe) const
{
  const Impl &I = *m_impl;
  vpPandaPoses P;
  I.currentPoses(P);
  fillPose(P.R[8] * I.flRe, P.t[8] + P.R[8] * I.flTe, fMe);
}

vpHomogeneousMatrix vpRobotPandaSim::get_fMe(const vpColVector &q) const { return m_impl->model.get_fMflange(q) * m_impl->flMe; }
vpHomogeneousMatrix vpRobotPandaSim::get_fMc(const vpColVector &q) const { return get_fMe(q) * m_impl->eMc; }

vpHomogeneousMatrix vpRobotPandaSim::get_fMflange() const
{
  vpPandaPoses P;
  m_impl->currentPoses(P);
  return toVp(P.R[8], P.t[8]);
}

void vpRobotPandaSim::getVelocity(const vpRobot::vpControlFrameType frame, vpColVector &velocity) const
{
  double q[7], qd[7];
  m_impl->readJoints(q, qd);
  vpColVector vqd(7);
  for (unsigned i = 0; i < 7; ++i)
    vqd[i] = qd[i];
  if (frame == vpRobot::JOINT_STATE)
    velocity = vqd;
  else if (frame == vpRobot::END_EFFECTOR_FRAME)
    velocity = get_eJe() * vqd;
  else if (frame == vpRobot::TOOL_FRAME)
    velocity = vpVelocityTwistMatrix(m_impl->eMc.inverse()) * (get_eJe() * vqd);
  else if (frame == vpRobot::REFERENCE_FRAME)
    velocity = get_fJe() * vqd;
  else
    throw vpSimException(vpSimException::badParameter, "vpRobotPandaSim::getVelocity: frame " + std::to_string(static_cast<int>(frame)) + " not supported");
}

vpMatrix vpRobotPandaSim::get_fJe() const
{
  vpColVector q;
  getPosition(vpRobot::JOINT_STATE, q);
  return m_impl->model.get_fJe(q, m_impl->flMe);
}
vpMatrix vpRobotPandaSim::get_eJe() const
{
  vpColVector q;
  getPosition(vpRobot::JOINT_STATE, q);
  return m_impl->model.get_eJe(q, m_impl->flMe);
}
void vpRobotPandaSim::get_eJe(vpMatrix &eJe_) { eJe_ = get_eJe(); }
void vpRobotPandaSim::get_fJe(vpMatrix &fJe_) { fJe_ = get_fJe(); }
void vpRobotPandaSim::get_eJe(const vpColVector &q, vpMatrix &eJe_) const { eJe_ = m_impl->model.get_eJe(q, m_impl->flMe); }
void vpRobotPandaSim::get_fJe(const vpColVector &q, vpMatrix &fJe_) const { fJe_ = m_impl->model.get_fJe(q, m_impl->flMe); }

vpColVector vpRobotPandaSim::getMotorTorques() const
{
  vpColVector tau(7);
  for (unsigned i = 0; i < 7; ++i)
    tau[i] = m_impl->joints->getAppliedImpulse(static_cast<int>(i)) / m_impl->params.dt;
  return tau;
}

std::optional<int> vpRobotPandaSim::jointLimitReached() const { return m_impl->command.jointLimitReached(); }
unsigned long long vpRobotPandaSim::getSolverFallbackCount() const
{
  return m_impl->mlcp ? static_cast<unsigned long long>(m_impl->mlcp->getNumFallbacks()) : 0ULL;
}

std::optional<double> vpRobotPandaSim::getSmallestSingularValue() const { return m_impl->command.getSmallestSingularValue(); }
bool vpRobotPandaSim::isNearSingularity() const { return m_impl->command.isNearSingularity(); }

std::vector<vpHomogeneousMatrix> vpRobotPandaSim::getBulletLinkPoses() const
{
  std::vector<vpHomogeneousMatrix> out(9);
  out[0] = toVp(m_impl->mb->getBaseWorldTransform());
  for (int i = 0; i < 7; ++i) {
    const btMultiBodyLinkCollider *col = m_impl->mb->getLink(i).m_collider;
    if (!col)
      throw vpSimException(vpSimException::badState, "vpRobotPandaSim: link " + std::to_string(i + 1) + " has no collider");
    out[static_cast<std::size_t>(i) + 1] = toVp(col->getWorldTransform() * m_impl->comMdh[i]);
  }
  const vpPandaDH &fl = m_impl->model.data().flange;
  out[8] = out[7] * vpHomogeneousMatrix(0, 0, 0, fl.alpha, 0, 0) * vpHomogeneousMatrix(fl.a, 0, fl.d, 0, 0, 0);
  return out;
}

void vpRobotPandaSim::setTarget(const vpHomogeneousMatrix &fMt, double width, double height)
{
  if (!(std::isfinite(width) && width > 0.0))
    throw vpSimException(vpSimException::badParameter, "vpRobotPandaSim::setTarget width = " + num(width) + " m, must be finite and > 0");
  if (!(std::isfinite(height) && height > 0.0))
    throw vpSimException(vpSimException::badParameter, "vpRobotPandaSim::setTarget height = " + num(height) + " m, must be finite and > 0");
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 4; ++j)
      if (!std::isfinite(fMt[i][j]))
        throw vpSimException(vpSimException::badParameter, "vpRobotPandaSim::setTarget fMt entry (" + std::to_string(i) + "," +
                                                               std::to_string(j) + ") is not finite");
  if (!fMt.isAnHomogeneousMatrix(1e-9))
    throw vpSimException(vpSimException::badParameter, "vpRobotPandaSim::setTarget fMt is not a rigid transform");
  Impl &I = *m_impl;
  I.removeTarget();
  const double w = 0.5 * width, h = 0.5 * height;
  btTransform pose = toBt(fMt);
  if (I.params.targetShape == vpSimTargetShape::TriangleMesh) {
    I.targetMesh = std::make_unique<btTriangleMesh>(true, false);
    const btVector3 c0(-w, -h, 0), c1(w, -h, 0), c2(w, h, 0), c3(-w, h, 0);
    I.targetMesh->addTriangle(c0, c1, c2);
    I.targetMesh->addTriangle(c0, c2, c3);
    I.targetShape = std::make_unique<btBvhTriangleMeshShape>(I.targetMesh.get(), true);
  } else {
    const double th = I.params.targetThickness;
    I.targetShape = std::make_unique<btBoxShape>(btVector3(w, h, 0.5 * th));
    pose = pose * btTransform(btMatrix3x3::getIdentity(), btVector3(0, 0, -0.5 * th));
  }
  I.targetObject = std::make_unique<btCollisionObject>();
  I.targetObject->setCollisionShape(I.targetShape.get());
  I.targetObject->setWorldTransform(pose);
  I.world->addCollisionObject(I.targetObject.get(), vpSimCollision::kTarget,
                              vpSimCollision::kRay | (I.params.robotTargetContact ? vpSimCollision::kRobot : 0));
  I.world->updateSingleAabb(I.targetObject.get());
  I.fMt = fMt;
  I.targetW = width;
  I.targetH = height;
}

void vpRobotPandaSim::setTarget(const vpSimBoard &board)
{
  if (!board.isValid())
    throw vpSimException(vpSimException::badParameter, "vpRobotPandaSim::setTarget: empty board (size 0)");
  setTarget(board.get_fMt(), board.getWidth(), board.getHeight());
}

vpSimBoard vpRobotPandaSim::getTarget() const { return vpSimBoard(getTargetPose(), m_impl->targetW, m_impl->targetH); }

bool vpRobotPandaSim::hasTarget() const { return static_cast<bool>(m_impl->targetObject); }

vpHomogeneousMatrix vpRobotPandaSim::getTargetPose() const
{
  if (!hasTarget())
    throw vpSimException(vpSimException::badState, "vpRobotPandaSim: no target set (call setTarget)");
  return m_impl->fMt;
}

vpPlane vpRobotPandaSim::getTargetPlane() const
{
  const vpHomogeneousMatrix fMt = getTargetPose();
  const double nx = fMt[0][2], ny = fMt[1][2], nz = fMt[2][2];
  const double D = -(nx * fMt[0][3] + ny * fMt[1][3] + nz * fMt[2][3]);
  return vpPlane(nx, ny, nz, D);
}

vpPlane vpRobotPandaSim::getTargetPlaneInE() const
{
  const vpHomogeneousMatrix eMt = get_fMe().inverse() * getTargetPose();
  const double nx = eMt[0][2], ny = eMt[1][2], nz = eMt[2][2];
  const double D = -(nx * eMt[0][3] + ny * eMt[1][3] + nz * eMt[2][3]);
  return vpPlane(nx, ny, nz, D);
}

std::optional<double> vpRobotPandaSim::castRay(const vpColVector &fOrigin, const vpColVector &fDir, double length,
                                               bool seeRobot) const
{
  checkFinite(fOrigin, 3, "vpRobotPandaSim::castRay origin");
  checkFinite(fDir, 3, "vpRobotPandaSim::castRay direction");
  if (std::fabs(fDir.frobeniusNorm() - 1.0) > 1e-9)
    throw vpSimException(vpSimException::badParameter, "vpRobotPandaSim::castRay direction has norm " + num(fDir.frobeniusNorm()) + ", must be unit");
  if (!(std::isfinite(length) && length > 0.0))
    throw vpSimException(vpSimException::badParameter, "vpRobotPandaSim::castRay length = " + num(length) + " m, must be > 0");
  return castRay(fOrigin.data, fDir.data, length, seeRobot);
}

std::optional<double> vpRobotPandaSim::castRay(const double *o, const double *u, double length, bool seeRobot) const
{
  const btVector3 from(o[0], o[1], o[2]);
  const btVector3 to(o[0] + length * u[0], o[1] + length * u[1], o[2] + length * u[2]);
  btCollisionWorld::ClosestRayResultCallback cb(from, to);
  if (!seeRobot) {
    // A sensor ray (group kRay) accepts only kTarget, and the target is the one object of that
    // group: Bullet's ray test against it alone (rayTestSingle, the narrow phase that
    // world->rayTest runs for each broad-phase candidate; it reads no filter) gives the same hit
    // without the broad-phase traversal.
    btCollisionObject *target = m_impl->targetObject.get();
    if (!target)
      return std::nullopt;
    btTransform fromT, toT;
    fromT.setIdentity();
    fromT.setOrigin(from);
    toT.setIdentity();
    toT.setOrigin(to);
    btCollisionWorld::rayTestSingle(fromT, toT, target, target->getCollisionShape(), target->getWorldTransform(), cb);
    if (!cb.hasHit())
      return std::nullopt;
    return cb.m_closestHitFraction * length;
  }
  // validation only: a ray group that the arm accepts (and the target, through kRay), through
  // the whole world
  cb.m_collisionFilterGroup = vpSimCollision::kRay | kValidationRay;
  cb.m_collisionFilterMask = vpSimCollision::kTarget | vpSimCollision::kRobot;
  m_impl->world->updateAabbs();
  m_impl->world->rayTest(from, to, cb);
  if (!cb.hasHit())
    return std::nullopt;
  return cb.m_closestHitFraction * length;
}

void vpRobotPandaSim::fillSnapshot(vpSceneSnapshot &snap) const
{
  const Impl &I = *m_impl;
  vpPandaPoses P;
  I.currentPoses(P);
  snap.time = getTime();
  snap.capsules.clear();
  snap.rays.clear();
  auto toArr = [](const Eigen::Vector3d &v) { return std::array<double, 3>{v(0), v(1), v(2)}; };
  for (const vpPandaCapsule &c : I.model.data().capsules) {
    const Eigen::Vector3d ctr(c.center[0], c.center[1], c.center[2]), a(c.axis[0], c.axis[1], c.axis[2]);
    const std::size_t l = static_cast<std::size_t>(c.link);
    vpSnapshotCapsule s;
    s.p0 = toArr(P.t[l] + P.R[l] * (ctr - 0.5 * c.length * a));
    s.p1 = toArr(P.t[l] + P.R[l] * (ctr + 0.5 * c.length * a));
    s.radius = c.radius;
    s.link = c.link;
    snap.capsules.push_back(s);
  }
  // Array mount (drawing only, not a collider): flange -> F_E, and a body along z of F_E.
  const Eigen::Vector3d fPe = P.t[8] + P.R[8] * I.flTe;
  const Eigen::Matrix3d fRe = P.R[8] * I.flRe;
  vpSimDetail::appendArrayBody(P.t[8], fPe, fRe, snap.capsules);
  fillPose(fRe, fPe, snap.fMe);  // in place: a snapshot refilled at every control step allocates nothing
  if (hasTarget())
    vpSimDetail::fillBoardCorners(I.fMt, I.targetW, I.targetH, snap);
}
