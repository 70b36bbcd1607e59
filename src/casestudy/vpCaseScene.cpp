// The physical set-up of the case study (Section IV): see vpCaseScene.h.
#include <casestudy/vpCaseScene.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include <visp3/core/vpRxyzVector.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/core/vpTranslationVector.h>

namespace
{
constexpr double kDeg = M_PI / 180.0;

vpHomogeneousMatrix poseFromAxes(const vpColVector &x, const vpColVector &y, const vpColVector &z, const vpColVector &t)
{
  vpHomogeneousMatrix M;
  for (int r = 0; r < 3; ++r) {
    M[r][0] = x[r];
    M[r][1] = y[r];
    M[r][2] = z[r];
    M[r][3] = t[r];
  }
  return M;
}

vpColVector col(const vpHomogeneousMatrix &M, int c)
{
  vpColVector v(3);
  for (int r = 0; r < 3; ++r) v[r] = M[r][c];
  return v;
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

bool vpCaseScene::inverseKinematics(const vpPandaModel &model, const vpHomogeneousMatrix &flMe,
                                    const vpHomogeneousMatrix &fMe_target, const vpColVector &seed, vpColVector &q)
{
  q = seed;
  const vpColVector qMin = model.getQMin(), qMax = model.getQMax();
  for (int it = 0; it < 500; ++it) {
    const vpHomogeneousMatrix fMe = model.get_fMflange(q) * flMe;
    // Error twist in F_0: position error of the origin of F_E, rotation error theta u of fRe* fRe^T.
    Eigen::Matrix<double, 6, 1> err;
    for (int r = 0; r < 3; ++r) err[r] = fMe_target[r][3] - fMe[r][3];
    const vpThetaUVector tu(fMe_target.getRotationMatrix() * fMe.getRotationMatrix().t());
    for (int r = 0; r < 3; ++r) err[3 + r] = tu[r];
    if (err.norm() < 1e-10) return model.withinLimits(q);
    const vpMatrix J = model.get_fJe(q, flMe);
    Eigen::Matrix<double, 6, 7> Je;
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 7; ++c) Je(r, c) = J[r][c];
    // Damped least squares (lambda^2 = 1e-6): well defined near singular configurations.
    const Eigen::Matrix<double, 6, 6> A = Je * Je.transpose() + 1e-6 * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, 7, 1> dq = Je.transpose() * A.ldlt().solve(err);
    for (int j = 0; j < 7; ++j) q[j] = std::min(qMax[j], std::max(qMin[j], q[j] + dq[j]));
  }
  return false;
}

vpCaseScene::vpCaseScene(const vpCaseConfig &cfg, bool withRobot)
{
  if (withRobot) {
    const std::string root = VPPROX_SOURCE_ROOT;
    const std::string file = cfg.robot.model_file.empty() || cfg.robot.model_file[0] == '/'
                                 ? cfg.robot.model_file
                                 : root + "/" + cfg.robot.model_file;
    try {
      m_model = vpPandaModel::load(file);
    } catch (const std::exception &ex) {
      throw vpConfigError(cfg.source_name + ": key 'robot.model_file': cannot load '" + file + "': " + ex.what());
    }
  }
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
  m_flMe.buildFrom(t, vpRotationMatrix(rxyz));

  // Target board: the horizontal plane turned by tilt about the base's lateral axis y_B, its face
  // toward the robot: F_T = Trans(position) R_y(-tilt), normal +z_T = (-sin tilt, 0, cos tilt).
  const double tilt = cfg.scene.tilt_deg * kDeg;
  m_fMt.buildFrom(vpTranslationVector(cfg.scene.position_m[0], cfg.scene.position_m[1], cfg.scene.position_m[2]),
                  vpRotationMatrix(vpRxyzVector(0.0, -tilt, 0.0)));
  m_width = cfg.scene.size_m[0];
  m_height = cfg.scene.size_m[1];

  // Desired pose (Section IV): y_E along the target normal (the plane is y_E = -distance), x_E the
  // base's lateral axis projected on the plane, origin at the distance from the face centre.
  const vpColVector n = col(m_fMt, 2);
  vpColVector y0(3, 0.0);
  y0[1] = 1.0;
  vpColVector xE = y0 - vpColVector::dotProd(y0, n) * n;
  xE.normalize();
  const vpColVector zE = vpColVector::crossProd(xE, n);
  const vpColVector c = col(m_fMt, 3);
  m_fMe_desired = poseFromAxes(xE, n, zE, c + cfg.desired_distance_m * n);

  // Initial pose: the desired pose moved back along y_E to initial.distance_m and turned about
  // x_E and z_E (the two rotations the task controls): readings near 50 cm (Section IV).
  const vpHomogeneousMatrix offset(vpTranslationVector(0.0, cfg.initial.distance_m - cfg.desired_distance_m, 0.0),
                                   vpRotationMatrix(vpRxyzVector(cfg.initial.rx_deg * kDeg, 0.0,
                                                                 cfg.initial.rz_deg * kDeg)));
  m_fMe_initial = m_fMe_desired * offset;
  if (!withRobot) return;
  vpColVector seed(7);
  for (int j = 0; j < 7; ++j) seed[j] = cfg.robot.q0_rad[j];
  if (!inverseKinematics(*m_model, m_flMe, m_fMe_initial, seed, m_q0))
    throw vpConfigError(cfg.source_name + ": keys 'initial.*' / 'robot.q0_rad': the initial pose of F_E is not "
                        "reachable within the joint limits from the seed q0 (inverse kinematics did not converge)");
}
