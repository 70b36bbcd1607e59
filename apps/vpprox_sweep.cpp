// vpprox_sweep: convergence domains and error budgets of the case study (issue 13). Runs every
// point of a sweep file (a grid or a seeded random design over configuration keys) for its
// arrays and laws, on the Bullet Panda or the kinematic end effector, beside the stability
// criterion predicted without simulation (eq. 18 at the initial and desired poses). Thin: options,
// configuration, sweep file, then the engine of casestudy/vpSweep.h.
//
//   vpprox_sweep -c config/paper.yaml -s config/sweeps/theta.yaml -o results/sweeps/theta
//   vpprox_sweep -c config/paper.yaml -s config/sweeps/theta.yaml -o out --jobs 2 --set control.duration_s=5
#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpOutputFile.h>
#include <casestudy/vpSweep.h>

namespace
{
std::atomic<bool> gInterrupt{false};
extern "C" void onSignal(int) { gInterrupt.store(true); }
}  // namespace

int main(int argc, char **argv)
{
  CLI::App app{"Sweeps of the case study of Thomas & Chaumette, RA-L 2023: one closed-loop run per point of the "
               "sweep file, array and law, beside the stability criterion of eq. (18) predicted without "
               "simulation. Writes <dir>/points.csv and <dir>/summary.md; resumable (rerun the same command)."};
  std::string configPath = std::string(VPPROX_CONFIG_DIR) + "/paper.yaml";
  std::string sweepPath, output;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool quiet = false;
  std::vector<std::string> sets;
  app.add_option("--config,-c", configPath, "configuration file (YAML)")->capture_default_str();
  app.add_option("--sweep,-s", sweepPath, "sweep file (YAML, e.g. config/sweeps/theta.yaml)")->required();
  app.add_option("--output,-o", output, "output folder (points.csv, summary.md, the journal while running)")->required();
  app.add_option("--jobs,-j", jobs, "parallel point-runs (the results do not depend on it)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--set", sets, "override a configuration key for every point: --set control.duration_s=5 (repeatable)");
  app.add_flag("--quiet,-q", quiet, "no progress line on stderr");
  app.footer("Exit codes: 0 done; 2 bad option, configuration, sweep file or journal of another sweep (nothing "
             "written); 3 a file could not be written (the message names it); 130 interrupted (SIGINT, SIGTERM: "
             "finished point-runs are kept in <dir>/points.journal.csv, rerun the same command to resume).");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  vpCaseConfig cfg;
  vpSweepSpec spec;
  try {
    cfg = loadCaseConfig(configPath);
    for (const std::string &s : sets) applyOverride(cfg, s);
    spec = loadSweep(sweepPath, cfg);
  } catch (const vpConfigError &ex) {
    std::cerr << "vpprox_sweep: " << ex.what() << "\n";
    return 2;
  }
  const vpSweepPlan plan(cfg, spec);
  vpSweepOptions opt;
  opt.outDir = output;
  opt.jobs = jobs;
  opt.quiet = quiet;
  opt.fingerprintText = vpSweepFingerprint(spec, cfg);
  opt.interrupt = &gInterrupt;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  if (!quiet)
    std::fprintf(stderr, "vpprox_sweep: %zu points x %zu arrays x %zu laws = %zu point-runs on the %s plant, %d jobs\n",
                 plan.points(), spec.arrays.size(), spec.laws.size(), plan.runs(), toString(spec.plant), jobs);
  try {
    if (!runSweep(plan, opt)) {
      std::cerr << "vpprox_sweep: interrupted; the finished point-runs are in " << output
                << "/points.journal.csv: rerun the same command to resume\n";
      return 130;
    }
  } catch (const vpConfigError &ex) {
    std::cerr << "vpprox_sweep: " << ex.what() << "\n";
    return 2;
  } catch (const vpWriteError &ex) {
    std::cerr << "vpprox_sweep: " << ex.what() << "\n";
    return 3;
  }
  if (!quiet) std::fprintf(stderr, "vpprox_sweep: wrote %s/points.csv and %s/summary.md\n", output.c_str(), output.c_str());
  return 0;
}
