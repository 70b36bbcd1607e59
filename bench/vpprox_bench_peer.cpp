// SPDX-License-Identifier: GPL-2.0-or-later
// vpprox_bench_peer (issue 20): the project's Bullet simulation against the peer a user would pick
// instead, MuJoCo, on the same work, side by side in one run (scripts/bench.sh interleaves the
// repetitions at random and prints the ratios):
//   - one 1 kHz step of the arm alone (joint velocity targets): the bare Bullet world and the
//     simulator (vpRobotPandaSim) against MuJoCo's model without board or sensors;
//   - one step with the sensors read: vpRobotPandaSim's step and its ray casts against the board
//     against MuJoCo's step of the model with the board and the rangefinders;
//   - one full closed-loop run of case I (config/paper.yaml, minimal array, classical law): the
//     real loop (vpClosedLoop) on the Bullet plant against the same loop on the MuJoCo plant
//     (vpBenchMujocoPlant). Counter simulated_s.
// The equality of the two systems is checked by test_bench_mujoco (ctest), not here.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpRxyzVector.h>
#include <visp3/core/vpTranslationVector.h>

#include <visp_proximity/sim/vpPandaModel.h>
#include <visp_proximity/sim/vpRobotPandaSim.h>
#include <visp_proximity/sim/vpSimProximitySensors.h>

#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCaseRunner.h>
#include <casestudy/vpCaseScene.h>
#include <casestudy/vpClosedLoop.h>

#include "vpBenchBareBullet.h"
#include "vpBenchCaseConfig.h"
#include "vpBenchMujoco.h"
#include "vpBenchMujocoPlant.h"
#include "vpBenchReporter.h"

namespace
{
using vpprox_bench::paperConfig;
using vpprox_bench::setupConfig;
using vpprox_bench::benchSpec;
constexpr int kFlipEvery = 400;  // steps between reversals of the test motion (as vpprox_bench)
const double kQdot[7] = {0.10, -0.08, 0.06, 0.10, -0.12, 0.10, 0.15};

// The scene of case I: model, mount, board, initial joints (inverse kinematics), sensors.
const vpCaseScene &scene()
{
  static const vpCaseScene s(paperConfig());
  return s;
}
const vpProximityArray &minimalArray()
{
  static const vpProximityArray a = vpCaseScene::makeArray(paperConfig(), "minimal");
  return a;
}
// The joint targets of step n of the test motion (reversed every kFlipEvery steps).
bool nextTargets(long n, double *qd)
{
  if (n % kFlipEvery != 0) return false;
  const double sgn = ((n / kFlipEvery) % 2) ? -1.0 : 1.0;
  for (int i = 0; i < 7; ++i) qd[i] = sgn * kQdot[i];
  return true;
}

// ---------------------------------------------------------------- one step of the arm alone
void BM_ArmStep_BulletBare(benchmark::State &state)
{
  const vpRobotPandaSimParams p;  // the simulator's solver: direct MLCP (Dantzig), PGS fallback 50
  vpBenchBareBullet bare(scene().model(), p.solverIterations, true, vpBareSolver::MLCP_Dantzig);
  bare.setPosition(scene().initialJoints().data);
  double qd[7];
  long n = 0;
  for (auto _ : state) {
    if (nextTargets(n++, qd)) bare.setVelocityTargets(qd);
    bare.step();
  }
}
BENCHMARK(BM_ArmStep_BulletBare)->Unit(benchmark::kMicrosecond);

void BM_ArmStep_BulletSim(benchmark::State &state)
{
  vpRobotPandaSim robot(scene().model(), scene().robotParams());
  robot.setSamplingTime(0.0);  // stepped by hand
  robot.set_flMe(scene().flMe());
  robot.setPosition(scene().initialJoints());
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  vpColVector qd(7);
  long n = 0;
  for (auto _ : state) {
    if (nextTargets(n++, qd.data)) robot.setVelocity(vpRobot::JOINT_STATE, qd);
    robot.step();
  }
}
BENCHMARK(BM_ArmStep_BulletSim)->Unit(benchmark::kMicrosecond);

void BM_ArmStep_MuJoCo(benchmark::State &state)
{
  vpBenchMujoco mj(scene().model(), vpBenchMujocoSettings::userDefaults(scene().model()), scene().flMe());
  mj.setPosition(scene().initialJoints().data);
  double qd[7];
  long n = 0;
  for (auto _ : state) {
    if (nextTargets(n++, qd)) mj.setVelocityTargets(qd);
    mj.step();
  }
}
BENCHMARK(BM_ArmStep_MuJoCo)->Unit(benchmark::kMicrosecond);

// ---------------------------------------------------------------- one step with the sensors read
void BM_SensorStep_BulletSim(benchmark::State &state)
{
  vpRobotPandaSim robot(scene().model(), scene().robotParams());
  robot.setSamplingTime(0.0);  // stepped by hand
  robot.set_flMe(scene().flMe());
  robot.setTarget(scene().fMt(), scene().targetWidth(), scene().targetHeight());
  robot.setPosition(scene().initialJoints());
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  const vpSimProximitySensors sensors(minimalArray(), scene().sensorParams());
  vpColVector qd(7);
  long n = 0;
  double sum = 0.0;
  for (auto _ : state) {
    if (nextTargets(n++, qd.data)) robot.setVelocity(vpRobot::JOINT_STATE, qd);
    robot.step();
    const vpSimProximityScan scan = sensors.sampleNow(robot);
    sum += scan.readings[0].trueDistance.value_or(0.0);
  }
  benchmark::DoNotOptimize(sum);
}
BENCHMARK(BM_SensorStep_BulletSim)->Unit(benchmark::kMicrosecond);

void BM_SensorStep_MuJoCo(benchmark::State &state)
{
  const vpBenchMujocoBoard board{scene().fMt(), scene().targetWidth(), scene().targetHeight()};
  vpBenchMujoco mj(scene().model(), vpBenchMujocoSettings::userDefaults(scene().model()), scene().flMe(), &minimalArray(), &board);
  mj.setPosition(scene().initialJoints().data);
  double qd[7];
  long n = 0;
  double sum = 0.0;
  for (auto _ : state) {
    if (nextTargets(n++, qd)) mj.setVelocityTargets(qd);
    mj.step();  // the rangefinders are computed in mj_step1, at the state the step starts from
    for (unsigned i = 0; i < mj.sensorCount(); ++i) sum += mj.range(i);
  }
  benchmark::DoNotOptimize(sum);
}
BENCHMARK(BM_SensorStep_MuJoCo)->Unit(benchmark::kMicrosecond);

// ---------------------------------------------------------------- one closed-loop run of case I
/*! One whole run of case I per iteration (config \p cfg, minimal array, classical law, CSV to
    /dev/null, set-up included) in the real loop, vpClosedLoop, on the plant \p makePlant makes
    (empty: the Bullet Panda). Counter simulated_s. */
void timeRuns(benchmark::State &state, const vpCaseConfig &cfg, const vpCasePlantFactory &makePlant)
{
  const vpRunSpec spec = benchSpec(1);
  double simulated = 0.0;
  for (auto _ : state) {
    vpClosedLoop loop(cfg, spec, makePlant);
    while (loop.step()) {
    }
    const vpRunResult r = loop.finish();
    if (r.status != vpRunStatus::Converged && r.status != vpRunStatus::NotConverged) {
      state.SkipWithError(("case I stopped: " + r.message).c_str());
      break;
    }
    simulated = r.tEnd;
    benchmark::DoNotOptimize(r.finalErrorTrue);
  }
  state.counters["simulated_s"] = simulated;
}
vpCasePlantFactory mujoco() { return vpBenchMujocoPlant::factory(vpBenchMujocoSettings::userDefaults(scene().model())); }

void BM_RunCaseI_Bullet(benchmark::State &state) { timeRuns(state, paperConfig(), {}); }
BENCHMARK(BM_RunCaseI_Bullet)->Unit(benchmark::kMillisecond)->Iterations(2);
void BM_RunCaseI_MuJoCo(benchmark::State &state) { timeRuns(state, paperConfig(), mujoco()); }
BENCHMARK(BM_RunCaseI_MuJoCo)->Unit(benchmark::kMillisecond)->Iterations(2);

// The set-up of one run with the shortest loop the configuration allows (two control rows, one
// control period, the safe stop: 20 physics steps), as vpprox_bench's BM_RunCaseSetup: scene,
// inverse kinematics of the initial pose, the engine's world (Bullet's; MuJoCo's MJCF written,
// parsed and compiled), sensors, CSV header. BM_RunCaseI_* minus this is the loop alone.
void BM_RunCaseISetup_Bullet(benchmark::State &state) { timeRuns(state, setupConfig(), {}); }
BENCHMARK(BM_RunCaseISetup_Bullet)->Unit(benchmark::kMillisecond);
void BM_RunCaseISetup_MuJoCo(benchmark::State &state) { timeRuns(state, setupConfig(), mujoco()); }
BENCHMARK(BM_RunCaseISetup_MuJoCo)->Unit(benchmark::kMillisecond);
}  // namespace

// Exit status 1 when a benchmark reports an error (ctest bench_peer_smoke runs every benchmark once).
int main(int argc, char **argv)
{
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  vpBenchReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  benchmark::Shutdown();
  return rep.exitCode("vpprox_bench_peer");
}
