// SPDX-License-Identifier: GPL-2.0-or-later
// Tests of the case-study runner (issue 4 point 6, issue 5 point 2): the CSV contract, determinism,
// the closed-loop behaviour the paper predicts for case I (exponential decay) and case III (both
// laws give the same task error when the normal is exact, eq. (39)), and one provoked run per
// failure status (each checks the status, the message, the CSV rows and that they are flushed).
//
// Tolerances are derived from the configuration (noise amplitude a, gain lambda, control period T)
// and explained where they are used; every run is short (1-5 s of simulated time, ~0.05 s of CPU
// per simulated second).
#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCaseRunner.h>
#include <casestudy/vpCsvLog.h>

#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpRxyzVector.h>
#include <visp3/core/vpTranslationVector.h>
#include <visp_proximity/sim/vpSceneSnapshot.h>

#include <gtest/gtest.h>

#include "vpTestCsv.h"
#include "vpTestTempDir.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>  // getpid: a unique temporary directory per process

namespace fs = std::filesystem;

namespace
{
const double kPi = 3.14159265358979323846;

// ---- a strict CSV reader (every field must be a complete number) ----
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<std::size_t> widths;  // fields per data row, as read
  int col(const std::string &name) const
  {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  }
  double at(std::size_t r, const std::string &name) const { return rows.at(r).at(static_cast<std::size_t>(col(name))); }
};


// Reads \p path; a field that is not a complete number fails the calling test (ADD_FAILURE).
Csv readCsv(const std::string &path)
{
  Csv c;
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot open " << path;
  std::string line;
  if (!std::getline(in, line)) return c;
  c.header = vpprox_test::splitCsvLine(line);
  int lineNo = 1;
  while (std::getline(in, line)) {
    ++lineNo;
    const std::vector<std::string> f = vpprox_test::splitCsvLine(line);
    c.widths.push_back(f.size());
    std::vector<double> row;
    for (const std::string &s : f) {
      char *end = nullptr;
      const double x = std::strtod(s.c_str(), &end);
      if (s.empty() || end != s.c_str() + s.size()) {
        ADD_FAILURE() << path << ":" << lineNo << ": field '" << s << "' is not a number";
        row.push_back(std::nan(""));
      } else {
        row.push_back(x);
      }
    }
    c.rows.push_back(row);
  }
  return c;
}

std::string readBytes(const std::string &path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t countLines(const std::string &path)
{
  const std::string b = readBytes(path);
  return static_cast<std::size_t>(std::count(b.begin(), b.end(), '\n'));
}

// TempDir of test/common/vpTestTempDir.h, named after this binary.
struct TempDir : vpprox_test::TempDir {
  explicit TempDir(const std::string &name) : vpprox_test::TempDir("runner", name) {}
};

vpCaseConfig paper(const std::vector<std::string> &sets = {})
{
  vpCaseConfig cfg = loadCaseConfig(std::string(VPPROX_CONFIG_DIR) + "/paper.yaml");
  for (const std::string &s : sets) applyOverride(cfg, s);
  return cfg;
}

vpRunSpec spec(int caseId, const std::string &array, vpCaseLaw law, const fs::path &csv)
{
  vpRunSpec s;
  s.caseId = caseId;
  s.array = array;
  s.law = law;
  s.csvPath = csv.string();
  return s;
}

double norm3(double a, double b, double c) { return std::sqrt(a * a + b * b + c * c); }

double eTrueNorm(const Csv &c, std::size_t r)
{
  return norm3(c.at(r, "e_true_1"), c.at(r, "e_true_2"), c.at(r, "e_true_3"));
}

// Checks that the CSV of a run is complete and consistent with its result: exactly `steps` rows,
// all of the header's width, all finite, t = k T; the result's summary numbers equal the CSV's.
void expectCsvMatchesResult(const Csv &c, const vpRunResult &res, const vpCaseConfig &cfg)
{
  ASSERT_EQ(c.rows.size(), static_cast<std::size_t>(res.steps)) << "one row per logged step";
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    ASSERT_EQ(c.widths[r], c.header.size()) << "row " << r;
    for (std::size_t j = 0; j < c.rows[r].size(); ++j)
      ASSERT_TRUE(std::isfinite(c.rows[r][j])) << "row " << r << " column " << c.header[j];
    // t strictly increasing by the control period, from 0 (no latency in these runs).
    EXPECT_NEAR(c.rows[r][0], static_cast<double>(r) * cfg.control.period_s, 1e-9) << "row " << r;
  }
  if (c.rows.empty()) return;
  EXPECT_DOUBLE_EQ(res.tEnd, c.rows.back()[0]);
  EXPECT_NEAR(res.finalErrorTrue, eTrueNorm(c, c.rows.size() - 1), 1e-12);
  EXPECT_NEAR(res.initialErrorTrue, eTrueNorm(c, 0), 1e-12);
  double minCrit = INFINITY, minLam = INFINITY, minRe = INFINITY;
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    minCrit = std::min(minCrit, c.at(r, "criterion"));
    minLam = std::min(minLam, c.at(r, "lambda_min"));
    minRe = std::min(minRe, c.at(r, "min_re_eig"));
  }
  EXPECT_NEAR(res.minCriterion, minCrit, 1e-12);
  EXPECT_NEAR(res.minLambdaMin, minLam, 1e-12);
  EXPECT_NEAR(res.minMinReEig, minRe, 1e-12);
}

std::string contractHeader(int n)
{
  // The README contract, written out (not generated by vpCsvLog) so that a change of the logger
  // shows up here.
  if (n == 3)
    return "t,e_1,e_2,e_3,e_true_1,e_true_2,e_true_3,v_x,v_y,v_z,w_x,w_y,w_z,delta_1,delta_2,delta_3,"
           "delta_true_1,delta_true_2,delta_true_3,n_x,n_y,n_z,nhat_x,nhat_y,nhat_z,normal_error_deg,"
           "criterion,lambda_min,min_re_eig,q_1,q_2,q_3,q_4,q_5,q_6,q_7,p_x,p_y,p_z,tu_x,tu_y,tu_z";
  return "t,e_1,e_2,e_3,e_true_1,e_true_2,e_true_3,v_x,v_y,v_z,w_x,w_y,w_z,delta_1,delta_2,delta_3,delta_4,"
         "delta_true_1,delta_true_2,delta_true_3,delta_true_4,n_x,n_y,n_z,nhat_x,nhat_y,nhat_z,"
         "normal_error_deg,criterion,lambda_min,min_re_eig,q_1,q_2,q_3,q_4,q_5,q_6,q_7,p_x,p_y,p_z,tu_x,tu_y,tu_z";
}

std::string firstLine(const std::string &path)
{
  std::ifstream in(path);
  std::string l;
  std::getline(in, l);
  return l;
}
}  // namespace

// ------------------------------------------------------------------------------------------------
// CSV schema (issue 4.6)
// ------------------------------------------------------------------------------------------------

TEST(CaseRunnerCsv, HeaderIsTheReadmeContract)
{
  for (int n : {3, 4, 5}) {
    std::string h;
    for (const std::string &c : vpCsvLog::runColumns(n)) h += (h.empty() ? "" : ",") + c;
    if (n <= 4) {
      EXPECT_EQ(h, contractHeader(n));
    }
    EXPECT_EQ(vpCsvLog::runColumns(n).size(), static_cast<std::size_t>(1 + 3 + 3 + 6 + 2 * n + 6 + 1 + 3 + 7 + 6));
    EXPECT_EQ(vpCsvLog::runColumns(n, false).size(), static_cast<std::size_t>(1 + 3 + 3 + 6 + 2 * n + 6 + 1 + 3 + 6))
        << "the kinematic plant has no joints";
  }
}

// Case II (theta = 10 deg, both arrays) and case IV (theta = 27 deg): the rows are the contract's,
// and the logged quantities obey what they are: n unit, n^ = R_z(theta) n (same z, turned by theta
// in the x-y plane of F_E), e - e_true = C (delta - delta_true) and |delta - delta_true| <= a.
TEST(CaseRunnerCsv, RowsObeyTheContract)
{
  const TempDir dir("schema");
  const vpCaseConfig cfg = paper({"control.duration_s=1"});
  struct Run {
    int caseId;
    const char *array;
  };
  for (const Run run : {Run{2, "minimal"}, Run{2, "redundant"}, Run{4, "minimal"}}) {
    SCOPED_TRACE(std::string("case ") + std::to_string(run.caseId) + " " + run.array);
    const fs::path csv = dir / ("case" + std::to_string(run.caseId) + "-" + run.array + ".csv");
    const vpRunResult res = runCase(cfg, spec(run.caseId, run.array, vpCaseLaw::classical, csv));
    const int N = static_cast<int>(cfg.array(run.array).sensors.size());
    EXPECT_EQ(firstLine(csv.string()), contractHeader(N));
    const Csv c = readCsv(csv.string());
    expectCsvMatchesResult(c, res, cfg);
    // A run that neither converged (1 s is < the hold time + decay) nor stopped covers the duration.
    EXPECT_EQ(res.status, vpRunStatus::NotConverged) << res.message;
    EXPECT_EQ(res.steps, static_cast<int>(std::lround(cfg.control.duration_s / cfg.control.period_s)) + 1);

    const double theta = cfg.caseById(run.caseId).normal_error_deg * kPi / 180.0;
    const std::vector<std::vector<double>> &C = cfg.array(run.array).C;
    const double a = cfg.sensors.noise_amplitude_m;
    for (std::size_t r = 0; r < c.rows.size(); ++r) {
      const double nx = c.at(r, "n_x"), ny = c.at(r, "n_y"), nz = c.at(r, "n_z");
      const double hx = c.at(r, "nhat_x"), hy = c.at(r, "nhat_y"), hz = c.at(r, "nhat_z");
      ASSERT_NEAR(norm3(nx, ny, nz), 1.0, 1e-9) << "row " << r;
      ASSERT_NEAR(norm3(hx, hy, hz), 1.0, 1e-9) << "row " << r;
      // R_z(theta) keeps z and turns (x, y) by theta: the signed angle from (n_x, n_y) to (nhat_x, nhat_y).
      ASSERT_NEAR(hz, nz, 1e-12) << "row " << r;
      ASSERT_NEAR(std::atan2(nx * hy - ny * hx, nx * hx + ny * hy), theta, 1e-9) << "row " << r;
      // normal_error_deg: the angle between n and n^ (here |theta| in 3-D, since z is kept only when
      // n lies in the x-y plane: the angle is that of the 3-D vectors, computed independently).
      const double dot = nx * hx + ny * hy + nz * hz;
      ASSERT_NEAR(c.at(r, "normal_error_deg"), std::acos(std::min(1.0, dot)) * 180.0 / kPi, 1e-6) << "row " << r;
      for (int i = 0; i < N; ++i) {
        const double d = c.at(r, "delta_" + std::to_string(i + 1)), dt = c.at(r, "delta_true_" + std::to_string(i + 1));
        ASSERT_LE(std::fabs(d - dt), a + 1e-12) << "row " << r << ": uniform noise in [-a, a], sampled now";
      }
      for (int k = 0; k < 3; ++k) {
        double cd = 0.0;
        for (int i = 0; i < N; ++i) {
          const double cki = C.empty() ? (i == k ? 1.0 : 0.0) : C[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)];
          cd += cki * (c.at(r, "delta_" + std::to_string(i + 1)) - c.at(r, "delta_true_" + std::to_string(i + 1)));
        }
        const std::string kk = std::to_string(k + 1);
        ASSERT_NEAR(c.at(r, "e_" + kk) - c.at(r, "e_true_" + kk), cd, 1e-12) << "row " << r << " e = C (delta - delta*)";
      }
    }
  }
}

TEST(CaseRunnerCsv, SummaryColumnsAndRows)
{
  const TempDir dir("summary");
  const vpCaseConfig cfg = paper({"control.duration_s=1"});
  std::vector<vpRunResult> results;
  results.push_back(runCase(cfg, spec(1, "minimal", vpCaseLaw::classical, dir / "a.csv")));
  vpRunSpec s = spec(1, "redundant", vpCaseLaw::newLaw, dir / "b.csv");
  s.perturbReadings = [](double t, vpColVector &d) {
    if (t >= 0.2) d[0] = std::nan("");
  };
  results.push_back(runCase(cfg, s));
  ASSERT_EQ(results[1].status, vpRunStatus::NonFinite);
  const fs::path sum = dir / "summary.csv";
  writeSummary(sum.string(), results);
  EXPECT_EQ(firstLine(sum.string()), "case,array,law,status,final_error_true_m,time_to_converge_s,min_criterion,"
                                     "min_lambda_min,min_min_re_eig,initial_error_true_m,t_end_s,steps,message");
  std::ifstream in(sum);
  std::string line;
  std::getline(in, line);
  for (const vpRunResult &r : results) {
    ASSERT_TRUE(std::getline(in, line));
    const std::vector<std::string> f = vpprox_test::splitCsvLine(line);
    ASSERT_EQ(f.size(), 13u) << line << " (a comma in the message would break the row)";
    EXPECT_EQ(f[0], std::to_string(r.spec.caseId));
    EXPECT_EQ(f[1], r.spec.array);
    EXPECT_EQ(f[2], toString(r.spec.law));
    EXPECT_EQ(f[3], toString(r.status));
    EXPECT_NEAR(std::stod(f[4]), r.finalErrorTrue, 1e-8 * std::max(1.0, r.finalErrorTrue));
    EXPECT_EQ(f[5].empty(), !r.timeToConverge.has_value());
    EXPECT_NEAR(std::stod(f[8]), r.minMinReEig, 1e-8 * std::max(1.0, std::fabs(r.minMinReEig)));
    EXPECT_NEAR(std::stod(f[10]), r.tEnd, 1e-9);
    EXPECT_EQ(f[11], std::to_string(r.steps));
    EXPECT_FALSE(f[12].empty());
  }
  EXPECT_FALSE(std::getline(in, line)) << "one row per run";
}

// ------------------------------------------------------------------------------------------------
// Determinism (issue 4.6)
// ------------------------------------------------------------------------------------------------

TEST(CaseRunnerDeterminism, SameSeedSameBytesOtherSeedOtherBytes)
{
  const TempDir dir("determinism");
  const vpCaseConfig cfg = paper({"control.duration_s=1"});
  const vpRunResult r1 = runCase(cfg, spec(2, "redundant", vpCaseLaw::newLaw, dir / "run1.csv"));
  const vpRunResult r2 = runCase(cfg, spec(2, "redundant", vpCaseLaw::newLaw, dir / "run2.csv"));
  const std::string b1 = readBytes((dir / "run1.csv").string()), b2 = readBytes((dir / "run2.csv").string());
  ASSERT_GT(b1.size(), 1000u);
  EXPECT_TRUE(b1 == b2) << "same configuration and seed: the CSV files must be byte-identical";
  EXPECT_EQ(r1.steps, r2.steps);

  vpCaseConfig other = cfg;
  applyOverride(other, "sensors.seed=2");
  runCase(other, spec(2, "redundant", vpCaseLaw::newLaw, dir / "seed2.csv"));
  const std::string b3 = readBytes((dir / "seed2.csv").string());
  EXPECT_FALSE(b1 == b3) << "another noise seed must give other measured readings";
  // ... but the same initial truth: the first row's true readings do not depend on the seed.
  const Csv c1 = readCsv((dir / "run1.csv").string()), c3 = readCsv((dir / "seed2.csv").string());
  ASSERT_FALSE(c1.rows.empty());
  ASSERT_FALSE(c3.rows.empty());
  EXPECT_EQ(c1.at(0, "delta_true_1"), c3.at(0, "delta_true_1"));
  EXPECT_NE(c1.at(0, "delta_1"), c3.at(0, "delta_1"));
}

// ------------------------------------------------------------------------------------------------
// Case I: exponential decay of the noise-free task error (Section IV-A)
// ------------------------------------------------------------------------------------------------

namespace
{
/* Largest excess of |e_true_i(t_k) - e_true_i(0) (1 - lambda T)^k| over its tolerance (< 0 when
   every sample is within), the tolerance of component i being the sum of:
   - start-up lag: the arm starts at rest; if it reaches the commanded twist within one control
     period T, the response is delayed by at most T, which shifts e by at most lambda T |e_i(t)|
     <= lambda T |e_i(0)| (lambda T = 0.008 at 100 Hz);
   - noise: the law uses e = e_true + C w, w_j uniform in [-a, a] (std a/sqrt(3)), independent
     per reading and step. With L L^+ = I (perfect model) the sampled loop is
     e_true(k+1) = (1 - lambda T) e_true(k) - lambda T C w(k): a first-order filter whose stationary
     std is sigma_i = |C_i| (a/sqrt(3)) sqrt(lambda T / (2 - lambda T)) (0.18 mm for a = 5 mm and
     C = I, 0.37 mm for the redundant rows of norm 2); 6 sigma_i.
   The reference (1 - lambda T)^k is the exact solution of the sampled loop (zero-order hold, one
   command per period); it differs from exp(-lambda t) by e(0) exp(-lambda t) lambda^2 T t / 2,
   up to 0.15% of e(0), which would otherwise be the largest term. The noise also enters L (the
   hit points use the measured readings): a zero-mean, second-order term (a run with a = 0 deviates
   as much as the noisy ones, measured). */
double exponentialExcess(const Csv &c, const vpCaseConfig &cfg, int N, double *worstDev, double *worstT)
{
  const double lambda = cfg.control.lambda, T = cfg.control.period_s, a = cfg.sensors.noise_amplitude_m;
  const std::vector<std::vector<double>> &C = cfg.array(N == 3 ? "minimal" : "redundant").C;
  double excess = -INFINITY;
  *worstDev = 0.0;
  for (int i = 0; i < 3; ++i) {
    double rowNorm2 = 0.0;
    for (int j = 0; j < N; ++j) {
      const double cij = C.empty() ? (i == j ? 1.0 : 0.0) : C[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
      rowNorm2 += cij * cij;
    }
    const double sigma = std::sqrt(rowNorm2) * a / std::sqrt(3.0) * std::sqrt(lambda * T / (2.0 - lambda * T));
    const std::string col = "e_true_" + std::to_string(i + 1);
    const double e0 = c.at(0, col);
    const double tol = lambda * T * std::fabs(e0) + 6.0 * sigma;
    for (std::size_t k = 0; k < c.rows.size(); ++k) {
      const double ref = e0 * std::pow(1.0 - lambda * T, static_cast<double>(k));
      const double dev = std::fabs(c.at(k, col) - ref);
      excess = std::max(excess, dev - tol);
      if (dev > *worstDev) {
        *worstDev = dev;
        *worstT = c.at(k, "t");
      }
    }
  }
  return excess;
}
}  // namespace

TEST(CaseRunnerCaseI, TrueErrorDecaysExponentially)
{
  const TempDir dir("case1");
  // 3 s: the error falls to exp(-2.4) = 9% of e(0), 60-150 mm, far above the 5 mm noise.
  const vpCaseConfig cfg = paper({"control.duration_s=3"});
  for (const char *array : {"minimal", "redundant"})
    for (vpCaseLaw law : {vpCaseLaw::classical, vpCaseLaw::newLaw}) {
      SCOPED_TRACE(std::string(array) + " " + toString(law));
      const fs::path csv = dir / (std::string(array) + "-" + toString(law) + ".csv");
      const vpRunResult res = runCase(cfg, spec(1, array, law, csv));
      ASSERT_EQ(res.status, vpRunStatus::NotConverged) << res.message;
      const Csv c = readCsv(csv.string());
      expectCsvMatchesResult(c, res, cfg);
      double dev = 0.0, at = 0.0;
      const double excess = exponentialExcess(c, cfg, static_cast<int>(cfg.array(array).sensors.size()), &dev, &at);
      EXPECT_LE(excess, 0.0) << "largest deviation from e(0) (1 - lambda T)^k: " << dev << " m at t = " << at
                             << " s (e(0) = " << res.initialErrorTrue << " m)";
      EXPECT_LT(dev, 0.01 * res.initialErrorTrue) << "a small fraction of e(0)";
    }
}

// The same check fails where the model is wrong (case III, M != I): the test can tell.
TEST(CaseRunnerCaseI, ExponentialCheckRejectsCaseIII)
{
  const TempDir dir("case1-control");
  const vpCaseConfig cfg = paper({"control.duration_s=2"});
  const fs::path csv = dir / "case3.csv";
  runCase(cfg, spec(3, "minimal", vpCaseLaw::classical, csv));
  const Csv c = readCsv(csv.string());
  double dev = 0.0, at = 0.0;
  EXPECT_GT(exponentialExcess(c, cfg, 3, &dev, &at), 0.0) << "case III deviates by " << dev << " m at " << at << " s";
}

// ------------------------------------------------------------------------------------------------
// Case III: both laws give the same noise-free task error (eq. (39): M_p = M_n when n^ = n)
// ------------------------------------------------------------------------------------------------

namespace
{
// Largest |e_true_i| difference between two runs over their common rows.
double maxTrueErrorDifference(const Csv &a, const Csv &b, std::size_t *rows)
{
  *rows = std::min(a.rows.size(), b.rows.size());
  double w = 0.0;
  for (std::size_t k = 0; k < *rows; ++k)
    for (int i = 1; i <= 3; ++i)
      w = std::max(w, std::fabs(a.at(k, "e_true_" + std::to_string(i)) - b.at(k, "e_true_" + std::to_string(i))));
  return w;
}
}  // namespace

/* With the exact normal the two inverses differ only by motions in the null space of the true L
   (translations parallel to the plane, rotation about its normal: they change no reading, whatever
   the extrinsics), so L L^- = L L^+ and de/dt is the same for both laws. The same seed gives the
   same noise sequence, hence the same measured readings as long as the true readings agree. What
   remains are second-order effects (robot dynamics, the twist held over a period): the two runs
   must agree to better than the noise amplitude a, i.e. below what a single reading resolves.
   Compared over the common time span (case III minimal/new stops at a joint limit). */
TEST(CaseRunnerCaseIII, BothLawsGiveTheSameTrueError)
{
  const TempDir dir("case3");
  const vpCaseConfig cfg = paper({"control.duration_s=3"});
  const double a = cfg.sensors.noise_amplitude_m;
  for (const char *array : {"minimal", "redundant"}) {
    SCOPED_TRACE(array);
    const fs::path pc = dir / (std::string(array) + "-classical.csv"), pn = dir / (std::string(array) + "-new.csv");
    const vpRunResult rc = runCase(cfg, spec(3, array, vpCaseLaw::classical, pc));
    const vpRunResult rn = runCase(cfg, spec(3, array, vpCaseLaw::newLaw, pn));
    const Csv cc = readCsv(pc.string()), cn = readCsv(pn.string());
    expectCsvMatchesResult(cc, rc, cfg);
    expectCsvMatchesResult(cn, rn, cfg);
    std::size_t rows = 0;
    const double d = maxTrueErrorDifference(cc, cn, &rows);
    EXPECT_GE(rows, 100u) << "at least 1 s in common";
    EXPECT_LT(d, a) << "over " << rows << " common rows";
  }
  // Control: with a normal error (case IV, theta = 27 deg) eq. (39) does not hold and the same
  // comparison exceeds a, so the check above can fail.
  const fs::path pc = dir / "case4-classical.csv", pn = dir / "case4-new.csv";
  runCase(cfg, spec(4, "minimal", vpCaseLaw::classical, pc));
  runCase(cfg, spec(4, "minimal", vpCaseLaw::newLaw, pn));
  std::size_t rows = 0;
  EXPECT_GT(maxTrueErrorDifference(readCsv(pc.string()), readCsv(pn.string()), &rows), a);
}

// ------------------------------------------------------------------------------------------------
// Failure statuses (issue 5.2): one provoked run each
// ------------------------------------------------------------------------------------------------

// The rays leave the board while the robot moves: the estimated model swaps the two ring-1 sensors
// (alpha^ = 290, 250 deg for 250, 290 deg), which flips the sign of the estimated rotation about z_E;
// the initial 10 deg rotation about z_E grows instead of shrinking and a ray sweeps off the board.
TEST(CaseRunnerStop, TargetLostDuringMotion)
{
  const TempDir dir("target-lost");
  const vpCaseConfig cfg = paper({"control.duration_s=3", "cases[id=1].model_errors.minimal.alpha_offset_deg=[40,-40,0]"});
  const fs::path csv = dir / "run.csv";
  const vpRunResult res = runCase(cfg, spec(1, "minimal", vpCaseLaw::classical, csv));
  EXPECT_EQ(res.status, vpRunStatus::TargetLost) << res.message;
  EXPECT_NE(res.message.find("no hit"), std::string::npos) << res.message;
  EXPECT_LT(res.tEnd, cfg.control.duration_s);
  EXPECT_GT(res.steps, 10) << "the target was seen at the start, lost during the motion";
  const Csv c = readCsv(csv.string());
  expectCsvMatchesResult(c, res, cfg);
  // The misalignment about z_E grew: the angle of the plane normal from y_E in the x-y plane of
  // F_E (10 deg at the start) is larger at the end, the robot turned away.
  const auto angleZ = [&](std::size_t r) { return std::fabs(std::atan2(c.at(r, "n_x"), c.at(r, "n_y"))); };
  ASSERT_GE(c.rows.size(), 2u);
  EXPECT_GT(angleZ(c.rows.size() - 1), angleZ(0)) << "start " << angleZ(0) << " rad";
}

// A board too small for the initial rays: the run cannot start, vpConfigError, no file written.
TEST(CaseRunnerStop, InitialPoseSeesNothingThrowsAndWritesNothing)
{
  const TempDir dir("initial-miss");
  const vpCaseConfig cfg = paper({"scene.target.size_m=[0.35,0.35]"});
  vpRunSpec s = spec(1, "minimal", vpCaseLaw::classical, dir / "run.csv");
  s.snapshotPrefix = (dir / "snap").string();
  try {
    runCase(cfg, s);
    FAIL() << "expected vpConfigError";
  } catch (const vpConfigError &ex) {
    EXPECT_NE(std::string(ex.what()).find("does not see the target"), std::string::npos) << ex.what();
    EXPECT_NE(std::string(ex.what()).find("scene.target"), std::string::npos) << "names the keys: " << ex.what();
  }
  EXPECT_FALSE(fs::exists(dir / "run.csv"));
  EXPECT_TRUE(fs::is_empty(dir)) << "no CSV, no snapshot";
}

/* An array whose rays all lie in one plane has L_e of rank < 3 at every pose (eq. (21): the hit
   points are collinear, l = 0): the servo library refuses to build it, and the runner refuses the
   configuration before anything is written, naming the keys. Putting sensor 3 on ring 1's height
   (d = +5.5 cm) does that to the true array (and to every estimated model of it); co-locating two
   estimated sensors (ring 1, both at 270 deg) does it to the estimated model alone. */
TEST(CaseRunnerStop, DegenerateArraysAreRefusedBeforeAnythingIsWritten)
{
  const TempDir dir("degenerate");
  struct Bad {
    std::vector<std::string> sets;
    int caseId;
    const char *key;
  };
  for (const Bad &b : {Bad{{"arrays.minimal.sensors.2.d=0.055"}, 1, "arrays.minimal.sensors"},
                       Bad{{"arrays.minimal.sensors.2.d=0.055"}, 3, "arrays.minimal.sensors"},
                       Bad{{"cases[id=1].model_errors.minimal.alpha_offset_deg=[20,-20,0]"}, 1, "model_errors.minimal"}}) {
    SCOPED_TRACE(b.sets.front());
    const vpCaseConfig cfg = paper(b.sets);
    const fs::path csv = dir / "run.csv";
    try {
      runCase(cfg, spec(b.caseId, "minimal", vpCaseLaw::classical, csv));
      ADD_FAILURE() << "a degenerate array was run";
    } catch (const vpConfigError &ex) {
      const std::string m = ex.what();
      EXPECT_NE(m.find(b.key), std::string::npos) << m;
      EXPECT_NE(m.find("rank"), std::string::npos) << m;
    }
    EXPECT_FALSE(fs::exists(csv));
  }
}

/* The estimated interaction matrix singular at run time: measured readings of -r for sensors 1 and
   2 (injected) put both estimated hit points on the axis of ring 1, (0, 0, d_1): two coincident
   points, l = 0 (eq. (21)). The law refuses to invert: status singular at the first step, with an
   empty but well-formed CSV. (The true interaction matrix singular at run time would need the true
   hit points collinear, which no pose of the paper's arrays gives: vpProximityStability::evaluate's
   TRUE_SINGULAR is tested in test_proximity_stability.) */
TEST(CaseRunnerStop, SingularEstimatedInteractionMatrix)
{
  const TempDir dir("singular-l");
  const vpCaseConfig cfg = paper({"control.duration_s=1", "sensors.noise_amplitude_m=0"});
  const fs::path csv = dir / "run.csv";
  vpRunSpec s = spec(1, "minimal", vpCaseLaw::newLaw, csv);
  const double r = cfg.array("minimal").sensors[0].r;
  s.perturbReadings = [r](double, vpColVector &d) { d[0] = d[1] = -r; };
  const vpRunResult res = runCase(cfg, s);
  EXPECT_EQ(res.status, vpRunStatus::Singular) << res.message;
  EXPECT_NE(res.message.find("control law"), std::string::npos) << res.message;
  EXPECT_EQ(res.steps, 0);
  const Csv c = readCsv(csv.string());
  EXPECT_EQ(firstLine(csv.string()), contractHeader(3));
  expectCsvMatchesResult(c, res, cfg);
}

namespace
{
std::vector<double> yamlVector(const YAML::Node &n)
{
  std::vector<double> v;
  for (const YAML::Node &x : n) v.push_back(x.as<double>());
  return v;
}
}  // namespace

/* Case III, minimal array, new law on the paper configuration: the lateral drift the new law
   allows (it does not project out the motions parallel to the plane) brings joint 4 to its limit.
   Checks from the CSV: every row within the limits, the named joint moving toward its nearer
   limit at the end, and within reach of it: the stop happens during the period after the last
   row, when the joint's command exceeds the braking speed sqrt(2 qddot_max d) (vpRobotPandaSim),
   so at the last row d <= |qdot| T + qdot_max^2 / (2 qddot_max) (Panda data, data/panda.yaml). */
TEST(CaseRunnerStop, JointLimitCaseIIIMinimalNew)
{
  const TempDir dir("joint-limit");
  const vpCaseConfig cfg = paper({"control.duration_s=3"});
  const fs::path csv = dir / "run.csv";
  const vpRunResult res = runCase(cfg, spec(3, "minimal", vpCaseLaw::newLaw, csv));
  ASSERT_EQ(res.status, vpRunStatus::JointLimit) << res.message;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(res.message, m, std::regex("joint ([1-7]) reached its limit"))) << res.message;
  const int j = std::stoi(m[1]) - 1;
  const Csv c = readCsv(csv.string());
  expectCsvMatchesResult(c, res, cfg);
  ASSERT_GE(c.rows.size(), 2u);

  const YAML::Node limits = YAML::LoadFile(std::string(VPPROX_DATA_DIR) + "/panda.yaml")["limits"];
  const std::vector<double> qdd = yamlVector(limits["qddot_max"]), qdMax = yamlVector(limits["qdot_max"]);
  ASSERT_EQ(qdd.size(), 7u) << "limits.qddot_max in data/panda.yaml";
  ASSERT_EQ(qdMax.size(), 7u) << "limits.qdot_max in data/panda.yaml";

  for (std::size_t r = 0; r < c.rows.size(); ++r)
    for (int k = 0; k < 7; ++k) {
      const double q = c.at(r, "q_" + std::to_string(k + 1));
      ASSERT_GE(q, kPandaQMin[k]) << "row " << r << " joint " << k + 1;
      ASSERT_LE(q, kPandaQMax[k]) << "row " << r << " joint " << k + 1;
    }
  const std::string qj = "q_" + std::to_string(j + 1);
  const std::size_t last = c.rows.size() - 1;
  const double q = c.at(last, qj), dq = q - c.at(last - 1, qj);
  const bool towardMin = q - kPandaQMin[j] < kPandaQMax[j] - q;
  EXPECT_TRUE(towardMin ? dq < 0.0 : dq > 0.0) << "joint " << j + 1 << " moving toward its nearer limit";
  const double d = towardMin ? q - kPandaQMin[j] : kPandaQMax[j] - q;
  const std::size_t uj = static_cast<std::size_t>(j);
  const double bound = std::fabs(dq) + qdMax[uj] * qdMax[uj] / (2.0 * qdd[uj]);
  EXPECT_LE(d, bound) << "joint " << j + 1 << " at " << q << " rad, " << d << " rad from its limit";
  // ... and that joint is the one nearest its limit (relative to its range) at the end.
  for (int k = 0; k < 7; ++k) {
    const double qk = c.at(last, "q_" + std::to_string(k + 1));
    const double dk = std::min(qk - kPandaQMin[k], kPandaQMax[k] - qk) / (kPandaQMax[k] - kPandaQMin[k]);
    EXPECT_GE(dk, d / (kPandaQMax[j] - kPandaQMin[j]) - 1e-12) << "joint " << k + 1 << " nearer its limit";
  }
}

/* Robot singularity: the board's face centre lowered to the base's height (z = 0): the desired
   pose, 20 cm above the tilted face, is low and forward, and the arm stretches toward it until
   the smallest singular value of fJe falls below the simulator's threshold (0.05). */
TEST(CaseRunnerStop, RobotSingularity)
{
  const TempDir dir("robot-singular");
  const vpCaseConfig cfg = paper({"control.duration_s=3", "scene.target.position_m=[0.6,0,0.0]"});
  const fs::path csv = dir / "run.csv";
  const vpRunResult res = runCase(cfg, spec(1, "minimal", vpCaseLaw::classical, csv));
  EXPECT_EQ(res.status, vpRunStatus::Singular) << res.message;
  EXPECT_NE(res.message.find("robot near a singularity"), std::string::npos) << res.message;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(res.message, m, std::regex("sigma_min\\(fJe\\) = ([0-9.eE+-]+)"))) << res.message;
  EXPECT_LT(std::stod(m[1]), vpRobotPandaSimParams().singularValueThreshold);
  EXPECT_LT(res.tEnd, cfg.control.duration_s);
  const Csv c = readCsv(csv.string());
  expectCsvMatchesResult(c, res, cfg);
}

/* Collision, the geometric check itself: capsules against a 0.8 m x 0.6 m board in z = 0 of F_T. */
TEST(CaseRunnerStop, CapsuleBoardContactGeometry)
{
  const vpHomogeneousMatrix fMt(vpTranslationVector(0.6, 0.0, 0.25), vpRotationMatrix(vpRxyzVector(0.0, -0.5, 0.0)));
  const vpHomogeneousMatrix tMf = fMt.inverse();
  auto capsuleInT = [&](const std::array<double, 3> &a, const std::array<double, 3> &b, double r) {
    vpSceneSnapshot snap;
    vpSnapshotCapsule c;
    const vpColVector fa = fMt * vpColVector({a[0], a[1], a[2], 1.0}), fb = fMt * vpColVector({b[0], b[1], b[2], 1.0});
    c.p0 = {fa[0], fa[1], fa[2]};
    c.p1 = {fb[0], fb[1], fb[2]};
    c.radius = r;
    snap.capsules.push_back(c);
    return vpSimBoard::firstCapsuleTouching(snap, tMf, 0.8, 0.6);
  };
  EXPECT_EQ(capsuleInT({0.1, 0.1, 0.05}, {0.2, 0.1, 0.30}, 0.06), 0);    // end point 5 cm above, radius 6 cm
  EXPECT_EQ(capsuleInT({0.1, 0.1, 0.07}, {0.2, 0.1, 0.30}, 0.06), -1);   // 7 cm above: clear
  EXPECT_EQ(capsuleInT({0.0, 0.0, -0.2}, {0.0, 0.0, 0.2}, 0.01), 0);     // crosses the board
  EXPECT_EQ(capsuleInT({0.6, 0.0, -0.2}, {0.6, 0.0, 0.2}, 0.01), -1);    // crosses the plane beside the board
  EXPECT_EQ(capsuleInT({0.405, 0.0, -0.2}, {0.405, 0.0, 0.2}, 0.01), 0); // within a radius of the edge
  EXPECT_EQ(capsuleInT({0.1, 0.1, -0.05}, {0.2, 0.1, -0.30}, 0.06), 0);  // behind the board, also a contact
}

/* Collision in a run: the initial pose 9 cm from the board and turned 60 deg about x_E puts the
   array's body (5 cm radius, 11 cm long along z_E: link 8 of the snapshot) into the board; the run
   stops at its first step with the named status, its row written. The contact dynamics are off in
   the case study: the check is geometric. */
TEST(CaseRunnerStop, CollisionWithTheBoard)
{
  const TempDir dir("collision");
  const vpCaseConfig cfg = paper({"control.duration_s=2", "initial.distance_m=0.09", "initial.rx_deg=60"});
  const fs::path csv = dir / "run.csv";
  const vpRunResult res = runCase(cfg, spec(1, "minimal", vpCaseLaw::classical, csv));
  ASSERT_EQ(res.status, vpRunStatus::Collision) << res.message;
  EXPECT_NE(res.message.find("link 8 touches the target board"), std::string::npos) << res.message;
  const Csv c = readCsv(csv.string());
  expectCsvMatchesResult(c, res, cfg);
  // 12 cm away with the same turn, nothing touches.
  const vpRunResult ok =
      runCase(paper({"control.duration_s=2", "initial.distance_m=0.12", "initial.rx_deg=60"}), spec(1, "minimal", vpCaseLaw::classical, {}));
  EXPECT_NE(ok.status, vpRunStatus::Collision) << ok.message;
}

/* Divergence with the default rule (|e| > 3 |e(0)|): the swapped estimated model of
   TargetLostDuringMotion on a board and a range large enough that the rays do not leave it:
   the rotation about z_E grows, the rays become grazing and the readings grow without bound.
   (On the paper's 0.8 m board and 1 m range, readings are bounded by the range, |e_i| <= 0.8 m <
   3 |e(0)| = 2.1 m: the target is always lost first.) A large normal error does not diverge
   either: from theta ~ 40 deg the estimated plane becomes parallel to a sensor axis during the
   motion and the law reports target-lost (measured, see the report). */
TEST(CaseRunnerStop, DivergedSwappedModel)
{
  const TempDir dir("diverged");
  const vpCaseConfig cfg = paper({"control.duration_s=5", "cases[id=1].model_errors.minimal.alpha_offset_deg=[40,-40,0]",
                                  "sensors.max_range_m=5", "scene.target.size_m=[5,5]"});
  const fs::path csv = dir / "run.csv";
  const vpRunResult res = runCase(cfg, spec(1, "minimal", vpCaseLaw::classical, csv));
  ASSERT_EQ(res.status, vpRunStatus::Diverged) << res.message;
  const Csv c = readCsv(csv.string());
  expectCsvMatchesResult(c, res, cfg);
  const double e0 = eTrueNorm(c, 0), f = cfg.stop.divergence_factor;
  for (std::size_t r = 0; r + 1 < c.rows.size(); ++r) ASSERT_LE(eTrueNorm(c, r), f * e0) << "row " << r;
  EXPECT_GT(eTrueNorm(c, c.rows.size() - 1), f * e0) << "the run stops at the first row beyond the rule";
}

/* The divergence rule itself: factor 1.05 and a growing offset on the measured readings,
   delta_meas = delta_true - k t (k = 0.3 m/s). The law drives delta_meas to delta*, so delta_true
   follows delta* + k t (lagging by k / lambda): the robot backs away and |e_true| grows past
   1.05 |e(0)| after ~2.3 s while the readings stay below 1 m. The board is enlarged to 2 m x 2 m
   so that the rays, which spread as the robot backs away, stay on it (on the 0.8 m board a ray
   leaves it first, at 2.29 s: target-lost). Without the hook the same run decays (case I) and
   never meets the rule. */
TEST(CaseRunnerStop, DivergenceRuleWithGrowingOffset)
{
  const TempDir dir("divergence-rule");
  const vpCaseConfig cfg = paper({"control.duration_s=4", "stop.divergence_factor=1.05", "scene.target.size_m=[2,2]"});
  vpRunSpec s = spec(1, "minimal", vpCaseLaw::classical, dir / "run.csv");
  const double k = 0.3;
  s.perturbReadings = [k](double t, vpColVector &d) {
    for (unsigned int i = 0; i < d.size(); ++i) d[i] -= k * t;
  };
  const vpRunResult res = runCase(cfg, s);
  ASSERT_EQ(res.status, vpRunStatus::Diverged) << res.message;
  const Csv c = readCsv(s.csvPath);
  expectCsvMatchesResult(c, res, cfg);
  const double e0 = eTrueNorm(c, 0), f = cfg.stop.divergence_factor;
  for (std::size_t r = 0; r + 1 < c.rows.size(); ++r) ASSERT_LE(eTrueNorm(c, r), f * e0) << "row " << r;
  EXPECT_GT(eTrueNorm(c, c.rows.size() - 1), f * e0);
  EXPECT_NE(res.message.find("|e(0)|"), std::string::npos) << res.message;
  // The measured readings carry the offset: e(t) differs from e_true(t) by -C k t (+ noise).
  const std::size_t last = c.rows.size() - 1;
  EXPECT_NEAR(c.at(last, "e_1") - c.at(last, "e_true_1"), -k * c.at(last, "t"), 2.0 * cfg.sensors.noise_amplitude_m);

  const vpRunResult plain = runCase(cfg, spec(1, "minimal", vpCaseLaw::classical, dir / "plain.csv"));
  EXPECT_NE(plain.status, vpRunStatus::Diverged) << plain.message;
}

/* A NaN reading at t = 0.5 s: status non-finite, the CSV keeps the 50 rows before it (t < 0.5),
   all finite. The hook also checks, at every step, that the rows of the previous steps are already
   in the file (each row flushed when written). */
TEST(CaseRunnerStop, NonFiniteReadingKeepsTheRowsBefore)
{
  const TempDir dir("non-finite");
  const vpCaseConfig cfg = paper({"control.duration_s=1"});
  vpRunSpec s = spec(2, "redundant", vpCaseLaw::classical, dir / "run.csv");
  const double tNaN = 0.5;
  int calls = 0, flushFailures = 0;
  const std::string path = s.csvPath;
  s.perturbReadings = [&](double t, vpColVector &d) {
    // Step k = calls: header + k rows must be on disk already, in the run's temporary file (the
    // CSV appears under its name when the run ends: vpAtomicFile).
    std::size_t lines = 0;
    for (const auto &e : fs::directory_iterator(fs::path(path).parent_path()))
      if (e.path().filename().string().rfind(".run.csv.tmp.", 0) == 0) lines = countLines(e.path().string());
    if (lines != static_cast<std::size_t>(calls) + 1) ++flushFailures;
    ++calls;
    if (t >= tNaN - 1e-9) d[2] = std::nan("");
  };
  const vpRunResult res = runCase(cfg, s);
  EXPECT_EQ(res.status, vpRunStatus::NonFinite) << res.message;
  EXPECT_NE(res.message.find("non-finite"), std::string::npos) << res.message;
  EXPECT_EQ(flushFailures, 0) << "rows not flushed when written";
  const int expected = static_cast<int>(std::lround(tNaN / cfg.control.period_s));
  EXPECT_EQ(res.steps, expected);
  EXPECT_EQ(calls, expected + 1);
  const Csv c = readCsv(s.csvPath);
  expectCsvMatchesResult(c, res, cfg);
  ASSERT_FALSE(c.rows.empty());
  EXPECT_LT(c.rows.back()[0], tNaN);
}
