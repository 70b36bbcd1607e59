// SPDX-License-Identifier: GPL-2.0-or-later
// The runner's numbers checked for value (issue 14, items 2-4): each quantity the README's results
// table and results/REPORT.md are made of is recomputed here from the run's own CSV by an
// independent route (the README's rules written out, vpProximityStability, vpPandaModel's forward
// kinematics, the analytic ray/plane intersection), the latency and sampling period are run end to
// end with the age of every sample asserted, the noise model is tested for its distribution, and
// every stop path is provoked once.
#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCaseRunner.h>
#include <casestudy/vpCaseScene.h>

#include <visp_proximity/vpProximityStability.h>
#include <visp_proximity/sim/vpPandaModel.h>

#include <gtest/gtest.h>

#include "vpTestCaseStudy.h"
#include "vpTestTempDir.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using vpprox_test::CsvTable;
using vpprox_test::paperConfig;
using vpprox_test::readCsvTable;
using vpprox_test::runSpec;

namespace
{
struct TempDir : vpprox_test::TempDir {
  explicit TempDir(const std::string &name) : vpprox_test::TempDir("runner-values", name) {}
};

const vpCasePlantKind kBullet = vpCasePlantKind::bullet, kKinematic = vpCasePlantKind::kinematic;

double maxAbsTrueError(const CsvTable &c, std::size_t r)
{
  return std::max({std::fabs(c.at(r, "e_true_1")), std::fabs(c.at(r, "e_true_2")), std::fabs(c.at(r, "e_true_3"))});
}

double trueErrorNorm(const CsvTable &c, std::size_t r)
{
  return std::sqrt(c.at(r, "e_true_1") * c.at(r, "e_true_1") + c.at(r, "e_true_2") * c.at(r, "e_true_2") +
                   c.at(r, "e_true_3") * c.at(r, "e_true_3"));
}

/* The README's rule, written out from the CSV: time_to_converge_s is the first logged time after
   which every |e_true_i| stays below the threshold (the first row's time when no row is above;
   none when the last row is above). */
std::optional<double> timeToConvergeFromCsv(const CsvTable &c, double threshold)
{
  std::optional<std::size_t> lastAbove;
  for (std::size_t r = 0; r < c.size(); ++r)
    if (maxAbsTrueError(c, r) >= threshold) lastAbove = r;
  if (!lastAbove) return c.size() ? std::optional<double>(c.at(0, "t")) : std::nullopt;
  if (*lastAbove + 1 >= c.size()) return std::nullopt;
  return c.at(*lastAbove + 1, "t");
}

/* The README's convergence status: the run lasted its duration and every |e_true_i| stayed below
   the threshold during the last hold seconds, i.e. from time_to_converge_s to the end is at least
   the hold (the hold counted from the first sample below). */
bool convergedFromCsv(const CsvTable &c, const vpCaseConfig &cfg)
{
  const std::optional<double> ttc = timeToConvergeFromCsv(c, cfg.stop.convergence_threshold_m);
  return ttc && c.size() && c.at(c.size() - 1, "t") - *ttc >= cfg.stop.convergence_hold_s - 1e-9;
}

std::string summaryField(const fs::path &path, std::size_t field)
{
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  const std::vector<std::string> f = vpprox_test::splitCsvLine(line);
  return field < f.size() ? f[field] : std::string("<missing>");
}

vpColVector rowVector(const CsvTable &c, std::size_t r, const std::string &prefix, int n, int first = 1)
{
  vpColVector v(static_cast<unsigned>(n));
  for (int i = 0; i < n; ++i) v[static_cast<unsigned>(i)] = c.at(r, prefix, first + i);
  return v;
}

vpColVector rowVector3(const CsvTable &c, std::size_t r, const std::string &prefix)
{
  vpColVector v(3);
  v[0] = c.at(r, prefix + "x");
  v[1] = c.at(r, prefix + "y");
  v[2] = c.at(r, prefix + "z");
  return v;
}

int ms(double t) { return static_cast<int>(std::lround(t * 1000.0)); }
}  // namespace

// ------------------------------------------------------------------------------------------------
// Convergence rule and time to converge (issue 14, item 2)
// ------------------------------------------------------------------------------------------------

/* Case I, minimal array, classical law, the Panda, the paper's 10 s: the run converges (README
   table) and its time_to_converge_s is the README's rule applied to its own CSV. The same run cut
   just after its convergence time (the trajectory is the same: same configuration and seed) must
   not be converged: catches a rule that checks only the last sample (that run ends below the
   threshold) and a time to converge taken from the last sample above instead of the first below. */
TEST(RunnerValuesConvergence, TimeToConvergeIsTheRuleAppliedToTheCsv)
{
  const TempDir dir("converge");
  const vpCaseConfig cfg = paperConfig();
  const fs::path csv = dir / "run.csv";
  const vpRunResult res = runCase(cfg, runSpec(1, "minimal", vpCaseLaw::classical, kBullet, csv.string()));
  const CsvTable c = readCsvTable(csv.string());
  ASSERT_EQ(c.size(), static_cast<std::size_t>(res.steps));
  ASSERT_EQ(res.status, vpRunStatus::Converged) << res.message;
  const std::optional<double> ttc = timeToConvergeFromCsv(c, cfg.stop.convergence_threshold_m);
  ASSERT_TRUE(ttc.has_value()) << "the CSV never stays below the threshold";
  ASSERT_TRUE(res.timeToConverge.has_value());
  EXPECT_NEAR(*res.timeToConverge, *ttc, 1e-9);
  EXPECT_GT(*ttc, 1.0) << "starts above the threshold (e(0) = " << res.initialErrorTrue << " m)";
  EXPECT_TRUE(convergedFromCsv(c, cfg));
  // The summary prints it (%.9g).
  writeSummary((dir / "summary.csv").string(), {res});
  EXPECT_NEAR(std::stod(summaryField(dir / "summary.csv", 5)), *ttc, 1e-9);

  // Cut 0.5 s after convergence: ends below the threshold, but not for the hold: not converged.
  vpCaseConfig cut = cfg;
  char buf[64];
  std::snprintf(buf, sizeof(buf), "control.duration_s=%.2f", *ttc + 0.5);
  applyOverride(cut, buf);
  const vpRunResult rc = runCase(cut, runSpec(1, "minimal", vpCaseLaw::classical, kBullet, (dir / "cut.csv").string()));
  const CsvTable cc = readCsvTable((dir / "cut.csv").string());
  ASSERT_FALSE(cc.size() == 0);
  EXPECT_LT(maxAbsTrueError(cc, cc.size() - 1), cfg.stop.convergence_threshold_m) << "the cut run ends below";
  EXPECT_EQ(rc.status, vpRunStatus::NotConverged) << rc.message;
  EXPECT_FALSE(convergedFromCsv(cc, cfg));
  // One meaning per number: a run that is not converged has no time to converge (the same
  // trajectory entered the band at *ttc, which the CSV shows).
  EXPECT_FALSE(rc.timeToConverge.has_value()) << "time to converge of a not-converged run";
  EXPECT_NEAR(timeToConvergeFromCsv(cc, cfg.stop.convergence_threshold_m).value_or(-1.0), *ttc, 1e-9)
      << "same trajectory, same entry into the band";
  // Cut exactly one hold after convergence: converged.
  vpCaseConfig hold = cfg;
  std::snprintf(buf, sizeof(buf), "control.duration_s=%.2f", *ttc + cfg.stop.convergence_hold_s);
  applyOverride(hold, buf);
  const vpRunResult rh = runCase(hold, runSpec(1, "minimal", vpCaseLaw::classical, kBullet, {}));
  EXPECT_EQ(rh.status, vpRunStatus::Converged) << rh.message;
}

/* The two uses of the convergence rule agree: with stop.end_on_convergence the converging run of
   the test above stops at t_stop = time_to_converge + hold (the hold counted from the first sample
   below, as the README's rule), converged. The same run ended by its duration at t_stop must be
   converged, and at t_stop - T (one control period short of the hold: the sample at
   t_stop - T - hold is above the threshold) not converged, as end_on_convergence did not stop it
   there. */
TEST(RunnerValuesConvergence, EndOfDurationAgreesWithEndOnConvergence)
{
  const vpCaseConfig cfg = paperConfig({"stop.end_on_convergence=true"});
  const vpRunResult early = runCase(cfg, runSpec(1, "minimal", vpCaseLaw::classical, kBullet, {}));
  ASSERT_EQ(early.status, vpRunStatus::Converged) << early.message;
  ASSERT_TRUE(early.timeToConverge.has_value());
  const double tStop = early.tEnd, T = cfg.control.period_s;
  EXPECT_NEAR(tStop - *early.timeToConverge, cfg.stop.convergence_hold_s, 1e-9) << "stops one hold after convergence";
  char buf[64];
  for (const double duration : {tStop, tStop - T}) {
    vpCaseConfig cut = paperConfig();
    std::snprintf(buf, sizeof(buf), "control.duration_s=%.2f", duration);
    applyOverride(cut, buf);
    const vpRunResult r = runCase(cut, runSpec(1, "minimal", vpCaseLaw::classical, kBullet, {}));
    const bool held = duration - *early.timeToConverge >= cfg.stop.convergence_hold_s - 1e-9;
    // A time to converge only for a converged run (one meaning per number).
    EXPECT_EQ(r.timeToConverge.has_value(), held) << buf;
    if (r.timeToConverge) {
      EXPECT_NEAR(*r.timeToConverge, *early.timeToConverge, 1e-9) << buf;
    }
    EXPECT_EQ(r.status, held ? vpRunStatus::Converged : vpRunStatus::NotConverged)
        << buf << ": " << r.message << (held ? "" : "\nthe run held below the threshold for hold - T only: the status at the end of the duration "
                                "(vpClosedLoop::finish) disagrees with the end_on_convergence rule, which did not stop "
                                "the same run at this time");
  }
}

/* Issue 14 "A bug": a run whose noise-free error is below the threshold from its first sample (the
   initial pose is the desired one) has time_to_converge_s = 0 (not -0.99); with
   stop.end_on_convergence it ends at t = 1.00 s, after the full hold counted from the first sample
   (101 samples), not after 2 samples. With a latency the first logged sample is at t = latency and
   the hold counts from it. */
TEST(RunnerValuesConvergence, StartConvergedRegression)
{
  const TempDir dir("start-converged");
  const std::vector<std::string> start = {"initial.distance_m=0.2", "initial.rx_deg=0", "initial.rz_deg=0",
                                          "control.duration_s=3"};
  struct Variant {
    const char *name;
    std::vector<std::string> sets;
    double t0, tEnd;
  };
  const Variant variants[] = {{"plain", {}, 0.0, 3.0},
                              {"end-on-convergence", {"stop.end_on_convergence=true"}, 0.0, 1.0},
                              {"latency", {"stop.end_on_convergence=true", "sensors.latency_s=0.02"}, 0.02, 1.02}};
  for (const Variant &v : variants) {
    SCOPED_TRACE(v.name);
    std::vector<std::string> sets = start;
    sets.insert(sets.end(), v.sets.begin(), v.sets.end());
    const vpCaseConfig cfg = paperConfig(sets);
    const fs::path csv = dir / (std::string(v.name) + ".csv");
    const vpRunResult res = runCase(cfg, runSpec(1, "minimal", vpCaseLaw::classical, kBullet, csv.string()));
    const CsvTable c = readCsvTable(csv.string());
    ASSERT_GE(c.size(), 2u);
    EXPECT_EQ(res.status, vpRunStatus::Converged) << res.message;
    for (std::size_t r = 0; r < c.size(); ++r)
      ASSERT_LT(maxAbsTrueError(c, r), cfg.stop.convergence_threshold_m) << "row " << r << ": starts and stays below";
    EXPECT_NEAR(c.at(0, "t"), v.t0, 1e-12) << "first logged sample";
    ASSERT_TRUE(res.timeToConverge.has_value());
    EXPECT_NEAR(*res.timeToConverge, v.t0, 1e-12) << "converged from the first logged sample";
    EXPECT_GE(*res.timeToConverge, 0.0);
    EXPECT_NEAR(res.tEnd, v.tEnd, 1e-9);
    EXPECT_EQ(res.steps, static_cast<int>(std::lround((v.tEnd - v.t0) / cfg.control.period_s)) + 1);
    writeSummary((dir / (std::string(v.name) + "-summary.csv")).string(), {res});
    EXPECT_NEAR(std::stod(summaryField(dir / (std::string(v.name) + "-summary.csv"), 5)), v.t0, 1e-12);
  }
}

// ------------------------------------------------------------------------------------------------
// Logged criterion and lambda_min (issue 14, item 2)
// ------------------------------------------------------------------------------------------------

namespace
{
/* Recomputes criterion and lambda_min of every row through vpProximityStability: the true model
   from the logged delta_true_*, n_* and the true extrinsics, the estimated model from the logged
   delta_* (or delta* with control.interaction=desired), nhat_* and the estimated extrinsics of the
   configuration; M_p (eq. 28) or M_n (eq. 29), then eq. (16)-(18). Returns the largest difference. */
double criterionDifference(const CsvTable &c, const vpCaseConfig &cfg, int caseId, const std::string &array, vpCaseLaw law,
                           double *minCriterion)
{
  const vpCaseArrayConfig &a = cfg.array(array);
  const vpProximityArray trueArray = vpCaseScene::makeArray(a, a.sensors);
  const vpProximityArray estArray = vpCaseScene::makeArray(a, cfg.caseById(caseId).estimatedExtrinsics(a));
  const int N = static_cast<int>(a.sensors.size());
  const vpColVector deltaStar = trueArray.desiredReadings(cfg.desired_distance_m);
  double worst = 0.0;
  *minCriterion = INFINITY;
  for (std::size_t r = 0; r < c.size(); ++r) {
    const vpProximityModel trueModel{trueArray, rowVector(c, r, "delta_true_", N), rowVector3(c, r, "n_")};
    const vpProximityModel estModel{estArray,
                                    cfg.control.interaction == vpCaseInteraction::desired ? deltaStar
                                                                                           : rowVector(c, r, "delta_", N),
                                    rowVector3(c, r, "nhat_")};
    const vpMatrix M = law == vpCaseLaw::classical ? vpProximityStability::closedLoopClassical(trueModel, estModel)
                                                   : vpProximityStability::closedLoopNew(trueModel, estModel);
    const vpStabilityResult s = vpProximityStability::analyse(M);
    worst = std::max({worst, std::fabs(s.criterion - c.at(r, "criterion")), std::fabs(s.lambdaMin - c.at(r, "lambda_min"))});
    *minCriterion = std::min(*minCriterion, s.criterion);
  }
  return worst;
}
}  // namespace

/* Case II (all model errors) and case IV (theta = 27 deg), both laws, 3 s on the Panda: every row's
   criterion and lambda_min equal the recomputation to 1e-9 (the same quantities by another route;
   they agree to ~1e-15). Catches a criterion computed from the estimated model (M = I, criterion 1:
   case IV's 0.0124 becomes 1), from the measured instead of the noise-free readings, with the
   estimated normal in the true model, or with the other law's inverse. */
TEST(RunnerValuesCriterion, EveryRowRecomputedThroughProximityStability)
{
  const TempDir dir("criterion");
  const vpCaseConfig cfg = paperConfig({"control.duration_s=3"});
  struct Run {
    int caseId;
    const char *array;
    vpCaseLaw law;
  };
  for (const Run run : {Run{2, "minimal", vpCaseLaw::classical}, Run{2, "redundant", vpCaseLaw::newLaw},
                        Run{4, "minimal", vpCaseLaw::classical}, Run{4, "redundant", vpCaseLaw::newLaw}}) {
    const std::string name = "case" + std::to_string(run.caseId) + "-" + run.array + "-" + toString(run.law);
    SCOPED_TRACE(name);
    const fs::path csv = dir / (name + ".csv");
    const vpRunResult res = runCase(cfg, runSpec(run.caseId, run.array, run.law, kBullet, csv.string()));
    const CsvTable c = readCsvTable(csv.string());
    ASSERT_EQ(c.size(), 301u) << res.message;
    double minCrit = 0.0;
    const double d = criterionDifference(c, cfg, run.caseId, run.array, run.law, &minCrit);
    std::printf("[ info ] %-26s min criterion %.4f, largest |difference| %.3g\n", name.c_str(), minCrit, d);
    EXPECT_LE(d, 1e-9);
    EXPECT_NEAR(res.minCriterion, minCrit, 1e-9);
    EXPECT_LT(minCrit, 0.99) << "model errors: M != I";
  }
}

// ------------------------------------------------------------------------------------------------
// Pose columns and the printed numbers (issue 14, item 2)
// ------------------------------------------------------------------------------------------------

/* p_* and tu_* of every row are the forward kinematics of the logged q_* (vpPandaModel, the
   configuration's model file) times the mount flMe of the scene: to 1e-12 m and rad. Catches a
   pose logged from another instant than q, without the mount, or with the columns mixed up. */
TEST(RunnerValuesCsv, PoseColumnsAreTheForwardKinematicsOfTheJoints)
{
  const TempDir dir("fk");
  const vpCaseConfig cfg = paperConfig({"control.duration_s=2"});
  const vpCaseScene scene(cfg);
  const vpPandaModel model = vpPandaModel::load(std::string(VPPROX_SOURCE_DIR) + "/" + cfg.robot.model_file);
  const fs::path csv = dir / "run.csv";
  runCase(cfg, runSpec(2, "redundant", vpCaseLaw::classical, kBullet, csv.string()));
  const CsvTable c = readCsvTable(csv.string());
  ASSERT_EQ(c.size(), 201u);
  double worst = 0.0;
  for (std::size_t r = 0; r < c.size(); ++r) {
    const vpHomogeneousMatrix fMe = model.get_fMflange(rowVector(c, r, "q_", 7)) * scene.flMe();
    const vpThetaUVector tu(fMe);
    const char *p[3] = {"p_x", "p_y", "p_z"}, *u[3] = {"tu_x", "tu_y", "tu_z"};
    for (unsigned i = 0; i < 3; ++i) {
      worst = std::max({worst, std::fabs(fMe[i][3] - c.at(r, p[i])), std::fabs(tu[i] - c.at(r, u[i]))});
      ASSERT_NEAR(c.at(r, p[i]), fMe[i][3], 1e-12) << "row " << r << " " << p[i];
      ASSERT_NEAR(c.at(r, u[i]), tu[i], 1e-12) << "row " << r << " " << u[i];
    }
  }
  std::printf("[ info ] FK of the logged q vs the logged pose: largest difference %.3g\n", worst);
  // The pose moved (the check is not on a constant).
  EXPECT_GT(std::fabs(c.at(0, "p_x") - c.at(c.size() - 1, "p_x")) + std::fabs(c.at(0, "tu_x") - c.at(c.size() - 1, "tu_x")),
            0.01);
}

/* Every number printed in a run's CSV reads back to a double that std::to_chars prints as the same
   text (the shortest exact form of the README), and strtod reads the same double. Both plants, a
   run with noise. Catches %.9g or %.17g printing, a locale-dependent printf, a lossy conversion. */
TEST(RunnerValuesCsv, PrintedNumbersReadBackExactly)
{
  const TempDir dir("round-trip");
  const vpCaseConfig cfg = paperConfig({"control.duration_s=1"});
  for (vpCasePlantKind plant : {kBullet, kKinematic}) {
    SCOPED_TRACE(toString(plant));
    const fs::path csv = dir / (std::string(toString(plant)) + ".csv");
    runCase(cfg, runSpec(4, "redundant", vpCaseLaw::newLaw, plant, csv.string()));
    const CsvTable c = readCsvTable(csv.string());
    ASSERT_EQ(c.size(), 101u);
    std::size_t fields = 0;
    for (std::size_t r = 0; r < c.size(); ++r)
      for (std::size_t j = 0; j < c.text[r].size(); ++j) {
        const std::string &s = c.text[r][j];
        const double x = c.rows[r][j];
        char buf[64];
        const std::to_chars_result w = std::to_chars(buf, buf + sizeof(buf), x);
        ASSERT_EQ(w.ec, std::errc());
        ASSERT_EQ(std::string(buf, w.ptr), s) << "row " << r << " column " << c.header[j];
        ASSERT_EQ(std::strtod(s.c_str(), nullptr), x) << "row " << r << " column " << c.header[j];
        ++fields;
      }
    EXPECT_EQ(fields, 101u * c.header.size());
  }
}

// ------------------------------------------------------------------------------------------------
// Latency and sampling period in the loop (issue 14, item 3)
// ------------------------------------------------------------------------------------------------

namespace
{
/* With noise off, the measured reading of the row at t is the noise-free reading of the pose at the
   sample it uses: the newest sample with sampleTime <= t - latency, samples on the grid k Ts from
   t = 0. The noise-free reading at a sample instant s is the delta_true of the row at s (the same
   ray cast at the same pose: equal bits), or the initial readings when s is before the first row
   (the plant holds still until the first delayed sample; exact at s = 0, 1e-12 m later on the
   Panda at rest). delta_true of every row is the analytic reading of its logged pose (1e-12 m).
   Returns the number of rows whose sample is exactly latency old (grid instants). */
int checkSampleAges(const CsvTable &c, const vpRunResult &res, const vpCaseConfig &cfg, const std::string &array,
                    int latencyMs, int samplingMs, bool kinematic)
{
  const vpCaseArrayConfig &a = cfg.array(array);
  const vpProximityArray trueArray = vpCaseScene::makeArray(a, a.sensors);
  const vpCaseScene scene(cfg, false);
  const int N = static_cast<int>(a.sensors.size());
  std::map<int, std::size_t> rowAt;
  for (std::size_t r = 0; r < c.size(); ++r) rowAt[ms(c.at(r, "t"))] = r;
  EXPECT_EQ(ms(c.at(0, "t")), latencyMs) << "the first logged row is at the first delayed sample";
  int exactAge = 0;
  for (std::size_t r = 0; r < c.size(); ++r) {
    const int t = ms(c.at(r, "t"));
    EXPECT_EQ(t, latencyMs + static_cast<int>(r) * ms(cfg.control.period_s)) << "row " << r;
    const int s = (t - latencyMs) / samplingMs * samplingMs;  // t >= latency: floor
    if (s == t - latencyMs) ++exactAge;
    // delta_true: the analytic reading of the logged pose.
    const std::vector<std::optional<double>> ref =
        vpprox_test::analyticReadings(trueArray, vpprox_test::poseOfRow(c, r), scene.fMt(), scene.targetWidth(), scene.targetHeight());
    for (int i = 0; i < N; ++i) {
      const std::size_t ui = static_cast<std::size_t>(i);
      if (!ref[ui].has_value()) {
        ADD_FAILURE() << "row " << r << " sensor " << i + 1 << ": the analytic ray misses the board";
        continue;
      }
      EXPECT_NEAR(c.at(r, "delta_true_", i + 1), *ref[ui], 1e-12) << "row " << r << " sensor " << i + 1;
      double sampled;
      double tol = 0.0;
      if (rowAt.count(s)) {
        sampled = c.at(rowAt[s], "delta_true_", i + 1);
      } else {
        EXPECT_LT(s, latencyMs) << "row " << r << ": sample at " << s << " ms has no row";
        sampled = res.initialReadings.at(ui);
        tol = (s == 0 || kinematic) ? 0.0 : 1e-12;
      }
      EXPECT_NEAR(c.at(r, "delta_", i + 1), sampled, tol)
          << "row " << r << " (t = " << t << " ms) sensor " << i + 1 << ": expected the sample of " << s << " ms";
    }
  }
  return exactAge;
}
}  // namespace

/* Latency 0.02 s, sampling period 0.03 s, and both, on both plants, noise off, 2 s of case I:
   the first row is at t = latency and each row's measured readings are the noise-free readings of
   the sample of the right age, checked exactly (including the rows whose sample is exactly
   latency old, where an off-by-one in the time comparison would take the previous one). */
TEST(RunnerValuesLatency, SampleAgesAreExact)
{
  const TempDir dir("latency");
  struct Timing {
    int latencyMs, samplingMs;
  };
  for (const Timing tm : {Timing{20, 10}, Timing{0, 30}, Timing{20, 30}})
    for (vpCasePlantKind plant : {kBullet, kKinematic}) {
      const std::string name = "L" + std::to_string(tm.latencyMs) + "-Ts" + std::to_string(tm.samplingMs) + "-" + toString(plant);
      SCOPED_TRACE(name);
      char l[64], s[64];
      std::snprintf(l, sizeof(l), "sensors.latency_s=%g", tm.latencyMs / 1000.0);
      std::snprintf(s, sizeof(s), "sensors.sampling_period_s=%g", tm.samplingMs / 1000.0);
      const vpCaseConfig cfg = paperConfig({"control.duration_s=2", "sensors.noise_amplitude_m=0", l, s});
      const fs::path csv = dir / (name + ".csv");
      const vpRunResult res = runCase(cfg, runSpec(1, "redundant", vpCaseLaw::classical, plant, csv.string()));
      const CsvTable c = readCsvTable(csv.string());
      ASSERT_EQ(res.status, vpRunStatus::NotConverged) << res.message;
      ASSERT_EQ(c.size(), static_cast<std::size_t>(res.steps));
      ASSERT_EQ(c.size(), static_cast<std::size_t>((2000 - tm.latencyMs) / 10 + 1));
      const int exact = checkSampleAges(c, res, cfg, "redundant", tm.latencyMs, tm.samplingMs, plant == kKinematic);
      EXPECT_GE(exact, static_cast<int>(c.size()) * 10 / tm.samplingMs - 1) << "rows at grid instants";
      EXPECT_NEAR(res.initialErrorTrue, std::sqrt(c.at(0, "e_true_1") * c.at(0, "e_true_1") + c.at(0, "e_true_2") * c.at(0, "e_true_2") +
                                                      c.at(0, "e_true_3") * c.at(0, "e_true_3")),
                  1e-15)
          << "e(0) is the first logged row's";
    }
}

/* With noise, a sample's draw is held as long as the sample is the output: rows that use the same
   sample have the same measured readings, rows that use another sample have other ones, and the
   measured reading is within a of the noise-free reading of its sample. */
TEST(RunnerValuesLatency, NoiseIsDrawnOncePerSample)
{
  const TempDir dir("latency-noise");
  const vpCaseConfig cfg = paperConfig({"control.duration_s=2", "sensors.latency_s=0.02", "sensors.sampling_period_s=0.03"});
  const fs::path csv = dir / "run.csv";
  const vpRunResult res = runCase(cfg, runSpec(1, "redundant", vpCaseLaw::classical, kKinematic, csv.string()));
  const CsvTable c = readCsvTable(csv.string());
  ASSERT_GE(c.size(), 100u) << res.message;
  std::map<int, std::size_t> rowAt;
  for (std::size_t r = 0; r < c.size(); ++r) rowAt[ms(c.at(r, "t"))] = r;
  const double a = cfg.sensors.noise_amplitude_m;
  for (std::size_t r = 1; r < c.size(); ++r) {
    const int s = (ms(c.at(r, "t")) - 20) / 30 * 30, sPrev = (ms(c.at(r - 1, "t")) - 20) / 30 * 30;
    for (int i = 1; i <= 4; ++i) {
      if (s == sPrev)
        EXPECT_EQ(c.at(r, "delta_", i), c.at(r - 1, "delta_", i)) << "row " << r << ": same sample, same reading";
      else
        EXPECT_NE(c.at(r, "delta_", i), c.at(r - 1, "delta_", i)) << "row " << r << ": a new sample, a new draw";
      const double truth = rowAt.count(s) ? c.at(rowAt[s], "delta_true_", i) : res.initialReadings.at(static_cast<std::size_t>(i - 1));
      EXPECT_LE(std::fabs(c.at(r, "delta_", i) - truth), a) << "row " << r;
    }
  }
}

/* Case I with a latency of 0.02 s (lambda tau = 0.016, far inside the stability margin of a delayed
   first-order loop) converges on the Panda in the paper's 10 s. */
TEST(RunnerValuesLatency, CaseIWithLatencyConverges)
{
  const vpCaseConfig cfg = paperConfig({"sensors.latency_s=0.02"});
  const vpRunResult res = runCase(cfg, runSpec(1, "minimal", vpCaseLaw::classical, kBullet, {}));
  EXPECT_EQ(res.status, vpRunStatus::Converged) << res.message;
  ASSERT_TRUE(res.timeToConverge.has_value());
  EXPECT_LT(*res.timeToConverge, 9.0);
  EXPECT_NEAR(res.tEnd, 10.0, 1e-9);
  EXPECT_EQ(res.steps, 999);
}

// ------------------------------------------------------------------------------------------------
// Noise model (issue 14, item 3)
// ------------------------------------------------------------------------------------------------

/* The measured readings are the noise-free ones plus independent U[-a, a] draws: over a 60 s case I
   run of the redundant array on the kinematic plant (6001 scans x 4 sensors, each scan sampled at
   its row: w = delta - delta_true),
   - shape: the Kolmogorov-Smirnov statistic D of all n = 24004 draws against U[-a, a] is below
     the critical value at significance alpha = 1e-3, D_crit = sqrt(-ln(alpha/2) / 2) / sqrt(n)
     (Kolmogorov's limit distribution, accurate to < 1 % for n > 100): 0.0126;
   - independence across sensors (the 6 pairwise correlations within a scan) and across steps (the
     4 lag-1 autocorrelations): under independence each sample correlation is ~N(0, 1/m), m = 6001;
     10 statistics at a family-wise alpha = 1e-3 (Bonferroni, 1e-4 each, two-sided z = 3.89) give
     |r| <= 3.89 / sqrt(m) = 0.050.
   A draw shared by the sensors of a scan has r = 1, a draw kept for two scans a lag-1 r = 0.5; a
   Gaussian or a triangular draw of the same support fails D (0.07 and 0.1). */
TEST(RunnerValuesNoise, UniformIndependentAcrossSensorsAndSteps)
{
  const TempDir dir("noise");
  const vpCaseConfig cfg = paperConfig({"control.duration_s=60"});
  const fs::path csv = dir / "run.csv";
  const vpRunResult res = runCase(cfg, runSpec(1, "redundant", vpCaseLaw::classical, kKinematic, csv.string()));
  const CsvTable c = readCsvTable(csv.string());
  ASSERT_EQ(c.size(), 6001u) << res.message;
  const int N = 4;
  const double a = cfg.sensors.noise_amplitude_m;
  std::vector<std::vector<double>> w(N, std::vector<double>(c.size()));
  std::vector<double> all;
  for (std::size_t r = 0; r < c.size(); ++r)
    for (int i = 0; i < N; ++i) {
      const double x = c.at(r, "delta_", i + 1) - c.at(r, "delta_true_", i + 1);
      ASSERT_LE(std::fabs(x), a * (1 + 1e-9)) << "row " << r;
      w[static_cast<std::size_t>(i)][r] = x;
      all.push_back(x);
    }
  std::sort(all.begin(), all.end());
  const double n = static_cast<double>(all.size());
  double D = 0.0;
  for (std::size_t k = 0; k < all.size(); ++k) {
    const double F = std::clamp((all[k] + a) / (2.0 * a), 0.0, 1.0);
    D = std::max({D, (k + 1) / n - F, F - k / n});
  }
  const double alpha = 1e-3;
  const double dCrit = std::sqrt(-std::log(alpha / 2.0) / 2.0) / std::sqrt(n);
  const double m = static_cast<double>(c.size());
  const double rCrit = 3.8906 / std::sqrt(m);  // Phi^-1(1 - 1e-4 / 2)
  auto corr = [](const std::vector<double> &x, const std::vector<double> &y, std::size_t lag) {
    const std::size_t len = x.size() - lag;
    double mx = 0, my = 0;
    for (std::size_t k = 0; k < len; ++k) {
      mx += x[k];
      my += y[k + lag];
    }
    mx /= len;
    my /= len;
    double sxy = 0, sxx = 0, syy = 0;
    for (std::size_t k = 0; k < len; ++k) {
      sxy += (x[k] - mx) * (y[k + lag] - my);
      sxx += (x[k] - mx) * (x[k] - mx);
      syy += (y[k + lag] - my) * (y[k + lag] - my);
    }
    return sxy / std::sqrt(sxx * syy);
  };
  double worstCross = 0.0, worstLag = 0.0;
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t j = i + 1; j < N; ++j) {
      const double r = corr(w[i], w[j], 0);
      worstCross = std::max(worstCross, std::fabs(r));
      EXPECT_LE(std::fabs(r), rCrit) << "sensors " << i + 1 << " and " << j + 1 << " correlated within a scan";
    }
    const double r1 = corr(w[i], w[i], 1);
    worstLag = std::max(worstLag, std::fabs(r1));
    EXPECT_LE(std::fabs(r1), rCrit) << "sensor " << i + 1 << ": lag-1 autocorrelation";
  }
  std::printf("[ info ] noise: KS D = %.4f (critical %.4f at alpha = 1e-3, n = %.0f); |r| across sensors <= %.4f, "
              "lag-1 <= %.4f (critical %.4f)\n",
              D, dCrit, n, worstCross, worstLag, rCrit);
  EXPECT_LE(D, dCrit) << "not uniform on [-a, a]";
}

// ------------------------------------------------------------------------------------------------
// Stop paths (issue 14, item 4): one provoked run each
// ------------------------------------------------------------------------------------------------

/* Target lost for the model: with a normal error of 60 deg the estimated plane, turned about z_E,
   becomes parallel to a sensor axis as the robot turns: the law refuses to use a sensor that does
   not face the estimated plane (n^_T . n_S >= -1e-6) and the run stops target-lost, while every ray
   still sees the board. */
TEST(RunnerValuesStop, TargetLostSensorNoLongerFacesTheEstimatedPlane)
{
  const TempDir dir("not-facing");
  const vpCaseConfig cfg = paperConfig({"control.duration_s=5", "cases[id=4].normal_error_deg=60"});
  const fs::path csv = dir / "run.csv";
  const vpRunResult res = runCase(cfg, runSpec(4, "minimal", vpCaseLaw::classical, kBullet, csv.string()));
  ASSERT_EQ(res.status, vpRunStatus::TargetLost) << res.message;
  EXPECT_NE(res.message.find("control law"), std::string::npos) << res.message;
  EXPECT_NE(res.message.find("facing away from the plane"), std::string::npos) << res.message;
  const CsvTable c = readCsvTable(csv.string());
  ASSERT_EQ(c.size(), static_cast<std::size_t>(res.steps));
  ASSERT_GE(c.size(), 1u);
  EXPECT_LT(res.tEnd, cfg.control.duration_s);
}

/* Target lost because a reading is beyond the maximum range: sensors.max_range_m = 0.6 m (readings
   start near 0.5 m) and measured readings offset by -k t (k = 0.3 m/s) make the robot back away
   until a true reading exceeds 0.6 m; the message names the sensor and "out of range", and the last
   logged row has every true reading within the range. */
TEST(RunnerValuesStop, TargetLostReadingOutOfRange)
{
  const TempDir dir("out-of-range");
  const vpCaseConfig cfg = paperConfig({"control.duration_s=4", "sensors.max_range_m=0.6"});
  vpRunSpec s = runSpec(1, "minimal", vpCaseLaw::classical, kBullet, (dir / "run.csv").string());
  s.perturbReadings = [](double t, vpColVector &d) {
    for (unsigned i = 0; i < d.size(); ++i) d[i] -= 0.3 * t;
  };
  const vpRunResult res = runCase(cfg, s);
  ASSERT_EQ(res.status, vpRunStatus::TargetLost) << res.message;
  EXPECT_NE(res.message.find("out of range"), std::string::npos) << res.message;
  const CsvTable c = readCsvTable(s.csvPath);
  ASSERT_GE(c.size(), 2u);
  double last = 0.0;
  for (int i = 1; i <= 3; ++i) {
    EXPECT_LE(c.at(c.size() - 1, "delta_true_", i), 0.6);
    last = std::max(last, c.at(c.size() - 1, "delta_true_", i));
  }
  EXPECT_GT(last, 0.55) << "the readings grew toward the range before the stop";
}

/* A non-finite computed quantity from finite readings (the perturbReadings hook injects them from
   t = 0.3 s): the README's non-finite status ("a NaN or inf appeared"), the rows before kept and
   all finite, no row written with the injected readings.
   - minimal array, one reading of 1.7e308 m: the estimated hit point overflows and l of eq. (21)
     is NaN (not small: the geometry is not singular);
   - redundant array, two readings of 1.7e308 m, L_e at delta* (finite l = 0.32): e = C (delta -
     delta*) sums them to inf;
   - kinematic plant, one reading of 1e300 m, L_e at delta*: a finite but huge twist whose
     exponential over 1 ms overflows: the pose of F_E is NaN.
   The logged-row check of the runner (every value of the row finite) is not reachable from
   finite readings: every quantity of the row is checked before it (the readings, l, v, M). */
TEST(RunnerValuesStop, NonFiniteComputedQuantity)
{
  const TempDir dir("non-finite-computed");
  struct Inj {
    const char *name, *array;
    std::vector<unsigned> sensors;
    double value;
    const char *interaction;
    vpCasePlantKind plant;
    const char *bug;
  };
  const Inj injections[] = {
      {"nan-l", "minimal", {1}, 1.7e308, "control.interaction=current", kBullet,
       "BUG (src/proximity/vpServoProximity.cpp computeControlLaw, mapped by src/casestudy/vpClosedLoop.cpp step 3): l = NaN "
       "is reported as 'interaction matrix singular' (degenerateGeometry -> status singular): the kernel's test "
       "!(|l| >= 1e-10 l_scale) takes a NaN for a small l"},
      {"inf-e", "redundant", {0, 1}, 1.7e308, "control.interaction=desired", kBullet,
       "BUG (src/proximity/vpServoProximity.cpp computeControlLaw 'velocity not finite ... degenerate input', mapped to "
       "status singular by src/casestudy/vpClosedLoop.cpp step 3): e = C (delta - delta*) is inf while l = 0.32, the "
       "run is reported singular"},
      {"nan-pose", "minimal", {1}, 1e300, "control.interaction=desired", kKinematic,
       "BUG (src/casestudy/vpCasePlant.cpp KinematicPlant::run / src/sim/vpSimKinematicEndEffector.cpp setVelocity): a "
       "finite twist whose exponential overflows makes fMe NaN; the next scan misses and the run is reported "
       "target-lost ('no hit') instead of non-finite"},
  };
  for (const Inj &inj : injections) {
    SCOPED_TRACE(inj.name);
    const vpCaseConfig cfg = paperConfig({"control.duration_s=1", inj.interaction});
    vpRunSpec s = runSpec(1, inj.array, vpCaseLaw::classical, inj.plant, (dir / (std::string(inj.name) + ".csv")).string());
    s.perturbReadings = [&inj](double t, vpColVector &d) {
      if (t >= 0.3 - 1e-9)
        for (unsigned i : inj.sensors) d[i] = inj.value;
    };
    const vpRunResult res = runCase(cfg, s);
    const CsvTable c = readCsvTable(s.csvPath);
    for (std::size_t r = 0; r < c.size(); ++r)
      for (double x : c.rows[r]) ASSERT_TRUE(std::isfinite(x)) << "row " << r;
    EXPECT_GE(c.size(), 30u) << "the rows before t = 0.3 s are kept";
    EXPECT_EQ(res.status, vpRunStatus::NonFinite) << toString(res.status) << ": " << res.message << "\n" << inj.bug;
  }
}

/* The 1 mm floor of the divergence rule: starting at the desired pose (|e_true(0)| ~ 1e-9 m), the
   rule is |e_true| > 3 max(|e_true(0)|, 1 mm) = 3 mm, not 3e-9 m. Measured readings offset by
   -k t (k = 5 mm/s, noise off) pull the robot away slowly: the run goes on while |e_true| <= 3 mm
   (for ~0.3 s, rows far beyond 3 |e(0)|) and stops diverged at the first row above 3 mm. */
TEST(RunnerValuesStop, DivergenceRuleOneMillimetreFloor)
{
  const TempDir dir("floor");
  const vpCaseConfig cfg = paperConfig({"control.duration_s=3", "initial.distance_m=0.2", "initial.rx_deg=0",
                                        "initial.rz_deg=0", "sensors.noise_amplitude_m=0"});
  vpRunSpec s = runSpec(1, "minimal", vpCaseLaw::classical, kBullet, (dir / "run.csv").string());
  s.perturbReadings = [](double t, vpColVector &d) {
    for (unsigned i = 0; i < d.size(); ++i) d[i] -= 0.005 * t;
  };
  const vpRunResult res = runCase(cfg, s);
  ASSERT_EQ(res.status, vpRunStatus::Diverged) << res.message;
  const CsvTable c = readCsvTable(s.csvPath);
  ASSERT_GE(c.size(), 10u) << "the floor, not 3 |e(0)| ~ 3e-9 m, is the limit";
  const double e0 = trueErrorNorm(c, 0), limit = cfg.stop.divergence_factor * 1e-3;
  EXPECT_LT(e0, 1e-6) << "starts at the desired pose";
  for (std::size_t r = 0; r + 1 < c.size(); ++r) ASSERT_LE(trueErrorNorm(c, r), limit) << "row " << r;
  EXPECT_GT(trueErrorNorm(c, c.size() - 1), limit) << "stops at the first row beyond 3 mm";
  EXPECT_GT(trueErrorNorm(c, c.size() - 2), 100.0 * cfg.stop.divergence_factor * e0);
}

/* control.interaction = desired in the runner: L_e at delta* (vpServo's DESIRED). Case I on the
   Panda converges in the 10 s, its commands differ from the current-L run's, and its logged
   criterion is the one of L_e(true) times the inverse at delta* and n^_T (recomputed). */
TEST(RunnerValuesStop, InteractionAtTheDesiredPoseConverges)
{
  const TempDir dir("desired-L");
  const vpCaseConfig cfg = paperConfig({"control.interaction=desired"});
  const fs::path csv = dir / "run.csv";
  const vpRunResult res = runCase(cfg, runSpec(1, "minimal", vpCaseLaw::classical, kBullet, csv.string()));
  EXPECT_EQ(res.status, vpRunStatus::Converged) << res.message;
  const CsvTable c = readCsvTable(csv.string());
  ASSERT_EQ(c.size(), 1001u);
  double minCrit = 0.0;
  EXPECT_LE(criterionDifference(c, cfg, 1, "minimal", vpCaseLaw::classical, &minCrit), 1e-9);
  EXPECT_LT(minCrit, 0.9) << "L(true) L*^+ is far from I at the start";

  // The option has an effect: the first command differs from the one with L_e at the current readings.
  const vpCaseConfig cur = paperConfig({"control.duration_s=1"});
  runCase(cur, runSpec(1, "minimal", vpCaseLaw::classical, kBullet, (dir / "current.csv").string()));
  const CsvTable cc = readCsvTable((dir / "current.csv").string());
  ASSERT_GE(cc.size(), 1u);
  double dv = 0.0;
  for (const char *k : {"v_x", "v_y", "v_z", "w_x", "w_y", "w_z"}) dv = std::max(dv, std::fabs(cc.at(0, k) - c.at(0, k)));
  EXPECT_GT(dv, 1e-3) << "L_e at delta* and at delta(0) give other commands";
}

/* An initial pose out of the Panda's reach (3 m from the board): vpConfigError naming the keys,
   nothing written. */
TEST(RunnerValuesStop, UnreachableInitialPoseNamesTheKeys)
{
  const TempDir dir("unreachable");
  const vpCaseConfig cfg = paperConfig({"initial.distance_m=3"});
  const fs::path csv = dir / "run.csv";
  try {
    runCase(cfg, runSpec(1, "minimal", vpCaseLaw::classical, kBullet, csv.string()));
    FAIL() << "expected vpConfigError";
  } catch (const vpConfigError &ex) {
    const std::string m = ex.what();
    EXPECT_NE(m.find("initial.*"), std::string::npos) << m;
    EXPECT_NE(m.find("robot.q0_rad"), std::string::npos) << m;
    EXPECT_NE(m.find("not reachable"), std::string::npos) << m;
  }
  EXPECT_FALSE(fs::exists(csv));
}
