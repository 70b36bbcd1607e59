// SPDX-License-Identifier: GPL-2.0-or-later
// The physical set-up of the case study (Section IV): see vpCaseScene.h.
#include <casestudy/vpCaseScene.h>
#include <casestudy/vpPackagePaths.h>

#include <visp_proximity/vpProximityException.h>

#include <algorithm>
#include <cmath>
#include <random>

#include <visp3/core/vpRxyzVector.h>
#include <visp3/core/vpTranslationVector.h>

#include <visp_proximity/sim/vpPandaPaperScene.h>
#include <visp_proximity/sim/vpSimBoard.h>

namespace
{
constexpr double kDeg = M_PI / 180.0;

// Smallest distance of a joint to one of its limits, as a fraction of that joint's range.
double jointLimitMargin(const vpColVector &q, const vpColVector &qMin, const vpColVector &qMax)
{
  double m = 0.5;
  for (unsigned int j = 0; j < q.size(); ++j)
    m = std::min(m, std::min(q[j] - qMin[j], qMax[j] - q[j]) / (qMax[j] - qMin[j]));
  return m;
}

// robot.ik_seed: max_margin. The inverse kinematics of the initial pose from q0 and from 24 seeds
// drawn once (std::mt19937, seed 1) uniformly in the inner 80 % of each joint's range; among the
// solutions reached, the one with the largest joint-limit margin (the first on a tie, q0's first).
// One rule for every case, set before any run: it depends on the pose and the model only.
bool maxMarginInverseKinematics(const vpPandaModel &model, const vpHomogeneousMatrix &flMe,
                                const vpHomogeneousMatrix &fMe, const vpColVector &q0, vpColVector &best)
{
  const vpColVector qMin = model.getQMin(), qMax = model.getQMax();
  std::vector<vpColVector> seeds{q0};
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(0.1, 0.9);
  for (int k = 0; k < 24; ++k) {
    vpColVector s(7);
    for (unsigned int j = 0; j < 7; ++j) s[j] = qMin[j] + U(rng) * (qMax[j] - qMin[j]);
    seeds.push_back(s);
  }
  double bestMargin = -1.0;
  vpColVector q;
  for (const vpColVector &seed : seeds)
    if (model.inverseKinematics(flMe, fMe, seed, q)) {
      const double m = jointLimitMargin(q, qMin, qMax);
      if (m > bestMargin) {
        bestMargin = m;
        best = q;
      }
    }
  return bestMargin >= 0.0;
}
}  // namespace

vpProximityArray vpCaseScene::makeArray(const vpCaseArrayConfig &array, const std::vector<vpCaseSensorExtrinsics> &ext)
{
  std::vector<vpRingExtrinsics> rings(ext.size());
  for (std::size_t i = 0; i < ext.size(); ++i) rings[i] = vpRingExtrinsics{ext[i].r, ext[i].d, ext[i].alpha};
  vpMatrix C(3, static_cast<unsigned int>(ext.size()), 0.0);
  if (array.C.empty()) {
    for (unsigned int i = 0; i < 3; ++i) C[i][i] = 1.0;
  } else {
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < ext.size(); ++j) C[i][j] = array.C[i][j];
  }
  return vpProximityArray(rings, C);
}

vpProximityArray vpCaseScene::makeArray(const vpCaseConfig &cfg, const std::string &arrayName, int caseId)
{
  const vpCaseArrayConfig &a = cfg.array(arrayName);
  try {
    return caseId == 0 ? makeArray(a, a.sensors) : makeArray(a, cfg.caseById(caseId).estimatedExtrinsics(a));
  } catch (const vpProximityException &ex) {
    const std::string keys = caseId == 0 ? "'arrays." + arrayName + ".sensors' / 'arrays." + arrayName + ".C'"
                                         : "'cases[id=" + std::to_string(caseId) + "].model_errors." + arrayName +
                                               "' (the estimated model of array '" + arrayName + "')";
    throw vpConfigError(cfg.source_name + ": keys " + keys + ": the servo library refuses this array: " +
                        ex.getStringMessage());
  }
}

std::shared_ptr<const vpPandaModel> vpCaseScene::loadModel(const vpCaseConfig &cfg)
{
  const std::string file = vpPackagePath(cfg.robot.model_file);  // relative: to the package root
  try {
    return std::make_shared<const vpPandaModel>(vpPandaModel::load(file));
  } catch (const std::exception &ex) {
    throw vpConfigError(cfg.source_name + ": key 'robot.model_file': cannot load '" + file + "': " + ex.what());
  }
}

vpCaseScene::vpCaseScene(const vpCaseConfig &cfg, bool withRobot)
  : vpCaseScene(cfg, withRobot ? loadModel(cfg) : std::shared_ptr<const vpPandaModel>())
{
}

vpCaseScene::vpCaseScene(const vpCaseConfig &cfg, std::shared_ptr<const vpPandaModel> model) : m_model(std::move(model))
{
  const bool withRobot = m_model != nullptr;
  m_robotParams.dt = cfg.robot.physics_dt_s;
  m_robotParams.solverIterations = cfg.robot.solver_iterations;

  m_sensorParams.maxRange = cfg.sensors.max_range_m;
  // The cast ray must reach beyond the range to tell "out of range" from "no hit".
  m_sensorParams.searchLength = std::max(m_sensorParams.searchLength, 2.0 * cfg.sensors.max_range_m);
  m_sensorParams.noiseAmplitude = cfg.sensors.noise_amplitude_m;
  m_sensorParams.seed = cfg.sensors.seed;
  m_sensorParams.samplingPeriod = cfg.sensors.sampling_period_s;
  m_sensorParams.latency = cfg.sensors.latency_s;

  const vpTranslationVector t(cfg.robot.mount_translation_m[0], cfg.robot.mount_translation_m[1],
                              cfg.robot.mount_translation_m[2]);
  const vpRxyzVector rxyz(cfg.robot.mount_rxyz_deg[0] * kDeg, cfg.robot.mount_rxyz_deg[1] * kDeg,
                          cfg.robot.mount_rxyz_deg[2] * kDeg);
  m_flMe = vpPandaPaperScene::mountPose(t, rxyz);

  // Target board: the horizontal plane turned by tilt about the base's lateral axis y_B, its face
  // toward the robot: F_T = Trans(position) R_y(-tilt), normal +z_T = (-sin tilt, 0, cos tilt).
  const double tilt = cfg.scene.tilt_deg * kDeg;
  m_fMt = vpSimBoard::tiltedPose(vpTranslationVector(cfg.scene.position_m[0], cfg.scene.position_m[1], cfg.scene.position_m[2]),
                                 tilt);
  m_width = cfg.scene.size_m[0];
  m_height = cfg.scene.size_m[1];

  // Desired pose (Section IV): y_E along the target normal (the plane is y_E = -distance), x_E the
  // base's lateral axis projected on the plane, origin at the distance from the face centre.
  m_fMe_desired = vpPandaPaperScene::desiredPose(m_fMt, cfg.desired_distance_m);

  // Initial pose: the desired pose moved back along y_E to initial.distance_m and turned about
  // x_E and z_E (the two rotations the task controls): readings near 50 cm (Section IV).
  m_fMe_initial = vpPandaPaperScene::initialPose(m_fMe_desired, cfg.desired_distance_m, cfg.initial.distance_m,
                                                 cfg.initial.rx_deg * kDeg, cfg.initial.rz_deg * kDeg);
  if (!withRobot) return;
  vpColVector seed(7);
  for (int j = 0; j < 7; ++j) seed[j] = cfg.robot.q0_rad[j];
  const bool reached = cfg.robot.ik_seed == vpCaseIkSeed::q0
                         ? m_model->inverseKinematics(m_flMe, m_fMe_initial, seed, m_q0)
                         : maxMarginInverseKinematics(*m_model, m_flMe, m_fMe_initial, seed, m_q0);
  if (!reached)
    throw vpConfigError(cfg.source_name + ": keys 'initial.*' / 'robot.q0_rad': the initial pose of F_E is not "
                        "reachable within the joint limits from the seed q0" +
                        std::string(cfg.robot.ik_seed == vpCaseIkSeed::q0 ? "" : " nor from the 24 seeds of robot.ik_seed: max_margin") +
                        " (inverse kinematics did not converge)");
}
