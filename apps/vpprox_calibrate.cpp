// SPDX-License-Identifier: GPL-2.0-or-later
// vpprox_calibrate: calibration of a proximity array's extrinsics on the robot (docs/calibration.md).
// Thin: options, configuration, plan file, then casestudy/vpCaseCalibration.h.
//
//   vpprox_calibrate plan  -c config/paper.yaml --case 3 --array redundant -k 12 -o config/calibration/case3_redundant.yaml
//   vpprox_calibrate run   -c config/paper.yaml -s config/calibration/case3_redundant.yaml -o results/calibration
//   vpprox_calibrate solve -c config/paper.yaml -s config/calibration/case3_redundant.yaml -l data/calibration_log.csv -o <dir>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>

#include <visp_proximity/vpProximityException.h>

#include <casestudy/vpCaseCalibration.h>
#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpOutputFile.h>
#include <casestudy/vpPackagePaths.h>

namespace fs = std::filesystem;

int main(int argc, char **argv)
{
  CLI::App app{"vpprox_calibrate: calibrates a proximity array's extrinsics (and the plane, optionally range offsets) "
               "from robot poses and readings against a static plane, by Levenberg-Marquardt (vpProximityCalibration)."};
  app.require_subcommand(0, 1);
  app.fallthrough();  // -c and --set also after the subcommand
  std::string configPath = vpDefaultConfigFile(), planPath, output, logPath, array = "redundant", name;
  std::vector<std::string> sets;
  int caseId = 3;
  unsigned int K = 12, candidates = 300, seed = 1;
  bool general = false, offsets = false, printSchema = false;
  app.add_option("--config,-c", configPath, "configuration file (YAML)")->capture_default_str();
  app.add_option("--set", sets, "override a configuration key (repeatable)");
  app.add_flag("--print-schema", printSchema, "print the plan file's key table (markdown) and exit");
  CLI::App *plan = app.add_subcommand("plan", "write a D-optimal plan of reachable poses in front of the board");
  plan->add_option("--case", caseId, "the initial guess: this case's estimated model")->capture_default_str();
  plan->add_option("--array", array, "the array calibrated")->capture_default_str();
  plan->add_option("-k", K, "poses chosen")->check(CLI::Range(2u, 1000u))->capture_default_str();
  plan->add_option("--candidates", candidates, "reachable candidate poses drawn")->check(CLI::Range(2u, 100000u))->capture_default_str();
  plan->add_option("--seed", seed, "seed of the candidates")->capture_default_str();
  plan->add_option("--name", name, "the plan's name (default: the output file's stem)");
  plan->add_flag("--general", general, "general model (origin and axis) instead of rings");
  plan->add_flag("--range-offsets", offsets, "estimate range offsets");
  plan->add_option("--output,-o", output, "the plan file to write")->required();
  CLI::App *run = app.add_subcommand("run", "execute a plan on the simulated Panda and calibrate");
  run->add_option("--plan,-s", planPath, "plan file (YAML, config/calibration/*.yaml)")->required();
  run->add_option("--output,-o", output, "output folder")->required();
  CLI::App *solve = app.add_subcommand("solve", "calibrate from a CSV log (docs/calibration.md)");
  solve->add_option("--plan,-s", planPath, "plan file: the array, the initial guess and the model (its poses are not used)")->required();
  solve->add_option("--log,-l", logPath, "CSV log")->required();
  solve->add_option("--output,-o", output, "output folder")->required();
  app.footer("Exit codes: 0 done; 2 bad option, configuration, plan or log, or the estimator refused the data (an "
             "unidentifiable plan, a missing reading; nothing written); 3 a file could not be written (the message names it).");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    if (printSchema) {
      std::cout << vpCalibrationPlanSchemaMarkdown();
      return 0;
    }
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (printSchema) {
    std::cout << vpCalibrationPlanSchemaMarkdown();
    return 0;
  }
  if (!plan->parsed() && !run->parsed() && !solve->parsed()) {
    std::cerr << "vpprox_calibrate: give a subcommand: plan, run or solve (see --help)\n";
    return 2;
  }
  try {
    vpCaseConfig cfg = loadCaseConfig(configPath);
    applyOverrides(cfg, sets);
    if (plan->parsed()) {
      if (name.empty()) name = fs::path(output).stem().string();
      cfg.array(array);
      cfg.caseById(caseId);
      const std::string text = vpMakeCalibrationPlan(cfg, name, caseId, array, K, candidates, seed, general, offsets);
      loadCalibrationPlanFromString(text, output, cfg);  // the file written is one the loader accepts
      vpAtomicFile f(output);
      f.write(text);
      f.commit();
      std::cerr << "vpprox_calibrate: wrote " << output << "\n";
      return 0;
    }
    const vpCalibrationPlan p = loadCalibrationPlan(planPath, cfg);
    const vpCalibrationOutcome out = run->parsed() ? vpRunCalibration(cfg, p)
                                                   : vpSolveCalibration(cfg, p, vpReadCalibrationLog(logPath, cfg, static_cast<unsigned int>(cfg.array(p.array).sensors.size())));
    std::error_code ec;
    fs::create_directories(output, ec);
    if (ec) throw vpWriteError("cannot create the output folder '" + output + "': " + ec.message(), ec.value());
    const vpOutputLock lock(output);
    vpWriteCalibrationOutputs(output, cfg, out);
    std::cerr << "vpprox_calibrate: residual RMS " << out.result.residualRms * 1e3 << " mm over " << out.samples.size()
              << " poses; wrote " << output << "/calibrated_array.yaml, report.md, samples.csv" << (out.hasTruth ? ", summary.csv" : "") << "\n";
  } catch (const vpConfigError &ex) {
    std::cerr << "vpprox_calibrate: " << ex.what() << "\n";
    return 2;
  } catch (const vpProximityException &ex) {
    std::cerr << "vpprox_calibrate: " << ex.getStringMessage() << "\n";
    return 2;
  } catch (const vpWriteError &ex) {
    std::cerr << "vpprox_calibrate: " << ex.what() << "\n";
    return 3;
  }
  return 0;
}
