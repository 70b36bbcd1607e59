// SPDX-License-Identifier: GPL-2.0-or-later
// vpprox_bench, part 2: the pieces of a 1 kHz step of the simulated Panda (the physics, the
// simulator's wrapper, the ray casts, the law and criterion, the CSV writer, the collision check),
// each timed alone against a bare Bullet step of the same arm (vpBenchBareBullet); the closed loop
// itself is timed only as the library runs it: vpClosedLoop (src/casestudy), stepped one control
// period per iteration (BM_ClosedLoopStep), a whole run without its set-up (BM_ClosedLoop10s), and
// runCase against the bare world replaying the run's own motion (BM_RunnerVsReplay).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <map>
#include <vector>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include <Eigen/Geometry>

#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpRxyzVector.h>
#include <visp3/core/vpTranslationVector.h>

#include <visp_proximity/vpProximityStability.h>
#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpServoProximity.h>
#include <visp_proximity/sim/vpPandaModel.h>
#include <visp_proximity/sim/vpRobotPandaSim.h>
#include <visp_proximity/sim/vpSimProximitySensors.h>

#include <casestudy/vpCsvLog.h>
#ifdef VPPROX_BENCH_RUNCASE
#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCaseRunner.h>
#include <casestudy/vpCaseScene.h>
#include <casestudy/vpClosedLoop.h>
#endif

#include "vpBenchBareBullet.h"
#include "vpBenchCaseConfig.h"
#include "vpBenchControl.h"


namespace
{
using vpprox_bench::paperConfig;
using vpprox_bench::setupConfig;
using vpprox_bench::benchSpec;
constexpr int kFlipEvery = 400;         // steps between reversals of the test motions (stays in the workspace)

const vpPandaModel &model()
{
  static const vpPandaModel m = vpPandaModel::load(std::string(VPPROX_DATA_DIR) + "/panda.yaml");
  return m;
}

vpColVector q0()
{
  // config/paper.yaml robot.q0_rad
  const double q[7] = {0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.785};
  vpColVector v(7);
  for (unsigned i = 0; i < 7; ++i) v[i] = q[i];
  return v;
}

// Joint velocities of the test motions (rad/s): slow, all joints moving, reversed every kFlipEvery steps.
const double kQdot[7] = {0.10, -0.08, 0.06, 0.10, -0.12, 0.10, 0.15};

/*! The case-study set-up without the configuration loader: the mount of config/paper.yaml
    (flMe = t(0, 0, 0.05) Rxyz(-90, 0, 0) deg), the robot at q0, a 0.8 m x 0.8 m board 0.22 m in
    front of the array (along -y of F_E, where the sensors look), tilted by 8 deg about x of F_E,
    so that the loop has something to correct. */
struct Scene {
  explicit Scene(bool redundant, int solverIterations = vpRobotPandaSimParams().solverIterations,
                 bool contact = vpRobotPandaSimParams().robotTargetContact)  // the simulator's default (off)
    : array(redundant ? vpProximityArray::paperRedundant() : vpProximityArray::paperMinimal()),
      robot(model(), paramsWith(solverIterations, contact)), sensors(array), task(vpprox_bench::makeOurTask(array))
  {
    robot.set_flMe(vpHomogeneousMatrix(vpTranslationVector(0.0, 0.0, 0.05),
                                       vpRotationMatrix(vpRxyzVector(vpMath::rad(-90.0), 0.0, 0.0))));
    robot.setSamplingTime(0.0);  // stepped by hand: one physics step per robot.step()
    robot.setPosition(q0());
    robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
    vpRotationMatrix eRt;  // columns x_t = x_E, y_t = -z_E, z_t = y_E (the board faces the array)
    eRt[0][0] = 1.0; eRt[0][1] = 0.0;  eRt[0][2] = 0.0;
    eRt[1][0] = 0.0; eRt[1][1] = 0.0;  eRt[1][2] = 1.0;
    eRt[2][0] = 0.0; eRt[2][1] = -1.0; eRt[2][2] = 0.0;
    const vpRotationMatrix tilt(vpRxyzVector(vpMath::rad(8.0), 0.0, 0.0));
    const vpHomogeneousMatrix eMt(vpTranslationVector(0.0, -0.22, 0.0), tilt * eRt);
    const vpHomogeneousMatrix fMt = robot.get_fMe() * eMt;
    robot.setTarget(fMt, 0.8, 0.8);
    fPlane = robot.getTargetPlane();
    // The bench board is close enough to the hand that a capsule touches it (the runner would stop
    // the run there). The collision check is timed against the same board pushed 1 m back along
    // its normal, so that it scans every capsule and finds none: the runner's usual case.
    tMfCheck = vpHomogeneousMatrix(vpTranslationVector(0.0, 0.0, 1.0), vpRotationMatrix()) * fMt.inverse();
    if (!sensors.read(robot) || !sensors.read(robot)->allHit())
      throw std::runtime_error("bench scene: a sensor does not see the target");
    deltaStar = array.desiredReadings(vpprox_bench::kDesiredDistance);
  }
  static vpRobotPandaSimParams paramsWith(int iterations, bool contact)
  {
    vpRobotPandaSimParams p;
    p.solverIterations = iterations;
    p.robotTargetContact = contact;
    return p;
  }

  vpProximityArray array;
  vpRobotPandaSim robot;
  vpSimProximitySensors sensors;
  vpServoProximity task;
  vpColVector deltaStar;
  vpHomogeneousMatrix tMfCheck;  // F_f in the frame of the board used by the collision check
  vpPlane fPlane;                 // the board's plane in F_0
};

// ---- pieces of a control step (library calls on the bench scene), each timed alone below ----
struct ControlScratch {
  vpColVector delta, deltaTrue, nT{vpColVector(3)}, v{vpColVector(6, 0.0)};
  vpProximityStabilityWorkspace stab;
  vpProximity::Vec3 eTrue;
  vpSceneSnapshot snap;
  vpHomogeneousMatrix fMe;  // of the control period (targetNormal)
  explicit ControlScratch(unsigned n) : delta(n), deltaTrue(n) {}
};

bool readSensors(Scene &s, ControlScratch &c)
{
  const std::optional<vpSimProximityScan> &scan = s.sensors.read(s.robot);
  if (!scan || !scan->allHit()) return false;
  for (unsigned i = 0; i < s.array.size(); ++i) {
    c.delta[i] = *scan->readings[i].measured;
    c.deltaTrue[i] = *scan->readings[i].trueDistance;
  }
  return true;
}
// As the runner: the board's fixed plane n_0 . x + D_0 = 0 in F_0, its normal in F_E is fRe^T n_0.
void targetNormal(Scene &s, ControlScratch &c)
{
  s.robot.get_fMe(c.fMe);
  for (unsigned r = 0; r < 3; ++r)
    c.nT[r] = c.fMe[0][r] * s.fPlane.getA() + c.fMe[1][r] * s.fPlane.getB() + c.fMe[2][r] * s.fPlane.getC();
}
void control(Scene &s, ControlScratch &c) { s.task.computeControlLaw(c.delta, c.nT, c.v); }  // case I: n^ = n
void stabilityCriterion(Scene &s, ControlScratch &c)
{
  if (vpProximityStability::evaluate(s.array, c.deltaTrue, c.nT, s.task, c.stab) != vpProximityStability::OK)
    throw std::runtime_error("bench: degenerate true model");
  s.array.error(c.deltaTrue, s.deltaStar, c.eTrue);
}
#ifdef VPPROX_BENCH_RUNCASE
// Step 6 of the runner: the arm's capsules against the board (geometric, vpSimBoard::firstCapsuleTouching).
int collisionCheck(Scene &s, ControlScratch &c)
{
  s.robot.fillSnapshot(c.snap);
  return vpSimBoard::firstCapsuleTouching(c.snap, s.tMfCheck, 0.8, 0.8);
}
#endif
// ---------------------------------------------------------------- physics
void bareStep(benchmark::State &state, bool limits, vpBareSolver solver = vpBareSolver::PGS)
{
  vpBenchBareBullet bare(model(), static_cast<int>(state.range(0)), limits, solver);
  const vpColVector q = q0();
  bare.setPosition(q.data);
  double qd[7];
  long n = 0;
  for (auto _ : state) {
    if (n++ % kFlipEvery == 0) {
      const double sgn = ((n / kFlipEvery) % 2) ? -1.0 : 1.0;
      for (int i = 0; i < 7; ++i) qd[i] = sgn * kQdot[i];
      bare.setVelocityTargets(qd);
    }
    bare.step();
  }
  double qq[7], qv[7];
  bare.getJoints(qq, qv);
  benchmark::DoNotOptimize(qq[0]);
}
void BM_BareBulletStep(benchmark::State &s) { bareStep(s, true); }
void BM_BareBulletStep_NoLimitConstraints(benchmark::State &s) { bareStep(s, false); }
BENCHMARK(BM_BareBulletStep)->Arg(10)->Arg(30)->Arg(50)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BareBulletStep_NoLimitConstraints)->Arg(10)->Arg(30)->Arg(50)->Unit(benchmark::kMicrosecond);
// The simulator's default solver: Bullet's direct MLCP (Dantzig) solver. The argument is only the
// iteration count of its PGS fallback (50, as vpRobotPandaSimParams). Accuracy: vpproxBenchSimCheck().
// The PGS rows above (10/30/50 iterations) are kept for the history (the former default was PGS 50).
void BM_BareBulletStep_MLCP(benchmark::State &s) { bareStep(s, true, vpBareSolver::MLCP_Dantzig); }
BENCHMARK(BM_BareBulletStep_MLCP)->Arg(50)->Unit(benchmark::kMicrosecond);

// robot.step() with a joint-velocity command: Bullet + the simulator's wrapper + the target board
// in the broadphase. Arm-board contact is off here (the motion of this benchmark is not the loop's,
// so contact pairs would differ); its cost is measured in the closed loop (contact:1 vs contact:0).
// Default solver settings (MLCP, PGS fallback 50): the arguments /10 /30 /50 of older versions only
// set the fallback's iteration count and are gone.
void BM_SimStep_JointCommand(benchmark::State &state)
{
  Scene s(false, vpRobotPandaSimParams().solverIterations, false);
  vpColVector qd(7);
  long n = 0;
  for (auto _ : state) {
    if (n++ % kFlipEvery == 0) {
      const double sgn = ((n / kFlipEvery) % 2) ? -1.0 : 1.0;
      for (unsigned i = 0; i < 7; ++i) qd[i] = sgn * kQdot[i];
      s.robot.setVelocity(vpRobot::JOINT_STATE, qd);
    }
    s.robot.step();
  }
}
BENCHMARK(BM_SimStep_JointCommand)->Unit(benchmark::kMicrosecond);

// robot.step() with a twist of F_E: adds the simulator's Cartesian-to-joint conversion at every
// physics step (FK, Jacobian, a 6x6 Cholesky test that sigma_min is clear of the damping
// threshold, LDLT solve; the 6x6 eigen-solve only near a singularity, not reached here).
// Cartesian minus joint command = the conversion as the simulator does it (no copy of its code).
void BM_SimStep_CartesianCommand(benchmark::State &state)
{
  Scene s(false, vpRobotPandaSimParams().solverIterations, false);
  vpColVector v(6, 0.0);
  long n = 0;
  for (auto _ : state) {
    if (n++ % kFlipEvery == 0) {
      const double sgn = ((n / kFlipEvery) % 2) ? -1.0 : 1.0;
      v[0] = 0.02 * sgn;
      v[1] = -0.02 * sgn;
      v[5] = 0.05 * sgn;
      s.robot.setVelocity(vpRobot::END_EFFECTOR_FRAME, v);
    }
    s.robot.step();
  }
}
BENCHMARK(BM_SimStep_CartesianCommand)->Unit(benchmark::kMicrosecond);


// ---------------------------------------------------------------- 100 Hz pieces (per call)
// The ray casts of one sample (one per sensor, against the board): sampleNow, noise-free, a new
// scan. (The runner samples through the sensors' queue, which adds a noise draw per sensor.)
void BM_SimSensorsSampleNow(benchmark::State &state)
{
  Scene s(state.range(0) != 0);
  for (auto _ : state) {
    vpSimProximityScan scan = s.sensors.sampleNow(s.robot);
    benchmark::DoNotOptimize(scan.readings.data());
  }
}
BENCHMARK(BM_SimSensorsSampleNow)->ArgName("redundant")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);


void BM_SimControlAndStability(benchmark::State &state)
{
  Scene s(state.range(0) != 0);
  ControlScratch c(s.array.size());
  readSensors(s, c);
  targetNormal(s, c);
  for (auto _ : state) {
    control(s, c);
    stabilityCriterion(s, c);
    benchmark::DoNotOptimize(c.stab.analysis.criterion);
  }
}
BENCHMARK(BM_SimControlAndStability)->ArgName("redundant")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

#ifdef VPPROX_BENCH_RUNCASE
// The runner's per-control-step collision check: robot.fillSnapshot + vpSimBoard::firstCapsuleTouching.
void BM_SimCollisionCheck(benchmark::State &state)
{
  Scene s(false);
  ControlScratch c(s.array.size());
  if (collisionCheck(s, c) >= 0) {
    state.SkipWithError("collision check: a capsule touches the pushed-back board");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(collisionCheck(s, c));
}
BENCHMARK(BM_SimCollisionCheck)->Unit(benchmark::kMicrosecond);
#endif

#ifdef VPPROX_BENCH_RUNCASE
// ---------------------------------------------------------------- the closed loop (vpClosedLoop)
/*! config/paper.yaml with the longest run it allows (3600 s) and no early end: a loop stepped
    by the benchmark runs as long as the benchmark wants it to. */
const vpCaseConfig &longConfig()
{
  static const vpCaseConfig cfg = [] {
    vpCaseConfig c = paperConfig();
    c.control.duration_s = 3600.0;
    c.stop.end_on_convergence = false;
    return c;
  }();
  return cfg;
}
vpRunSpec loopSpec(int caseId, bool redundant, bool csv)
{
  vpRunSpec spec = benchSpec(caseId);
  if (redundant) spec.array = "redundant";
  if (!csv) spec.csvPath.clear();
  return spec;
}

// The CSV writer alone, on a row of the real loop: the first row of a short vpClosedLoop run,
// read back from its file (names and values as the loop wrote them), then appended again and
// again to a log of the same columns open on /dev/null (to_chars of every value, one write).
void BM_SimLogRow(benchmark::State &state)
{
  const std::string path = "/tmp/vpprox_bench_row_" + std::to_string(::getpid()) + ".csv";
  {
    vpRunSpec spec = benchSpec(1);
    spec.csvPath = path;
    vpClosedLoop loop(setupConfig(), spec);
    while (loop.step()) {
    }
    loop.finish();
  }
  std::vector<std::string> columns;
  std::vector<double> row;
  {
    std::ifstream in(path);
    std::string header, first, cell;
    std::getline(in, header);
    std::getline(in, first);
    std::istringstream h(header), r(first);
    while (std::getline(h, cell, ',')) columns.push_back(cell);
    while (std::getline(r, cell, ',')) row.push_back(std::strtod(cell.c_str(), nullptr));
  }
  std::remove(path.c_str());
  if (columns.empty() || row.size() != columns.size()) {
    state.SkipWithError("the loop's CSV has no first row of the header's width");
    return;
  }
  vpCsvLog log;
  log.open("/dev/null", columns);
  for (auto _ : state) {
    log.add(row.data(), static_cast<int>(row.size()));
    log.endRow();
  }
  state.counters["columns"] = static_cast<double>(columns.size());
}
BENCHMARK(BM_SimLogRow)->Unit(benchmark::kMicrosecond);

/*! One control period of the real loop (vpClosedLoop::step: sensors, normal estimate, law,
    criterion, CSV row unless csv:0, collision check, stop rules, then 10 physics steps with the
    Cartesian-to-joint conversion at each), on config/paper.yaml case 1 run for up to 3600 s (the
    arm converges within the first seconds and then holds the pose). The time per physics step is
    the time per iteration / 10. Set-up (a new loop when a run ends) is not timed. */
void BM_ClosedLoopStep(benchmark::State &state)
{
  const vpRunSpec spec = loopSpec(1, state.range(0) != 0, state.range(1) != 0);
  auto loop = std::make_unique<vpClosedLoop>(longConfig(), spec);
  for (auto _ : state)
    if (!loop->step()) {
      state.PauseTiming();
      const vpRunResult r = loop->finish();
      if (r.status != vpRunStatus::NotConverged && r.status != vpRunStatus::Converged) {
        state.SkipWithError(("the loop stopped: " + r.message).c_str());
        break;
      }
      loop = std::make_unique<vpClosedLoop>(longConfig(), spec);
      state.ResumeTiming();
    }
  state.SetItemsProcessed(state.iterations() * std::lround(longConfig().control.period_s / longConfig().robot.physics_dt_s));
}
BENCHMARK(BM_ClosedLoopStep)->ArgNames({"redundant", "csv"})->Args({0, 1})->Args({1, 1})->Args({0, 0})->Unit(benchmark::kMicrosecond);

/*! A whole run of config/paper.yaml case 1 (10 s: 1001 control steps, 10010 physics steps with the
    safe stop) in vpClosedLoop, without its set-up (the loop's construction is not timed): the
    real-time factor of the loop, counter simulated_s. BM_RunCase minus this is the set-up. */
void BM_ClosedLoop10s(benchmark::State &state)
{
  const vpRunSpec spec = loopSpec(1, state.range(0) != 0, true);
  double simulated = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    auto loop = std::make_unique<vpClosedLoop>(paperConfig(), spec);
    state.ResumeTiming();
    while (loop->step()) {
    }
    const vpRunResult r = loop->finish();
    state.PauseTiming();
    simulated = r.tEnd;
    loop.reset();
    state.ResumeTiming();
  }
  state.counters["simulated_s"] = simulated;
}
BENCHMARK(BM_ClosedLoop10s)->ArgName("redundant")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

// The real runner on the paper's configuration (config/paper.yaml, its scene: board at 0.85 m,
// tilted 30 deg), CSV to /dev/null. Arg: case id; minimal array, classical law.
// Counter simulated_s: simulated time of the run, for the real-time factor.
// Physics steps of a run of \p cfg, counted through vpRunSpec::onPhysicsStep.
int physicsStepsOf(const vpCaseConfig &cfg, int caseId)
{
  vpRunSpec spec = benchSpec(caseId);
  int steps = 0;
  spec.onPhysicsStep = [&steps](const vpRobotPandaSim &) { ++steps; };
  runCase(cfg, spec);
  return steps;
}

void BM_RunCase(benchmark::State &state)
{
  const vpRunSpec spec = benchSpec(static_cast<int>(state.range(0)));
  double simulated = 0.0;
  for (auto _ : state) {
    const vpRunResult r = runCase(paperConfig(), spec);
    simulated = r.tEnd;
    benchmark::DoNotOptimize(r.finalErrorTrue);
  }
  state.counters["simulated_s"] = simulated;
}
BENCHMARK(BM_RunCase)->ArgName("case")->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond)->Iterations(2);

// The set-up of one run (scene, initial-pose IK, Bullet world, sensors, first scan, CSV header)
// with the shortest loop the configuration allows: two control rows, one control period and the
// safe stop (counter physics_steps). BM_RunCase minus this is its loop alone.
void BM_RunCaseSetup(benchmark::State &state)
{
  const vpRunSpec spec = benchSpec(1);
  const int steps = physicsStepsOf(setupConfig(), 1);
  for (auto _ : state) {
    const vpRunResult r = runCase(setupConfig(), spec);
    benchmark::DoNotOptimize(r.finalErrorTrue);
  }
  state.counters["physics_steps"] = steps;
}
BENCHMARK(BM_RunCaseSetup)->Unit(benchmark::kMillisecond);

// ---- the same physics without the runner: the bare world replays the run's motor targets ----
/*! The motion of one BM_RunCase run (config/paper.yaml, benchSpec): the joint
    positions at the start, the motor velocity targets sent at every physics step, and the joint
    positions after it (recorded through vpRunSpec::onPhysicsStep). */
struct vpRecordedRun {
  std::vector<double> q0;                       // 7
  std::vector<std::array<double, 7>> targets, q;  // per physics step
};
const vpRecordedRun &recordedRun(int caseId)
{
  static std::map<int, vpRecordedRun> runs;
  auto it = runs.find(caseId);
  if (it != runs.end()) return it->second;
  vpRecordedRun rec;
  const vpColVector q0 = vpCaseScene(paperConfig()).initialJoints();
  rec.q0.assign(q0.data, q0.data + 7);
  vpRunSpec spec = benchSpec(caseId);
  spec.onPhysicsStep = [&rec](const vpRobotPandaSim &robot) {
    const vpColVector u = robot.getJointVelocityCommand();
    vpColVector q(7);
    robot.getPosition(vpRobot::JOINT_STATE, q);
    std::array<double, 7> a{}, b{};
    for (unsigned i = 0; i < 7; ++i) {
      a[i] = u[i];
      b[i] = q[i];
    }
    rec.targets.push_back(a);
    rec.q.push_back(b);
  };
  runCase(paperConfig(), spec);
  return runs.emplace(caseId, std::move(rec)).first->second;
}
std::unique_ptr<vpBenchBareBullet> makeReplayWorld(const vpRecordedRun &rec)
{
  const vpRobotPandaSimParams p;  // the runner's solver settings are the defaults (config/paper.yaml)
  auto bare = std::make_unique<vpBenchBareBullet>(model(), p.solverIterations, true, vpBareSolver::MLCP_Dantzig);
  bare->setPosition(rec.q0.data());
  return bare;
}
/*! Largest |q_bare - q_run| over the replay of \p rec (rad): 0 when the bare world is the runner's physics. */
double replayDeviation(const vpRecordedRun &rec)
{
  const std::unique_ptr<vpBenchBareBullet> bare = makeReplayWorld(rec);
  double dq = 0.0, q[7], v[7];
  for (std::size_t k = 0; k < rec.targets.size(); ++k) {
    bare->setVelocityTargets(rec.targets[k].data());
    bare->step();
    bare->getJoints(q, v);
    for (int i = 0; i < 7; ++i) dq = std::max(dq, std::fabs(q[i] - rec.q[k][static_cast<std::size_t>(i)]));
  }
  return dq;
}
// Arg: case id. One iteration = one physics step of the recorded run (restarted from q0 at its end).
void BM_BareBulletReplay(benchmark::State &state)
{
  const vpRecordedRun &rec = recordedRun(static_cast<int>(state.range(0)));
  const std::unique_ptr<vpBenchBareBullet> bare = makeReplayWorld(rec);
  std::size_t k = 0;
  for (auto _ : state) {
    if (k == rec.targets.size()) {
      state.PauseTiming();
      bare->setPosition(rec.q0.data());
      k = 0;
      state.ResumeTiming();
    }
    bare->setVelocityTargets(rec.targets[k++].data());
    bare->step();
  }
  state.counters["physics_steps"] = static_cast<double>(rec.targets.size());
}
BENCHMARK(BM_BareBulletReplay)->ArgName("case")->Arg(1)->Unit(benchmark::kMicrosecond);

/*! The headline ratio, robust to this VM changing speed between benchmarks: each iteration times,
    back to back, a BM_RunCase run, a BM_RunCaseSetup run and a replay of the run in the bare world
    (steady clock, one thread), and the per-iteration overheads go to counters as medians:
      loop step = (T_run - T_setup) / (N - N_setup), replay step = T_replay / N,
      overhead_pct = 100 (loop step / replay step - 1); overhead_with_setup_pct uses T_run / N. */
void BM_RunnerVsReplay(benchmark::State &state)
{
  using Clock = std::chrono::steady_clock;
  const vpRecordedRun &rec = recordedRun(1);
  const vpRunSpec spec = benchSpec(1);
  const double n = static_cast<double>(rec.targets.size()), nSetup = physicsStepsOf(setupConfig(), 1);
  const std::unique_ptr<vpBenchBareBullet> bare = makeReplayWorld(rec);
  std::vector<double> loop, replayStep, overhead, overheadAll;
  for (auto _ : state) {
    const Clock::time_point t0 = Clock::now();
    benchmark::DoNotOptimize(runCase(paperConfig(), spec).finalErrorTrue);
    const Clock::time_point t1 = Clock::now();
    benchmark::DoNotOptimize(runCase(setupConfig(), spec).finalErrorTrue);
    const Clock::time_point t2 = Clock::now();
    bare->setPosition(rec.q0.data());
    for (const std::array<double, 7> &u : rec.targets) {
      bare->setVelocityTargets(u.data());
      bare->step();
    }
    const Clock::time_point t3 = Clock::now();
    const double tRun = std::chrono::duration<double>(t1 - t0).count(),
                 tSetup = std::chrono::duration<double>(t2 - t1).count(),
                 tReplay = std::chrono::duration<double>(t3 - t2).count();
    const double l = (tRun - tSetup) / (n - nSetup), r = tReplay / n;
    loop.push_back(l * 1e6);
    replayStep.push_back(r * 1e6);
    overhead.push_back(100.0 * (l / r - 1.0));
    overheadAll.push_back(100.0 * (tRun / n / r - 1.0));
  }
  auto median = [](std::vector<double> x) {
    std::sort(x.begin(), x.end());
    const std::size_t k = x.size();
    return k == 0 ? 0.0 : (k % 2 ? x[k / 2] : 0.5 * (x[k / 2 - 1] + x[k / 2]));
  };
  state.counters["loop_step_us"] = median(loop);
  state.counters["replay_step_us"] = median(replayStep);
  state.counters["overhead_pct"] = median(overhead);
  state.counters["overhead_with_setup_pct"] = median(overheadAll);
}
BENCHMARK(BM_RunnerVsReplay)->Unit(benchmark::kMillisecond)->Iterations(8);
#endif
}  // namespace

/*! Precondition of the bare-Bullet ratio: the bare world is the same dynamical system as the
    simulator's arm. Both track the same joint velocities for 300 steps from q0 (no target); the
    joint positions must agree to 1e-9 rad, and the tracking error must be the simulator's (a world
    in which Bullet skips the motors would fail here: see vpBenchBareBullet.cpp). */
bool vpproxBenchSimCheck()
{
  bool ok = true;
  for (int it : {10, 30, 50, 0}) {  // 0: the direct MLCP solver (the simulator's default; PGS fallback 50)
    const bool mlcp = it == 0;
    vpBenchBareBullet bare(model(), mlcp ? 50 : it, true, mlcp ? vpBareSolver::MLCP_Dantzig : vpBareSolver::PGS);
    const vpColVector q = q0();
    bare.setPosition(q.data);
    bare.setVelocityTargets(kQdot);
    vpRobotPandaSimParams p;
    p.solver = mlcp ? vpSimSolver::MLCP_Dantzig : vpSimSolver::PGS;
    p.solverIterations = mlcp ? 50 : it;
    vpRobotPandaSim robot(model(), p);
    robot.setSamplingTime(0.0);  // stepped by hand
    robot.setPosition(q);
    robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
    vpColVector qd(7), qr(7), vr(7);
    for (unsigned i = 0; i < 7; ++i) qd[i] = kQdot[i];
    robot.setVelocity(vpRobot::JOINT_STATE, qd);
    double dq = 0.0, errBare = 0.0, errRobot = 0.0, qb[7], vb[7];
    for (int k = 0; k < 300; ++k) {
      bare.step();
      robot.step();
      bare.getJoints(qb, vb);
      robot.getPosition(vpRobot::JOINT_STATE, qr);
      robot.getVelocity(vpRobot::JOINT_STATE, vr);
      for (unsigned i = 0; i < 7; ++i) {
        dq = std::max(dq, std::fabs(qb[i] - qr[i]));
        if (k >= 100) {
          errBare = std::max(errBare, std::fabs(vb[i] - kQdot[i]));
          errRobot = std::max(errRobot, std::fabs(vr[i] - kQdot[i]));
        }
      }
    }
    const bool good = dq <= 1e-9 && std::isfinite(errBare);
    std::printf("check bare Bullet vs vpRobotPandaSim, %d solver iterations (0: MLCP): max |q_bare - q_sim| = %.3g rad over 300 "
                "steps, velocity tracking error (steps 100-300) bare %.3g, sim %.3g rad/s %s\n",
                it, dq, errBare, errRobot, good ? "OK" : "MISMATCH");
    ok = ok && good;
  }
#ifdef VPPROX_BENCH_RUNCASE
  {  // the replay baseline of BM_RunCase: the bare world reproduces the run's joint positions
    const vpRecordedRun &rec = recordedRun(1);
    const double dq = replayDeviation(rec);
    const bool good = dq <= 1e-9 && rec.targets.size() > 1000;
    std::printf("check bare Bullet replay of runCase case 1 (%zu physics steps): max |q_bare - q_run| = %.3g rad %s\n",
                rec.targets.size(), dq, good ? "OK" : "MISMATCH");
    ok = ok && good;
  }
#endif
  {  // informational: accuracy of the direct MLCP solver (not a precondition of any ratio)
    vpBenchBareBullet bare(model(), 10, true, vpBareSolver::MLCP_Dantzig);
    const vpColVector q = q0();
    bare.setPosition(q.data);
    bare.setVelocityTargets(kQdot);
    double err = 0.0, qb[7], vb[7];
    for (int k = 0; k < 300; ++k) {
      bare.step();
      bare.getJoints(qb, vb);
      if (k >= 100)
        for (int i = 0; i < 7; ++i) err = std::max(err, std::fabs(vb[i] - kQdot[i]));
    }
    std::printf("info  bare Bullet with the MLCP (Dantzig) solver: velocity tracking error (steps 100-300) %.3g rad/s\n",
                err);
  }
  return ok;
}
