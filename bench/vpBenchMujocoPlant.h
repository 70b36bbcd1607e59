// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpBenchMujocoPlant.h
  \brief The case-study plant on MuJoCo: the peer benchmark and its trajectory check run the real
  closed loop (vpClosedLoop) on it, given by a vpCasePlantFactory.

  What is the same as the Bullet plant: everything vpClosedLoop does (scene, arrays, sensors'
  noise, sampling and latency through vpSimProximitySensors, law, criterion, CSV row, collision
  check, stop rules), and the resolution of the commanded twist into joint velocity targets at
  every physics step (vpPandaCommandResolver, the class vpRobotPandaSim uses: pseudo-inverse,
  damped near a singularity, scaled to qdot_max, braked before the position limits). What differs:
  the engine that executes those targets (MuJoCo's velocity actuators with bias compensation
  instead of Bullet's joint motors, see vpBenchMujocoSettings) and the sensors' ray cast (mj_ray
  against the board's box instead of Bullet's ray test against a triangle mesh).
*/
#pragma once

#include <array>
#include <memory>
#include <vector>

#include <visp_proximity/sim/vpPandaCommandResolver.h>

#include <casestudy/vpCasePlant.h>
#include <casestudy/vpClosedLoop.h>

#include "vpBenchMujoco.h"

/*! What the MuJoCo plant measured over a run (physics steps include the safe stop). */
struct vpBenchMujocoStats {
  int physicsSteps{0};
  std::vector<std::array<double, 7>> q;  //!< joints after every physics step (when recorded)
  double maxTrackingError{0.0};  //!< max over the physics steps of |qdot - target| (rad/s), after each step
  double rmsTrackingError{0.0};  //!< RMS of the same over the steps and joints (rad/s)
  std::array<double, 7> l1TrackingError{};  //!< per joint, the integral of the same over the run (rad)
  /*! When checked: max |mj_ray - the analytic ray/plane distance| over the sensors' rays (m), and
      max |fMe(MuJoCo) - fMe(vpPandaModel at MuJoCo's joints)| over the same casts (entries). */
  double maxRayError{0.0}, maxFkError{0.0};
};

class vpBenchMujocoPlant final : public vpCasePlant
{
public:
  /*! \p scene as for the Bullet plant (model, mount, board, initial joints); \p record: keep q
      after every physics step; \p check: compare every ray cast with the analytic intersection
      and MuJoCo's F_E with vpPandaModel's. */
  vpBenchMujocoPlant(const vpCaseScene &scene, const vpProximityArray &trueArray, const vpBenchMujocoSettings &settings,
                     bool record = false, bool check = false);
  ~vpBenchMujocoPlant() override;

  /*! The factory vpClosedLoop takes (run it with spec.plant = bullet: the Panda's scene). */
  static vpCasePlantFactory factory(const vpBenchMujocoSettings &settings, bool record = false, bool check = false);

  const vpSimSensorPlatform &platform() const override;
  bool hasJoints() const override { return true; }
  void getJoints(vpColVector &q) const override;
  std::optional<vpCaseStop> run(const vpColVector *v, int nSteps, bool checkFaults) override;
  std::optional<vpCaseStop> runJoints(const vpColVector &qdot, int nSteps, bool checkFaults) override;
  void get_eJe(vpMatrix &eJe) const override;
  void getJointLimits(vpColVector &qMin, vpColVector &qMax) const override;
  void fillSnapshot(vpSceneSnapshot &snap) const override;

  /*! The statistics so far (rmsTrackingError computed on the call). */
  vpBenchMujocoStats stats() const;

private:
  std::optional<vpCaseStop> steps(int nSteps, bool checkFaults);
  struct Impl;
  std::unique_ptr<Impl> m;
};
