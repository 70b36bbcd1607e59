// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpBenchMujocoLoop.h
  \brief The case-study closed loop of vpClosedLoop (src/casestudy) with MuJoCo as the physics
  engine, for issue 20's side-by-side benchmark and its trajectory check.

  What is the same as the runner on the Bullet Panda: the configuration (config/paper.yaml through
  vpCaseScene: model, mount, board, initial joints by inverse kinematics), the true and estimated
  arrays, the servo library's law (vpServoProximity) and criterion (vpProximityStability), the
  normal estimate (vpCaseNormalEstimate), the sensor noise (U[-a, a], std::mt19937 seeded as the
  configuration says, one draw per sensor per sample, a sample per control period), the CSV row
  (vpCsvLog), the capsules-against-board check (vpSimBoard), the stop rules, and the robot's
  command: at every 1 kHz step the twist of F_E (saturated at the Cartesian limits) is turned into
  joint velocities as vpRobotPandaSim does (vpPandaModel's Jacobian at the current joints,
  pseudo-inverse, damped near a singularity, scaled to qdot_max, braked before the position limits).
  What differs: the engine that executes those joint velocities (MuJoCo's velocity actuators
  with bias compensation instead of Bullet's joint motors, see vpBenchMujocoSettings) and the
  readings (MuJoCo's rangefinders against a box instead of Bullet's ray test against a triangle
  mesh). Sampling periods other than the control period and latencies are not supported here.
*/
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <casestudy/vpCaseConfig.h>

#include "vpBenchMujoco.h"

/*! Summary of one MuJoCo run. */
struct vpBenchMujocoRun {
  std::string status{"not-converged"};  //!< vpRunStatus names: "target-lost", "joint-limit", ...
  std::string message;
  int steps{0};                 //!< logged control steps
  int physicsSteps{0};          //!< including the safe stop
  double tEnd{0.0};             //!< time of the last logged step (s)
  double initialErrorTrue{0.0}, finalErrorTrue{0.0};  //!< ||e_true|| (m)
  std::vector<std::array<double, 7>> q;  //!< joints after every physics step (when recorded)
  double maxTrackingError{0.0};  //!< max over the physics steps of |qdot - target| (rad/s), after each step
  double rmsTrackingError{0.0};  //!< RMS of the same over the steps and joints (rad/s)
  std::array<double, 7> l1TrackingError{};  //!< per joint, the integral of the same over the run (rad)
  double maxRangeError{0.0};     //!< max |rangefinder - analytic ray/plane| at the control steps (m, when checked)
};

class vpBenchMujocoLoop
{
public:
  /*! \p record: keep q after every physics step; \p checkRanges: compare every rangefinder reading
      with the analytic intersection of its ray (vpPandaModel's FK) with the board's plane.
      \throw vpConfigError (as vpClosedLoop) or std::runtime_error (unsupported configuration). */
  vpBenchMujocoLoop(const vpCaseConfig &cfg, int caseId, const std::string &arrayName, const vpBenchMujocoSettings &settings,
                    bool record = false, bool checkRanges = false, const std::string &csvPath = "/dev/null");
  ~vpBenchMujocoLoop();
  vpBenchMujocoLoop(const vpBenchMujocoLoop &) = delete;
  vpBenchMujocoLoop &operator=(const vpBenchMujocoLoop &) = delete;

  bool step();  //!< one control period; false once the run is over
  vpBenchMujocoRun finish();  //!< safe stop (one period at zero joint velocity) and the summary

  /*! The whole run. */
  static vpBenchMujocoRun run(const vpCaseConfig &cfg, int caseId, const std::string &arrayName,
                              const vpBenchMujocoSettings &settings, bool record = false, bool checkRanges = false);

private:
  struct Impl;
  std::unique_ptr<Impl> m;
};
