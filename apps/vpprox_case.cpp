// vpprox_case: the case-study runs of Thomas & Chaumette (RA-L 2023), Section IV, on the
// simulated Panda. Thin: parse options, load and validate the configuration, call the runner.
//
//   vpprox_case --all                                   # the 16 runs, results/ + summary.csv
//   vpprox_case --case 4 --array minimal --law classical
//   vpprox_case --all --set control.lambda=0.5 --set sensors.seed=7
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCaseRunner.h>

namespace fs = std::filesystem;

int main(int argc, char **argv)
{
  CLI::App app{"Plane-to-plane positioning by proximity-based control on a simulated Panda: the four error "
               "cases of Thomas & Chaumette, RA-L 2023 (Section IV). Writes results/case<K>-<array>-<law>.csv "
               "and results/summary.csv."};
  std::string configPath = std::string(VPPROX_CONFIG_DIR) + "/paper.yaml";
  std::string output;
  int caseId = 0;
  std::string array, law, plant = "bullet";
  bool all = false, render = false, quiet = false;
  double videoFps = 0.0;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::string> sets;
  app.add_option("--config,-c", configPath, "configuration file (YAML)")->capture_default_str();
  app.add_option("--case", caseId, "case 1..4 (Section IV-A..D); with --all: all cases")->check(CLI::Range(1, 99));
  app.add_option("--array", array, "minimal | redundant")->check(CLI::IsMember({"minimal", "redundant"}));
  app.add_option("--law", law, "classical | new")->check(CLI::IsMember({"classical", "new"}));
  app.add_option("--plant", plant, "bullet (the simulated Panda) | kinematic (an ideal end effector moved by the exact "
                                   "exponential of the twist: no arm)")
      ->check(CLI::IsMember({"bullet", "kinematic"}))
      ->capture_default_str();
  app.add_flag("--all", all, "run every case x array x law of the configuration (16 for the paper)");
  app.add_option("--output,-o", output, "output folder (default: the config's output.dir)");
  app.add_option("--set", sets, "override a configuration key: --set control.lambda=0.5 (repeatable)");
  app.add_flag("--render", render, "write PNG snapshots of the initial and final scene in <output>/figures");
  app.add_option("--video", videoFps, "also write an AVI video per run at this frame rate (fps)")
      ->check(CLI::Range(1.0, 100.0));
  app.add_option("--jobs,-j", jobs, "parallel runs")->check(CLI::Range(1, 64))->capture_default_str();
  app.add_flag("--quiet,-q", quiet, "no progress lines");
  CLI11_PARSE(app, argc, argv);

  if (!all && (caseId == 0 || array.empty() || law.empty())) {
    std::cerr << "vpprox_case: give --all, or --case K --array A --law L (see --help)\n";
    return 2;
  }
  vpCaseConfig cfg;
  try {
    cfg = loadCaseConfig(configPath);
    for (const std::string &s : sets) applyOverride(cfg, s);
  } catch (const vpConfigError &ex) {
    std::cerr << "vpprox_case: configuration error: " << ex.what() << "\n";
    return 2;
  }
  if (output.empty()) output = cfg.output_dir;

  std::vector<vpRunSpec> specs;
  auto addSpec = [&](int c, const std::string &a, vpCaseLaw l) {
    vpRunSpec s;
    s.caseId = c;
    s.array = a;
    s.law = l;
    s.plant = *parsePlantKind(plant);
    const std::string name = "case" + std::to_string(c) + "-" + a + "-" + toString(l);
    s.csvPath = (fs::path(output) / (name + ".csv")).string();
    if (render) s.snapshotPrefix = (fs::path(output) / "figures" / name).string();
    if (videoFps > 0) {
      s.videoPath = (fs::path(output) / "videos" / (name + ".avi")).string();
      s.videoFps = videoFps;
    }
    specs.push_back(s);
  };
  try {
    if (all) {
      for (const vpCaseDefinition &c : cfg.cases)
        if (caseId == 0 || c.id == caseId)
          for (const vpCaseArrayConfig &a : cfg.arrays)
            if (array.empty() || a.name == array)
              for (vpCaseLaw l : cfg.control.laws)
                if (law.empty() || toString(l) == law) addSpec(c.id, a.name, l);
    } else {
      cfg.caseById(caseId);
      cfg.array(array);
      addSpec(caseId, array, law == "classical" ? vpCaseLaw::classical : vpCaseLaw::newLaw);
    }
  } catch (const vpConfigError &ex) {
    std::cerr << "vpprox_case: " << ex.what() << "\n";
    return 2;
  }

  std::error_code ec;
  fs::create_directories(output, ec);
  if (render) fs::create_directories(fs::path(output) / "figures", ec);
  if (videoFps > 0) fs::create_directories(fs::path(output) / "videos", ec);
  if (ec) {
    std::cerr << "vpprox_case: cannot create '" << output << "': " << ec.message() << "\n";
    return 2;
  }

  // Independent runs on a pool of threads; results in the canonical order.
  std::vector<vpRunResult> results(specs.size());
  std::vector<std::string> errors(specs.size());
  std::atomic<std::size_t> next{0};
  std::mutex ioMutex;
  std::size_t done = 0;
  auto worker = [&] {
    for (std::size_t i = next++; i < specs.size(); i = next++) {
      try {
        results[i] = runCase(cfg, specs[i]);
      } catch (const std::exception &ex) {
        errors[i] = ex.what();
        std::error_code rm;
        fs::remove(specs[i].csvPath, rm);  // a run that could not start leaves no partial file
      }
      std::lock_guard<std::mutex> lock(ioMutex);
      ++done;
      if (!quiet) {
        const vpRunSpec &s = specs[i];
        std::fprintf(stderr, "[%zu/%zu] case%d-%s-%s: ", done, specs.size(), s.caseId, s.array.c_str(),
                     toString(s.law));
        if (!errors[i].empty())
          std::fprintf(stderr, "error: %s\n", errors[i].c_str());
        else
          std::fprintf(stderr, "%s at t = %.2f s, noise-free |e| = %.2f mm, min criterion %.3f\n",
                       toString(results[i].status), results[i].tEnd, 1e3 * results[i].finalErrorTrue,
                       results[i].minCriterion);
      }
    }
  };
  std::vector<std::thread> pool;
  const int n = std::min<int>(jobs, static_cast<int>(specs.size()));
  for (int k = 0; k < n; ++k) pool.emplace_back(worker);
  for (std::thread &t : pool) t.join();

  std::vector<vpRunResult> ok;
  int failures = 0;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    if (errors[i].empty())
      ok.push_back(results[i]);
    else {
      ++failures;
      std::cerr << "vpprox_case: case" << specs[i].caseId << "-" << specs[i].array << "-" << toString(specs[i].law)
                << ": " << errors[i] << "\n";
    }
  }
  if (!ok.empty()) writeSummary((fs::path(output) / "summary.csv").string(), ok);
  return failures ? 2 : 0;
}
