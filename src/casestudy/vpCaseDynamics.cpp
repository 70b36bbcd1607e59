// SPDX-License-Identifier: GPL-2.0-or-later
// The reduced plane dynamics of a case-study configuration: see vpCaseDynamics.h.
#include <casestudy/vpCaseDynamics.h>

#include <cmath>

#include <casestudy/vpCasePrediction.h>
#include <casestudy/vpCaseScene.h>
#include <casestudy/vpCaseSetup.h>

namespace
{
vpProximityPlaneDynamicsSettings::vpNormalReading readingOf(vpNormalEstimate e)
{
  switch (e) {
  case vpNormalEstimate::rotatedTrue: return vpProximityPlaneDynamicsSettings::ROTATED_TRUE;
  case vpNormalEstimate::fixedDesired: return vpProximityPlaneDynamicsSettings::FIXED_DESIRED;
  case vpNormalEstimate::fixedInBase: return vpProximityPlaneDynamicsSettings::FIXED_IN_BASE;
  case vpNormalEstimate::fitted: return vpProximityPlaneDynamicsSettings::FITTED;
  }
  return vpProximityPlaneDynamicsSettings::ROTATED_TRUE;
}

// What the reduced dynamics does not model, refused before anything is built.
void checkModelled(const vpCaseConfig &cfg)
{
  const std::string where = cfg.source_name + ": the reduced plane dynamics ";
  if (cfg.control.command == vpCaseCommand::joint_velocities)
    throw vpConfigError(where + "models the Cartesian law only; key 'control.command' must be twist");
  if (cfg.sensors.latency_s != 0.0)
    throw vpConfigError(where + "has no latency; key 'sensors.latency_s' must be 0");
  const double T = cfg.control.period_s, sp = cfg.sensors.sampling_period_s;
  if (sp > 0.0) {
    const double m = T / sp;
    if (!(m >= 1.0 - 1e-9) || std::fabs(m - std::round(m)) > 1e-9)
      throw vpConfigError(where + "reads the sensors at every control step; key 'sensors.sampling_period_s' must be 0 "
                                  "or control.period_s / m for an integer m >= 1");
  }
}

// The settings from the arrays and the scene's frames a run is built on.
vpProximityPlaneDynamicsSettings settingsOf(const vpCaseConfig &cfg, const vpCaseDefinition &c, const vpProximityArray &trueArray,
                                            const vpProximityArray &estArray, const vpCaseScene &scene, vpCaseLaw law,
                                            bool withBoard)
{
  vpProximityPlaneDynamicsSettings s(trueArray, estArray);
  s.law = law == vpCaseLaw::classical ? vpServoProximity::CLASSICAL_PSEUDO_INVERSE : vpServoProximity::NEW_GENERALIZED_INVERSE;
  s.lambda = cfg.control.lambda;
  s.interaction = cfg.control.interaction == vpCaseInteraction::desired ? vpServoProximity::DESIRED : vpServoProximity::CURRENT;
  s.deltaStar = s.trueArray.desiredReadings(cfg.desired_distance_m);
  s.normalReading = readingOf(c.normal_estimate);
  s.theta = c.normal_error_deg * M_PI / 180.0;  // n^_T = R_z(theta) n_T (Section IV-B)
  // n*: the true normal in F_E at the desired pose, from the scene's frames as vpClosedLoop does.
  vpColVector fNormal(3);
  for (int r = 0; r < 3; ++r) fNormal[r] = scene.fMt()[r][2];
  const vpColVector nDesired = scene.fMe_desired().getRotationMatrix().t() * fNormal;
  s.nStar = vpProximity::Vec3(nDesired[0], nDesired[1], nDesired[2]);
  s.period = cfg.control.period_s;
  s.duration = cfg.control.duration_s;
  s.convergenceThreshold = cfg.stop.convergence_threshold_m;
  s.convergenceHold = cfg.stop.convergence_hold_s;
  s.divergenceFactor = cfg.stop.divergence_factor;
  s.endOnConvergence = cfg.stop.end_on_convergence;
  s.maxRange = cfg.sensors.max_range_m;
  if (withBoard) s.board = vpProximityPlaneBoard{0.5 * scene.targetWidth(), 0.5 * scene.targetHeight()};
  return s;
}
}  // namespace

vpProximityPlaneDynamicsSettings vpCaseDynamicsSettings(const vpCaseConfig &cfg, int caseId, const std::string &arrayName,
                                                        vpCaseLaw law, bool withBoard)
{
  checkModelled(cfg);
  const vpCaseDefinition &c = cfg.caseById(caseId);
  const vpProximityArray trueArray = vpCaseScene::makeArray(cfg, arrayName);
  const vpProximityArray estArray = vpCaseScene::makeArray(cfg, arrayName, caseId);
  return settingsOf(cfg, c, trueArray, estArray, vpCaseScene(cfg, false), law, withBoard);
}

vpProximityPlaneDynamicsSettings vpCaseDynamicsSettings(const vpCaseSetup &setup, bool withBoard)
{
  checkModelled(setup.config());
  return settingsOf(setup.config(), setup.caseDefinition(), setup.trueArray(), setup.estimatedArray(), setup.scene(),
                    setup.law(), withBoard);
}

vpPlane vpCaseDynamicsInitialPlane(const vpCaseConfig &cfg) { return vpCasePosePlane(cfg, vpCasePose::initial); }

vpHomogeneousMatrix vpCaseDynamicsInitialPose(const vpCaseConfig &cfg)
{
  const vpCaseScene scene(cfg, false);
  return scene.fMt().inverse() * scene.fMe_initial();
}

vpHomogeneousMatrix vpCaseDynamicsInitialPose(const vpCaseSetup &setup) { return setup.tMf() * setup.scene().fMe_initial(); }

vpRunStatus toRunStatus(vpProximityPlaneDynamics::Status s)
{
  switch (s) {
  case vpProximityPlaneDynamics::CONVERGED: return vpRunStatus::Converged;
  case vpProximityPlaneDynamics::NOT_CONVERGED: return vpRunStatus::NotConverged;
  case vpProximityPlaneDynamics::DIVERGED: return vpRunStatus::Diverged;
  case vpProximityPlaneDynamics::TARGET_LOST: return vpRunStatus::TargetLost;
  case vpProximityPlaneDynamics::SINGULAR: return vpRunStatus::Singular;
  case vpProximityPlaneDynamics::NON_FINITE:
  case vpProximityPlaneDynamics::RUNNING: return vpRunStatus::NonFinite;
  }
  return vpRunStatus::NonFinite;
}
