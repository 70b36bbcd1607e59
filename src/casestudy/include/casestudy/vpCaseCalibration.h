// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpCaseCalibration.h
  \brief Calibration of a configured array on the simulated Panda or from a recorded log (the engine
  of vpprox_calibrate): D-optimal plans of reachable poses in front of the board
  (config/calibration/<name>.yaml), their execution on the Bullet plant with the configuration's true
  array, the CSV log contract, and the outputs (calibrated_array.yaml in the configuration's array
  format, report.md). The estimator is the servo library's vpProximityCalibration.
*/
#pragma once

#include <string>
#include <vector>

#include <visp_proximity/vpProximityCalibration.h>

#include <casestudy/vpCaseConfig.h>

/*! A calibration plan file (config/calibration/<name>.yaml), as read by loadCalibrationPlan(). */
struct vpCalibrationPlan {
  std::string source_name, source_text;
  std::string name;                 //!< calibration.name
  int caseId{3};                    //!< calibration.case: the initial guess is this case's estimated model
  std::string array;                //!< calibration.array
  bool general{false};              //!< calibration.model: general (else ring)
  bool rangeOffsets{false};         //!< calibration.range_offsets
  std::vector<std::string> fixed;   //!< calibration.fixed
  double poseNoiseTranslation{0.0}; //!< calibration.pose_noise.translation_m (uniform per axis)
  double poseNoiseRotationDeg{0.0}; //!< calibration.pose_noise.rotation_deg (uniform per axis, exp map)
  double poseNoiseJoint{0.0};       //!< calibration.pose_noise.joint_rad (uniform per joint, before the kinematics)
  unsigned int seed{1};             //!< calibration.seed (the pose noise; the readings' noise is sensors.seed)
  std::vector<std::vector<double>> q;  //!< calibration.poses[].q_rad
};

/*! Reads a plan file against \p cfg. \throw vpConfigError naming the file, the key, the line and
    what is allowed. */
vpCalibrationPlan loadCalibrationPlan(const std::string &path, const vpCaseConfig &cfg);
vpCalibrationPlan loadCalibrationPlanFromString(const std::string &text, const std::string &name, const vpCaseConfig &cfg);
/*! The plan file's key table (markdown). */
std::string vpCalibrationPlanSchemaMarkdown();

/*! A D-optimal plan of \p K poses among \p candidates reachable poses in front of the board (seeded
    draws of distance 0.25-0.6 m, tilts rx, rz within +-32 deg, board offsets within +-10 cm,
    inverse kinematics from robot.q0_rad, every ray of the initial model hitting the board 10 cm
    inside its edges within the range, a margin for the model's error), chosen by vpProximityCalibration::selectDOptimal at the
    initial guess (case \p caseId's model, the nominal board). Returns the plan file's text.
    \throw vpConfigError when fewer than K candidates are reachable, vpProximityException when the
    chosen poses are not identifiable. */
std::string vpMakeCalibrationPlan(const vpCaseConfig &cfg, const std::string &name, int caseId, const std::string &array,
                                  unsigned int K, unsigned int candidates, unsigned int seed, bool general, bool rangeOffsets);

/*! The outcome of a calibration, with what is needed to report it. */
struct vpCalibrationOutcome {
  vpProximityCalibration::Result result;
  std::vector<vpProximityCalibrationSample> samples;
  std::vector<vpCaseSensorExtrinsics> initial, truth;  //!< truth: the configuration's array (empty for a log)
  std::vector<vpCaseSensorExtrinsics> calibrated;      //!< RING: the estimate; GENERAL: its nearest rings
  vpProximityCalibrationPlane truePlane;               //!< the board (run only)
  bool hasTruth{false};
  std::string arrayName;
};

/*! The initial guess and options of a plan (case's estimated model, the nominal board). */
vpProximityCalibration vpCalibrationOf(const vpCaseConfig &cfg, const vpCalibrationPlan &plan,
                                       const vpProximityCalibrationPlane &initialPlane);
/*! Executes \p plan on the simulated Panda (Bullet) whose array is the configuration's true one:
    teleports to each pose, reads the sensors (sensors.noise_amplitude_m, sensors.seed), takes fMe
    from the kinematics with the plan's pose noise, and solves from the case's estimated model.
    \throw vpConfigError (a pose out of the joint limits, a ray missing the board: named),
    vpProximityException (the estimator's refusals). */
vpCalibrationOutcome vpRunCalibration(const vpCaseConfig &cfg, const vpCalibrationPlan &plan);

/*! Reads a CSV log (the contract in docs/calibration.md): a header `t,q1..q7,d1..dN` (joint
    angles, fMe from the configuration's Panda model and mount) or `t,r11,r12,r13,r21,r22,r23,r31,
    r32,r33,tx,ty,tz,d1..dN` (fMe directly), then one row per sample. \throw vpConfigError naming
    the file, the line and the column. */
std::vector<vpProximityCalibrationSample> vpReadCalibrationLog(const std::string &path, const vpCaseConfig &cfg,
                                                              unsigned int nSensors);
/*! Solves \p samples from case \p plan.caseId's model of \p plan.array (no truth). */
vpCalibrationOutcome vpSolveCalibration(const vpCaseConfig &cfg, const vpCalibrationPlan &plan,
                                        const std::vector<vpProximityCalibrationSample> &samples);

/*! The calibrated array file: `arrays: <name>: {sensors: [...], C: ...}` in the configuration's
    format (readable by cases[].estimated_array_file). */
std::string vpCalibratedArrayYaml(const vpCaseConfig &cfg, const vpCalibrationOutcome &out);
/*! Writes <dir>/calibrated_array.yaml, report.md, samples.csv and, against a truth (run), summary.csv
    (one row: the largest errors and standard deviations) atomically. \throw vpWriteError. */
void vpWriteCalibrationOutputs(const std::string &dir, const vpCaseConfig &cfg, const vpCalibrationOutcome &out);
