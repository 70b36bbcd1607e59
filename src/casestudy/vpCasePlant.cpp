// SPDX-License-Identifier: GPL-2.0-or-later
// The two plants of the case-study closed loop: see vpCasePlant.h.
#include <casestudy/vpCasePlant.h>

#include <cmath>
#include <stdexcept>

#include <visp_proximity/sim/vpSimKinematicEndEffector.h>

#include <casestudy/vpCaseScene.h>

const char *toString(vpCasePlantKind k) { return k == vpCasePlantKind::bullet ? "bullet" : "kinematic"; }

std::optional<vpCasePlantKind> parsePlantKind(const std::string &name)
{
  if (name == "bullet") return vpCasePlantKind::bullet;
  if (name == "kinematic") return vpCasePlantKind::kinematic;
  return std::nullopt;
}

const char *toString(vpRunStatus s)
{
  switch (s) {
  case vpRunStatus::Converged: return "converged";
  case vpRunStatus::NotConverged: return "not-converged";
  case vpRunStatus::Diverged: return "diverged";
  case vpRunStatus::TargetLost: return "target-lost";
  case vpRunStatus::JointLimit: return "joint-limit";
  case vpRunStatus::Singular: return "singular";
  case vpRunStatus::NonFinite: return "non-finite";
  case vpRunStatus::Collision: return "collision";
  case vpRunStatus::Interrupted: return "interrupted";
  }
  return "unknown";
}

namespace
{
// The simulated Panda: the twist is resolved into joint velocities by vpRobotPandaSim at every
// physics step; joint limits and singularities are faults of the run.
class BulletPlant final : public vpCasePlant
{
public:
  BulletPlant(const vpCaseScene &scene, const vpProximityArray &trueArray,
              std::function<void(const vpRobotPandaSim &)> onPhysicsStep)
    : vpCasePlant(trueArray, scene.sensorParams()), m_robot(scene.model(), scene.robotParams()),
      m_observer(std::move(onPhysicsStep)), m_zero(7, 0.0)
  {
    m_robot.setSamplingTime(0.0);  // this plant steps itself, to update the sensors after every physics step
    m_robot.set_flMe(scene.flMe());
    m_robot.setTarget(scene.fMt(), scene.targetWidth(), scene.targetHeight());
    m_robot.setPosition(scene.initialJoints());  // IK of the initial pose, checked reachable by vpCaseScene
    m_robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  }
  const vpSimSensorPlatform &platform() const override { return m_robot; }
  bool hasJoints() const override { return true; }
  void getJoints(vpColVector &q) const override { m_robot.getPosition(vpRobot::JOINT_STATE, q); }
  std::optional<vpCaseStop> run(const vpColVector *v, int nSteps, bool checkFaults) override
  {
    if (v)
      m_robot.setVelocity(vpRobot::END_EFFECTOR_FRAME, *v);
    else
      m_robot.setVelocity(vpRobot::JOINT_STATE, m_zero);
    return steps(nSteps, checkFaults);
  }
  std::optional<vpCaseStop> runJoints(const vpColVector &qdot, int nSteps, bool checkFaults) override
  {
    m_robot.setVelocity(vpRobot::JOINT_STATE, qdot);
    return steps(nSteps, checkFaults);
  }
  void get_eJe(vpMatrix &eJe) const override { eJe = m_robot.get_eJe(); }
  void getJointLimits(vpColVector &qMin, vpColVector &qMax) const override
  {
    qMin = m_robot.getJointMin();
    qMax = m_robot.getJointMax();
  }
  void fillSnapshot(vpSceneSnapshot &snap) const override { m_robot.fillSnapshot(snap); }

private:
  std::optional<vpCaseStop> steps(int nSteps, bool checkFaults)
  {
    for (int s = 0; s < nSteps; ++s) {
      m_robot.step();
      m_sensors.update(m_robot);
      if (m_observer) m_observer(m_robot);
      if (!checkFaults) continue;
      if (const auto j = m_robot.jointLimitReached())
        return vpCaseStop{vpRunStatus::JointLimit, "joint " + std::to_string(*j + 1) + " reached its limit at t = " +
                                                       std::to_string(m_robot.getTime()) + " s"};
      if (m_robot.isNearSingularity())
        return vpCaseStop{vpRunStatus::Singular, "robot near a singularity (sigma_min(fJe) = " +
                                                     std::to_string(m_robot.getSmallestSingularValue().value_or(0.0)) +
                                                     ") at t = " + std::to_string(m_robot.getTime()) + " s"};
    }
    return std::nullopt;
  }
  vpRobotPandaSim m_robot;
  std::function<void(const vpRobotPandaSim &)> m_observer;
  vpColVector m_zero;
};

// The ideal end effector: F_E moves by exp(v dt) at each physics step; nothing can fail but what
// the loop itself checks (readings, the law, the array's body against the board).
class KinematicPlant final : public vpCasePlant
{
public:
  KinematicPlant(const vpCaseScene &scene, const vpProximityArray &trueArray)
    : vpCasePlant(trueArray, scene.sensorParams()), m_ee(scene.robotParams().dt), m_zero(6, 0.0)
  {
    m_ee.set_flMe(scene.flMe());
    m_ee.setTarget(scene.fMt(), scene.targetWidth(), scene.targetHeight());
    m_ee.setPosition(scene.fMe_initial());
  }
  const vpSimSensorPlatform &platform() const override { return m_ee; }
  bool hasJoints() const override { return false; }
  void getJoints(vpColVector &) const override {}
  // No joints: vpClosedLoop refuses a joint-space command on this plant before any step.
  std::optional<vpCaseStop> runJoints(const vpColVector &, int, bool) override
  {
    throw std::logic_error("vpCasePlant kinematic: no joints to command");
  }
  void get_eJe(vpMatrix &) const override { throw std::logic_error("vpCasePlant kinematic: no robot Jacobian"); }
  void getJointLimits(vpColVector &, vpColVector &) const override
  {
    throw std::logic_error("vpCasePlant kinematic: no joints");
  }
  std::optional<vpCaseStop> run(const vpColVector *v, int nSteps, bool checkFaults) override
  {
    m_ee.setVelocity(v ? *v : m_zero);
    for (int s = 0; s < nSteps; ++s) {
      m_ee.step();
      if (checkFaults && !finitePose())  // a finite twist whose exponential overflows (no saturation here)
        return vpCaseStop{vpRunStatus::NonFinite, "pose of F_E not finite (the commanded twist's exponential "
                                                  "overflowed) at t = " + std::to_string(m_ee.getTime()) + " s"};
      m_sensors.update(m_ee);
    }
    return std::nullopt;
  }
  void fillSnapshot(vpSceneSnapshot &snap) const override { m_ee.fillSnapshot(snap); }

private:
  bool finitePose()
  {
    m_ee.get_fMe(m_fMe);
    for (unsigned r = 0; r < 3; ++r)
      for (unsigned c = 0; c < 4; ++c)
        if (!std::isfinite(m_fMe[r][c])) return false;
    return true;
  }
  vpSimKinematicEndEffector m_ee;
  vpHomogeneousMatrix m_fMe;
  vpColVector m_zero;
};
}  // namespace

std::unique_ptr<vpCasePlant> vpCasePlant::make(vpCasePlantKind kind, const vpCaseScene &scene, const vpProximityArray &trueArray,
                                               std::function<void(const vpRobotPandaSim &)> onPhysicsStep)
{
  if (kind == vpCasePlantKind::bullet) return std::make_unique<BulletPlant>(scene, trueArray, std::move(onPhysicsStep));
  return std::make_unique<KinematicPlant>(scene, trueArray);
}
