// SPDX-License-Identifier: GPL-2.0-or-later
// vpprox_bench: where the time of a closed-loop run goes, against real baselines (issue 7).
//
//   part 1: one control step, ours (closed-form L^+ = P L^-, eq. (19)-(21)) vs ViSP's vpServo
//           (SVD pseudo-inverse) on the same inputs, results checked equal before any timing;
//           our new law (eq. (20)) and the stability analysis (eq. (14), (16)-(18)) alone.
//
// Ratios are computed from the measurements of this same run (CPU time per iteration, so a
// shared machine's descheduling does not enter) and printed at the end.
//
// Exit status: 1 when the equality checks fail or a benchmark reports an error (ctest bench_smoke
// runs every benchmark once). Own options (removed before Google Benchmark sees the command line):
//   --check-only   run the equality checks and exit (0: equal, 1: mismatch)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <visp3/core/vpMatrix.h>

#include <visp_proximity/vpProximityStability.h>
#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpServoProximity.h>

#include "vpBenchControl.h"
#include "vpBenchReporter.h"

using namespace vpprox_bench;

namespace
{
constexpr int kInputs = 64;  // inputs cycled through (power of 2), so no timing is of one repeated input

const vpProximityArray &arrayOf(bool redundant)
{
  static const vpProximityArray minimal = vpProximityArray::paperMinimal();
  static const vpProximityArray red = vpProximityArray::paperRedundant();
  return redundant ? red : minimal;
}
const std::vector<vpControlInput> &inputsOf(bool redundant)
{
  static const std::vector<vpControlInput> minimal = makeInputs(arrayOf(false), kInputs, 7);
  static const std::vector<vpControlInput> red = makeInputs(arrayOf(true), kInputs, 7);
  return redundant ? red : minimal;
}

// ---------------------------------------------------------------- part 1: control step
void controlStepOurs(benchmark::State &state, bool redundant, vpServoProximity::vpControlLaw law)
{
  const std::vector<vpControlInput> &in = inputsOf(redundant);
  vpServoProximity task = makeOurTask(arrayOf(redundant), law);
  vpColVector v(6);
  unsigned int i = 0;
  for (auto _ : state) {
    const vpControlInput &x = in[i++ & (kInputs - 1)];
    task.computeControlLaw(x.delta, x.eN_T, v);
    benchmark::DoNotOptimize(v.data);
    benchmark::ClobberMemory();
  }
}
void BM_ControlStep_Ours_Minimal(benchmark::State &s) { controlStepOurs(s, false, vpServoProximity::CLASSICAL_PSEUDO_INVERSE); }
void BM_ControlStep_Ours_Redundant(benchmark::State &s) { controlStepOurs(s, true, vpServoProximity::CLASSICAL_PSEUDO_INVERSE); }
void BM_ControlStep_OursNew_Minimal(benchmark::State &s) { controlStepOurs(s, false, vpServoProximity::NEW_GENERALIZED_INVERSE); }
void BM_ControlStep_OursNew_Redundant(benchmark::State &s) { controlStepOurs(s, true, vpServoProximity::NEW_GENERALIZED_INVERSE); }

template <typename Task> void controlStepVisp(benchmark::State &state, bool redundant)
{
  const std::vector<vpControlInput> &in = inputsOf(redundant);
  Task task(arrayOf(redundant));
  vpColVector v(6);
  unsigned int i = 0;
  for (auto _ : state) {
    task.step(in[i++ & (kInputs - 1)], v);
    benchmark::DoNotOptimize(v.data);
    benchmark::ClobberMemory();
  }
}
void BM_ControlStep_vpServo_Minimal(benchmark::State &s) { controlStepVisp<vpVispTaskWithFeature>(s, false); }
void BM_ControlStep_vpServo_Redundant(benchmark::State &s) { controlStepVisp<vpVispTaskWithFeature>(s, true); }
void BM_ControlStep_vpServoGeneric_Minimal(benchmark::State &s) { controlStepVisp<vpVispTaskGeneric>(s, false); }
void BM_ControlStep_vpServoGeneric_Redundant(benchmark::State &s) { controlStepVisp<vpVispTaskGeneric>(s, true); }

// Where vpServo's time goes: the SVD pseudo-inverse of a 3x6 vpMatrix alone.
void BM_Svd_PseudoInverse_3x6(benchmark::State &state)
{
  const vpProximityArray &a = arrayOf(false);
  const std::vector<vpControlInput> &in = inputsOf(false);
  std::vector<vpMatrix> Ls;
  for (const vpControlInput &x : in) Ls.push_back(a.interactionMatrix(x.delta, x.eN_T));
  vpMatrix Lp;
  unsigned int i = 0;
  for (auto _ : state) {
    Lp = Ls[i++ & (kInputs - 1)].pseudoInverse(1e-6);
    benchmark::DoNotOptimize(Lp.data);
    benchmark::ClobberMemory();
  }
}

// ---------------------------------------------------------------- part 1: stability analysis
// The runner's criterion at each control step, by the public call it uses
// (vpProximityStability::evaluate): true reduced model (true extrinsics, noise-free readings,
// true n_T), true L_e (eq. (7)/(10)), M = L_e x the inverse used (eq. (14), (28)-(29)), Gershgorin
// analysis of its symmetric part (eq. (16)-(18)); then the true task error (eq. (6)/(9)).
struct StabilityInputs {
  std::vector<vpColVector> deltaTrue;
  std::vector<vpColVector> nTrue;
  std::vector<vpProximity::Mat63> inverse;  // the inverse used by a task on a perturbed (estimated) array
  vpColVector deltaStar;
};
const StabilityInputs &stabilityInputsOf(bool redundant)
{
  static StabilityInputs cache[2];
  static bool made[2] = {false, false};
  StabilityInputs &s = cache[redundant ? 1 : 0];
  if (!made[redundant ? 1 : 0]) {
    const vpProximityArray &a = arrayOf(redundant);
    std::vector<vpRingExtrinsics> est = a.getExtrinsics();
    for (std::size_t k = 0; k < est.size(); ++k) {  // a fixed 5 deg / 10 % calibration error
      est[k].alpha += vpMath::rad(5.0) * ((k % 2) ? 1.0 : -1.0);
      est[k].r *= 1.1;
    }
    vpServoProximity task = makeOurTask(a.withExtrinsics(est));
    vpColVector v(6);
    for (const vpControlInput &x : inputsOf(redundant)) {
      task.computeControlLaw(x.delta, x.eN_T, v);
      s.deltaTrue.push_back(x.delta);
      s.nTrue.push_back(x.eN_T);
      s.inverse.push_back(task.inverse());
    }
    s.deltaStar = a.desiredReadings(kDesiredDistance);
    made[redundant ? 1 : 0] = true;
  }
  return s;
}

void stability(benchmark::State &state, bool redundant)
{
  const StabilityInputs &in = stabilityInputsOf(redundant);
  const vpProximityArray &trueArray = arrayOf(redundant);
  vpProximityStabilityWorkspace ws;
  vpProximity::Vec3 eTrue;
  unsigned int i = 0;
  for (auto _ : state) {
    const unsigned int k = i++ & (kInputs - 1);
    if (vpProximityStability::evaluate(trueArray, in.deltaTrue[k], in.nTrue[k], in.inverse[k], ws) !=
        vpProximityStability::OK) {
      state.SkipWithError("degenerate input");
      break;
    }
    trueArray.error(in.deltaTrue[k], in.deltaStar, eTrue);
    benchmark::DoNotOptimize(ws.analysis.criterion);
    benchmark::DoNotOptimize(eTrue.data());
    benchmark::ClobberMemory();
  }
}
void BM_Stability_Minimal(benchmark::State &s) { stability(s, false); }
void BM_Stability_Redundant(benchmark::State &s) { stability(s, true); }
}  // namespace

BENCHMARK(BM_ControlStep_Ours_Minimal);
BENCHMARK(BM_ControlStep_Ours_Redundant);
BENCHMARK(BM_ControlStep_OursNew_Minimal);
BENCHMARK(BM_ControlStep_OursNew_Redundant);
BENCHMARK(BM_ControlStep_vpServo_Minimal);
BENCHMARK(BM_ControlStep_vpServo_Redundant);
BENCHMARK(BM_ControlStep_vpServoGeneric_Minimal);
BENCHMARK(BM_ControlStep_vpServoGeneric_Redundant);
BENCHMARK(BM_Svd_PseudoInverse_3x6);
BENCHMARK(BM_Stability_Minimal);
BENCHMARK(BM_Stability_Redundant);

// ---------------------------------------------------------------- reporting of the ratios
namespace
{
// Console output as usual, plus the CPU and real time per iteration (s) of every run, for the
// ratios. With --benchmark_repetitions the median of the repetitions is used (robust to the
// bursts of load of a shared machine, better still with --benchmark_enable_random_interleaving).
class RatioReporter : public vpBenchReporter
{
public:
  void ReportRuns(const std::vector<Run> &runs) override
  {
    vpBenchReporter::ReportRuns(runs);
    for (const Run &r : runs) {
      if (r.error_occurred || r.run_type != Run::RT_Iteration) continue;
      const double mult = benchmark::GetTimeUnitMultiplier(r.time_unit);
      Acc &a = m_acc[r.benchmark_name()];
      a.cpu.push_back(r.GetAdjustedCPUTime() / mult);
      a.real.push_back(r.GetAdjustedRealTime() / mult);
      for (const auto &c : r.counters) a.counters[c.first].push_back(c.second.value);
    }
  }
  bool has(const std::string &name) const { return m_acc.count(name) > 0; }
  double seconds(const std::string &name) const { return median(m_acc.at(name).cpu); }
  double realSeconds(const std::string &name) const { return median(m_acc.at(name).real); }
  double counter(const std::string &name, const std::string &key) const
  {
    const auto &c = m_acc.at(name).counters;
    const auto it = c.find(key);
    return it == c.end() ? 0.0 : median(it->second);
  }
  double simulated(const std::string &name) const { return counter(name, "simulated_s"); }

private:
  struct Acc {
    std::vector<double> cpu, real;
    std::map<std::string, std::vector<double>> counters;  // one value per repetition (median used)
  };
  static double median(std::vector<double> x)
  {
    std::sort(x.begin(), x.end());
    const std::size_t n = x.size();
    return (n % 2) ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
  }
  std::map<std::string, Acc> m_acc;
};

void printRatio(const RatioReporter &rep, const char *label, const std::string &num, const std::string &den,
                double target = 0.0)
{
  if (!rep.has(num) || !rep.has(den)) return;
  const double ratio = rep.seconds(num) / rep.seconds(den);
  std::printf("ratio %-44s = %8.2f   (%s %.4g us / %s %.4g us)", label, ratio, num.c_str(), rep.seconds(num) * 1e6,
              den.c_str(), rep.seconds(den) * 1e6);
  if (target > 0.0) std::printf("  target >= %g: %s", target, ratio >= target ? "met" : "MISSED");
  std::printf("\n");
}

#ifdef VPPROX_BENCH_SIM
}  // namespace
bool vpproxBenchSimCheck();  // vpprox_bench_sim.cpp
namespace
{
#endif
#ifdef VPPROX_BENCH_SIM
// The real runner (case 1 of config/paper.yaml) against the bare world replaying its motion
// (the same physics, step for step, checked by vpproxBenchSimCheck): the headline ratio of part 2.
void printRunnerSummary(const RatioReporter &rep)
{
  const std::string paired = "BM_RunnerVsReplay/iterations:8";
  if (rep.has(paired)) {
    std::printf("\n---- the real runner (runCase, case 1, minimal, classical) vs the bare world replaying its motion,\n"
                "     timed back to back (run, set-up run, replay) in each of 8 iterations; medians ----\n");
    std::printf("%-48s %9.2f us\n", "bare Bullet step, replay of the run", rep.counter(paired, "replay_step_us"));
    std::printf("%-48s %9.2f us\n", "runCase loop, per physics step (set-up excluded)", rep.counter(paired, "loop_step_us"));
    const double o = rep.counter(paired, "overhead_pct");
    std::printf("overhead of the runner's loop over the replay          %5.1f %% (target <= 15 %%: %s)\n", o,
                o <= 15.0 ? "met" : "MISSED");
    std::printf("same, set-up of the run included                       %5.1f %%\n", rep.counter(paired, "overhead_with_setup_pct"));
  }
  // The same from separate benchmarks (medians of each; exposed to the machine changing speed between them).
  const std::string run = "BM_RunCase/case:1/iterations:2", setup = "BM_RunCaseSetup",
                    replay = "BM_BareBulletReplay/case:1";
  if (rep.has(run) && rep.has(replay)) {
    const double br = rep.seconds(replay), steps = rep.counter(replay, "physics_steps");
    std::printf("\n---- the same from separate benchmarks (medians of each: exposed to the machine changing speed between them) ----\n");
    std::printf("%-48s %9.2f us  (%.0f physics steps per run)\n", "bare Bullet step, replay of the run", br * 1e6, steps);
    const double whole = rep.seconds(run) / steps;
    if (rep.has(setup)) {
      const double loopStep = (rep.seconds(run) - rep.seconds(setup)) / (steps - rep.counter(setup, "physics_steps"));
      std::printf("%-48s %9.2f us\n", "runCase loop, per physics step (set-up excluded)", loopStep * 1e6);
      std::printf("ratio runCase loop step / bare replay step        = %8.3f   overhead %.1f %%\n", loopStep / br,
                  100.0 * (loopStep - br) / br);
      std::printf("set-up of one run (+ its %2.0f physics steps)       %9.2f ms  (%.2f us per physics step of the run)\n",
                  rep.counter(setup, "physics_steps"), rep.seconds(setup) * 1e3, rep.seconds(setup) / steps * 1e6);
    }
    std::printf("%-48s %9.2f us\n", "runCase, per physics step (set-up included)", whole * 1e6);
    std::printf("ratio runCase step (set-up incl.) / bare replay   = %8.3f   overhead %.1f %%\n", whole / br,
                100.0 * (whole - br) / br);
  }
}

// Part 2 summary: per physics step (1 kHz), 100 Hz pieces amortised over 10 physics steps.
void printSimSummary(const RatioReporter &rep)
{
  // The baseline is the bare step with the simulator's default solver (MLCP, PGS fallback 50).
  const std::string bare = "BM_BareBulletStep_MLCP/50", joint = "BM_SimStep_JointCommand",
                    cart = "BM_SimStep_CartesianCommand", loop = "BM_ClosedLoopStep/redundant:0/csv:1",
                    loopNoCsv = "BM_ClosedLoopStep/redundant:0/csv:0";
  const char *pieces[][2] = {{"BM_SimSensorsSampleNow/redundant:0", "ray casts (sampleNow, 3 rays)"},
                             {"BM_SimControlAndStability/redundant:0", "control law + stability criterion"},
                             {"BM_SimCollisionCheck", "collision check (snapshot + capsules/board)"},
                             {"BM_SimLogRow", "CSV row of the loop (to_chars + write)"}};
  const bool hasBare = rep.has(bare);
  const double b = hasBare ? rep.seconds(bare) : 0.0;
  std::printf("\n---- pieces of a 1 kHz physics step, each timed alone (CPU time; direct MLCP solver) ----\n"
              "(the headline ratio is the real runner against the replay of its own motion, below: the bare\n"
              " step's cost depends on the motion, so the pieces and the loop step are not held against it)\n");
  if (hasBare) std::printf("%-48s %9.2f us  (100 %%)\n", "bare Bullet step (same arm, motors, limits)", b * 1e6);
  auto line = [&](const char *what, double sec) {  // the share of the bare step only when it ran
    if (hasBare)
      std::printf("%-48s %9.2f us  (%6.1f %% of the bare step)\n", what, sec * 1e6, 100.0 * sec / b);
    else
      std::printf("%-48s %9.2f us\n", what, sec * 1e6);
  };
  if (hasBare && rep.has(joint)) line("robot.step() - bare step (joint command)", rep.seconds(joint) - b);
  if (rep.has(joint) && rep.has(cart))
    line("robot.step() Cartesian - joint command", rep.seconds(cart) - rep.seconds(joint));
  for (const auto &p : pieces)
    if (rep.has(p[0])) {
      const std::string label = std::string(p[1]) + " / 10";
      line(label.c_str(), rep.seconds(p[0]) / 10.0);
    }
  if (rep.has(loop)) {  // vpClosedLoop::step on config/paper.yaml case 1, per physics step
    const double w = rep.seconds(loop) / 10.0;
    std::printf("%-48s %9.2f us\n", "vpClosedLoop step, per physics step", w * 1e6);
    if (rep.has(loopNoCsv)) {
      const double wn = rep.seconds(loopNoCsv) / 10.0;
      std::printf("%-48s %9.2f us\n", "vpClosedLoop step without CSV", wn * 1e6);
      line("CSV in the loop (with - without) / 10", w - wn);
    }
  }
  for (int red = 0; red < 2; ++red) {
    const std::string name = std::string("BM_ClosedLoop10s/redundant:") + (red ? "1" : "0") + "/iterations:3";
    if (!rep.has(name)) continue;
    const double sim = rep.simulated(name);
    std::printf("real-time factor, vpClosedLoop case 1 without set-up, %s array, %.2f s simulated: %.1f (wall clock), "
                "%.1f (CPU)  target >= 50: %s\n",
                red ? "redundant" : "minimal", sim, sim / rep.realSeconds(name), sim / rep.seconds(name),
                sim / rep.seconds(name) >= 50.0 ? "met" : "MISSED");
  }
  for (const char *c : {"1", "4"}) {
    const std::string name = std::string("BM_RunCase/case:") + c + "/iterations:2";
    if (!rep.has(name)) continue;
    const double sim = rep.simulated(name);
    std::printf("real-time factor, runCase (config/paper.yaml, case %s, minimal, classical, %.2f s simulated): "
                "%.1f (wall clock), %.1f (CPU)  target >= 50: %s\n",
                c, sim, sim / rep.realSeconds(name), sim / rep.seconds(name),
                sim / rep.realSeconds(name) >= 50.0 ? "met" : "MISSED");
  }
  for (int it : {10, 30, 50}) {
    const std::string a = "BM_BareBulletStep/" + std::to_string(it), n = "BM_BareBulletStep_NoLimitConstraints/" + std::to_string(it);
    if (rep.has(a) && rep.has(n))
      std::printf("bare step, %2d iterations: %.2f us with limit constraints, %.2f us without\n", it,
                  rep.seconds(a) * 1e6, rep.seconds(n) * 1e6);
  }
  if (rep.has(bare) && rep.has("BM_BareBulletStep/50"))
    std::printf("bare step, direct MLCP (Dantzig) solver: %.2f us (%.2f x the 50-iteration PGS step)\n",
                rep.seconds(bare) * 1e6, rep.seconds(bare) / rep.seconds("BM_BareBulletStep/50"));
}
#endif

bool runChecks()
{
  bool ok = true;
#ifdef VPPROX_BENCH_SIM
  ok = vpproxBenchSimCheck();
#endif
  for (bool redundant : {false, true}) {
    const vpCheckResult r = checkControlStep(arrayOf(redundant), inputsOf(redundant));
    std::printf("check %s\n", r.describe(redundant ? "redundant" : "minimal").c_str());
    ok = ok && r.ok() && r.count == kInputs;
  }
  return ok;
}
}  // namespace

int main(int argc, char **argv)
{
  bool checkOnly = false;
  std::vector<char *> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--check-only") == 0)
      checkOnly = true;
    else
      args.push_back(argv[i]);
  }
  // Equality first: nothing is timed when the two sides do not compute the same velocity.
  if (!runChecks()) {
    std::fprintf(stderr, "vpprox_bench: our control step and vpServo's differ; refusing to time them\n");
    return 1;
  }
  if (checkOnly) return 0;

  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 2;
  RatioReporter rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  benchmark::Shutdown();

  std::printf("\n---- ratios (CPU time per iteration, same run) ----\n");
  printRatio(rep, "vpServo/ours, minimal (vpFeatureProximityArray)", "BM_ControlStep_vpServo_Minimal",
             "BM_ControlStep_Ours_Minimal", 50.0);
  printRatio(rep, "vpServo/ours, redundant (vpFeatureProximityArray)", "BM_ControlStep_vpServo_Redundant",
             "BM_ControlStep_Ours_Redundant", 50.0);
  printRatio(rep, "vpServo/ours, minimal (vpGenericFeature)", "BM_ControlStep_vpServoGeneric_Minimal",
             "BM_ControlStep_Ours_Minimal", 50.0);
  printRatio(rep, "vpServo/ours, redundant (vpGenericFeature)", "BM_ControlStep_vpServoGeneric_Redundant",
             "BM_ControlStep_Ours_Redundant", 50.0);
  printRatio(rep, "SVD pinv 3x6 alone / our whole step, minimal", "BM_Svd_PseudoInverse_3x6",
             "BM_ControlStep_Ours_Minimal");
#ifdef VPPROX_BENCH_SIM
  printSimSummary(rep);
  printRunnerSummary(rep);
#endif
  return rep.exitCode("vpprox_bench");
}
