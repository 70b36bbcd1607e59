// SPDX-License-Identifier: GPL-2.0-or-later
// vpprox_case: the case-study runs of Thomas & Chaumette (RA-L 2023), Section IV, on the
// simulated Panda. Thin: parse options, load and validate the configuration, call the runner.
//
//   vpprox_case --all                                   # the 16 runs, results/ + summary.csv
//   vpprox_case --case 4 --array minimal --law classical
//   vpprox_case --all --set control.lambda=0.5 --set sensors.seed=7
//
// What is on disk after an invocation (README, "Statuses"):
// - bad input (options, configuration, a run that cannot be set up): nothing, not even the folder;
// - every result file appears whole or not at all (vpAtomicFile): a write error leaves no file
//   under the failed file's final name (an older file of that name is removed, since the summary
//   no longer describes it);
// - summary.csv describes exactly the runs of this invocation that finished or were interrupted;
//   it is removed when the runs start and written at the end, so a killed invocation leaves no
//   summary describing other files;
// - SIGINT / SIGTERM: the running runs stop at their next control step with status interrupted
//   (their CSV committed), runs not yet started are skipped, the summary is written.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCaseRunner.h>
#include <casestudy/vpCaseScene.h>
#include <casestudy/vpCaseSetup.h>
#include <casestudy/vpClosedLoop.h>
#include <casestudy/vpOutputFile.h>
#include <casestudy/vpPackagePaths.h>
#include <visp_proximity/version.h>
#include <casestudy/vpSchemaDoc.h>

namespace fs = std::filesystem;

namespace
{
// Exit codes (also in --help and the README).
constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitWrite = 3;

const char *const kExitCodesHelp =
    "Exit codes:\n"
    "  0    every selected run finished (whatever its status: see summary.csv)\n"
    "  1    unexpected internal error\n"
    "  2    bad input: options, configuration, or a run that cannot be set up (initial pose\n"
    "       unreachable, a sensor that does not see the target); nothing is written, not even the folder\n"
    "  3    an output file or folder could not be written (the message names it and the OS error),\n"
    "       or the output folder is in use by another vpprox_case; no file is left half-written\n"
    "  130  interrupted by SIGINT, 143 by SIGTERM: the running runs stop at their next control step\n"
    "       with status 'interrupted' (their CSV complete up to there), runs not yet started are\n"
    "       skipped, summary.csv lists the finished and the interrupted runs; a second signal ends\n"
    "       the process at once (only temporary files are left then)\n"
    "Result files are written to a temporary in the same folder and renamed into place when complete;\n"
    "an existing symbolic link or folder at a result's name is refused, never followed.";

// Set by the SIGINT / SIGTERM handler, read by every run at each control step (vpRunSpec::interrupt).
std::atomic<bool> gInterrupt{false};
std::atomic<int> gSignal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "the signal handler may only touch lock-free atomics");

extern "C" void onStopSignal(int sig)
{
  int none = 0;
  gSignal.compare_exchange_strong(none, sig);
  gInterrupt.store(true);
}

// The first SIGINT / SIGTERM asks for a clean stop; SA_RESETHAND restores the default action, so a
// second one of the same kind ends the process at once (leaving only temporaries).
void installStopHandlers()
{
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int interruptedExitCode() { return 128 + gSignal.load(); }
const char *signalName() { return gSignal.load() == SIGINT ? "SIGINT" : "SIGTERM"; }

// f(i) for i in [0, n) on up to \p jobs threads; no new index is handed out once interrupted.
template <class F>
void forEachOnPool(std::size_t n, int jobs, const F &f)
{
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    while (!gInterrupt.load()) {
      const std::size_t i = next++;
      if (i >= n) return;
      f(i);
    }
  };
  std::vector<std::thread> pool;
  const int k = std::min<int>(jobs, static_cast<int>(n));
  for (int t = 0; t < k; ++t) pool.emplace_back(worker);
  for (std::thread &t : pool) t.join();
}

std::string runName(const vpRunSpec &s)
{
  return "case" + std::to_string(s.caseId) + "-" + s.array + "-" + toString(s.law);
}

// The progress line's verdict: the convergence time of summary.csv, or where the run stopped.
std::string verdict(const vpRunResult &r)
{
  char buf[160];
  if (r.status == vpRunStatus::Converged && r.timeToConverge)
    std::snprintf(buf, sizeof(buf), "converged (in %.2f s)", *r.timeToConverge);
  else if (r.status == vpRunStatus::NotConverged)
    std::snprintf(buf, sizeof(buf), "not-converged (ran the whole %.2f s)", r.tEnd);
  else
    std::snprintf(buf, sizeof(buf), "stopped: %s at t = %.2f s", toString(r.status), r.tEnd);
  std::string s = buf;
  if (r.steps > 0) {
    std::snprintf(buf, sizeof(buf), ", noise-free |e| = %.2f mm, min criterion %.3f", 1e3 * r.finalErrorTrue,
                  r.minCriterion);
    s += buf;
  }
  return s;
}

void makeFolder(const fs::path &dir)
{
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw vpWriteError("cannot create the output folder '" + dir.string() + "': " + ec.message(), ec.value());
}

// Removes the regular file \p path if there is one (never a link or a folder).
void removeStale(const std::string &path)
{
  std::error_code ec;
  if (fs::is_regular_file(fs::symlink_status(path, ec))) fs::remove(path, ec);
}

enum class Failure { none, badInput, write, internal };
}  // namespace

int main(int argc, char **argv)
{
  installStopHandlers();  // first: a signal during validation ends the process with nothing written

  CLI::App app{"Plane-to-plane positioning by proximity-based control on a simulated Panda: the four error "
               "cases of Thomas & Chaumette, RA-L 2023 (Section IV). Writes results/case<K>-<array>-<law>.csv "
               "and results/summary.csv."};
  app.footer(kExitCodesHelp);
  app.set_version_flag("--version", "vpprox_case (visp_proximity) " VPPROX_VERSION_STRING);
  std::string configPath = vpDefaultConfigFile();  // installed or source tree (vpPackagePaths.h)
  std::string output;
  int caseId = 0;
  std::string array, law, plant = "bullet";
  bool all = false, render = false, quiet = false;
  double videoFps = 0.0;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::string> sets;
  app.add_option("--config,-c", configPath, "configuration file (YAML)")->capture_default_str();
  // The id range is the schema's (cases[].id): any id a configuration may hold can be selected.
  const auto idRange = vpCaseConfigIntegerRange("cases[].id");
  app.add_option("--case", caseId, "case id of the configuration, in [" + std::to_string(idRange.first) + ", " +
                                       std::to_string(idRange.second) +
                                       "] (the paper: 1..4, Section IV-A..D); with --all: only this case")
      ->check(CLI::Range(static_cast<int>(idRange.first), static_cast<int>(idRange.second)));
  app.add_option("--array", array, "array name of the configuration (the paper: minimal | redundant); with --all: only "
                                   "this array");
  app.add_option("--law", law, "classical | new")->check(CLI::IsMember({"classical", "new"}));
  app.add_option("--plant", plant, "bullet (the simulated Panda) | kinematic (an ideal end effector moved by the exact "
                                   "exponential of the twist: no arm)")
      ->check(CLI::IsMember({"bullet", "kinematic"}))
      ->capture_default_str();
  app.add_flag("--all", all, "run every case x array x law of the configuration (16 for the paper)");
  app.add_option("--output,-o", output, "output folder (default: the config's output.dir)");
  app.add_option("--set", sets, "override a configuration key: --set control.lambda=0.5 (repeatable)");
  app.add_flag("--render", render, "write PNG snapshots of the initial and final scene in <output>/figures");
  // CLI::Range lets a NaN through (every comparison with it is false): finite and in range, checked here.
  app.add_option("--video", videoFps, "also write an AVI video per run at this frame rate (fps), a finite number in [1, 100]")
      ->check(CLI::Validator(
          [](std::string &v) {
            char *end = nullptr;
            const double x = std::strtod(v.c_str(), &end);
            if (v.empty() || end != v.c_str() + v.size() || !std::isfinite(x) || x < 1.0 || x > 100.0)
              return "value '" + v + "': allowed: a finite number of frames per second in [1, 100]";
            return std::string();
          },
          "FPS in [1, 100]"));
  app.add_option("--jobs,-j", jobs, "parallel runs")->check(CLI::Range(1, 64))->capture_default_str();
  app.add_flag("--quiet,-q", quiet, "no progress lines");
  std::string printSchema;
  app.add_option("--print-schema", printSchema,
                 "print the reference generated from the input files' schemas and exit: config (the README's "
                 "configuration table), panda (its robot data table), sweep (its sweep file table), dict "
                 "(test/fuzz/config.dict) or yaml (the configuration file -c with its key comments regenerated)")
      ->check(CLI::IsMember({"config", "panda", "sweep", "dict", "yaml"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    const int code = app.exit(e);  // prints the help (code 0) or the error
    return code == 0 ? kExitOk : kExitBadInput;
  }

  if (!printSchema.empty()) {
    if (printSchema == "yaml") {
      try {
        std::cout << vpSchemaUpdateYamlFile(configPath);
      } catch (const vpConfigError &e) {
        std::cerr << "vpprox_case: " << e.what() << "\n";
        return kExitBadInput;
      }
    } else {
      std::cout << (printSchema == "dict" ? vpSchemaFuzzDictionary() : vpSchemaMarkdown(printSchema));
    }
    return std::cout.flush() ? kExitOk : kExitWrite;
  }
  if (!all && (caseId == 0 || array.empty() || law.empty())) {
    std::cerr << "vpprox_case: give --all, or --case K --array A --law L (see --help)\n";
    return kExitBadInput;
  }
  vpCaseConfig cfg;
  try {
    cfg = loadCaseConfig(configPath);
    applyOverrides(cfg, sets);  // all applied, then validated once: their order does not matter
  } catch (const vpConfigError &ex) {
    std::cerr << "vpprox_case: configuration error: " << ex.what() << "\n";
    return kExitBadInput;
  }
  if (app.count("--output") && output.empty()) {
    std::cerr << "vpprox_case: -o '': allowed: a folder name (created if needed; without -o: the configuration's "
                 "output.dir)\n";
    return kExitBadInput;
  }
  if (output.empty()) output = cfg.output_dir;

  std::vector<vpRunSpec> specs;
  auto addSpec = [&](int c, const std::string &a, vpCaseLaw l) {
    vpRunSpec s;
    s.caseId = c;
    s.array = a;
    s.law = l;
    s.plant = *parsePlantKind(plant);
    s.interrupt = &gInterrupt;
    const std::string name = runName(s);
    s.csvPath = (fs::path(output) / (name + ".csv")).string();
    if (render) s.snapshotPrefix = (fs::path(output) / "figures" / name).string();
    if (videoFps > 0) {
      s.videoPath = (fs::path(output) / "videos" / (name + ".avi")).string();
      s.videoFps = videoFps;
    }
    specs.push_back(s);
  };
  try {
    // The selection is checked against the configuration (its ids and array names), with or without --all.
    if (caseId != 0) cfg.caseById(caseId);
    if (!array.empty()) cfg.array(array);
    if (all) {
      for (const vpCaseDefinition &c : cfg.cases)
        if (caseId == 0 || c.id == caseId)
          for (const vpCaseArrayConfig &a : cfg.arrays)
            if (array.empty() || a.name == array)
              for (vpCaseLaw l : cfg.control.laws)
                if (law.empty() || toString(l) == law) addSpec(c.id, a.name, l);
    } else {
      addSpec(caseId, array, law == "classical" ? vpCaseLaw::classical : vpCaseLaw::newLaw);
    }
  } catch (const vpConfigError &ex) {
    std::cerr << "vpprox_case: " << ex.what() << "\n";
    return kExitBadInput;
  }
  if (specs.empty()) {
    std::cerr << "vpprox_case: no run selected (control.laws of the configuration does not contain '" << law
              << "')\n";
    return kExitBadInput;
  }

  // 1. Every run is set up once (vpCaseSetup: arrays, scene; one model load and one inverse
  //    kinematics for the configuration, shared) and its loop built and validated without output
  //    (the initial readings): a run that would be refused stops the invocation before anything is
  //    written. The validated loops are the ones that run, their outputs attached in step 3.
  const auto shared = std::make_shared<const vpCaseConfig>(cfg);
  std::shared_ptr<const vpCaseScene> scene;
  try {
    scene = vpCaseSetup::makeScene(*shared, *parsePlantKind(plant));
  } catch (const std::exception &) {
    // Left null: each run's set-up builds its own scene and reports the error as its own.
  }
  std::vector<std::unique_ptr<const vpCaseSetup>> setups(specs.size());
  std::vector<std::unique_ptr<vpClosedLoop>> loops(specs.size());
  std::vector<std::string> refused(specs.size());
  std::vector<Failure> setupFailure(specs.size(), Failure::none);
  forEachOnPool(specs.size(), jobs, [&](std::size_t i) {
    const vpRunSpec &s = specs[i];
    try {
      setups[i] = std::make_unique<const vpCaseSetup>(shared, s.caseId, s.array, s.law, s.plant, scene);
      loops[i] = std::make_unique<vpClosedLoop>(*setups[i], s);
    } catch (const vpConfigError &ex) {
      refused[i] = ex.what();
      setupFailure[i] = Failure::badInput;
    } catch (const std::exception &ex) {
      refused[i] = ex.what();
      setupFailure[i] = Failure::internal;
    }
  });
  bool anyRefused = false, anyInternal = false;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    if (setupFailure[i] == Failure::none) continue;
    anyRefused = anyRefused || setupFailure[i] == Failure::badInput;
    anyInternal = anyInternal || setupFailure[i] == Failure::internal;
    std::cerr << "vpprox_case: " << runName(specs[i]) << ": " << refused[i] << "\n";
  }
  if (anyRefused || anyInternal) {
    std::cerr << "vpprox_case: nothing written\n";
    return anyInternal ? kExitInternal : kExitBadInput;
  }
  if (gInterrupt.load()) {
    std::cerr << "vpprox_case: interrupted by " << signalName() << " before any run started; nothing written\n";
    return interruptedExitCode();
  }

  // 2. The output folder: created, locked for the invocation, every result name checked (no link,
  //    no folder), and the previous summary removed (it describes files this invocation replaces).
  const std::string summaryPath = (fs::path(output) / "summary.csv").string();
  std::optional<vpOutputLock> lock;
  try {
    makeFolder(output);
    lock.emplace(output);
    if (render) makeFolder(fs::path(output) / "figures");
    if (videoFps > 0) makeFolder(fs::path(output) / "videos");
    vpCheckOutputTarget(summaryPath);
    for (const vpRunSpec &s : specs) {
      vpCheckOutputTarget(s.csvPath);
      if (!s.snapshotPrefix.empty()) {
        vpCheckOutputTarget(s.snapshotPrefix + "-initial.png");
        vpCheckOutputTarget(s.snapshotPrefix + "-final.png");
      }
      if (!s.videoPath.empty()) vpCheckOutputTarget(s.videoPath);
    }
    removeStale(summaryPath);
  } catch (const vpWriteError &ex) {
    std::cerr << "vpprox_case: " << ex.what() << "\n";
    return kExitWrite;
  }

  // 3. Independent runs on a pool of threads; results in the canonical order.
  std::vector<std::optional<vpRunResult>> results(specs.size());
  std::vector<std::string> errors(specs.size());
  std::vector<Failure> failure(specs.size(), Failure::none);
  std::mutex ioMutex;
  std::size_t done = 0;
  forEachOnPool(specs.size(), jobs, [&](std::size_t i) {
    try {
      vpClosedLoop &loop = *loops[i];
      loop.attachOutputs();
      while (loop.step()) {
      }
      results[i] = loop.finish();
    } catch (const vpWriteError &ex) {
      errors[i] = ex.what();
      failure[i] = Failure::write;
    } catch (const vpConfigError &ex) {
      errors[i] = ex.what();
      failure[i] = Failure::badInput;
    } catch (const std::exception &ex) {
      errors[i] = ex.what();
      failure[i] = Failure::internal;
    }
    loops[i].reset();  // its plant (the Bullet world) freed as soon as it is done
    // A failed run's CSV was never renamed into place; an older file of that name would now sit
    // beside a summary that does not describe it.
    if (failure[i] != Failure::none) removeStale(specs[i].csvPath);
    std::lock_guard<std::mutex> guard(ioMutex);
    ++done;
    if (!quiet) {
      std::fprintf(stderr, "[%zu/%zu] %s: %s\n", done, specs.size(), runName(specs[i]).c_str(),
                   failure[i] != Failure::none ? ("error: " + errors[i]).c_str() : verdict(*results[i]).c_str());
    }
  });

  std::vector<vpRunResult> finished;
  bool writeFailed = false, internal = false, badInput = false;
  std::size_t stoppedByRequest = 0, notStarted = 0;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    if (results[i]) {
      finished.push_back(*results[i]);
      if (results[i]->status == vpRunStatus::Interrupted) ++stoppedByRequest;
    } else if (failure[i] == Failure::none) {
      ++notStarted;
    } else {
      writeFailed = writeFailed || failure[i] == Failure::write;
      internal = internal || failure[i] == Failure::internal;
      badInput = badInput || failure[i] == Failure::badInput;
      std::cerr << "vpprox_case: " << runName(specs[i]) << ": " << errors[i] << "\n";
    }
  }
  // 4. The summary of exactly the runs that finished (or were interrupted) in this invocation.
  if (!finished.empty()) {
    try {
      writeSummary(summaryPath, finished);
    } catch (const vpWriteError &ex) {
      std::cerr << "vpprox_case: " << ex.what() << "\n";
      writeFailed = true;
    }
  }
  if (gInterrupt.load())
    std::cerr << "vpprox_case: interrupted by " << signalName() << ": " << stoppedByRequest
              << " run(s) stopped early (status interrupted), " << notStarted << " not started\n";
  if (writeFailed) return kExitWrite;
  if (internal) return kExitInternal;
  if (badInput) return kExitBadInput;
  if (gInterrupt.load()) return interruptedExitCode();
  return kExitOk;
}
