// SPDX-License-Identifier: GPL-2.0-or-later
// The case-study closed loop on MuJoCo (see vpBenchMujocoLoop.h): the steps of
// src/casestudy/vpClosedLoop.cpp, with the plant replaced by vpBenchMujoco.
#include "vpBenchMujocoLoop.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <visp3/core/vpThetaUVector.h>

#include <visp_proximity/vpProximityException.h>
#include <visp_proximity/vpProximityStability.h>
#include <visp_proximity/vpServoProximity.h>
#include <visp_proximity/sim/vpRobotPandaSim.h>
#include <visp_proximity/sim/vpSimBoard.h>

#include <casestudy/vpCaseNormalEstimate.h>
#include <casestudy/vpCaseScene.h>
#include <casestudy/vpCsvLog.h>

namespace
{
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Vec7 = Eigen::Matrix<double, 7, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/*! The command conversion of vpRobotPandaSim (END_EFFECTOR_FRAME, one physics step), written from
    its documented rule: fJe at \p q, v_0 = (fRe v, fRe w), qdot = fJe^T (fJe fJe^T + l^2 I)^-1 v_0
    with l^2 = (1 - (s_min / threshold)^2) maxDamping^2 when s_min(fJe) < threshold (else 0), the
    vector scaled to qdot_max, each joint braked before its limits (v^2 = 2 qddot_max distance, at
    most the distance in one step). */
struct TwistToJoints {
  const vpPandaModel &model;
  Eigen::Matrix3d flRe;
  Eigen::Vector3d flTe;
  double threshold, maxDamping, dt;
  vpPandaPoses poses;
  Eigen::Matrix<double, 6, 7> J;

  TwistToJoints(const vpPandaModel &m, const vpHomogeneousMatrix &flMe, double dt_) : model(m), dt(dt_)
  {
    const vpRobotPandaSimParams p;
    threshold = p.singularValueThreshold;
    maxDamping = p.maxDamping;
    for (unsigned r = 0; r < 3; ++r) {
      for (unsigned c = 0; c < 3; ++c) flRe(r, c) = flMe[r][c];
      flTe(r) = flMe[r][3];
    }
  }
  // Returns the first joint braked at its limit (or -1); nearSingular set when damped.
  int operator()(const Vec6 &vE, const double *q, double *targets, bool &nearSingular)
  {
    const vpPandaModelData &d = model.data();
    model.computePoses(q, poses);
    const Eigen::Vector3d fPe = poses.t[8] + poses.R[8] * flTe;
    vpPandaModel::computeJacobian(poses, fPe, J);
    const Eigen::Matrix3d fRe = poses.R[8] * flRe;
    Vec6 fv;
    fv.head<3>() = fRe * vE.head<3>();
    fv.tail<3>() = fRe * vE.tail<3>();
    Mat6 A = J * J.transpose();
    const double t2 = threshold * threshold;
    // A - t2 I positive definite <=> s_min > threshold: no damping, no eigen-solve.
    Mat6 B = A;
    B.diagonal().array() -= (1.0 + 1e-6) * t2 + 1e-13 * A.trace();
    Vec7 u;
    if (Eigen::LLT<Mat6>(B).info() == Eigen::Success) {
      nearSingular = false;
      u.noalias() = J.transpose() * A.llt().solve(fv);
    } else {
      const double lmin = Eigen::SelfAdjointEigenSolver<Mat6>(A, Eigen::EigenvaluesOnly).eigenvalues()(0);
      const double smin = std::sqrt(std::max(0.0, lmin));
      nearSingular = smin < threshold;
      if (nearSingular) {
        const double r = smin / threshold;
        A.diagonal().array() += (1.0 - r * r) * maxDamping * maxDamping;
      }
      u.noalias() = J.transpose() * A.ldlt().solve(fv);
    }
    double s = 1.0;
    for (int i = 0; i < 7; ++i) {
      const double a = std::fabs(u(i));
      if (a > d.qdotMax[static_cast<std::size_t>(i)]) s = std::min(s, d.qdotMax[static_cast<std::size_t>(i)] / a);
    }
    u *= s;
    return brake(q, u.data(), targets);
  }
  int brake(const double *q, const double *u, double *targets) const
  {
    const vpPandaModelData &d = model.data();
    int limit = -1;
    for (std::size_t i = 0; i < 7; ++i) {
      const double dUp = std::max(0.0, d.qMax[i] - q[i]), dDown = std::max(0.0, q[i] - d.qMin[i]);
      const double hi = std::min(std::sqrt(2.0 * d.qddotMax[i] * dUp), dUp / dt);
      const double lo = -std::min(std::sqrt(2.0 * d.qddotMax[i] * dDown), dDown / dt);
      targets[i] = u[i];
      if (u[i] > hi || u[i] < lo) {
        targets[i] = std::clamp(u[i], lo, hi);
        if (limit < 0) limit = static_cast<int>(i);
      }
    }
    return limit;
  }
};

vpColVector column(const vpHomogeneousMatrix &M, unsigned c)
{
  vpColVector v(3);
  for (unsigned r = 0; r < 3; ++r) v[r] = M[r][c];
  return v;
}
}  // namespace

struct vpBenchMujocoLoop::Impl {
  const vpCaseConfig cfg;
  const vpProximityArray trueArray, estArray;
  const unsigned int N;
  const vpCaseScene scene;
  vpBenchMujocoBoard board;
  vpBenchMujoco mj;
  TwistToJoints convert;
  vpServoProximity task;
  vpColVector deltaStar, fNormal;
  std::unique_ptr<vpCaseNormalEstimate> normalEstimate;
  std::mt19937 rng;
  std::uniform_real_distribution<double> noise;
  double maxRange;
  bool record, checkRanges;
  vpCsvLog log;
  vpSceneSnapshot snap;
  vpHomogeneousMatrix tMf, fMe;
  vpThetaUVector tu;
  int physicsPerControl{0}, nControl{0}, k{0};
  bool over{false}, stopped{false};
  vpColVector delta, deltaTrue, nT, nHat, v, qv;
  vpProximityStabilityWorkspace stab;
  vpProximity::Vec3 eTrue;
  double row[3 * 16 + 64];
  double sumSq{0.0};
  long nSq{0};
  vpBenchMujocoRun res;

  Impl(const vpCaseConfig &c, int caseId, const std::string &arrayName, const vpBenchMujocoSettings &s, bool rec, bool check)
    : cfg(c), trueArray(vpCaseScene::makeArray(c, arrayName)), estArray(vpCaseScene::makeArray(c, arrayName, caseId)),
      N(trueArray.size()), scene(c, true), board{scene.fMt(), scene.targetWidth(), scene.targetHeight()},
      mj(scene.model(), s, scene.flMe(), &trueArray, &board), convert(scene.model(), scene.flMe(), s.dt), task(estArray),
      fNormal(column(scene.fMt(), 2)), rng(c.sensors.seed), noise(-c.sensors.noise_amplitude_m, c.sensors.noise_amplitude_m),
      maxRange(c.sensors.max_range_m), record(rec), checkRanges(check), delta(N), deltaTrue(N), nT(3), nHat(3), v(6, 0.0),
      qv(7)
  {
  }

  void stop(const char *status, const std::string &why)
  {
    res.status = status;
    res.message = why;
    stopped = over = true;
  }
  // After a physics step: the recorded joints and the tracking error of the targets just executed.
  void afterPhysicsStep(const double *targets)
  {
    double q[7], qd[7];
    mj.getJoints(q, qd);
    for (int i = 0; i < 7; ++i) {
      const double e = std::fabs(qd[i] - targets[i]);
      res.maxTrackingError = std::max(res.maxTrackingError, e);
      sumSq += e * e;
      ++nSq;
      res.l1TrackingError[static_cast<std::size_t>(i)] += e * convert.dt;
    }
    if (record) res.q.push_back({q[0], q[1], q[2], q[3], q[4], q[5], q[6]});
    ++res.physicsSteps;
  }
  void checkReadings()
  {
    double q[7];
    mj.getJoints(q, nullptr);
    vpColVector qc(7);
    for (unsigned i = 0; i < 7; ++i) qc[i] = q[i];
    const vpHomogeneousMatrix fMeModel = scene.model().get_fMflange(qc) * scene.flMe();
    const vpColVector p0 = column(scene.fMt(), 3);
    for (unsigned i = 0; i < N; ++i) {
      const vpColVector o = fMeModel.getRotationMatrix() * trueArray.getSensor(i).getOrigin() + column(fMeModel, 3);
      const vpColVector u = fMeModel.getRotationMatrix() * trueArray.getSensor(i).getAxis();
      double num = 0.0, den = 0.0;
      for (unsigned r = 0; r < 3; ++r) {
        num += fNormal[r] * (p0[r] - o[r]);
        den += fNormal[r] * u[r];
      }
      res.maxRangeError = std::max(res.maxRangeError, std::fabs(mj.range(i) - num / den));
    }
  }
  bool controlStep();
};

vpBenchMujocoLoop::vpBenchMujocoLoop(const vpCaseConfig &cfg, int caseId, const std::string &arrayName,
                                     const vpBenchMujocoSettings &settings, bool record, bool checkRanges, const std::string &csvPath)
{
  if (std::fabs(cfg.sensors.sampling_period_s - cfg.control.period_s) > 1e-12 || cfg.sensors.latency_s != 0.0)
    throw std::runtime_error("vpBenchMujocoLoop: only sensors.sampling_period_s = control.period_s and latency_s = 0");
  if (std::fabs(settings.dt - cfg.robot.physics_dt_s) > 1e-15)
    throw std::runtime_error("vpBenchMujocoLoop: settings.dt must be robot.physics_dt_s");
  m = std::make_unique<Impl>(cfg, caseId, arrayName, settings, record, checkRanges);
  Impl &I = *m;
  const vpCaseDefinition &caseDef = cfg.caseById(caseId);
  I.task.setLambda(cfg.control.lambda);
  I.task.setControlLaw(vpServoProximity::CLASSICAL_PSEUDO_INVERSE);
  I.task.setInteractionMatrixType(cfg.control.interaction == vpCaseInteraction::desired ? vpServoProximity::DESIRED
                                                                                          : vpServoProximity::CURRENT);
  I.deltaStar = I.trueArray.desiredReadings(cfg.desired_distance_m);
  I.task.setDesiredReadings(I.deltaStar);
  I.mj.setPosition(I.scene.initialJoints().data);
  I.mj.get_fMe(I.fMe);
  const vpColVector nDesired = I.scene.fMe_desired().getRotationMatrix().t() * I.fNormal;
  I.normalEstimate = std::make_unique<vpCaseNormalEstimate>(caseDef.normal_estimate, caseDef.normal_error_deg * M_PI / 180.0,
                                                            I.estArray, nDesired, I.fMe, I.fNormal);
  I.log.open(csvPath, vpCsvLog::runColumns(static_cast<int>(I.N), true));
  I.tMf = I.scene.fMt().inverse();
  I.physicsPerControl = static_cast<int>(std::lround(cfg.control.period_s / cfg.robot.physics_dt_s));
  I.nControl = static_cast<int>(std::floor(cfg.control.duration_s / cfg.control.period_s + 1e-9)) + 1;
}

vpBenchMujocoLoop::~vpBenchMujocoLoop() = default;

bool vpBenchMujocoLoop::step()
{
  Impl &I = *m;
  if (I.over) return false;
  const bool more = I.controlStep();
  ++I.k;
  if (!more || I.k >= I.nControl) I.over = true;
  return !I.over;
}

bool vpBenchMujocoLoop::Impl::controlStep()
{
  const double t = k * cfg.control.period_s;
  // 1. The state at t: MuJoCo's poses and rangefinders (mj_step1 of the period's first step).
  mj.beginStep();
  for (unsigned i = 0; i < N; ++i) {
    const double r = mj.range(i), draw = noise(rng);  // one draw per sensor per sample, as the simulator
    if (r < 0.0 || r > maxRange) {
      stop("target-lost", "sensor " + std::to_string(i + 1) + (r < 0.0 ? ": no hit" : ": out of range") + " at t = " +
                              std::to_string(t) + " s");
      return false;
    }
    deltaTrue[i] = r;
    delta[i] = r + draw;
  }
  if (checkRanges) checkReadings();
  // 2. True normal in F_E and its estimate.
  mj.get_fMe(fMe);
  for (unsigned r = 0; r < 3; ++r) nT[r] = fMe[0][r] * fNormal[0] + fMe[1][r] * fNormal[1] + fMe[2][r] * fNormal[2];
  std::string why;
  if (!normalEstimate->estimate(nT, fMe, delta, nHat, &why)) {
    stop("singular", "fitted plane: " + why);
    return false;
  }
  // 3. The law, 4. the criterion.
  try {
    task.computeControlLaw(delta, nHat, v);
  } catch (const vpProximityException &ex) {
    stop("singular", "control law: " + ex.getStringMessage());
    return false;
  }
  if (vpProximityStability::evaluate(trueArray, deltaTrue, nT, task, stab) != vpProximityStability::OK) {
    stop("singular", "true interaction matrix degenerate");
    return false;
  }
  trueArray.error(deltaTrue, deltaStar, eTrue);
  // 5. The row.
  mj.getJoints(qv.data, nullptr);
  tu.buildFrom(fMe);
  const vpProximity::Vec3 &e = task.e();
  int c = 0;
  row[c++] = t;
  for (int i = 0; i < 3; ++i) row[c++] = e[i];
  for (int i = 0; i < 3; ++i) row[c++] = eTrue[i];
  for (unsigned i = 0; i < 6; ++i) row[c++] = v[i];
  for (unsigned i = 0; i < N; ++i) row[c++] = delta[i];
  for (unsigned i = 0; i < N; ++i) row[c++] = deltaTrue[i];
  for (unsigned i = 0; i < 3; ++i) row[c++] = nT[i];
  for (unsigned i = 0; i < 3; ++i) row[c++] = nHat[i];
  row[c++] = vpCaseNormalEstimate::angleDeg(nT, nHat);
  row[c++] = stab.criterion();
  row[c++] = stab.lambdaMin();
  for (unsigned i = 0; i < 7; ++i) row[c++] = qv[i];
  for (unsigned i = 0; i < 3; ++i) row[c++] = fMe[i][3];
  for (unsigned i = 0; i < 3; ++i) row[c++] = tu[i];
  log.add(row, c);
  log.endRow();
  ++res.steps;
  res.tEnd = t;
  res.finalErrorTrue = eTrue.norm();
  if (res.steps == 1) res.initialErrorTrue = res.finalErrorTrue;
  // 6. The capsules against the board.
  mj.fillCapsules(snap);
  if (const int hit = vpSimBoard::firstCapsuleTouching(snap, tMf, scene.targetWidth(), scene.targetHeight()); hit >= 0) {
    stop("collision", "capsule of link " + std::to_string(snap.capsules[static_cast<std::size_t>(hit)].link) + " touches the board");
    return false;
  }
  // 7. Divergence; the last row has no command after it.
  if (res.finalErrorTrue > cfg.stop.divergence_factor * std::max(res.initialErrorTrue, 1e-3)) {
    stop("diverged", "noise-free |e| = " + std::to_string(res.finalErrorTrue));
    return false;
  }
  if (k == nControl - 1) return false;
  // 8. The twist held for one period: the robot's conversion at every physics step.
  Vec6 vE;
  const double vMax = scene.model().data().vMax, wMax = scene.model().data().wMax;
  for (int i = 0; i < 6; ++i) vE(i) = v[static_cast<unsigned>(i)];
  const double nv = vE.head<3>().norm(), nw = vE.tail<3>().norm();
  double s = 1.0;
  if (nv > vMax) s = std::min(s, vMax / nv);
  if (nw > wMax) s = std::min(s, wMax / nw);
  vE *= s;
  for (int p = 0; p < physicsPerControl; ++p) {
    if (p > 0) mj.beginStep();
    double q[7], targets[7];
    mj.getJoints(q, nullptr);
    bool nearSingular = false;
    const int limit = convert(vE, q, targets, nearSingular);
    mj.setVelocityTargets(targets);
    mj.endStep();
    afterPhysicsStep(targets);
    if (limit >= 0) {
      stop("joint-limit", "joint " + std::to_string(limit + 1) + " reached its limit");
      return false;
    }
    if (nearSingular) {
      stop("singular", "robot near a singularity");
      return false;
    }
  }
  return true;
}

vpBenchMujocoRun vpBenchMujocoLoop::finish()
{
  Impl &I = *m;
  const double zero[7] = {0, 0, 0, 0, 0, 0, 0};
  for (int p = 0; p < I.physicsPerControl; ++p) {  // safe stop: zero joint velocity (braked as the robot's)
    I.mj.beginStep();
    double q[7], targets[7];
    I.mj.getJoints(q, nullptr);
    I.convert.brake(q, zero, targets);
    I.mj.setVelocityTargets(targets);
    I.mj.endStep();
    I.afterPhysicsStep(targets);
  }
  if (!I.stopped) I.res.status = "completed";  // ran the whole duration (the hold rule is not evaluated here)
  I.res.rmsTrackingError = I.nSq > 0 ? std::sqrt(I.sumSq / static_cast<double>(I.nSq)) : 0.0;
  I.log.close();
  return I.res;
}

vpBenchMujocoRun vpBenchMujocoLoop::run(const vpCaseConfig &cfg, int caseId, const std::string &arrayName,
                                        const vpBenchMujocoSettings &settings, bool record, bool checkRanges)
{
  vpBenchMujocoLoop loop(cfg, caseId, arrayName, settings, record, checkRanges);
  while (loop.step()) {
  }
  return loop.finish();
}
