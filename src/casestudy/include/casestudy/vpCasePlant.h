// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpCasePlant.h
  \brief What the case-study closed loop drives: the simulated world that executes the commanded
  twist of F_E and carries the simulated sensors. Two plants behind one interface:
  - bullet: the simulated Panda (vpRobotPandaSim, Bullet dynamics, joint limits, singularities);
  - kinematic: an ideal velocity-resolved end effector (vpSimKinematicEndEffector: F_E moved by the
    exact SE(3) exponential of the twist), which separates what the law does from what the robot does.
  Both use the same board, the same sensor model (vpSimProximitySensors: noise, sampling, latency,
  seed) and the same physics step, so the sensors are sampled at the same instants.
  A plant outside the library (another engine driving the same arm) implements the interface and
  is given to vpClosedLoop by a vpCasePlantFactory.
*/
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/sim/vpRobotPandaSim.h>
#include <visp_proximity/sim/vpSceneSnapshot.h>
#include <visp_proximity/sim/vpSimProximitySensors.h>

#include <casestudy/vpCaseConfig.h>

class vpCaseScene;

/*! The plants: names in files and on the command line "bullet", "kinematic". */
enum class vpCasePlantKind { bullet, kinematic };
const char *toString(vpCasePlantKind k);
/*! The plant named \p name, or nullopt. */
std::optional<vpCasePlantKind> parsePlantKind(const std::string &name);

/*! How a run ended. Every status but Converged and NotConverged stops the run early, with the
    robot brought to rest (zero velocity) and every CSV row written so far kept. */
enum class vpRunStatus {
  Converged,     //!< noise-free |e| below the threshold during the last hold seconds
  NotConverged,  //!< ran the whole duration without meeting the convergence rule
  Diverged,      //!< noise-free |e| > divergence_factor |e(0)|
  TargetLost,    //!< a sensor saw nothing (no hit or beyond max range)
  JointLimit,    //!< the robot reached a joint position limit
  Singular,      //!< interaction matrix singular (eq. 21) or robot at a singularity
  NonFinite,     //!< a NaN or inf appeared in a computed quantity
  Collision,     //!< a capsule of the arm (or the array's body) touches the target board
  Interrupted    //!< stopped on request (SIGINT, SIGTERM: vpRunSpec::interrupt)
};
const char *toString(vpRunStatus s);

/*! A physical stop of a run: its status and a sentence for a person. */
struct vpCaseStop {
  vpRunStatus status{vpRunStatus::NotConverged};
  std::string message;
};

/*!
  \class vpCasePlant
  \brief The simulated world of one run: a platform for the sensors, the sensors themselves, and
  the execution of a command over a number of physics steps.
*/
class vpCasePlant
{
public:
  virtual ~vpCasePlant() = default;

  /*! \p scene gives the board, the mount, the initial pose (and for bullet the model, the robot's
      settings and the initial joints); \p trueArray the simulated sensors. For bullet,
      \p onPhysicsStep (may be empty) is called after every physics step (benchmarks, tests). */
  static std::unique_ptr<vpCasePlant> make(vpCasePlantKind kind, const vpCaseScene &scene, const vpProximityArray &trueArray,
                                           std::function<void(const vpRobotPandaSim &)> onPhysicsStep = {});

  virtual const vpSimSensorPlatform &platform() const = 0;
  vpSimProximitySensors &sensors() { return m_sensors; }
  double time() const { return platform().getTime(); }
  void get_fMe(vpHomogeneousMatrix &fMe) const { platform().get_fMe(fMe); }
  /*! True when the plant has joints (the CSV then logs q_1..q_7). */
  virtual bool hasJoints() const = 0;
  /*! The 7 joint positions (rad); only when hasJoints(). */
  virtual void getJoints(vpColVector &q) const = 0;

  /*! Holds the twist \p v of F_E in F_E (6), or comes to rest when \p v is null (zero joint
      velocity, zero twist), for \p nSteps physics steps, the sensors updated after each. With
      \p checkFaults, stops after the first step at which the robot reports a fault (a joint at its
      limit, a singular configuration) and returns it. */
  virtual std::optional<vpCaseStop> run(const vpColVector *v, int nSteps, bool checkFaults) = 0;
  /*! Holds the joint velocities \p qdot (7, rad/s) for \p nSteps physics steps, as run() (only
      when hasJoints()). */
  virtual std::optional<vpCaseStop> runJoints(const vpColVector &qdot, int nSteps, bool checkFaults) = 0;
  /*! The robot Jacobian eJe (6x7: the twist of F_E in F_E is eJe q_dot) and the joint position
      limits (rad); only when hasJoints(). */
  virtual void get_eJe(vpMatrix &eJe) const = 0;
  virtual void getJointLimits(vpColVector &qMin, vpColVector &qMax) const = 0;
  /*! Time, fMe, the capsules of what can touch the board (the arm and the array's body), the
      board's corners; rays cleared. */
  virtual void fillSnapshot(vpSceneSnapshot &snap) const = 0;

protected:
  vpCasePlant(const vpProximityArray &trueArray, const vpSimProximitySensorsParams &params) : m_sensors(trueArray, params) {}
  vpSimProximitySensors m_sensors;
};
