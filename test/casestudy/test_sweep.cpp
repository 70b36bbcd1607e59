// SPDX-License-Identifier: GPL-2.0-or-later
// Tests of vpprox_sweep (issue 13 items 2, 3, 5): the sweep file's validation (one test per rule,
// through the executable: exit 2, the message names the file and the key, nothing written), the
// independence of the results from --jobs, resuming after a killed run, a sweep point against the
// single vpprox_case run of the same configuration (both plants), and the predictions against
// vpprox_stability_map. Short runs on the kinematic plant unless the Panda is the point.
#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpSweep.h>

#include <gtest/gtest.h>

#include "vpTestCsv.h"
#include "vpTestProcess.h"
#include "vpTestTempDir.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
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
                 {"key 'sweep.axes[0]'", "cases[id=4].normal_eror_deg", "refused by the configuration",
                  "did you mean"}},
        BadSweep{"bad-axis-value",
                 "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: cases[id=4].normal_error_deg\n"
                 "      values: [0, 95]\n",
                 {"key 'sweep.axes[0]'", "value 95", "sweep.axes[0].values[1]", "out of range"}},
        BadSweep{"bad-range-start",
                 "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: control.lambda\n"
                 "      range: {start: -1, stop: 1, count: 3}\n",
                 {"key 'sweep.axes[0]'", "sweep.axes[0].range.start", "control.lambda", "out of range"}},
        BadSweep{"bad-linked-key",
                 "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: cases[id=4].normal_error_deg\n"
                 "      values: [0, 10]\n      linked: [{key: initial.rx_dg, factor: 1}]\n",
                 {"key 'sweep.axes[0]'", "initial.rx_dg", "refused by the configuration"}},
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
                                        "t_end_s", "message"};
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
  ASSERT_EQ(sweep(file, out, "--set control.duration_s=2 --set cases[id=4].normal_error_deg=5", dir).code, 0);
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
