// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpCaseDynamics.h
  \brief The reduced plane dynamics (vpProximityPlaneDynamics) of one case, array and law of a
  case-study configuration: the same arrays, delta*, theta, n*, law settings and stop rules as the
  closed loop (vpClosedLoop) and the prediction (vpPredictCase), without the plant.

  What it models is the case-study loop with the kinematic plant and noise-free readings
  (sensors.noise_amplitude_m is ignored): the board's edges are checked when the run starts from
  the scene's pose (vpCaseDynamicsInitialPose), the array body's collision with the board is not
  (the loop's Collision status has no counterpart here).

  \code
  const vpProximityPlaneDynamics dyn(vpCaseDynamicsSettings(cfg, 4, "minimal", vpCaseLaw::classical));
  const vpProximityPlaneRun run = dyn.simulate(vpCaseDynamicsInitialPose(cfg));
  const vpRunStatus predicted = toRunStatus(run.status);
  \endcode
*/
#pragma once

#include <string>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpPlane.h>

#include <visp_proximity/vpProximityPlaneDynamics.h>

#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCasePlant.h>

/*! The settings of case \p caseId, array \p arrayName, law \p law of \p cfg: true and estimated
    arrays (vpCaseScene::makeArray), delta* at desired.distance_m, the case's theta and
    normal_estimate, n* the true normal at the desired pose (the scene's), control.lambda,
    control.interaction, control.period_s, control.duration_s, the stop.* rules,
    sensors.max_range_m and, with \p withBoard, the board of scene.target.size_m.
    \throw vpConfigError for an unknown case or array, and for what the reduced dynamics does not
    model, naming the key: control.command joint_velocities (the twist then depends on the arm),
    sensors.latency_s > 0, sensors.sampling_period_s that is not 0 or T / m for an integer m (the
    reading used at t = k T would not be the one taken at k T). */
vpProximityPlaneDynamicsSettings vpCaseDynamicsSettings(const vpCaseConfig &cfg, int caseId, const std::string &arrayName,
                                                        vpCaseLaw law, bool withBoard = true);

class vpCaseSetup;
/*! The same settings from the arrays and frames of \p setup (its case, array and law), not rebuilt.
    \throw vpConfigError for what the reduced dynamics does not model, as above. */
vpProximityPlaneDynamicsSettings vpCaseDynamicsSettings(const vpCaseSetup &setup, bool withBoard = true);

/*! The initial plane in F_E, vpCasePosePlane(cfg, vpCasePose::initial) (unbounded plane). */
vpPlane vpCaseDynamicsInitialPlane(const vpCaseConfig &cfg);

/*! The initial pose of F_E in the board's frame F_T, tMe0 = fMt^-1 fMe_initial of vpCaseScene (the
    kinematic plant's start): its plane is vpCaseDynamicsInitialPlane(cfg) up to rounding; the
    board's edges and the reading fixed_in_base need it. */
vpHomogeneousMatrix vpCaseDynamicsInitialPose(const vpCaseConfig &cfg);
/*! The same pose from the frames of \p setup's scene. */
vpHomogeneousMatrix vpCaseDynamicsInitialPose(const vpCaseSetup &setup);

/*! The case-study status of a reduced-dynamics status (RUNNING, which no run ends with, gives NonFinite). */
vpRunStatus toRunStatus(vpProximityPlaneDynamics::Status s);
