// SPDX-License-Identifier: GPL-2.0-or-later
// Tests of the vpprox_case executable (issue 4 point 6, issue 5 point 2, issue 6 point 3): run as
// a user would, through the shell, on short runs (1-3 s of simulated time). The path of the
// binary comes from CMake ($<TARGET_FILE:vpprox_case>).
#include <casestudy/vpCaseConfig.h>

#include <gtest/gtest.h>

#include "vpTestCsv.h"
#include "vpTestProcess.h"
#include "vpTestTempDir.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <visp_proximity/sim/vpSceneRenderer.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace
{
using vpprox_test::AppRun;

using vpprox_test::readBytes;

// TempDir of test/common/vpTestTempDir.h, named after this binary.
struct TempDir : vpprox_test::TempDir {
  explicit TempDir(const std::string &name) : vpprox_test::TempDir("app", name) {}
};

// Runs the executable with \p args (already shell-quoted where needed), stdout/stderr captured in
// \p dir; returns the exit status.
AppRun runApp(const std::string &args, const fs::path &dir) { return vpprox_test::runExe(VPPROX_CASE_EXE, args, dir); }

using vpprox_test::Table;
Table readTable(const fs::path &path) { return vpprox_test::readTable(path.string()); }

const std::string kSummaryHeader = "case,array,law,status,final_error_true_m,time_to_converge_s,min_criterion,"
                                   "min_lambda_min,min_min_re_eig,initial_error_true_m,t_end_s,steps,message";

// Every summary row agrees with its CSV: steps = rows, t_end = last t, all CSV fields numbers.
void expectSummaryMatchesCsvs(const fs::path &dir)
{
  const Table sum = readTable(dir / "summary.csv");
  for (std::size_t r = 0; r < sum.rows.size(); ++r) {
    const std::string name = "case" + sum.get(r, "case") + "-" + sum.get(r, "array") + "-" + sum.get(r, "law") + ".csv";
    SCOPED_TRACE(name);
    const Table c = readTable(dir / name);
    ASSERT_EQ(std::to_string(c.rows.size()), sum.get(r, "steps"));
    if (c.rows.empty()) continue;
    for (const auto &row : c.rows) {
      ASSERT_EQ(row.size(), c.header.size());
      for (const std::string &s : row) {
        char *end = nullptr;
        const double x = std::strtod(s.c_str(), &end);
        ASSERT_TRUE(!s.empty() && end == s.c_str() + s.size() && std::isfinite(x)) << "field '" << s << "'";
      }
    }
    EXPECT_NEAR(std::stod(c.rows.back()[0]), std::stod(sum.get(r, "t_end_s")), 1e-9);
  }
}

bool anyFile(const fs::path &dir, const std::string &ext)
{
  if (!fs::exists(dir)) return false;
  for (const auto &e : fs::recursive_directory_iterator(dir))
    if (e.path().extension() == ext) return true;
  return false;
}
}  // namespace

TEST(CaseApp, HelpExitsZero)
{
  const TempDir dir("help");
  const AppRun r = runApp("--help", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  for (const char *opt : {"--case", "--array", "--law", "--all", "--output", "--set", "--render", "--video", "--jobs"})
    EXPECT_NE(r.out.find(opt), std::string::npos) << "--help lists " << opt;
}

TEST(CaseApp, BadOptionsFail)
{
  const TempDir dir("bad-option");
  EXPECT_NE(runApp("--no-such-option", dir).code, 0);
  EXPECT_NE(runApp("--case 1 --array triangle --law new -o '" + (dir / "o").string() + "'", dir).code, 0);
  EXPECT_NE(runApp("--case 1 --array minimal --law fast -o '" + (dir / "o").string() + "'", dir).code, 0);
  const AppRun none = runApp("-o '" + (dir / "o").string() + "'", dir);  // no run selected
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.err.find("--all"), std::string::npos) << none.err;
  EXPECT_FALSE(fs::exists(dir / "o")) << "nothing written";
}

// Issue 4.6 + 6.3: a short headless run with snapshots; the final image shows the robot where the
// CSV says it ended (in 1 s, |e| falls to exp(-0.8) = 45% of e(0): the array moves by ~0.2 m, tens
// of pixels at the renderer's scale).
TEST(CaseApp, ShortRenderedRun)
{
  const TempDir dir("render");
  const fs::path out = dir / "out";
  const AppRun r = runApp("--case 1 --array minimal --law classical --set control.duration_s=1 --render -q -o '" +
                           out.string() + "'",
                       dir);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(out / "case1-minimal-classical.csv"));
  ASSERT_TRUE(fs::exists(out / "summary.csv"));
  EXPECT_EQ(readBytes(out / "summary.csv").substr(0, kSummaryHeader.size()), kSummaryHeader);
  expectSummaryMatchesCsvs(out);
  const Table sum = readTable(out / "summary.csv");
  ASSERT_EQ(sum.rows.size(), 1u);
  EXPECT_EQ(sum.get(0, "steps"), "101") << "1 s at 100 Hz, t = 0 included";

  const fs::path pi = out / "figures" / "case1-minimal-classical-initial.png";
  const fs::path pf = out / "figures" / "case1-minimal-classical-final.png";
  ASSERT_TRUE(fs::exists(pi));
  ASSERT_TRUE(fs::exists(pf));
  EXPECT_GT(fs::file_size(pi), 0u);
  EXPECT_GT(fs::file_size(pf), 0u);
  const cv::Mat a = cv::imread(pi.string(), cv::IMREAD_COLOR), b = cv::imread(pf.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(a.empty()) << "PNG decodes";
  ASSERT_FALSE(b.empty()) << "PNG decodes";
  ASSERT_EQ(a.size(), b.size());
  // Not a blank image: more than one colour.
  double mn = 0.0, mx = 0.0;
  cv::Mat grey;
  cv::extractChannel(a, grey, 0);
  cv::minMaxLoc(grey, &mn, &mx);
  EXPECT_LT(mn, mx);
  // The robot moved in the images, not only the time stamp: the array (F_E, inside its 5 cm body)
  // projects, in the app's default view, at the first row's p_* in the initial image and at the
  // last row's in the final one; the pixels around both points change between the two images, and
  // many pixels change outside the top-right text (time stamp, hit count). Catches a final
  // snapshot of the initial scene with only the time updated.
  const Table c = readTable(out / "case1-minimal-classical.csv");
  ASSERT_EQ(c.rows.size(), 101u);
  const vpSceneRenderer renderer;
  auto at = [&](std::size_t row) {
    return renderer.project({std::stod(c.get(row, "p_x")), std::stod(c.get(row, "p_y")), std::stod(c.get(row, "p_z"))});
  };
  const auto p0 = at(0), p1 = at(c.rows.size() - 1);
  ASSERT_TRUE(p0.has_value() && p1.has_value());
  EXPECT_GT(std::hypot(p1->x - p0->x, p1->y - p0->y), 10.0) << "the array moved by tens of pixels";
  auto changedAround = [&](const cv::Point2d &p) {
    int n = 0;
    for (int y = static_cast<int>(p.y) - 3; y <= static_cast<int>(p.y) + 3; ++y)
      for (int x = static_cast<int>(p.x) - 3; x <= static_cast<int>(p.x) + 3; ++x) {
        if (x < 0 || y < 0 || x >= a.cols || y >= a.rows) continue;
        const cv::Vec3b u = a.at<cv::Vec3b>(y, x), w = b.at<cv::Vec3b>(y, x);
        if (std::max({std::abs(u[0] - w[0]), std::abs(u[1] - w[1]), std::abs(u[2] - w[2])}) > 30) ++n;
      }
    return n;
  };
  EXPECT_GT(changedAround(*p0), 10) << "the array left its initial place " << *p0;
  EXPECT_GT(changedAround(*p1), 10) << "the array is at its final place " << *p1;
  int outsideText = 0;
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x) {
      if (y < 70 && x > a.cols - 260) continue;  // time stamp and hit count
      const cv::Vec3b u = a.at<cv::Vec3b>(y, x), w = b.at<cv::Vec3b>(y, x);
      if (std::max({std::abs(u[0] - w[0]), std::abs(u[1] - w[1]), std::abs(u[2] - w[2])}) > 30) ++outsideText;
    }
  EXPECT_GT(outsideText, 1000) << "pixels changed outside the text";
}

// Config errors: exit 2, the key named on stderr, no CSV and no summary written.
TEST(CaseApp, BadSetExits2AndWritesNothing)
{
  const TempDir dir("bad-set");
  const fs::path out = dir / "out";
  const AppRun r = runApp("--case 1 --array minimal --law classical --set control.lambda=-1 -q -o '" + out.string() + "'", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("control.lambda"), std::string::npos) << r.err;
  EXPECT_FALSE(anyFile(out, ".csv")) << "no CSV, no summary";
  const AppRun unknown = runApp("--all --set control.lamda=1 -q -o '" + out.string() + "'", dir);
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.err.find("control.lamda"), std::string::npos) << unknown.err;
  EXPECT_FALSE(anyFile(out, ".csv"));
}

// A configuration that cannot start (the initial rays miss a 35 cm board): exit 2, no CSV left,
// no summary (no run succeeded).
TEST(CaseApp, InitialPoseSeesNothingExits2AndWritesNothing)
{
  const TempDir dir("initial-miss");
  const fs::path out = dir / "out";
  const AppRun r = runApp("--case 1 --array minimal --law classical --set 'scene.target.size_m=[0.35,0.35]' -q -o '" +
                           out.string() + "'",
                       dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("does not see the target"), std::string::npos) << r.err;
  EXPECT_FALSE(anyFile(out, ".csv"));
}

// Issue 5.2 through the executable: summary.csv records the named status of each run and agrees
// with the CSV files. Case III minimal: the new law reaches a joint limit (paper config); the
// classical one runs the whole 3 s and its status follows the convergence rule on its CSV.
TEST(CaseApp, SummaryRecordsStopStatuses)
{
  const TempDir dir("statuses");
  const fs::path out = dir / "out";
  const AppRun r = runApp("--case 3 --array minimal --all --set control.duration_s=3 -q -j 2 -o '" + out.string() + "'", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  expectSummaryMatchesCsvs(out);
  const Table sum = readTable(out / "summary.csv");
  ASSERT_EQ(sum.rows.size(), 2u);
  std::map<std::string, std::size_t> row;
  for (std::size_t i = 0; i < sum.rows.size(); ++i) row[sum.get(i, "law")] = i;
  ASSERT_EQ(row.count("new"), 1u);
  ASSERT_EQ(row.count("classical"), 1u);
  EXPECT_EQ(sum.get(row["new"], "status"), "joint-limit") << sum.get(row["new"], "message");
  EXPECT_NE(sum.get(row["new"], "message").find("joint"), std::string::npos);

  // classical: converged iff max_i |e_true_i| < threshold over the last hold seconds.
  const vpCaseConfig cfg = loadCaseConfig(std::string(VPPROX_CONFIG_DIR) + "/paper.yaml");
  const Table c = readTable(out / "case3-minimal-classical.csv");
  ASSERT_FALSE(c.rows.empty());
  const double tEnd = std::stod(c.rows.back()[0]);
  bool held = true;
  for (std::size_t k = 0; k < c.rows.size(); ++k) {
    if (std::stod(c.get(k, "t")) < tEnd - cfg.stop.convergence_hold_s + 1e-9) continue;
    for (int i = 1; i <= 3; ++i)
      if (std::fabs(std::stod(c.get(k, "e_true_" + std::to_string(i)))) >= cfg.stop.convergence_threshold_m) held = false;
  }
  EXPECT_EQ(sum.get(row["classical"], "status"), held ? "converged" : "not-converged");

  // A second status through the executable: the rays leave the board (swapped estimated sensors,
  // see test_runner's TargetLostDuringMotion).
  const fs::path out2 = dir / "out2";
  const AppRun r2 = runApp("--case 1 --array minimal --law classical --set control.duration_s=3 "
                        "--set 'cases[id=1].model_errors.minimal.alpha_offset_deg=[40,-40,0]' -q -o '" +
                            out2.string() + "'",
                        dir);
  ASSERT_EQ(r2.code, 0) << r2.err;
  expectSummaryMatchesCsvs(out2);
  const Table sum2 = readTable(out2 / "summary.csv");
  ASSERT_EQ(sum2.rows.size(), 1u);
  EXPECT_EQ(sum2.get(0, "status"), "target-lost") << sum2.get(0, "message");
}

// The thread pool does not change the results: --jobs 1 and --jobs 2 give the same bytes.
TEST(CaseApp, JobsDoNotChangeTheResults)
{
  const TempDir dir("jobs");
  const std::string common = "--case 2 --all --set control.duration_s=1 -q ";
  ASSERT_EQ(runApp(common + "-j 1 -o '" + (dir / "j1").string() + "'", dir).code, 0);
  ASSERT_EQ(runApp(common + "-j 2 -o '" + (dir / "j2").string() + "'", dir).code, 0);
  int files = 0;
  for (const auto &e : fs::directory_iterator(dir / "j1")) {
    if (e.path().extension() != ".csv") continue;
    ++files;
    EXPECT_TRUE(readBytes(e.path()) == readBytes(dir / "j2" / e.path().filename())) << e.path().filename();
  }
  EXPECT_EQ(files, 5) << "4 runs + summary";
}

// Values of the command line that did nothing or something else than asked: refused (exit 2),
// nothing written.
TEST(CaseApp, BadCommandLineValuesAreRefused)
{
  const TempDir dir("bad-cli");
  const fs::path out = dir / "out";
  for (const std::string video : {"nan", "inf", "-inf", "0", "1e9", "''"}) {
    const AppRun r = runApp("--case 1 --array minimal --law new --video " + video + " -q -o '" + out.string() + "'", dir);
    EXPECT_EQ(r.code, 2) << video << ": " << r.err;
    EXPECT_NE(r.err.find("--video"), std::string::npos) << r.err;
  }
  const AppRun r = runApp("--case 1 --array minimal --law new -q -o ''", dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("-o ''"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(dir / "results")) << "-o '' meant ./results";
}

// One meaning per number: summary.csv's time_to_converge_s only for a converged run. Case 4,
// minimal array, classical law (the paper's configuration): the error ends below the threshold
// but not for the whole hold time (not-converged; main wrote 9.51 there).
TEST(CaseApp, TimeToConvergeOnlyForConvergedRuns)
{
  const TempDir dir("ttc");
  const fs::path out = dir / "out";
  const AppRun r = runApp("--case 4 --array minimal --law classical -q -o '" + out.string() + "'", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Table sum = readTable(out / "summary.csv");
  ASSERT_EQ(sum.rows.size(), 1u);
  EXPECT_EQ(sum.get(0, "status"), "not-converged");
  EXPECT_EQ(sum.get(0, "time_to_converge_s"), "");
}
