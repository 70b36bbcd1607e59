// SPDX-License-Identifier: GPL-2.0-or-later
// The case-study closed loop, one control step per call: see vpClosedLoop.h and the README.
#include <casestudy/vpClosedLoop.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <visp3/core/vpThetaUVector.h>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpProximityException.h>
#include <visp_proximity/vpProximityStability.h>
#include <visp_proximity/vpServoProximity.h>
#include <visp_proximity/sim/vpSceneRenderer.h>
#include <visp_proximity/sim/vpSimBoard.h>

#include <casestudy/vpCaseNormalEstimate.h>
#include <casestudy/vpCaseScene.h>
#include <casestudy/vpCsvLog.h>
#include <casestudy/vpNumberText.h>
#include <casestudy/vpRunRow.h>

namespace
{
bool allFinite(const double *x, int n)
{
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(x[i])) return false;
  return true;
}
}  // namespace

struct vpClosedLoop::Impl {
  std::unique_ptr<const vpCaseSetup> ownSetup;  // the set-up of a loop built from a configuration
  const vpCaseSetup &setup;
  const vpCaseConfig &cfg;
  const vpRunSpec spec;
  const vpProximityArray &trueArray;
  const unsigned int N;
  const vpCaseScene &scene;
  std::unique_ptr<vpCasePlant> plant;
  vpServoProximity task;
  const vpColVector &deltaStar;
  const vpColVector &fNormal;  // the board's unit normal in F_0 (+z of F_T)
  std::unique_ptr<vpCaseNormalEstimate> normalEstimate;

  vpCsvLog log;
  vpSceneRenderer renderer;
  std::unique_ptr<vpSceneVideoWriter> video;
  vpSceneSnapshot snap, collisionSnap;
  vpSimProximityScan truthScan;

  const int physicsPerControl, nControl;
  int videoEvery{1};
  int k{0};
  bool over{false}, stopped{false}, attached{false};

  vpColVector delta, deltaTrue, nT, nHat, v, q;
  // Joint-space command (control.command: joint_velocities): eJe, the law's q_dot, the secondary
  // task's term and the joint limits it keeps away from.
  const bool jointSpace;
  vpMatrix eJe;
  vpColVector qdot, qdot2, qMin, qMax;
  vpHomogeneousMatrix fMe;  // refilled in place at each control step
  vpThetaUVector tu;
  vpProximityStabilityWorkspace stab;
  vpProximity::Vec3 eTrue;
  vpRunRow row;  // the CSV row of the step (its columns' names and order: vpRunRow)

  vpRunResult res;
  double lastAbove{0.0};  // last time max_i |e_true_i| >= threshold (set at the first logged row)

  Impl(std::unique_ptr<const vpCaseSetup> own, const vpCaseSetup &su, const vpRunSpec &s, const vpCasePlantFactory &makePlant)
    : ownSetup(std::move(own)), setup(su), cfg(su.config()), spec(s), trueArray(su.trueArray()), N(trueArray.size()),
      scene(su.scene()),
      plant(makePlant ? makePlant(scene, trueArray) : vpCasePlant::make(s.plant, scene, trueArray, s.onPhysicsStep)),
      task(su.estimatedArray()), deltaStar(su.desiredReadings()), fNormal(su.boardNormal()),
      physicsPerControl(su.physicsStepsPerControl()), nControl(su.controlSteps()),
      delta(N), deltaTrue(N), nT(3), nHat(3), v(6, 0.0), q(7), jointSpace(su.jointSpace()), qdot(7, 0.0), qdot2(7, 0.0),
      row(N, plant->hasJoints())
  {
  }
  void validate();
  bool law(double t);

  void stop(vpRunStatus st, const std::string &why)
  {
    res.status = st;
    res.message = why;
    stopped = over = true;
  }
  void snapshot()
  {
    plant->fillSnapshot(snap);       // arm (or the array's body), target, F_E (clears the rays)
    plant->sensors().fillSnapshot(snap);  // the rays of the last scan
  }
  // Times as the run CSV writes them (shortest text that reads back to the same double).
  static std::string timeText(double t) { return vpNumberText(t); }
  std::string at(double t) const { return " at t = " + timeText(t) + " s"; }
  // The convergence rule (README): every |e_true_i| below the threshold at every sample from
  // t - hold to t, i.e. the last sample above it is at least hold + T before t. One rule for the
  // early end (stop.end_on_convergence) and for the status at the end of the duration.
  bool heldBelow(double t) const
  {
    return t - lastAbove >= cfg.stop.convergence_hold_s + cfg.control.period_s - 1e-9;
  }
  bool controlStep();
};

// The run's own state over the set-up: the task's settings, the joint limits of a joint-space
// command, the initial readings (all must hit the target, or the run is refused and nothing is
// written), the sensors' first update and the normal estimate from the plant's initial pose.
void vpClosedLoop::Impl::validate()
{
  res.spec = spec;
  task.setLambda(cfg.control.lambda);
  task.setControlLaw(setup.servoLaw());
  task.setInteractionMatrixType(setup.interactionAt());
  task.setDesiredReadings(deltaStar);
  if (jointSpace) {
    if (!plant->hasJoints())
      throw vpConfigError(cfg.source_name + ": key 'control.command': joint_velocities needs a plant with joints "
                          "(--plant bullet); the kinematic plant only executes twists");
    plant->getJointLimits(qMin, qMax);
  }

  vpSimProximitySensors &sensors = plant->sensors();
  {
    const vpSimProximityScan start = sensors.sampleNow(plant->platform());
    res.initialReadings.assign(N, 0.0);
    for (unsigned int i = 0; i < N; ++i) {
      if (start.readings[i].status != vpSimRangeStatus::Hit)
        throw vpConfigError(cfg.source_name + ": sensor " + std::to_string(i + 1) + " of array '" + spec.array +
                            "' does not see the target at the initial pose (" + toString(start.readings[i].status) +
                            "; keys initial.*, robot.q0_rad, scene.target.*, sensors.max_range_m)");
      res.initialReadings[i] = *start.readings[i].trueDistance;
    }
  }
  sensors.update(plant->platform());

  // n*_T: the true normal in F_E at the desired pose; the initial pose is where the plant starts.
  vpHomogeneousMatrix fMe0;
  plant->get_fMe(fMe0);
  normalEstimate = std::make_unique<vpCaseNormalEstimate>(setup.caseDefinition().normal_estimate, setup.normalError(),
                                                          setup.estimatedArray(), setup.desiredNormal(), fMe0, fNormal);
  videoEvery = std::max(1, static_cast<int>(std::lround(1.0 / (spec.videoFps * cfg.control.period_s))));
  res.minCriterion = std::numeric_limits<double>::infinity();
  res.minLambdaMin = std::numeric_limits<double>::infinity();
  res.minMinReEig = std::numeric_limits<double>::infinity();
}

vpClosedLoop::vpClosedLoop(const vpCaseSetup &setup, const vpRunSpec &spec, const vpCasePlantFactory &makePlant)
{
  if (!setup.matches(spec))
    throw std::invalid_argument("vpClosedLoop: the run spec (case " + std::to_string(spec.caseId) + ", array '" + spec.array +
                                "', law " + toString(spec.law) + ", plant " + toString(spec.plant) +
                                ") is not the set-up's (case " + std::to_string(setup.caseId()) + ", array '" +
                                setup.arrayName() + "', law " + toString(setup.law()) + ", plant " +
                                toString(setup.plant()) + ")");
  m = std::make_unique<Impl>(nullptr, setup, spec, makePlant);
  m->validate();
}

vpClosedLoop::vpClosedLoop(const vpCaseConfig &cfg, const vpRunSpec &spec) : vpClosedLoop(cfg, spec, vpCasePlantFactory()) {}

vpClosedLoop::vpClosedLoop(const vpCaseConfig &cfg, const vpRunSpec &spec, const vpCasePlantFactory &makePlant)
{
  auto own = std::make_unique<const vpCaseSetup>(cfg, spec);
  const vpCaseSetup &setup = *own;
  m = std::make_unique<Impl>(std::move(own), setup, spec, makePlant);
  m->validate();
  attachOutputs();
}

void vpClosedLoop::attachOutputs()
{
  Impl &I = *m;
  if (I.attached) return;
  if (I.k > 0) throw std::logic_error("vpClosedLoop::attachOutputs: after the first step");
  I.attached = true;
  const vpRunSpec &spec = I.spec;
  if (!spec.csvPath.empty())
    I.log.open(spec.csvPath, I.row.columns());
  if (!spec.videoPath.empty()) {
    I.video = std::make_unique<vpSceneVideoWriter>(I.renderer);
    if (!I.video->open(spec.videoPath, spec.videoFps, cv::Size(960, 720)))
      throw vpWriteError(I.video->lastError());
  }
  if (!spec.snapshotPrefix.empty()) {
    I.plant->sensors().output(I.plant->time());
    I.snapshot();
    if (!I.renderer.writePng(I.snap, spec.snapshotPrefix + "-initial.png")) throw vpWriteError(I.renderer.lastError());
  }
}

const vpCaseSetup &vpClosedLoop::setup() const { return m->setup; }

vpClosedLoop::~vpClosedLoop() = default;

vpCasePlant &vpClosedLoop::plant() { return *m->plant; }

bool vpClosedLoop::step()
{
  Impl &I = *m;
  if (I.over) return false;
  if (!I.attached) attachOutputs();
  if (I.k >= I.nControl) {
    I.over = true;
    return false;
  }
  const bool more = I.controlStep();
  ++I.k;
  if (!more) I.over = true;
  return more && I.k < I.nControl;
}

// One control step at t = k T; false when the run ends at this step.
bool vpClosedLoop::Impl::controlStep()
{
  const double t = k * cfg.control.period_s;
  if (spec.interrupt && spec.interrupt->load(std::memory_order_relaxed)) {
    stop(vpRunStatus::Interrupted, res.steps > 0 ? "interrupted after t = " + timeText(res.tEnd) + " s (the last row)"
                                                 : std::string("interrupted before the first step"));
    return false;
  }
  vpSimProximitySensors &sensors = plant->sensors();
  // 1. Sensors: the measured scan (noise, sampling, latency) and the current truth. A sensor
  //    that sees nothing stops the run (before the row, which would be incomplete).
  const std::optional<vpSimProximityScan> &scan = sensors.output(plant->time());
  if (!scan) {  // latency: no sample old enough yet; hold the robot still
    plant->run(nullptr, physicsPerControl, false);
    return true;
  }
  // The truth at this instant: the scan's own noise-free readings when it was sampled now (no
  // latency, sample due), else a fresh noise-free cast (same rays, same pose: same numbers).
  const bool scanIsNow = std::fabs(scan->sampleTime - plant->time()) < 1e-9;
  if (!scanIsNow) truthScan = sensors.sampleNow(plant->platform());
  const vpSimProximityScan &truth = scanIsNow ? *scan : truthScan;
  for (unsigned int i = 0; i < N; ++i) {
    const vpSimRangeStatus st = scan->readings[i].status != vpSimRangeStatus::Hit ? scan->readings[i].status
                                                                                  : truth.readings[i].status;
    if (st != vpSimRangeStatus::Hit) {
      stop(vpRunStatus::TargetLost, "sensor " + std::to_string(i + 1) + ": " + toString(st) + at(t));
      return false;
    }
  }
  for (unsigned int i = 0; i < N; ++i) {
    delta[i] = *scan->readings[i].measured;
    deltaTrue[i] = *truth.readings[i].trueDistance;
  }
  if (spec.perturbReadings) spec.perturbReadings(t, delta);
  if (!allFinite(delta.data, static_cast<int>(N))) {
    stop(vpRunStatus::NonFinite, "non-finite measured reading" + at(t));
    return false;
  }
  // 2. True normal in F_E (toward the sensors) and its estimate n^_T. The board's normal n_0 in
  //    F_0 is fixed; in F_E it is fRe^T n_0.
  plant->get_fMe(fMe);
  for (int r = 0; r < 3; ++r) nT[r] = fMe[0][r] * fNormal[0] + fMe[1][r] * fNormal[1] + fMe[2][r] * fNormal[2];
  {
    std::string why;
    if (!normalEstimate->estimate(nT, fMe, delta, nHat, &why)) {
      stop(vpRunStatus::Singular, "fitted plane: " + why + at(t));
      return false;
    }
  }

  // 3. Control law (eq. 12 or 20) on the estimated model with the measured readings.
  if (!law(t)) return false;
  // 4. Criterion: closed-loop matrix of the law in use, true L_e times the inverse used (eq. 14,
  //    28-29), and its Gershgorin criterion (eq. 16-18). The true L_e is singular when |l| of eq. (21)
  //    is below the library's relative threshold (the true hit points collinear). In joint space the
  //    inverse used is the twist per unit error W J^-1 of the last step (the secondary task's term
  //    is left out: it is not a function of e).
  const vpProximityStability::Status st =
    jointSpace ? vpProximityStability::evaluate(trueArray, deltaTrue, nT, task.getCartesianInverse(), stab)
               : vpProximityStability::evaluate(trueArray, deltaTrue, nT, task, stab);
  switch (st) {
  case vpProximityStability::OK: break;
  case vpProximityStability::TRUE_SINGULAR:
    stop(vpRunStatus::Singular, "true interaction matrix singular (eq. 21: l = " + std::to_string(stab.lTrue) + ")" + at(t));
    return false;
  case vpProximityStability::NON_FINITE:
    if (stab.badSensor < 0) {  // the readings are finite: M itself is not
      stop(vpRunStatus::NonFinite, "non-finite value" + at(t));
      return false;
    }
    [[fallthrough]];
  default:
    stop(vpRunStatus::Singular, "true interaction matrix degenerate" + at(t));
    return false;
  }
  trueArray.error(deltaTrue, deltaStar, eTrue);

  // 5. Log the row.
  if (plant->hasJoints()) plant->getJoints(q);
  tu.buildFrom(fMe);
  const vpProximity::Vec3 &e = task.e();
  row.t = t;
  for (int i = 0; i < 3; ++i) {
    row.e[i] = e[i];
    row.eTrue[i] = eTrue[i];
    row.n[i] = nT[i];
    row.nHat[i] = nHat[i];
    row.p[i] = fMe[i][3];
    row.tu[i] = tu[i];
  }
  for (int i = 0; i < 6; ++i) row.v[i] = v[i];
  for (unsigned int i = 0; i < N; ++i) {
    row.delta[i] = delta[i];
    row.deltaTrue[i] = deltaTrue[i];
  }
  row.normalErrorDeg = vpCaseNormalEstimate::angleDeg(nT, nHat);
  row.criterion = stab.criterion();
  row.lambdaMin = stab.lambdaMin();
  row.minReEig = stab.minReEig();
  if (row.withJoints())
    for (int i = 0; i < 7; ++i) row.q[i] = q[i];
  if (!row.allFinite()) {
    stop(vpRunStatus::NonFinite, "non-finite value" + at(t));
    return false;
  }
  if (log.isOpen()) log.addRow(row);
  ++res.steps;
  res.tEnd = t;
  res.finalErrorTrue = eTrue.norm();
  if (res.steps == 1) {
    // e(0) is the first logged row's (with a latency, the first delayed sample's); the hold rule
    // counts from it: a run that starts below the threshold has converged from its first row.
    res.initialErrorTrue = res.finalErrorTrue;
    lastAbove = t - cfg.control.period_s;
  }
  res.minCriterion = std::min(res.minCriterion, stab.criterion());
  res.minLambdaMin = std::min(res.minLambdaMin, stab.lambdaMin());
  res.minMinReEig = std::min(res.minMinReEig, stab.minReEig());
  if (eTrue.cwiseAbs().maxCoeff() >= cfg.stop.convergence_threshold_m) lastAbove = t;
  if (video && k % videoEvery == 0) {
    snapshot();
    video->add(snap);
  }

  // 6. Collision of the arm (or the array's body) with the board (the simulated contact dynamics
  //    are off by default: touching the target is a fault of the run, not part of the task).
  plant->fillSnapshot(collisionSnap);
  if (const int hit = vpSimBoard::firstCapsuleTouching(collisionSnap, setup.tMf(), scene.targetWidth(), scene.targetHeight()); hit >= 0) {
    stop(vpRunStatus::Collision,
         "capsule of link " + std::to_string(collisionSnap.capsules[hit].link) + " touches the target board" + at(t));
    return false;
  }
  // 7. Divergence rule, then the convergence rule when the run may end early.
  if (res.finalErrorTrue > cfg.stop.divergence_factor * std::max(res.initialErrorTrue, 1e-3)) {
    stop(vpRunStatus::Diverged, "noise-free |e| = " + std::to_string(res.finalErrorTrue) + " m > " +
                                    std::to_string(cfg.stop.divergence_factor) + " |e(0)|" + at(t));
    return false;
  }
  if (cfg.stop.end_on_convergence && heldBelow(t)) return false;
  if (k == nControl - 1) return false;  // the last row is logged; no command after it

  // 8. The velocity of F_E in F_E (or the joint velocities), held by the plant for one control period.
  if (const std::optional<vpCaseStop> fault = jointSpace ? plant->runJoints(qdot, physicsPerControl, true)
                                                         : plant->run(&v, physicsPerControl, true)) {
    stop(fault->status, fault->message);
    return false;
  }
  return true;
}

// The law of step 3 on the estimated model and the measured readings: the twist v (eq. 12 or 20), or
// in joint space q_dot = -lambda J^-1 e (+ the secondary task projected in the null space of J) and
// the twist it gives, v = eJe q_dot. False when the run stops here.
bool vpClosedLoop::Impl::law(double t)
{
  try {
    if (!jointSpace) {
      task.computeControlLaw(delta, nHat, v);
      return true;
    }
    plant->get_eJe(eJe);
    plant->getJoints(q);
    task.set_eJe(eJe);
    task.computeJointControlLaw(delta, nHat, qdot);
    if (cfg.control.secondary_task == vpCaseSecondaryTask::joint_limits) {
      task.computeJointLimitAvoidance(q, qdot, qMin, qMax, qdot2);
      qdot += qdot2;
    }
    for (unsigned int r = 0; r < 6; ++r) {
      double s = 0.0;
      for (unsigned int j = 0; j < 7; ++j) s += eJe[r][j] * qdot[j];
      v[r] = s;
    }
    return true;
  } catch (const vpProximityException &ex) {
    // l ~ 0 (eq. 21): singular; a sensor axis parallel to / facing away from the estimated plane:
    // the target is lost for the model; anything else is a non-finite or invalid quantity.
    const int code = ex.getCode();
    const vpRunStatus st = code == vpProximityException::degenerateGeometry ? vpRunStatus::Singular
                           : code == vpProximityException::sensorNotFacing  ? vpRunStatus::TargetLost
                                                                            : vpRunStatus::NonFinite;
    stop(st, "control law at t = " + timeText(t) + " s: " + ex.getStringMessage());
    return false;
  }
}

vpRunResult vpClosedLoop::finish()
{
  Impl &I = *m;
  // Safe stop: zero velocity, let the arm come to rest.
  I.plant->run(nullptr, I.physicsPerControl, false);
  vpRunResult &res = I.res;
  if (!I.stopped) {
    const bool held = res.steps > 0 && I.heldBelow(res.tEnd);
    res.status = held ? vpRunStatus::Converged : vpRunStatus::NotConverged;
    res.message = held ? "noise-free task error below threshold for the last hold time" : "duration elapsed";
  }
  // A time to converge only for a converged run (one meaning per number: empty otherwise).
  if (res.status == vpRunStatus::Converged && res.steps > 0 && I.lastAbove < res.tEnd)
    res.timeToConverge = I.lastAbove + I.cfg.control.period_s;
  if (res.steps == 0) res.minCriterion = res.minLambdaMin = res.minMinReEig = 0.0;
  if (!I.spec.snapshotPrefix.empty()) {
    I.plant->sensors().output(I.plant->time());
    I.snapshot();
    if (!I.renderer.writePng(I.snap, I.spec.snapshotPrefix + "-final.png"))
      throw vpWriteError(I.renderer.lastError());
  }
  I.log.close();
  if (I.video && !I.video->finish()) throw vpWriteError(I.video->lastError());  // whole, or not at all
  return res;
}
