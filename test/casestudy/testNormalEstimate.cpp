// SPDX-License-Identifier: GPL-2.0-or-later
// The four readings of the paper's normal error theta (issue 12): each run's logged n^_T is checked
// against the definition of its reading, computed here from the logged columns and the
// configuration (not through vpCaseNormalEstimate), and normal_error_deg against the angle between
// the logged n_T and n^_T.
#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCaseRunner.h>
#include <casestudy/vpCaseScene.h>

#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpRxyzVector.h>
#include <visp3/core/vpThetaUVector.h>

#include <visp_proximity/vpProximityPlaneEstimator.h>

#include <gtest/gtest.h>

#include "vpTestCsv.h"
#include "vpTestTempDir.h"

#include <cmath>
#include <string>
#include <vector>

namespace
{
using vpprox_test::NumericCsv;
const double kPi = 3.14159265358979323846;

vpCaseConfig paper(const std::vector<std::string> &sets)
{
  vpCaseConfig cfg = loadCaseConfig(std::string(VPPROX_CONFIG_DIR) + "/paper.yaml");
  for (const std::string &s : sets) applyOverride(cfg, s);
  return cfg;
}

// Runs case 4 (theta = 27 deg) with \p reading for 1 s and returns its CSV.
NumericCsv run(const vpprox_test::TempDir &dir, const std::string &reading, const std::string &array, vpCaseLaw law,
               vpCasePlantKind plant, vpRunResult *result = nullptr, std::vector<std::string> sets = {})
{
  sets.push_back("control.duration_s=1");
  sets.push_back("cases[id=4].normal_estimate=" + reading);
  const vpCaseConfig cfg = paper(sets);
  vpRunSpec s;
  s.caseId = 4;
  s.array = array;
  s.law = law;
  s.plant = plant;
  s.csvPath = (dir / (reading + "-" + array + ".csv")).string();
  const vpRunResult r = runCase(cfg, s);
  if (result) *result = r;
  return vpprox_test::readNumericCsv(s.csvPath);
}

vpColVector vec(const NumericCsv &c, std::size_t r, const std::string &prefix)
{
  vpColVector v(3);
  for (int i = 0; i < 3; ++i) v[i] = c.at(r, prefix + "xyz"[i]);
  return v;
}

vpRotationMatrix rotationOfRow(const NumericCsv &c, std::size_t r)
{
  return vpRotationMatrix(vpThetaUVector(c.at(r, "tu_x"), c.at(r, "tu_y"), c.at(r, "tu_z")));
}

double angleDeg(const vpColVector &a, const vpColVector &b)
{
  return std::acos(std::max(-1.0, std::min(1.0, vpColVector::dotProd(a, b)))) * 180.0 / kPi;
}

const vpRotationMatrix Rz27(vpRxyzVector(0.0, 0.0, 27.0 * kPi / 180.0));

// Every row: n and n^ unit, normal_error_deg the angle between them (acos, independent of the
// runner's atan2 form: agrees to ~1e-6 deg away from 0).
void expectUnitAndLoggedAngle(const NumericCsv &c)
{
  ASSERT_GT(c.rows.size(), 50u);
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    const vpColVector n = vec(c, r, "n_"), h = vec(c, r, "nhat_");
    ASSERT_NEAR(n.frobeniusNorm(), 1.0, 1e-12) << "row " << r;
    ASSERT_NEAR(h.frobeniusNorm(), 1.0, 1e-12) << "row " << r;
    ASSERT_NEAR(c.at(r, "normal_error_deg"), angleDeg(n, h), 1e-6) << "row " << r;
  }
}
}  // namespace

TEST(NormalEstimate, RotatedTrueTurnsTheCurrentNormalByTheta)
{
  const vpprox_test::TempDir dir("normal", "rotated");
  const NumericCsv c = run(dir, "rotated_true", "minimal", vpCaseLaw::classical, vpCasePlantKind::kinematic);
  expectUnitAndLoggedAngle(c);
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    const vpColVector want = Rz27 * vec(c, r, "n_");
    for (int i = 0; i < 3; ++i) ASSERT_NEAR(c.at(r, std::string("nhat_") + "xyz"[i]), want[i], 1e-15) << "row " << r;
  }
}

// Constant in F_E: R_z(theta) times the true normal at the desired pose, which is +y of F_E there
// by construction of the desired pose (the plane y_E = -distance).
TEST(NormalEstimate, FixedDesiredIsConstantInTheArrayFrame)
{
  const vpprox_test::TempDir dir("normal", "fixed_desired");
  const NumericCsv c = run(dir, "fixed_desired", "redundant", vpCaseLaw::classical, vpCasePlantKind::kinematic);
  expectUnitAndLoggedAngle(c);
  const double th = 27.0 * kPi / 180.0;
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    ASSERT_NEAR(c.at(r, "nhat_x"), -std::sin(th), 1e-12) << "row " << r;
    ASSERT_NEAR(c.at(r, "nhat_y"), std::cos(th), 1e-12) << "row " << r;
    ASSERT_NEAR(c.at(r, "nhat_z"), 0.0, 1e-12) << "row " << r;
  }
  // The law's normal error is then not theta: at the start it includes the initial rotation.
  EXPECT_GT(std::fabs(c.at(0, "normal_error_deg") - 27.0), 1.0);
}

// Constant in F_0: fRe n^ is the same at every row (through the logged pose, so on the Panda this
// also checks that the estimate follows the robot's measured motion), and at the first row it is
// R_z(theta) n_T of the initial pose.
TEST(NormalEstimate, FixedInBaseIsConstantInTheRobotBase)
{
  for (vpCasePlantKind plant : {vpCasePlantKind::kinematic, vpCasePlantKind::bullet}) {
    SCOPED_TRACE(toString(plant));
    const vpprox_test::TempDir dir("normal", std::string("fixed_in_base-") + toString(plant));
    const NumericCsv c = run(dir, "fixed_in_base", "minimal", vpCaseLaw::classical, plant);
    expectUnitAndLoggedAngle(c);
    const vpColVector first = Rz27 * vec(c, 0, "n_");
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(c.at(0, std::string("nhat_") + "xyz"[i]), first[i], 1e-12);
    const vpColVector f0 = rotationOfRow(c, 0) * vec(c, 0, "nhat_");
    double worst = 0.0;
    for (std::size_t r = 0; r < c.rows.size(); ++r)
      worst = std::max(worst, (rotationOfRow(c, r) * vec(c, r, "nhat_") - f0).frobeniusNorm());
    // theta-u is printed exactly; the rotation rebuilt from it differs from fRe by ~1e-15.
    EXPECT_LT(worst, 1e-12);
    // ... while the estimate in F_E moves with the array (the robot turns by several degrees in 1 s).
    EXPECT_GT(angleDeg(vec(c, 0, "nhat_"), vec(c, c.rows.size() - 1, "nhat_")), 1.0);
  }
}

// The plane through the logged measured readings with the case's estimated extrinsics, turned by
// theta; and, with no noise and exact extrinsics, the fitted normal is the true one.
TEST(NormalEstimate, FittedIsThePlaneOfTheMeasuredReadings)
{
  const vpprox_test::TempDir dir("normal", "fitted");
  for (const char *array : {"minimal", "redundant"}) {
    SCOPED_TRACE(array);
    const NumericCsv c = run(dir, "fitted", array, vpCaseLaw::newLaw, vpCasePlantKind::kinematic);
    expectUnitAndLoggedAngle(c);
    const vpCaseConfig cfg = paper({});
    const vpCaseArrayConfig &a = cfg.array(array);
    const vpProximityPlaneEstimator fit(vpCaseScene::makeArray(a, cfg.caseById(4).estimatedExtrinsics(a)));
    const unsigned N = static_cast<unsigned>(a.sensors.size());
    for (std::size_t r = 0; r < c.rows.size(); ++r) {
      vpColVector d(N);
      for (unsigned i = 0; i < N; ++i) d[i] = c.at(r, "delta_" + std::to_string(i + 1));
      const vpColVector want = Rz27 * fit.estimate(d).normal;
      for (int i = 0; i < 3; ++i) ASSERT_NEAR(c.at(r, std::string("nhat_") + "xyz"[i]), want[i], 1e-12) << "row " << r;
    }
  }
  // Noise-free: the fit is exact, so the logged error is theta at every row (the normal of the
  // board lies in no special position: the check is |angle - 27| over 3-D vectors).
  const NumericCsv c = run(dir, "fitted", "minimal", vpCaseLaw::newLaw, vpCasePlantKind::kinematic, nullptr,
                           {"sensors.noise_amplitude_m=0"});
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    const vpColVector want = Rz27 * vec(c, r, "n_");
    for (int i = 0; i < 3; ++i) ASSERT_NEAR(c.at(r, std::string("nhat_") + "xyz"[i]), want[i], 1e-9) << "row " << r;
  }
}

TEST(NormalEstimate, DefaultIsRotatedTrueAndBadValuesAreRefused)
{
  vpCaseConfig cfg = paper({});
  for (const vpCaseDefinition &c : cfg.cases) EXPECT_EQ(c.normal_estimate, vpNormalEstimate::rotatedTrue);
  try {
    applyOverride(cfg, "cases[id=4].normal_estimate=fitted_plane");
    FAIL() << "a bad reading was accepted";
  } catch (const vpConfigError &ex) {
    const std::string m = ex.what();
    EXPECT_NE(m.find("normal_estimate"), std::string::npos) << m;
    for (const char *v : {"rotated_true", "fixed_desired", "fixed_in_base", "fitted"})
      EXPECT_NE(m.find(v), std::string::npos) << "the message lists " << v << ": " << m;
  }
  EXPECT_EQ(cfg.caseById(4).normal_estimate, vpNormalEstimate::rotatedTrue) << "a refused override changes nothing";
  for (const std::string &name : vpNormalEstimateNames()) EXPECT_EQ(toString(*parseNormalEstimate(name)), name);
}
