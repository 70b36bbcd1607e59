// SPDX-License-Identifier: GPL-2.0-or-later
// Tests of vpprox_sweep (issue 13 items 2, 3, 5): the sweep file's validation (one test per rule,
// through the executable: exit 2, the message names the file and the key, nothing written), the
// independence of the results from --jobs, resuming after a killed run, a sweep point against the
// single vpprox_case run of the same configuration (both plants), and the predictions against
// vpprox_stability_map. Short runs on the kinematic plant unless the Panda is the point.
#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpSweep.h>

#include <gtest/gtest.h>

#include "../../src/casestudy/vpSweepDetail.h"
#include "vpTestCsv.h"
#include "vpTestProcess.h"
#include "vpTestTempDir.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

namespace fs = std::filesystem;

namespace
{
const std::string kConfig = std::string(VPPROX_CONFIG_DIR) + "/paper.yaml";

using vpprox_test::AppRun;

using vpprox_test::readBytes;

void writeText(const fs::path &path, const std::string &text)
{
  std::ofstream f(path, std::ios::binary);
  f << text;
}

struct TempDir : vpprox_test::TempDir {
  explicit TempDir(const std::string &name) : vpprox_test::TempDir("sweep", name) {}
};

std::string q(const fs::path &p) { return vpprox_test::shellQuote(p); }
AppRun run(const std::string &exe, const std::string &args, const fs::path &dir) { return vpprox_test::runExe(exe, args, dir); }

AppRun sweep(const fs::path &sweepFile, const fs::path &out, const std::string &extra, const fs::path &dir)
{
  return run(VPPROX_SWEEP_EXE, "-c " + q(kConfig) + " -s " + q(sweepFile) + " -o " + q(out) + " -q " + extra, dir);
}

using vpprox_test::Table;
Table readTable(const fs::path &path) { return vpprox_test::readTable(path.string()); }

// Two numbers printed with different precisions (shortest round-trip, %.9g) agree.
void expectSameNumber(const std::string &a, const std::string &b, const std::string &what)
{
  ASSERT_FALSE(a.empty()) << what;
  ASSERT_FALSE(b.empty()) << what;
  const double x = std::stod(a), y = std::stod(b);
  EXPECT_NEAR(x, y, 1e-8 * std::max(1.0, std::fabs(y))) << what << ": " << a << " vs " << b;
}

const std::string kHeaderStart = "point,array,law,";
}  // namespace

// ------------------------------------------------------------------------------------------
// The sweep file: one test per rule. Each bad file is refused with exit code 2 before anything
// runs, the message names the file (with its line) and the key, and the output folder is not created.
// ------------------------------------------------------------------------------------------

struct BadSweep {
  const char *name;
  const char *text;
  std::vector<std::string> expected;  // substrings of the message, besides the file name
};

class SweepFileRule : public ::testing::TestWithParam<BadSweep>
{
};

TEST_P(SweepFileRule, RefusedBeforeAnythingRuns)
{
  const BadSweep &b = GetParam();
  const TempDir dir(std::string("rule-") + b.name);
  const fs::path file = dir / "bad.yaml", out = dir / "out";
  writeText(file, b.text);
  const AppRun r = sweep(file, out, "", dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(file.string() + ":"), std::string::npos) << "names the file and line: " << r.err;
  for (const std::string &s : b.expected) EXPECT_NE(r.err.find(s), std::string::npos) << "'" << s << "' in: " << r.err;
  EXPECT_FALSE(fs::exists(out)) << "nothing written, not even the folder";
}

#define AXIS_THETA "  axes:\n    - key: cases[id=4].normal_error_deg\n      values: [0, 10]\n"

INSTANTIATE_TEST_SUITE_P(
    Rules, SweepFileRule,
    ::testing::Values(
        BadSweep{"unknown-key", "sweep:\n  case: 4\n  plnt: kinematic\n" AXIS_THETA,
                 {"unknown key 'sweep.plnt'", "did you mean 'sweep.plant'"}},
        BadSweep{"unknown-root-key", "sweeps:\n  case: 4\n", {"unknown key 'sweeps'", "did you mean 'sweep'"}},
        BadSweep{"wrong-type-case", "sweep:\n  case: four\n  plant: kinematic\n" AXIS_THETA,
                 {"key 'sweep.case'", "'four' is not an integer"}},
        BadSweep{"wrong-type-axes", "sweep:\n  case: 4\n  plant: kinematic\n  axes: {key: x}\n",
                 {"key 'sweep.axes'", "expected a list"}},
        BadSweep{"count-out-of-range",
                 "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: cases[id=4].normal_error_deg\n"
                 "      range: {start: 0, stop: 10, count: 0}\n",
                 {"key 'sweep.axes[0].range.count'", "out of range", "[1, 100000]"}},
        BadSweep{"count-one-with-span",
                 "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: cases[id=4].normal_error_deg\n"
                 "      range: {start: 0, stop: 10, count: 1}\n",
                 {"key 'sweep.axes[0].range.count'", "count >= 2"}},
        BadSweep{"bad-design", "sweep:\n  case: 4\n  plant: kinematic\n  design: grd\n" AXIS_THETA,
                 {"key 'sweep.design'", "did you mean 'grid'"}},
        BadSweep{"random-without-points", "sweep:\n  case: 4\n  plant: kinematic\n  design: random\n" AXIS_THETA,
                 {"key 'sweep.points'", "missing required key"}},
        BadSweep{"points-with-grid", "sweep:\n  case: 4\n  plant: kinematic\n  points: 10\n" AXIS_THETA,
                 {"key 'sweep.points'", "random design only"}},
        BadSweep{"count-with-random",
                 "sweep:\n  case: 4\n  plant: kinematic\n  design: random\n  points: 5\n  axes:\n"
                 "    - key: cases[id=4].normal_error_deg\n      range: {start: 0, stop: 10, count: 3}\n",
                 {"key 'sweep.axes[0].range.count'", "grid design only"}},
        BadSweep{"bad-axis-key",
                 "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: cases[id=4].normal_eror_deg\n"
                 "      values: [0, 10]\n",
                 {"key 'sweep.axes[0].values[0]'", "cases[id=4].normal_eror_deg", "refused by the configuration",
                  "did you mean"}},
        BadSweep{"bad-axis-value",
                 "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: cases[id=4].normal_error_deg\n"
                 "      values: [0, 95]\n",
                 {"key 'sweep.axes[0].values[1]'", "value 95", "out of range"}},
        BadSweep{"bad-range-start",
                 "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: control.lambda\n"
                 "      range: {start: -1, stop: 1, count: 3}\n",
                 {"key 'sweep.axes[0].range.start'", "control.lambda", "out of range"}},
        BadSweep{"bad-linked-key",
                 "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: cases[id=4].normal_error_deg\n"
                 "      values: [0, 10]\n      linked: [{key: initial.rx_dg, factor: 1}]\n",
                 {"key 'sweep.axes[0].values[0]'", "initial.rx_dg", "refused by the configuration"}},
        BadSweep{"linked-not-numeric",
                 "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: cases[id=4].normal_error_deg\n"
                 "      values: [0, ten]\n      linked: [{key: initial.rx_deg}]\n",
                 {"key 'sweep.axes[0].values[1]'", "not a number"}},
        BadSweep{"duplicate-axis",
                 "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: initial.rx_deg\n      values: [0, 10]\n"
                 "    - key: initial.rx_deg\n      values: [5]\n",
                 {"key 'sweep.axes[1].key'", "repeated", "sweep.axes[0]"}},
        BadSweep{"values-and-range",
                 "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: initial.rx_deg\n      values: [0, 10]\n"
                 "      range: {start: 0, stop: 1, count: 2}\n",
                 {"key 'sweep.axes[0].range'", "one of the two"}},
        BadSweep{"no-values", "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: initial.rx_deg\n",
                 {"key 'sweep.axes[0].values'", "missing required key"}},
        BadSweep{"list-value",
                 "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: initial.rx_deg\n      values: [[0, 1]]\n",
                 {"key 'sweep.axes[0].values[0]'", "a scalar value"}},
        BadSweep{"missing-axes", "sweep:\n  case: 4\n  plant: kinematic\n", {"key 'sweep.axes'", "missing required key"}},
        BadSweep{"unknown-array", "sweep:\n  case: 4\n  plant: kinematic\n  arrays: [minimal, redundnt]\n" AXIS_THETA,
                 {"key 'sweep.arrays[1]'", "did you mean 'redundant'"}},
        BadSweep{"repeated-array", "sweep:\n  case: 4\n  plant: kinematic\n  arrays: [minimal, minimal]\n" AXIS_THETA,
                 {"key 'sweep.arrays[1]'", "repeated"}},
        BadSweep{"unknown-law", "sweep:\n  case: 4\n  plant: kinematic\n  laws: [classic]\n" AXIS_THETA,
                 {"key 'sweep.laws[0]'", "did you mean 'classical'"}},
        BadSweep{"unknown-plant", "sweep:\n  case: 4\n  plant: pybullet\n" AXIS_THETA,
                 {"key 'sweep.plant'", "did you mean 'bullet'"}},
        BadSweep{"missing-plant", "sweep:\n  case: 4\n" AXIS_THETA, {"key 'sweep.plant'", "missing required key"}},
        BadSweep{"unknown-case", "sweep:\n  case: 7\n  plant: kinematic\n" AXIS_THETA,
                 {"key 'sweep.case'", "value 7 is not a case", "1, 2, 3, 4"}},
        BadSweep{"seed-out-of-range", "sweep:\n  case: 4\n  plant: kinematic\n  seed: -1\n" AXIS_THETA,
                 {"key 'sweep.seed'", "out of range"}},
        BadSweep{"yaml-syntax", "sweep:\n  case: 4\n  plant: [kinematic\n", {"YAML syntax error"}},
        // Every value of an axis is checked with the file, exactly as a --set would be (exit 2 naming
        // the axis, the value and its index), not only the first and the last one.
        BadSweep{"middle-name",
                 "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: cases[id=4].normal_estimate\n"
                 "      values: [rotated_true, bogus_name, fitted]\n",
                 {"key 'sweep.axes[0].values[1]'", "bogus_name", "cases[id=4].normal_estimate"}},
        BadSweep{"middle-number",
                 "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: cases[id=4].normal_error_deg\n"
                 "      values: [0, 95, 10]\n",
                 {"key 'sweep.axes[0].values[1]'", "value 95", "out of range"}},
        BadSweep{"middle-nan",
                 "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: cases[id=4].normal_error_deg\n"
                 "      values: [0, .nan, 10]\n",
                 {"key 'sweep.axes[0].values[1]'", "not finite"}},
        BadSweep{"middle-huge",
                 "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: cases[id=4].normal_error_deg\n"
                 "      values: [0, 1e308, 10]\n",
                 {"key 'sweep.axes[0].values[1]'", "out of range"}},
        BadSweep{"middle-seed",
                 "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: sensors.seed\n      values: [1, 1.5, 2]\n",
                 {"key 'sweep.axes[0].values[1]'", "not an integer"}},
        BadSweep{"random-draws-bad-name",
                 "sweep:\n  case: 4\n  plant: kinematic\n  design: random\n  points: 3\n  axes:\n"
                 "    - key: cases[id=4].normal_estimate\n      values: [rotated_true, fitted, bogus]\n",
                 {"key 'sweep.axes[0].values[2]'", "bogus"}},
        // Numbers are numbers: a quoted or !!str value is a text, refused where a number is expected.
        BadSweep{"quoted-numbers",
                 "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: cases[id=4].normal_error_deg\n"
                 "      values: [\"0\", \"10\"]\n",
                 {"key 'sweep.axes[0].values[0]'", "quoted", "not a number"}},
        BadSweep{"str-tagged-number",
                 "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: cases[id=4].normal_error_deg\n"
                 "      values: [0, !!str 10]\n",
                 {"key 'sweep.axes[0].values[1]'", "not a number"}},
        BadSweep{"str-tagged-seed", "sweep:\n  case: 4\n  plant: kinematic\n  seed: !!str 3\n" AXIS_THETA,
                 {"key 'sweep.seed'", "tagged !!str", "not an integer"}},
        BadSweep{"second-document", "sweep:\n  case: 4\n  plant: kinematic\n" AXIS_THETA "---\nsweep:\n  case: 1\n",
                 {":7: a second YAML document", "one document per file"}},
        BadSweep{"key-linked-to-itself",
                 "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: initial.rx_deg\n      values: [0, 10]\n"
                 "      linked: [{key: initial.rx_deg, factor: 2}]\n",
                 {"key 'sweep.axes[0].key'", "repeated (also set by sweep.axes[0])"}},
        BadSweep{"grid-too-large",
                 "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n"
                 "    - {key: initial.rx_deg, range: {start: -10, stop: 10, count: 1001}}\n"
                 "    - {key: initial.rz_deg, range: {start: -10, stop: 10, count: 1001}}\n",
                 {"key 'sweep.axes'", "at most 1000000"}}),
    [](const ::testing::TestParamInfo<BadSweep> &i) {
      std::string n = i.param.name;
      std::replace(n.begin(), n.end(), '-', '_');
      return n;
    });

TEST(Sweep, EmptyFileIsRefused)
{
  const TempDir dir("empty");
  const fs::path file = dir / "empty.yaml", out = dir / "out";
  writeText(file, "");
  const AppRun r = sweep(file, out, "", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(file.string() + ": the file is empty"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Sweep, BadSetAndMissingFilesAreRefused)
{
  const TempDir dir("bad-set");
  const fs::path file = dir / "ok.yaml", out = dir / "out";
  writeText(file, "sweep:\n  case: 4\n  plant: kinematic\n" AXIS_THETA);
  AppRun r = sweep(file, out, "--set control.lamda=1", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("control.lamda"), std::string::npos) << r.err;
  r = sweep(dir / "none.yaml", out, "", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("none.yaml: cannot open"), std::string::npos) << r.err;
  r = run(VPPROX_SWEEP_EXE, "-s " + q(file), dir);  // no -o
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(out));
  // A --set of a key an axis sets would be overridden at every point: refused, naming both.
  r = sweep(file, out, "--set cases[id=4].normal_error_deg=5", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("key 'sweep.axes[0].key'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("also given by --set cases[id=4].normal_error_deg=5"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Sweep, CombinationTheConfigurationRefusesIsRecorded)
{
  // Each value alone is valid; together (theta -40 with sensor 2's estimated alpha 290 + 60) the
  // estimated sensor no longer faces the estimated plane: that point is recorded as refused, with
  // the configuration's message, and the sweep goes on.
  const TempDir dir("refused-point");
  const fs::path file = dir / "combo.yaml", out = dir / "out";
  const std::string text = "sweep:\n  case: 3\n  plant: kinematic\n  arrays: [minimal]\n  laws: [new]\n  axes:\n"
                           "    - key: cases[id=3].normal_error_deg\n      values: [0, -40]\n"
                           "    - key: cases[id=3].model_errors.minimal.alpha_offset_deg[1]\n      values: [0, 60]\n";
  writeText(file, text);
  const vpCaseConfig cfg = loadCaseConfig(kConfig);
  const vpSweepPlan plan(cfg, loadSweepFromString(text, file.string(), cfg));
  ASSERT_EQ(plan.points(), 4u);
  EXPECT_NO_THROW(plan.pointConfig(0));
  EXPECT_THROW(plan.pointConfig(3), vpConfigError);
  const AppRun r = sweep(file, out, "--set control.duration_s=2", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Table t = readTable(out / "points.csv");
  ASSERT_EQ(t.rows.size(), 4u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NE(t.get(i, "status"), "refused") << i;
  EXPECT_EQ(t.get(3, "status"), "refused");
  EXPECT_NE(t.get(3, "message").find("does not face the estimated plane"), std::string::npos) << t.get(3, "message");
  EXPECT_EQ(t.get(3, "final_error_true_m"), "") << "nothing measured";
  EXPECT_EQ(t.get(3, "predicted_criterion_initial"), "");
}

TEST(Sweep, ShippedSweepsAreValid)
{
  // Every file of config/sweeps/ loads against config/paper.yaml (its axes checked by the
  // configuration), names a plant, and its size is what its comment says it is not far from.
  const vpCaseConfig cfg = loadCaseConfig(kConfig);
  std::size_t n = 0;
  for (const auto &e : fs::directory_iterator(fs::path(VPPROX_CONFIG_DIR) / "sweeps")) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    vpSweepSpec spec;
    ASSERT_NO_THROW(spec = loadSweep(e.path().string(), cfg));
    const vpSweepPlan plan(cfg, spec);
    EXPECT_GT(plan.runs(), 0u);
    EXPECT_LE(plan.runs(), spec.plant == vpCasePlantKind::bullet ? 1000u : 5000u) << "affordable";
    ++n;
  }
  EXPECT_GE(n, 4u) << "theta, extrinsics_vs_theta, scale, initial_pose";
}

TEST(Sweep, ShippedSummariesNameNoAbsolutePath)
{
  // docs/sweeps/*.md are summaries as vpprox_sweep writes them: inputs by their path relative to
  // the repository, never a path of the machine that made them.
  std::size_t n = 0;
  for (const auto &e : fs::directory_iterator(fs::path(VPPROX_SOURCE_DIR) / "docs" / "sweeps")) {
    if (e.path().extension() != ".md") continue;
    ++n;
    const std::string text = readBytes(e.path());
    for (const std::string &bad : {std::string(" /"), std::string("`/"), std::string("(/")})
      for (std::size_t at = text.find(bad); at != std::string::npos; at = text.find(bad, at + 1)) {
        const char next = at + bad.size() < text.size() ? text[at + bad.size()] : ' ';
        EXPECT_FALSE(std::isalnum(static_cast<unsigned char>(next)) || next == '.')
            << e.path().filename() << ": an absolute path at byte " << at << ": " << text.substr(at, 40);
      }
  }
  EXPECT_GE(n, 4u);
}

TEST(Sweep, PlotScriptRefusesMissingOrEmptyFolders)
{
  const TempDir dir("plot");
  const std::string script = std::string(VPPROX_SOURCE_DIR) + "/scripts/plot_sweep.py";
  AppRun r = run("/usr/bin/python3", q(script) + " --help", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("--format"), std::string::npos);
  r = run("/usr/bin/python3", q(script) + " " + q(dir / "none"), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no such folder"), std::string::npos) << r.err;
  fs::create_directories(dir / "empty");
  r = run("/usr/bin/python3", q(script) + " " + q(dir / "empty"), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("points.csv: missing"), std::string::npos) << r.err;
  writeText(dir / "empty" / "points.csv", "");
  r = run("/usr/bin/python3", q(script) + " " + q(dir / "empty"), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("points.csv: empty"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "empty" / "figures"));

  // Non-finite axes or values, ragged rows: refused with the file and the line; a file or a link
  // named figures: refused; never a traceback.
  const std::string header = "point,array,law,initial.rx_deg,status,time_to_converge_s,final_error_true_m,min_criterion,"
                             "min_lambda_min,predicted_criterion_initial,predicted_criterion_desired,t_end_s,message\n";
  auto rowOf = [](const std::string &p, const std::string &x, const std::string &ttc) {
    return p + ",minimal,new," + x + ",converged," + ttc + ",0.001,0.5,0.5,0.5,0.5,10,ok\n";
  };
  struct Bad {
    const char *name;
    std::string text, expected;
  };
  const std::vector<Bad> bad{
      {"nan-axis", header + rowOf("0", "1", "1") + rowOf("1", "nan", "1"), "points.csv:3: axis initial.rx_deg: value 'nan'"},
      {"huge-axis", header + rowOf("0", "1", "1") + rowOf("1", "1e308", "1"), "points.csv:3: axis initial.rx_deg"},
      {"inf-value", header + rowOf("0", "1", "inf") + rowOf("1", "2", "1"), "points.csv:2: time_to_converge_s: 'inf'"},
      {"ragged", header + rowOf("0", "1", "1") + "1,minimal,new,2\n", "points.csv:3: 4 fields"},
  };
  for (const Bad &b : bad) {
    SCOPED_TRACE(b.name);
    fs::create_directories(dir / b.name);
    writeText(dir / b.name / "points.csv", b.text);
    r = run("/usr/bin/python3", q(script) + " " + q(dir / b.name), dir);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(b.expected), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("Traceback"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / b.name / "figures"));
  }
  fs::create_directories(dir / "figures-file");
  writeText(dir / "figures-file" / "points.csv", header + rowOf("0", "1", "1") + rowOf("1", "2", "1"));
  writeText(dir / "figures-file" / "figures", "a file\n");
  r = run("/usr/bin/python3", q(script) + " --format png " + q(dir / "figures-file"), dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("figures: exists and is not a folder"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("Traceback"), std::string::npos) << r.err;
  fs::remove(dir / "figures-file" / "figures");
  fs::create_directories(dir / "elsewhere");
  fs::create_directory_symlink(dir / "elsewhere", dir / "figures-file" / "figures");
  r = run("/usr/bin/python3", q(script) + " --format png " + q(dir / "figures-file"), dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("figures: a symbolic link"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(dir / "elsewhere"));
}

// ------------------------------------------------------------------------------------------
// Points, seeds, order
// ------------------------------------------------------------------------------------------

TEST(Sweep, PointSeedIsAFixedHash)
{
  // Pinned: changing the hash changes every sweep's noise, hence its results.
  EXPECT_EQ(vpSweepPointSeed(1, 0), vpSweepPointSeed(1, 0));
  EXPECT_NE(vpSweepPointSeed(1, 0), vpSweepPointSeed(1, 1));
  EXPECT_NE(vpSweepPointSeed(1, 0), vpSweepPointSeed(2, 0));
  const std::uint32_t pinned[3] = {vpSweepPointSeed(1, 0), vpSweepPointSeed(1, 1), vpSweepPointSeed(7, 12345)};
  // splitmix64(splitmix64(seed) + p) >> 32, computed independently:
  auto mix = [](std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
  };
  EXPECT_EQ(pinned[0], static_cast<std::uint32_t>(mix(mix(1) + 0) >> 32));
  EXPECT_EQ(pinned[1], static_cast<std::uint32_t>(mix(mix(1) + 1) >> 32));
  EXPECT_EQ(pinned[2], static_cast<std::uint32_t>(mix(mix(7) + 12345) >> 32));
}

TEST(Sweep, GridIsRowMajorAndRandomIsSeeded)
{
  const vpCaseConfig cfg = loadCaseConfig(kConfig);
  const vpSweepSpec grid = loadSweepFromString(
      "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - {key: initial.rx_deg, values: [0, 5]}\n"
      "    - {key: initial.rz_deg, range: {start: -10, stop: 10, count: 3}}\n",
      "grid.yaml", cfg);
  const vpSweepPlan g(cfg, grid);
  ASSERT_EQ(g.points(), 6u);
  EXPECT_EQ(g.runs(), 24u);
  const std::vector<std::vector<std::string>> expected{{"0", "-10"}, {"0", "0"}, {"0", "10"},
                                                       {"5", "-10"}, {"5", "0"}, {"5", "10"}};
  for (std::size_t p = 0; p < 6; ++p) EXPECT_EQ(g.values(p), expected[p]) << "point " << p;
  const vpCaseConfig c4 = g.pointConfig(4);
  EXPECT_EQ(c4.initial.rx_deg, 5.0);
  EXPECT_EQ(c4.initial.rz_deg, 0.0);
  EXPECT_EQ(c4.sensors.seed, vpSweepPointSeed(1, 4));

  const std::string text = "sweep:\n  case: 4\n  plant: kinematic\n  design: random\n  points: 50\n  seed: 9\n"
                           "  axes:\n    - {key: initial.rx_deg, range: {start: -20, stop: 20}}\n"
                           "    - {key: 'cases[id=4].normal_estimate', values: [rotated_true, fitted]}\n";
  const vpSweepPlan r1(cfg, loadSweepFromString(text, "r.yaml", cfg)), r2(cfg, loadSweepFromString(text, "r.yaml", cfg));
  ASSERT_EQ(r1.points(), 50u);
  std::map<std::string, int> seen;
  for (std::size_t p = 0; p < 50; ++p) {
    EXPECT_EQ(r1.values(p), r2.values(p));
    const double x = std::stod(r1.values(p)[0]);
    EXPECT_GE(x, -20.0);
    EXPECT_LE(x, 20.0);
    ++seen[r1.values(p)[1]];
  }
  EXPECT_EQ(seen.size(), 2u) << "both choices drawn";
}

// ------------------------------------------------------------------------------------------
// The executable: --jobs, resume, outputs
// ------------------------------------------------------------------------------------------

namespace
{
const char *kSmallGrid = "sweep:\n  case: 4\n  plant: kinematic\n  seed: 3\n  axes:\n"
                         "    - key: cases[id=4].normal_error_deg\n      values: [-30, 0, 30]\n"
                         "    - key: initial.rx_deg\n      range: {start: 0, stop: 20, count: 2}\n";
}

TEST(Sweep, JobsDoNotChangeTheBytes)
{
  const TempDir dir("jobs");
  const fs::path file = dir / "grid.yaml";
  writeText(file, kSmallGrid);
  const std::string set = "--set control.duration_s=2";
  const AppRun a = sweep(file, dir / "j1", set + " --jobs 1", dir);
  ASSERT_EQ(a.code, 0) << a.err;
  const AppRun b = sweep(file, dir / "j2", set + " --jobs 2", dir);
  ASSERT_EQ(b.code, 0) << b.err;
  const std::string csv = readBytes(dir / "j1" / "points.csv");
  EXPECT_EQ(csv, readBytes(dir / "j2" / "points.csv"));
  EXPECT_EQ(readBytes(dir / "j1" / "summary.md"), readBytes(dir / "j2" / "summary.md"));
  EXPECT_FALSE(fs::exists(dir / "j1" / "points.journal.csv")) << "the journal is removed when done";

  // One row per (point, array, law), in that order, with the documented columns.
  const Table t = readTable(dir / "j1" / "points.csv");
  const std::vector<std::string> header{"point", "array", "law", "cases[id=4].normal_error_deg", "initial.rx_deg",
                                        "status", "time_to_converge_s", "final_error_true_m", "min_criterion",
                                        "min_lambda_min", "predicted_criterion_initial", "predicted_criterion_desired",
                                        "t_end_s", "min_min_re_eig", "predicted_min_re_eig_initial",
                                        "predicted_min_re_eig_desired", "predicted_status", "predicted_time_to_converge_s",
                                        "message"};
  EXPECT_EQ(t.header, header);
  ASSERT_EQ(t.rows.size(), 24u);
  std::size_t r = 0;
  for (int p = 0; p < 6; ++p)
    for (const char *arr : {"minimal", "redundant"})
      for (const char *law : {"classical", "new"}) {
        EXPECT_EQ(t.get(r, "point"), std::to_string(p));
        EXPECT_EQ(t.get(r, "array"), arr);
        EXPECT_EQ(t.get(r, "law"), law);
        EXPECT_EQ(t.rows[r].size(), header.size());
        ++r;
      }
  EXPECT_EQ(t.get(0, "cases[id=4].normal_error_deg"), "-30");
  EXPECT_EQ(t.get(4, "initial.rx_deg"), "20");
  const std::string summary = readBytes(dir / "j1" / "summary.md");
  for (const char *s : {"## Success rate", "| minimal | classical |", "predicted stable", "predicted unstable",
                        "disagree"})
    EXPECT_NE(summary.find(s), std::string::npos) << s;

  // The random design too.
  const fs::path rfile = dir / "random.yaml";
  writeText(rfile, "sweep:\n  case: 4\n  plant: kinematic\n  laws: [new]\n  design: random\n  points: 6\n"
                   "  axes:\n    - {key: initial.rz_deg, range: {start: -30, stop: 30}}\n");
  ASSERT_EQ(sweep(rfile, dir / "r1", set + " --jobs 1", dir).code, 0);
  ASSERT_EQ(sweep(rfile, dir / "r2", set + " --jobs 2", dir).code, 0);
  EXPECT_EQ(readBytes(dir / "r1" / "points.csv"), readBytes(dir / "r2" / "points.csv"));
  EXPECT_EQ(readTable(dir / "r1" / "points.csv").rows.size(), 12u);
}

TEST(Sweep, ResumeAfterAKilledRunGivesTheSameBytes)
{
  const TempDir dir("resume");
  const fs::path file = dir / "theta.yaml";
  // 100 point-runs of 10 simulated s on the kinematic plant (~1 s in all on one core).
  writeText(file, "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: cases[id=4].normal_error_deg\n"
                  "      range: {start: -24, stop: 24, count: 25}\n");
  const AppRun ref = sweep(file, dir / "ref", "--jobs 2", dir);
  ASSERT_EQ(ref.code, 0) << ref.err;
  const std::string expected = readBytes(dir / "ref" / "points.csv");

  const fs::path out = dir / "killed", journal = out / "points.journal.csv";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);
    ::dup2(devnull, 2);
    ::execl(VPPROX_SWEEP_EXE, VPPROX_SWEEP_EXE, "-c", kConfig.c_str(), "-s", file.c_str(), "-o", out.c_str(), "--jobs",
            "1", static_cast<char *>(nullptr));
    ::_exit(127);
  }
  // Kill -9 once the journal holds a few finished point-runs (2 lines of header).
  bool killed = false;
  for (int i = 0; i < 20000 && !killed; ++i) {
    const std::string j = readBytes(journal);
    if (std::count(j.begin(), j.end(), '\n') >= 2 + 5) {
      ::kill(pid, SIGKILL);
      killed = true;
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(killed);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep finished before it could be killed";
  ASSERT_TRUE(fs::exists(journal));
  EXPECT_FALSE(fs::exists(out / "points.csv"));
  const std::string partial = readBytes(journal);
  EXPECT_LT(static_cast<std::size_t>(std::count(partial.begin(), partial.end(), '\n')), 2u + 100u);
  // A torn last line, as a crash in the middle of a write would leave it.
  {
    std::ofstream f(journal, std::ios::app | std::ios::binary);
    f << "7,minimal,classi";
  }
  const AppRun resumed = sweep(file, out, "--jobs 2", dir);
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(readBytes(out / "points.csv"), expected);
  EXPECT_EQ(readBytes(out / "summary.md"), readBytes(dir / "ref" / "summary.md"));
  EXPECT_FALSE(fs::exists(journal));
}

TEST(Sweep, JournalOfAnotherSweepIsRefused)
{
  const TempDir dir("other-journal");
  const fs::path file = dir / "grid.yaml", out = dir / "out";
  writeText(file, kSmallGrid);
  fs::create_directories(out);
  const std::string other = "# vpprox_sweep journal fingerprint=0123456789abcdef\npoint,array,law\n";
  writeText(out / "points.journal.csv", other);
  AppRun r = sweep(file, out, "--set control.duration_s=2", dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("points.journal.csv:1: journal of another sweep"), std::string::npos) << r.err;
  EXPECT_EQ(readBytes(out / "points.journal.csv"), other) << "left as it was";
  EXPECT_FALSE(fs::exists(out / "points.csv"));
  // The same sweep with other overrides is another sweep.
  fs::remove(out / "points.journal.csv");
  ASSERT_EQ(sweep(file, out, "--set control.duration_s=2 --set control.lambda=0.5", dir).code, 0);
  writeText(out / "points.journal.csv", "not a journal\n");
  r = sweep(file, out, "--set control.duration_s=2", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not a vpprox_sweep journal"), std::string::npos) << r.err;
}

TEST(Sweep, WriteErrorExitsThree)
{
  const TempDir dir("write-error");
  const fs::path file = dir / "grid.yaml";
  writeText(file, kSmallGrid);
  writeText(dir / "plain-file", "x");
  const AppRun r = sweep(file, dir / "plain-file" / "out", "--set control.duration_s=2", dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find((dir / "plain-file" / "out").string()), std::string::npos) << r.err;
}

// ------------------------------------------------------------------------------------------
// Provenance and integrity: every row traceable to the content of its inputs; a journal or a
// shard edited, duplicated, reordered, torn or of other inputs is refused (file, line, what).
// ------------------------------------------------------------------------------------------

namespace
{
// SHA-256 of a file by coreutils' sha256sum (independent of the tool's OpenSSL).
std::string sha256sum(const fs::path &file, const fs::path &dir)
{
  const AppRun r = run("/usr/bin/sha256sum", q(file), dir);
  return r.code == 0 ? r.out.substr(0, 64) : "sha256sum failed: " + r.err;
}

std::vector<std::string> lines(const std::string &text)
{
  std::vector<std::string> v;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    v.push_back(text.substr(pos, eol - pos));
    pos = eol + 1;
  }
  return v;
}
std::string joinLines(const std::vector<std::string> &v)
{
  std::string s;
  for (const auto &l : v) s += l + "\n";
  return s;
}

// 100 point-runs of 10 simulated s on the kinematic plant (about a second on one core).
const char *kResumeSweep = "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: cases[id=4].normal_error_deg\n"
                           "      range: {start: -24, stop: 24, count: 25}\n";

// Starts the sweep of \p file into \p out on one thread and kills it (SIGKILL) once its journal
// holds at least \p rows finished point-runs. False when it finished first.
bool killMidSweep(const fs::path &file, const fs::path &out, std::size_t rows)
{
  const fs::path journal = out / "points.journal.csv";
  const pid_t pid = ::fork();
  if (pid < 0) return false;
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);
    ::dup2(devnull, 2);
    ::execl(VPPROX_SWEEP_EXE, VPPROX_SWEEP_EXE, "-c", kConfig.c_str(), "-s", file.c_str(), "-o", out.c_str(), "--jobs",
            "1", static_cast<char *>(nullptr));
    ::_exit(127);
  }
  bool killed = false;
  for (int i = 0; i < 20000 && !killed; ++i) {
    const std::string j = readBytes(journal);
    if (static_cast<std::size_t>(std::count(j.begin(), j.end(), '\n')) >= 2 + rows) {
      ::kill(pid, SIGKILL);
      killed = true;
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return killed && WIFSIGNALED(status);
}

// Every row line of a journal: its fields, then a 16-hex-digit checksum.
void expectWholeJournal(const std::string &journal, std::size_t fields)
{
  const std::vector<std::string> v = lines(journal);
  ASSERT_GE(v.size(), 2u);
  EXPECT_EQ(journal.back(), '\n');
  std::set<std::string> seen;
  for (std::size_t i = 2; i < v.size(); ++i) {
    const std::string &l = v[i];
    EXPECT_EQ(static_cast<std::size_t>(std::count(l.begin(), l.end(), ',')), fields) << "line " << i + 1 << ": " << l;
    const std::string check = l.substr(l.rfind(',') + 1);
    EXPECT_EQ(check.size(), 16u) << "line " << i + 1 << ": " << l;
    EXPECT_EQ(check.find_first_not_of("0123456789abcdef"), std::string::npos) << l;
    EXPECT_TRUE(seen.insert(l.substr(0, l.find(',', l.find(',', l.find(',') + 1) + 1))).second) << "repeated: " << l;
  }
}
}  // namespace

TEST(Sweep, ProvenanceNamesEveryInputByItsContent)
{
  const TempDir dir("provenance");
  const fs::path file = dir / "grid.yaml", out = dir / "out";
  writeText(file, kSmallGrid);
  const AppRun r = sweep(file, out, "--set control.duration_s=2", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string prov = readBytes(out / "provenance.txt");
  // The sweep file by its path relative to the repository (the test folder may be inside it).
  const fs::path rel = fs::weakly_canonical(file).lexically_relative(fs::weakly_canonical(VPPROX_SOURCE_DIR));
  const std::string sweepName = rel.empty() || rel.string().rfind("..", 0) == 0 ? "grid.yaml" : rel.string();
  const std::string panda = std::string(VPPROX_SOURCE_DIR) + "/data/panda.yaml";
  for (const std::string &line :
       {"input config config/paper.yaml sha256 " + sha256sum(kConfig, dir), "input sweep " + sweepName + " sha256 " + sha256sum(file, dir),
        "input robot data/panda.yaml sha256 " + sha256sum(panda, dir), std::string("set control.duration_s=2"),
        "output points.csv sha256 " + sha256sum(out / "points.csv", dir) + " rows 24", std::string("tool vpprox_sweep ")})
    EXPECT_NE(prov.find(line), std::string::npos) << "'" << line << "' in:\n" << prov;
  EXPECT_NE(prov.find("\nfingerprint "), std::string::npos) << prov;
  // The summary names the inputs relative to the repository, with their hash, never by an absolute path.
  const std::string summary = readBytes(out / "summary.md");
  EXPECT_EQ(summary.rfind("# Sweep " + sweepName + "\n", 0), 0u) << summary.substr(0, 80);
  EXPECT_NE(summary.find("`config/paper.yaml` " + sha256sum(kConfig, dir).substr(0, 16)), std::string::npos) << summary;
  EXPECT_NE(summary.find("`data/panda.yaml` " + sha256sum(panda, dir).substr(0, 16)), std::string::npos) << summary;
  EXPECT_EQ(summary.find(static_cast<const fs::path &>(dir).string()), std::string::npos) << "an absolute path in: " << summary;
  EXPECT_EQ(summary.find(VPPROX_SOURCE_DIR), std::string::npos) << "an absolute path in: " << summary;
}

TEST(Sweep, FingerprintCoversTheRobotDataFileContent)
{
  const vpCaseConfig cfg = loadCaseConfig(kConfig);
  const vpSweepSpec spec = loadSweepFromString(kSmallGrid, "grid.yaml", cfg);
  const vpSweepProvenance a = vpSweepProvenanceOf(spec, cfg);
  ASSERT_EQ(a.inputs.size(), 3u);
  EXPECT_EQ(a.inputs[2].role, "robot");
  EXPECT_EQ(a.inputs[2].name, "data/panda.yaml");
  EXPECT_EQ(a.fingerprint, vpSweepProvenanceOf(spec, cfg).fingerprint) << "a fixed function of the inputs";
  // Another robot data file (here: another file of the repository) is another sweep, and the
  // parts say it is the robot's.
  vpCaseConfig other = cfg;
  applyOverride(other, "robot.model_file", "config/paper.yaml");
  other.overrides = cfg.overrides;  // the same --set values: only the robot file's content differs
  const vpSweepProvenance b = vpSweepProvenanceOf(spec, other);
  EXPECT_EQ(b.inputs[2].sha256, a.inputs[0].sha256) << "the hash of config/paper.yaml's content";
  EXPECT_NE(a.fingerprint, b.fingerprint);
  const std::string pa = a.parts(), pb = b.parts();
  EXPECT_NE(pa.substr(pa.find(" robot=")), pb.substr(pb.find(" robot=")));
  EXPECT_EQ(pa.substr(pa.find(" tool="), pa.find(" robot=") - pa.find(" tool=")),
            pb.substr(pb.find(" tool="), pb.find(" robot=") - pb.find(" tool=")));
}

// A case's estimated-array file (cases[].estimated_array_file) is an input by its content: another
// content is another sweep (a resume or merge of the old rows is refused), and provenance.txt names it.
TEST(Sweep, FingerprintCoversTheEstimatedArrayFileContent)
{
  const TempDir dir("array-file");
  const vpCaseConfig cfg = loadCaseConfig(kConfig);
  const vpSweepSpec spec = loadSweepFromString(kSmallGrid, "grid.yaml", cfg);
  const std::string calibrated = std::string(VPPROX_SOURCE_DIR) + "/config/calibration/case3_calibrated_arrays.yaml";
  const fs::path file = dir / "arrays.yaml";
  writeText(file, readBytes(calibrated));
  vpCaseConfig with = cfg;
  applyOverride(with, "cases[id=3].estimated_array_file", file.string());
  with.overrides = cfg.overrides;  // only the file's content can differ below
  const vpSweepProvenance a = vpSweepProvenanceOf(spec, with);
  ASSERT_EQ(a.inputs.size(), 4u);
  EXPECT_EQ(a.inputs[3].role, "array");
  EXPECT_FALSE(fs::path(a.inputs[3].name).is_absolute()) << a.inputs[3].name;  // never an absolute path
  EXPECT_EQ(fs::path(a.inputs[3].name).filename(), "arrays.yaml");
  EXPECT_EQ(a.inputs[3].sha256, vpSweepDetail::sha256Hex(readBytes(calibrated)));
  EXPECT_NE(a.fingerprint, vpSweepProvenanceOf(spec, cfg).fingerprint);
  // the same file, one digit changed: another fingerprint, and the parts name the array file
  std::string text = readBytes(calibrated);
  const std::size_t at = text.find_first_of("123456789", text.find("alpha_deg"));
  ASSERT_NE(at, std::string::npos);
  text[at] = text[at] == '9' ? '8' : static_cast<char>(text[at] + 1);
  writeText(file, text);
  const vpSweepProvenance b = vpSweepProvenanceOf(spec, with);
  EXPECT_NE(a.fingerprint, b.fingerprint);
  const std::string pa = a.parts(), pb = b.parts();
  EXPECT_NE(pa.substr(pa.find(" array=")), pb.substr(pb.find(" array=")));
  EXPECT_EQ(pa.substr(pa.find(" robot=")), pb.substr(pb.find(" robot=")));
}

TEST(Sweep, EditedJournalsAreRefusedNamingTheLine)
{
  const TempDir dir("edited-journal");
  const fs::path file = dir / "theta.yaml", src = dir / "killed";
  writeText(file, kResumeSweep);
  ASSERT_TRUE(killMidSweep(file, src, 6)) << "the sweep finished before it could be killed";
  std::string journal = readBytes(src / "points.journal.csv");
  journal = journal.substr(0, journal.rfind('\n') + 1);  // without a torn last line
  const std::vector<std::string> j = lines(journal);
  ASSERT_GE(j.size(), 2u + 6u);
  expectWholeJournal(journal, 18);

  const std::string row = j[2];  // line 3: the first point-run
  auto field = [&](const std::string &l, std::size_t k) {
    std::vector<std::string> f;
    std::stringstream ss(l);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    return f[k];
  };
  auto withField = [&](const std::string &l, std::size_t k, const std::string &v) {
    std::vector<std::string> f;
    std::stringstream ss(l);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    f[k] = v;
    std::string o;
    for (std::size_t i = 0; i < f.size(); ++i) o += (i ? "," : "") + f[i];
    return o;
  };
  const std::string status = field(row, 4);
  struct Edit {
    const char *name;
    std::string text;
    std::vector<std::string> expected;
  };
  std::vector<std::string> dup = j, dupOther = j, movedTorn = j;
  dup.push_back(row);                            // the same line twice
  dupOther.push_back(withField(row, 6, "0.5"));  // the same point-run with another value
  movedTorn[3] = movedTorn[3].substr(0, movedTorn[3].size() / 2);  // a torn line that is not the last
  std::string crlf;
  for (const auto &l : j) crlf += l + "\r\n";
  std::vector<std::string> head = j;
  head[0] = head[0].substr(0, head[0].find(" robot=")) + " robot=0000000000000000" +
            head[0].substr(head[0].find(" sets="));
  std::vector<std::string> tool = j;
  tool[0] = tool[0].substr(0, tool[0].find(" tool=")) + " tool=0.0.1" + tool[0].substr(tool[0].find(" config="));
  const std::string robotHash = j[0].substr(j[0].find(" robot=") + 7, 16);
  std::vector<Edit> edits{
      {"bogus-status", joinLines([&] { auto v = j; v[2] = withField(row, 4, "bogus"); return v; }()),
       {"points.journal.csv:3: the checksum", "status 'bogus'"}},
      {"other-status",
       joinLines([&] { auto v = j; v[2] = withField(row, 4, status == "diverged" ? "converged" : "diverged"); return v; }()),
       {"points.journal.csv:3: the checksum", "edited or corrupted"}},
      {"final-error", joinLines([&] { auto v = j; v[2] = withField(row, 6, "0.5"); return v; }()),
       {"points.journal.csv:3: the checksum"}},
      {"final-error-nan", joinLines([&] { auto v = j; v[2] = withField(row, 6, "nan"); return v; }()),
       {"points.journal.csv:3: the checksum", "not a finite number"}},
      {"duplicated", joinLines(dup), {"points.journal.csv:" + std::to_string(dup.size()) + ":", "again (already at line 3)"}},
      {"duplicated-other-values", joinLines(dupOther), {"points.journal.csv:" + std::to_string(dupOther.size()) + ": the checksum"}},
      {"torn-in-the-middle", joinLines(movedTorn), {"points.journal.csv:4:"}},
      {"crlf", crlf, {"points.journal.csv:1: journal of another sweep", "CR LF"}},
      {"robot-changed", joinLines(head), {"points.journal.csv:1: journal of another sweep", "robot (0000000000000000 -> " + robotHash + ")"}},
      {"tool-changed", joinLines(tool), {"points.journal.csv:1: journal of another sweep", "tool (0.0.1 -> "}},
  };
  for (const Edit &e : edits) {
    SCOPED_TRACE(e.name);
    const fs::path out = dir / e.name;
    fs::create_directories(out);
    writeText(out / "points.journal.csv", e.text);
    const AppRun r = sweep(file, out, "", dir);
    EXPECT_EQ(r.code, 2) << r.err;
    for (const std::string &x : e.expected) EXPECT_NE(r.err.find(x), std::string::npos) << "'" << x << "' in: " << r.err;
    EXPECT_EQ(r.err.find("this command: "), std::string::npos) << "names what differs: " << r.err;
    EXPECT_EQ(readBytes(out / "points.journal.csv"), e.text) << "left as it was";
    EXPECT_FALSE(fs::exists(out / "points.csv"));
  }
  // Another --set is another sweep, and the message says the --set values changed.
  const fs::path out = dir / "other-set";
  fs::create_directories(out);
  writeText(out / "points.journal.csv", journal);
  const AppRun r = sweep(file, out, "--set control.lambda=0.5", dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("changed: sets ("), std::string::npos) << r.err;
}

TEST(Sweep, KilledResumedAndKilledAgainKeepsEveryLineWhole)
{
  const TempDir dir("killed-twice");
  const fs::path file = dir / "theta.yaml", out = dir / "out", journal = out / "points.journal.csv";
  writeText(file, kResumeSweep);
  ASSERT_EQ(sweep(file, dir / "ref", "--jobs 2", dir).code, 0);
  ASSERT_TRUE(killMidSweep(file, out, 5));
  {
    std::ofstream f(journal, std::ios::app | std::ios::binary);
    f << "7,minimal,classi";  // a torn last line, as a crash in the middle of a write leaves it
  }
  const std::size_t first = lines(readBytes(journal)).size();
  ASSERT_TRUE(killMidSweep(file, out, first + 5 - 2)) << "the resumed sweep finished before it could be killed";
  std::string j = readBytes(journal);
  j = j.substr(0, j.rfind('\n') + 1);
  expectWholeJournal(j, 18);  // the torn line was dropped, not glued to the next one
  EXPECT_EQ(j.find("classi\n"), std::string::npos);
  const AppRun resumed = sweep(file, out, "--jobs 2", dir);
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(readBytes(out / "points.csv"), readBytes(dir / "ref" / "points.csv"));
  EXPECT_EQ(readBytes(out / "summary.md"), readBytes(dir / "ref" / "summary.md"));
}

TEST(Sweep, MergeRefusesEditedMovedDuplicatedOrRepeatedShards)
{
  const TempDir dir("merge");
  const fs::path file = dir / "grid.yaml", sh = dir / "sh";
  writeText(file, kSmallGrid);
  const std::string set = "--set control.duration_s=2";
  ASSERT_EQ(sweep(file, dir / "one", set, dir).code, 0);
  for (const char *k : {"1/2", "2/2"}) ASSERT_EQ(sweep(file, sh, set + " --shard " + k, dir).code, 0);
  // merge -o into a folder that does not exist yet: created, the same bytes as one run.
  AppRun r = run(VPPROX_SWEEP_EXE, "merge " + q(sh) + " -o " + q(dir / "new" / "merged"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(readBytes(dir / "new" / "merged" / "points.csv"), readBytes(dir / "one" / "points.csv"));
  EXPECT_EQ(readBytes(dir / "new" / "merged" / "summary.md"), readBytes(dir / "one" / "summary.md"));
  EXPECT_EQ(readBytes(dir / "new" / "merged" / "provenance.txt"), readBytes(dir / "one" / "provenance.txt"));

  const fs::path s2 = sh / "shard-2-of-2" / "points.csv";
  const std::string good = readBytes(s2);
  const std::vector<std::string> v = lines(good);
  ASSERT_GE(v.size(), 4u);
  auto edited = [&](std::size_t line, const std::string &from, const std::string &to) {
    std::vector<std::string> w = v;
    const std::size_t at = w[line - 1].find(from);
    if (at != std::string::npos) w[line - 1].replace(at, from.size(), to);
    return joinLines(w);
  };
  std::vector<std::string> swapped = v, duplicated = v;
  std::swap(swapped[1], swapped[2]);
  duplicated.insert(duplicated.begin() + 2, v[1]);
  struct Edit {
    const char *name;
    std::string text;
    std::vector<std::string> expected;
  };
  const std::vector<Edit> edits{
      {"status", edited(2, ",not-converged,", ",converged,"), {"shard-2-of-2/points.csv:2: the checksum"}},
      {"value", edited(3, ",0.", ",0.9"), {"shard-2-of-2/points.csv:3: the checksum"}},
      {"swapped", joinLines(swapped), {"shard-2-of-2/points.csv:2: point-run", "in order"}},
      {"duplicated", joinLines(duplicated), {"shard-2-of-2/points.csv:3: point-run", "in order"}},
      {"truncated", joinLines(std::vector<std::string>(v.begin(), v.end() - 1)), {"lines missing"}},
  };
  for (const Edit &e : edits) {
    SCOPED_TRACE(e.name);
    writeText(s2, e.text);
    r = run(VPPROX_SWEEP_EXE, "merge " + q(sh) + " -o " + q(dir / e.name), dir);
    EXPECT_EQ(r.code, 2) << r.err;
    for (const std::string &x : e.expected) EXPECT_NE(r.err.find(x), std::string::npos) << "'" << x << "' in: " << r.err;
    EXPECT_FALSE(fs::exists(dir / e.name / "points.csv"));
  }
  writeText(s2, good);
  // A shard given twice.
  r = run(VPPROX_SWEEP_EXE, "merge " + q(sh / "shard-1-of-2") + " " + q(sh / "shard-1-of-2") + " " + q(sh / "shard-2-of-2") +
                                " -o " + q(dir / "twice"),
          dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("shard 1/2 given twice"), std::string::npos) << r.err;
  // A shard of other inputs: the message says which.
  ASSERT_EQ(sweep(file, dir / "other", set + " --set control.lambda=0.5 --shard 2/2", dir).code, 0);
  r = run(VPPROX_SWEEP_EXE, "merge " + q(sh / "shard-1-of-2") + " " + q(dir / "other" / "shard-2-of-2") + " -o " + q(dir / "mixed"), dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("changed: sets ("), std::string::npos) << r.err;
  // Unbounded or absurd shard files: refused at once, nothing allocated from them.
  fs::remove(s2);
  fs::create_symlink("/dev/zero", s2);
  r = run(VPPROX_SWEEP_EXE, "merge " + q(sh) + " -o " + q(dir / "zero"), dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << r.err;
  fs::remove(s2);
  writeText(s2, good);
  const std::string info = readBytes(sh / "shard-1-of-2" / "shard.txt");
  for (const std::string head : {"vpprox_sweep shard 1/2000000000", "vpprox_sweep shard 4294967298/4294967299",
                                 "vpprox_sweep shard 0/2", "vpprox_sweep shard 1/"}) {
    SCOPED_TRACE(head);
    writeText(sh / "shard-1-of-2" / "shard.txt", head + info.substr(info.find('\n')));
    r = run(VPPROX_SWEEP_EXE, "merge " + q(sh) + " -o " + q(dir / "absurd"), dir);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("shard.txt:1: '" + head + "' is not a shard description"), std::string::npos) << r.err;
  }
  writeText(sh / "shard-1-of-2" / "shard.txt", info + "\n" + std::string(2 << 20, 'x') + "\n");
  r = run(VPPROX_SWEEP_EXE, "merge " + q(sh) + " -o " + q(dir / "absurd"), dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("more than 1048576 bytes"), std::string::npos) << r.err;
}

TEST(Sweep, ShardOutputAndConfigOptionsAreChecked)
{
  const TempDir dir("options");
  const fs::path file = dir / "grid.yaml", out = dir / "out";
  writeText(file, kSmallGrid);
  for (const std::string shard : {"''", "0/3", "3/2", "4294967298/4294967299", "1/100001", "1/2x", "/2", "1/"}) {
    SCOPED_TRACE(shard);
    const AppRun r = sweep(file, out, "--shard " + shard, dir);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("allowed: k/N with 1 <= k <= N <= 100000"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
  AppRun r = run(VPPROX_SWEEP_EXE, "-c " + q(kConfig) + " -s " + q(file) + " -o ''", dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("-o ''"), std::string::npos) << r.err;
  r = run(VPPROX_SWEEP_EXE, "merge " + q(dir) + " -o ''", dir);
  EXPECT_EQ(r.code, 2) << r.err;
  // A FIFO as -c is refused at once, not waited on.
  const fs::path fifo = dir / "config.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  r = run("/usr/bin/timeout", "20 " + q(VPPROX_SWEEP_EXE) + " -c " + q(fifo) + " -s " + q(file) + " -o " + q(out), dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("config.fifo: is a FIFO"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Sweep, TimeToConvergeOnlyForConvergedRuns)
{
  // Case 4, the new law, theta -30 and -29: the error is below the threshold at the end, but not
  // for the whole hold time: not-converged, and then no time to converge.
  const TempDir dir("time-to-converge");
  const fs::path file = dir / "ttc.yaml", out = dir / "out";
  writeText(file, "sweep:\n  case: 4\n  plant: kinematic\n  arrays: [minimal]\n  laws: [new]\n  axes:\n"
                  "    - key: cases[id=4].normal_error_deg\n      values: [-30, -29, 0]\n");
  const AppRun r = sweep(file, out, "", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Table t = readTable(out / "points.csv");
  std::size_t notConverged = 0, converged = 0;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    if (t.get(i, "status") == "converged") {
      ++converged;
      EXPECT_FALSE(t.get(i, "time_to_converge_s").empty()) << i;
    } else {
      ++notConverged;
      EXPECT_EQ(t.get(i, "time_to_converge_s"), "") << i << ": " << t.get(i, "status");
    }
  }
  EXPECT_GE(notConverged, 1u);
  EXPECT_GE(converged, 1u);
}

TEST(Sweep, SummaryPredictionTableIsRecomputedFromPoints)
{
  // Theta -56: the redundant array's classical law has a negative criterion at the initial pose
  // and a positive one at the desired pose, so "predicted stable" (> 0 at both) differs from
  // "> 0 at either". Each table of summary.md is recomputed here from points.csv.
  const TempDir dir("summary-table");
  const fs::path file = dir / "t.yaml", out = dir / "out";
  writeText(file, "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: cases[id=4].normal_error_deg\n"
                  "      values: [-56, -30, 0, 30]\n");
  ASSERT_EQ(sweep(file, out, "--set control.duration_s=4", dir).code, 0);
  const Table t = readTable(out / "points.csv");
  const std::string summary = readBytes(out / "summary.md");
  std::size_t mixed = 0;
  for (const char *array : {"minimal", "redundant"})
    for (const char *law : {"classical", "new"}) {
      std::size_t table[3][2] = {};
      for (std::size_t i = 0; i < t.rows.size(); ++i) {
        if (t.get(i, "array") != array || t.get(i, "law") != law) continue;
        const std::string st = t.get(i, "status");
        if (st == "refused" || st == "error") continue;
        const std::string a = t.get(i, "predicted_criterion_initial"), b = t.get(i, "predicted_criterion_desired");
        const int pred = a.empty() || b.empty() ? 2 : (std::stod(a) > 0 && std::stod(b) > 0 ? 0 : 1);
        if (!a.empty() && !b.empty() && (std::stod(a) > 0) != (std::stod(b) > 0)) ++mixed;
        ++table[pred][st == "converged" ? 0 : 1];
      }
      const std::string head = std::string("### ") + array + ", " + law + "\n";
      const std::size_t at = summary.find(head);
      ASSERT_NE(at, std::string::npos) << head;
      const std::string section = summary.substr(at, summary.find("\n###", at + 1) - at);
      auto row = [](const char *name, std::size_t c, std::size_t n) {
        return std::string("| ") + name + " | " + std::to_string(c) + " | " + std::to_string(n) + " |\n";
      };
      EXPECT_NE(section.find(row("predicted stable", table[0][0], table[0][1])), std::string::npos) << section;
      EXPECT_NE(section.find(row("predicted unstable", table[1][0], table[1][1])), std::string::npos) << section;
      if (table[2][0] + table[2][1] > 0) {
        EXPECT_NE(section.find(row("no prediction", table[2][0], table[2][1])), std::string::npos) << section;
      }
    }
  EXPECT_GE(mixed, 1u) << "a point-run predicted stable at one pose only";
}

TEST(Sweep, FuzzSeedsOfTheRowReadersAreReadWhole)
{
  // test/fuzz/corpus holds one valid input per reader mode of fuzz_config ('^' journal, '$' shard
  // points.csv, '&' shard.txt) of its small sweep, so that the fuzzer starts from accepted inputs.
  const vpCaseConfig cfg = loadCaseConfig(kConfig);
  const vpSweepPlan plan(cfg, loadSweepFromString("sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: initial.rz_deg\n"
                                                  "      values: [0, 10]\n",
                                                  "small.yaml", cfg));
  const std::string fp(64, 'a');
  std::size_t seen = 0;
  for (const auto &e : fs::directory_iterator(fs::path(VPPROX_SOURCE_DIR) / "test" / "fuzz" / "corpus")) {
    const std::string text = readBytes(e.path());
    if (text.empty()) continue;
    SCOPED_TRACE(e.path().filename().string());
    if (text[0] == '^') {
      const auto js = vpSweepDetail::readJournalText(plan, text.substr(1), "journal",
                                                     std::string(vpSweepDetail::kJournalMagic) + "fingerprint=" + fp, fp, 0,
                                                     plan.runs());
      EXPECT_EQ(js.done, 5u);
      EXPECT_LT(js.complete, js.size) << "a torn last line";
      ++seen;
    } else if (text[0] == '$') {
      std::vector<vpSweepRow> rows;
      EXPECT_NO_THROW(vpSweepDetail::shardRowsText(plan, text.substr(1), "points.csv", fp, 1, 2, rows));
      EXPECT_EQ(rows.size(), 4u);
      ++seen;
    } else if (text[0] == '&') {
      const auto info = vpSweepDetail::parseShardInfo(text.substr(1), "shard.txt");
      EXPECT_EQ(info.k, 1u);
      EXPECT_EQ(info.n, 2u);
      ++seen;
    }
  }
  EXPECT_EQ(seen, 3u);
}

// ------------------------------------------------------------------------------------------
// Against the other executables
// ------------------------------------------------------------------------------------------

TEST(Sweep, PointEqualsTheSingleCaseRunOnBothPlants)
{
  const TempDir dir("vs-case");
  for (const char *plant : {"kinematic", "bullet"}) {
    SCOPED_TRACE(plant);
    const fs::path file = dir / (std::string(plant) + ".yaml"), out = dir / (std::string("sweep-") + plant);
    writeText(file, std::string("sweep:\n  case: 4\n  arrays: [minimal]\n  plant: ") + plant +
                        "\n  seed: 5\n  axes:\n    - key: cases[id=4].normal_error_deg\n      values: [12, 20]\n");
    const AppRun s = sweep(file, out, "--set control.duration_s=2 --jobs 2", dir);
    ASSERT_EQ(s.code, 0) << s.err;
    const Table pts = readTable(out / "points.csv");
    ASSERT_EQ(pts.rows.size(), 4u);
    for (std::size_t r = 0; r < pts.rows.size(); ++r) {
      const std::string p = pts.get(r, "point"), law = pts.get(r, "law");
      SCOPED_TRACE("point " + p + " " + law);
      const std::string seed = std::to_string(vpSweepPointSeed(5, std::stoul(p)));
      const fs::path caseOut = dir / ("case-" + std::string(plant) + "-" + p + "-" + law);
      const AppRun c = run(VPPROX_CASE_EXE,
                           "-c " + q(kConfig) + " --case 4 --array minimal --law " + law + " --plant " + plant +
                               " --set control.duration_s=2 --set 'cases[id=4].normal_error_deg=" +
                               pts.get(r, "cases[id=4].normal_error_deg") + "' --set sensors.seed=" + seed + " -q -o " +
                               q(caseOut),
                           dir);
      ASSERT_EQ(c.code, 0) << c.err;
      const Table sum = readTable(caseOut / "summary.csv");
      ASSERT_EQ(sum.rows.size(), 1u);
      EXPECT_EQ(pts.get(r, "status"), sum.get(0, "status"));
      expectSameNumber(pts.get(r, "final_error_true_m"), sum.get(0, "final_error_true_m"), "final error");
      expectSameNumber(pts.get(r, "min_criterion"), sum.get(0, "min_criterion"), "min criterion");
      expectSameNumber(pts.get(r, "min_lambda_min"), sum.get(0, "min_lambda_min"), "min lambda_min");
      expectSameNumber(pts.get(r, "t_end_s"), sum.get(0, "t_end_s"), "t_end");
      EXPECT_EQ(pts.get(r, "time_to_converge_s").empty(), sum.get(0, "time_to_converge_s").empty());
      if (!sum.get(0, "time_to_converge_s").empty())
        expectSameNumber(pts.get(r, "time_to_converge_s"), sum.get(0, "time_to_converge_s"), "time to converge");
    }
  }
}

TEST(Sweep, PredictionsEqualTheStabilityMap)
{
  const TempDir dir("vs-map");
  const AppRun m = run(VPPROX_STABILITY_MAP_EXE, "-c " + q(kConfig) + " -o " + q(dir / "map"), dir);
  ASSERT_EQ(m.code, 0) << m.err;
  // map[(family, error, array, law, pose)] = criterion
  std::map<std::string, std::string> map;
  const Table t = readTable(dir / "map" / "stability_map.csv");
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    map[t.get(r, "sweep") + "," + t.get(r, "error_deg") + "," + t.get(r, "array") + "," + t.get(r, "law") + "," +
        t.get(r, "pose")] = t.get(r, "criterion");

  // The theta family: case IV (exact extrinsics), n^_T = R_z(theta) n_T.
  const fs::path theta = dir / "theta.yaml";
  writeText(theta, "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: cases[id=4].normal_error_deg\n"
                   "      values: [0, 10.5, 27, 45]\n");
  ASSERT_EQ(sweep(theta, dir / "theta", "--set control.duration_s=2", dir).code, 0);
  // The alpha family: case III's errors, +a on ring 1 and -a on ring 2, r^ = d^ = 1.2, exact normal.
  const fs::path alpha = dir / "alpha.yaml";
  writeText(alpha, "sweep:\n  case: 3\n  plant: kinematic\n  axes:\n"
                   "    - key: cases[id=3].model_errors.minimal.alpha_offset_deg[0]\n      values: [0, 9.5, 18]\n"
                   "      linked:\n"
                   "        - {key: 'cases[id=3].model_errors.minimal.alpha_offset_deg[1]', factor: 1}\n"
                   "        - {key: 'cases[id=3].model_errors.minimal.alpha_offset_deg[2]', factor: -1}\n"
                   "        - {key: 'cases[id=3].model_errors.redundant.alpha_offset_deg[0]', factor: 1}\n"
                   "        - {key: 'cases[id=3].model_errors.redundant.alpha_offset_deg[1]', factor: 1}\n"
                   "        - {key: 'cases[id=3].model_errors.redundant.alpha_offset_deg[2]', factor: -1}\n"
                   "        - {key: 'cases[id=3].model_errors.redundant.alpha_offset_deg[3]', factor: -1}\n");
  ASSERT_EQ(sweep(alpha, dir / "alpha", "--set control.duration_s=2", dir).code, 0);

  for (const auto &[family, folder, column] :
       {std::tuple<std::string, std::string, std::string>{"theta", "theta", "cases[id=4].normal_error_deg"},
        {"alpha", "alpha", "cases[id=3].model_errors.minimal.alpha_offset_deg[0]"}}) {
    const Table pts = readTable(dir / folder / "points.csv");
    ASSERT_EQ(pts.rows.size(), family == "theta" ? 16u : 12u);
    for (std::size_t r = 0; r < pts.rows.size(); ++r) {
      char deg[32];
      std::snprintf(deg, sizeof(deg), "%.1f", std::stod(pts.get(r, column)));
      const std::string k = family + "," + deg + "," + pts.get(r, "array") + "," + pts.get(r, "law") + ",";
      SCOPED_TRACE(k);
      ASSERT_TRUE(map.count(k + "initial") && map.count(k + "desired"));
      expectSameNumber(pts.get(r, "predicted_criterion_initial"), map[k + "initial"], "initial pose");
      expectSameNumber(pts.get(r, "predicted_criterion_desired"), map[k + "desired"], "desired pose");
    }
  }
}
