// One closed-loop run of the case study (Section IV). See vpCaseRunner.h and the README.
#include <casestudy/vpCaseRunner.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpRxyzVector.h>
#include <visp3/core/vpThetaUVector.h>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpProximityException.h>
#include <visp_proximity/vpServoProximity.h>
#include <visp_proximity/sim/vpPandaModel.h>
#include <visp_proximity/sim/vpRobotPandaSim.h>
#include <visp_proximity/sim/vpSceneRenderer.h>
#include <visp_proximity/sim/vpSimProximitySensors.h>

#include <casestudy/vpCaseScene.h>
#include <casestudy/vpCsvLog.h>

namespace K = vpProximityKernel;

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
  }
  return "unknown";
}

const char *toString(vpCaseLaw law) { return law == vpCaseLaw::classical ? "classical" : "new"; }

const char *toString(vpSimRangeStatus s)
{
  switch (s) {
  case vpSimRangeStatus::Hit: return "hit";
  case vpSimRangeStatus::OutOfRange: return "out of range";
  case vpSimRangeStatus::NoHit: return "no hit";
  }
  return "unknown";
}

namespace
{
bool allFinite(const double *x, int n)
{
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(x[i])) return false;
  return true;
}
}  // namespace

// First capsule of the snapshot that touches the board (plane z = 0 of F_T, |x| <= w/2, |y| <= h/2),
// or -1. A segment is closest to a plane at an end point or where it crosses it; the board's edges
// are widened by the radius (conservative by at most a radius at the corners).
int vpCapsuleTouchingBoard(const vpSceneSnapshot &snap, const vpHomogeneousMatrix &tMf, double w, double h)
{
  for (std::size_t c = 0; c < snap.capsules.size(); ++c) {
    const vpSnapshotCapsule &cap = snap.capsules[c];
    double a[3], b[3];
    for (int r = 0; r < 3; ++r) {
      a[r] = tMf[r][3];
      b[r] = tMf[r][3];
      for (int k = 0; k < 3; ++k) {
        a[r] += tMf[r][k] * cap.p0[k];
        b[r] += tMf[r][k] * cap.p1[k];
      }
    }
    auto inside = [&](const double *p, double margin) {
      return std::fabs(p[0]) <= 0.5 * w + margin && std::fabs(p[1]) <= 0.5 * h + margin;
    };
    if ((std::fabs(a[2]) < cap.radius && inside(a, cap.radius)) || (std::fabs(b[2]) < cap.radius && inside(b, cap.radius)))
      return static_cast<int>(c);
    if ((a[2] > 0) != (b[2] > 0)) {  // crosses the plane
      const double s = a[2] / (a[2] - b[2]);
      const double p[3] = {a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]), 0.0};
      if (inside(p, cap.radius)) return static_cast<int>(c);
    }
  }
  return -1;
}

vpRunResult runCase(const vpCaseConfig &cfg, const vpRunSpec &spec)
{
  vpRunResult res;
  res.spec = spec;

  // ---- models: true array (simulated sensors, criterion), estimated array (the law) ----
  const vpCaseArrayConfig &arrayCfg = cfg.array(spec.array);
  const vpCaseDefinition &caseDef = cfg.caseById(spec.caseId);
  const vpProximityArray trueArray = vpCaseScene::makeArray(arrayCfg, arrayCfg.sensors);
  const vpProximityArray estArray = vpCaseScene::makeArray(arrayCfg, caseDef.estimatedExtrinsics(arrayCfg));
  const unsigned int N = trueArray.size();
  const double theta = caseDef.normal_error_deg * M_PI / 180.0;
  const vpRotationMatrix Rz_theta(vpRxyzVector(0.0, 0.0, theta));  // n^_T = R_z(theta) n_T (Section IV-B)

  // ---- the simulated world ----
  const vpCaseScene scene(cfg);
  vpRobotPandaSim robot(scene.model(), scene.robotParams());
  robot.set_flMe(scene.flMe());
  robot.setTarget(scene.fMt(), scene.targetWidth(), scene.targetHeight());
  robot.setPosition(scene.initialJoints());  // IK of the initial pose, checked reachable by vpCaseScene

  vpSimProximitySensors sensors(trueArray, scene.sensorParams());
  const vpColVector deltaStar = trueArray.desiredReadings(cfg.desired_distance_m);

  vpServoProximity task(estArray);
  task.setLambda(cfg.control.lambda);
  task.setControlLaw(spec.law == vpCaseLaw::classical ? vpServoProximity::CLASSICAL_PSEUDO_INVERSE
                                                      : vpServoProximity::NEW_GENERALIZED_INVERSE);
  task.setInteractionMatrixType(cfg.control.interaction == vpCaseInteraction::desired ? vpServoProximity::DESIRED
                                                                                        : vpServoProximity::CURRENT);
  task.setDesiredReadings(deltaStar);

  // The readings at the start must all hit the target: otherwise the configuration is wrong,
  // and nothing is written.
  {
    const vpSimProximityScan start = sensors.sampleNow(robot);
    res.initialReadings.assign(N, 0.0);
    for (unsigned int i = 0; i < N; ++i) {
      if (start.readings[i].status != vpSimRangeStatus::Hit)
        throw vpConfigError(cfg.source_name + ": sensor " + std::to_string(i + 1) + " of array '" + spec.array +
                            "' does not see the target at the initial pose (" + toString(start.readings[i].status) +
                            "; keys initial.*, robot.q0_rad, scene.target.*, sensors.max_range_m)");
      res.initialReadings[i] = *start.readings[i].trueDistance;
    }
  }
  sensors.update(robot);

  vpCsvLog log;
  if (!spec.csvPath.empty()) log.open(spec.csvPath, vpCsvLog::runColumns(static_cast<int>(N)));
  vpSceneRenderer renderer;
  std::unique_ptr<vpSceneVideoWriter> video;
  vpSceneSnapshot snap, collisionSnap;
  vpSimProximityScan truthScan;
  const vpPlane fPlane = robot.getTargetPlane();
  const vpHomogeneousMatrix tMf = scene.fMt().inverse();
  auto snapshot = [&] {
    robot.fillSnapshot(snap);  // arm, target, F_E (clears the rays)
    sensors.fillSnapshot(snap);  // the rays of the last scan
  };
  if (!spec.videoPath.empty()) {
    video = std::make_unique<vpSceneVideoWriter>(renderer);
    if (!video->open(spec.videoPath, spec.videoFps, cv::Size(960, 720)))
      throw std::runtime_error("cannot write video: " + video->lastError());
  }
  if (!spec.snapshotPrefix.empty()) {
    sensors.output(robot.getTime());
    snapshot();
    if (!renderer.writePng(snap, spec.snapshotPrefix + "-initial.png"))
      throw std::runtime_error("cannot write snapshot: " + renderer.lastError());
  }

  const int physicsPerControl = static_cast<int>(std::lround(cfg.control.period_s / cfg.robot.physics_dt_s));
  const int nControl = static_cast<int>(std::floor(cfg.control.duration_s / cfg.control.period_s + 1e-9)) + 1;
  const int videoEvery =
      std::max(1, static_cast<int>(std::lround(1.0 / (spec.videoFps * cfg.control.period_s))));

  vpColVector delta(N), deltaTrue(N), nT(3), nHat(3), v(6, 0.0), q(7);
  vpHomogeneousMatrix fMe;  // refilled in place at each control step
  vpThetaUVector tu;
  K::Reduced trueReduced;
  K::Mat36 Ltrue;
  K::Gershgorin gersh;
  K::VecN deltaTrueK(N), deltaStarK(N);
  for (unsigned int i = 0; i < N; ++i) deltaStarK[i] = deltaStar[i];
  K::Vec3 eTrue;
  double row[3 * 16 + 64];
  res.minCriterion = std::numeric_limits<double>::infinity();
  res.minLambdaMin = std::numeric_limits<double>::infinity();
  double lastAbove = -1.0;  // last time max_i |e_true_i| >= threshold
  bool stopped = false;
  auto stop = [&](vpRunStatus s, const std::string &why) {
    res.status = s;
    res.message = why;
    stopped = true;
  };

  for (int k = 0; k < nControl && !stopped; ++k) {
    const double t = k * cfg.control.period_s;
    // 1. Sensors: the measured scan (noise, sampling, latency) and the current truth. A sensor
    //    that sees nothing stops the run (before the row, which would be incomplete).
    const std::optional<vpSimProximityScan> &scan = sensors.output(robot.getTime());
    if (!scan) {  // latency: no sample old enough yet; hold the robot still
      robot.setVelocity(vpRobot::JOINT_STATE, vpColVector(7, 0.0));
      for (int s = 0; s < physicsPerControl; ++s) {
        robot.step();
        sensors.update(robot);
        if (spec.onPhysicsStep) spec.onPhysicsStep(robot);
      }
      continue;
    }
    // The truth at this instant: the scan's own noise-free readings when it was sampled now (no
    // latency, sample due), else a fresh noise-free cast (same rays, same pose: same numbers).
    const bool scanIsNow = std::fabs(scan->sampleTime - robot.getTime()) < 1e-9;
    if (!scanIsNow) truthScan = sensors.sampleNow(robot);
    const vpSimProximityScan &truth = scanIsNow ? *scan : truthScan;
    for (unsigned int i = 0; i < N && !stopped; ++i) {
      const vpSimRangeStatus st = scan->readings[i].status != vpSimRangeStatus::Hit ? scan->readings[i].status
                                                                                    : truth.readings[i].status;
      if (st != vpSimRangeStatus::Hit)
        stop(vpRunStatus::TargetLost,
             "sensor " + std::to_string(i + 1) + ": " + toString(st) + " at t = " + std::to_string(t) + " s");
    }
    if (stopped) break;
    for (unsigned int i = 0; i < N; ++i) {
      delta[i] = *scan->readings[i].measured;
      deltaTrue[i] = *truth.readings[i].trueDistance;
      deltaTrueK[i] = deltaTrue[i];
    }
    if (spec.perturbReadings) spec.perturbReadings(t, delta);
    if (!allFinite(delta.data, static_cast<int>(N))) {
      stop(vpRunStatus::NonFinite, "non-finite measured reading at t = " + std::to_string(t) + " s");
      break;
    }
    // 2. True normal in F_E (toward the sensors) and its estimate n^_T = R_z(theta) n_T.
    //    The board's plane n_0 . x + D_0 = 0 in F_0 is fixed; in F_E its normal is fRe^T n_0.
    robot.get_fMe(fMe);
    for (int r = 0; r < 3; ++r) nT[r] = fMe[0][r] * fPlane.getA() + fMe[1][r] * fPlane.getB() + fMe[2][r] * fPlane.getC();
    for (int r = 0; r < 3; ++r) nHat[r] = Rz_theta[r][0] * nT[0] + Rz_theta[r][1] * nT[1] + Rz_theta[r][2] * nT[2];

    // 3. Control law (eq. 12 or 20) on the estimated model with the measured readings.
    try {
      task.computeControlLaw(delta, nHat, v);
    } catch (const vpProximityException &ex) {
      // l ~ 0 (eq. 21): singular; a sensor axis parallel to / facing away from the estimated plane:
      // the target is lost for the model; anything else is a non-finite or invalid quantity.
      const int code = ex.getCode();
      const vpRunStatus st = code == vpProximityException::degenerateGeometry ? vpRunStatus::Singular
                             : code == vpProximityException::sensorNotFacing  ? vpRunStatus::TargetLost
                                                                              : vpRunStatus::NonFinite;
      stop(st, std::string("control law at t = ") + std::to_string(t) + " s: " + ex.getStringMessage());
      break;
    }
    // 4. Criterion: closed-loop matrix of the law in use, true L_e times the inverse used (eq. 14, 28-29).
    const K::Vec3 nTk(nT[0], nT[1], nT[2]);
    if (K::reduce(trueArray.geometry(), deltaTrueK, nTk, trueReduced) != K::Status::Ok) {
      stop(vpRunStatus::Singular, "true interaction matrix degenerate at t = " + std::to_string(t) + " s");
      break;
    }
    // reduce() does not test the rank: the true L is singular when |l| of eq. (21) is below the
    // library's relative threshold (the true hit points collinear), as the law tests for L^.
    {
      double lScale = 0.0;
      const double lTrue = K::lValue(trueReduced, &lScale);
      if (!(std::fabs(lTrue) >= K::kMinRelativeL * lScale) || !(lScale > 0.0)) {
        stop(vpRunStatus::Singular, "true interaction matrix singular (eq. 21: l = " + std::to_string(lTrue) +
                                        ") at t = " + std::to_string(t) + " s");
        break;
      }
    }
    K::interaction(trueReduced, Ltrue);
    const K::Mat3 M = Ltrue * task.inverse();
    K::gershgorin(M, gersh);
    K::taskError(trueArray.geometry(), deltaTrueK, deltaStarK, eTrue);

    // 5. Log the row.
    robot.getPosition(vpRobot::JOINT_STATE, q);
    tu.buildFrom(fMe);
    const K::Vec3 &e = task.e();
    int c = 0;
    row[c++] = t;
    for (int i = 0; i < 3; ++i) row[c++] = e[i];
    for (int i = 0; i < 3; ++i) row[c++] = eTrue[i];
    for (int i = 0; i < 6; ++i) row[c++] = v[i];
    for (unsigned int i = 0; i < N; ++i) row[c++] = delta[i];
    for (unsigned int i = 0; i < N; ++i) row[c++] = deltaTrue[i];
    for (int i = 0; i < 3; ++i) row[c++] = nT[i];
    for (int i = 0; i < 3; ++i) row[c++] = nHat[i];
    row[c++] = gersh.criterion;
    row[c++] = gersh.lambdaMin;
    for (int i = 0; i < 7; ++i) row[c++] = q[i];
    for (int i = 0; i < 3; ++i) row[c++] = fMe[i][3];
    for (int i = 0; i < 3; ++i) row[c++] = tu[i];
    if (!allFinite(row, c)) {
      stop(vpRunStatus::NonFinite, "non-finite value at t = " + std::to_string(t) + " s");
      break;
    }
    if (log.isOpen()) {
      log.add(row, c);
      log.endRow();
    }
    ++res.steps;
    res.tEnd = t;
    res.finalErrorTrue = eTrue.norm();
    if (k == 0) res.initialErrorTrue = res.finalErrorTrue;
    res.minCriterion = std::min(res.minCriterion, gersh.criterion);
    res.minLambdaMin = std::min(res.minLambdaMin, gersh.lambdaMin);
    if (eTrue.cwiseAbs().maxCoeff() >= cfg.stop.convergence_threshold_m) lastAbove = t;
    if (video && k % videoEvery == 0) {
      snapshot();
      video->add(snap);
    }

    // 6. Collision of the arm with the board (the simulated contact dynamics are off by default:
    //    touching the target is a fault of the run, not part of the task).
    robot.fillSnapshot(collisionSnap);
    if (const int hit = vpCapsuleTouchingBoard(collisionSnap, tMf, scene.targetWidth(), scene.targetHeight());
        hit >= 0) {
      stop(vpRunStatus::Collision, "capsule of link " + std::to_string(collisionSnap.capsules[hit].link) +
                                       " touches the target board at t = " + std::to_string(t) + " s");
      break;
    }
    // 7. Divergence rule, then the convergence rule when the run may end early.
    if (res.finalErrorTrue > cfg.stop.divergence_factor * std::max(res.initialErrorTrue, 1e-3)) {
      stop(vpRunStatus::Diverged, "noise-free |e| = " + std::to_string(res.finalErrorTrue) + " m > " +
                                      std::to_string(cfg.stop.divergence_factor) + " |e(0)| at t = " +
                                      std::to_string(t) + " s");
      break;
    }
    if (cfg.stop.end_on_convergence && t - lastAbove >= cfg.stop.convergence_hold_s + 1e-9) break;
    if (k == nControl - 1) break;  // the last row is logged; no command after it

    // 8. Send the velocity of F_E in F_E and run the physics for one control period.
    robot.setVelocity(vpRobot::END_EFFECTOR_FRAME, v);
    for (int s = 0; s < physicsPerControl && !stopped; ++s) {
      robot.step();
      sensors.update(robot);
      if (spec.onPhysicsStep) spec.onPhysicsStep(robot);
      if (const auto j = robot.jointLimitReached())
        stop(vpRunStatus::JointLimit, "joint " + std::to_string(*j + 1) + " reached its limit at t = " +
                                          std::to_string(robot.getTime()) + " s");
      else if (robot.isNearSingularity())
        stop(vpRunStatus::Singular, "robot near a singularity (sigma_min(fJe) = " +
                                        std::to_string(robot.getSmallestSingularValue().value_or(0.0)) +
                                        ") at t = " + std::to_string(robot.getTime()) + " s");
    }
  }

  // Safe stop: zero velocity, let the arm come to rest.
  robot.setVelocity(vpRobot::JOINT_STATE, vpColVector(7, 0.0));
  for (int s = 0; s < physicsPerControl; ++s) {
    robot.step();
    sensors.update(robot);
    if (spec.onPhysicsStep) spec.onPhysicsStep(robot);
  }
  if (!stopped) {
    const bool held = res.steps > 0 && res.tEnd - lastAbove >= cfg.stop.convergence_hold_s - 1e-9;
    res.status = held ? vpRunStatus::Converged : vpRunStatus::NotConverged;
    res.message = held ? "noise-free task error below threshold for the last hold time" : "duration elapsed";
  }
  if (res.steps > 0 && lastAbove < res.tEnd) res.timeToConverge = lastAbove + cfg.control.period_s;
  if (res.steps == 0) res.minCriterion = res.minLambdaMin = 0.0;
  if (!spec.snapshotPrefix.empty()) {
    sensors.output(robot.getTime());
    snapshot();
    if (!renderer.writePng(snap, spec.snapshotPrefix + "-final.png"))
      throw std::runtime_error("cannot write snapshot: " + renderer.lastError());
  }
  return res;
}

void writeSummary(const std::string &path, const std::vector<vpRunResult> &results)
{
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot open '" + path + "' for writing");
  f << "case,array,law,status,final_error_true_m,time_to_converge_s,min_criterion,min_lambda_min,"
       "initial_error_true_m,t_end_s,steps,message\n";
  char buf[64];
  auto num = [&](double x) {
    std::snprintf(buf, sizeof(buf), "%.9g", x);
    return std::string(buf);
  };
  for (const vpRunResult &r : results) {
    std::string msg = r.message;
    std::replace(msg.begin(), msg.end(), ',', ';');
    std::replace(msg.begin(), msg.end(), '"', '\'');
    f << r.spec.caseId << ',' << r.spec.array << ',' << toString(r.spec.law) << ',' << toString(r.status) << ','
      << num(r.finalErrorTrue) << ',' << (r.timeToConverge ? num(*r.timeToConverge) : std::string()) << ','
      << num(r.minCriterion) << ',' << num(r.minLambdaMin) << ',' << num(r.initialErrorTrue) << ',' << num(r.tEnd)
      << ',' << r.steps << ',' << msg << '\n';
  }
}
