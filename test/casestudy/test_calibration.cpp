// SPDX-License-Identifier: GPL-2.0-or-later
// The calibration's case-study side: the calibrated array file's round trip (written by
// vpCalibratedArrayYaml, read by vpLoadArraysFile and by cases[].estimated_array_file), the key's
// refusals, the plan file's schema, and a plan run on the simulated Panda recovering the true array
// within its reported uncertainty.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include <casestudy/vpCaseCalibration.h>
#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCaseDomain.h>
#include <casestudy/vpCaseScene.h>

#include "vpTestTempDir.h"

using vpprox_test::TempDir;

namespace
{
const std::string kConfig = std::string(VPPROX_SOURCE_DIR) + "/config/paper.yaml";
const std::string kPlan = std::string(VPPROX_SOURCE_DIR) + "/config/calibration/case3_redundant.yaml";

void writeFile(const std::filesystem::path &p, const std::string &text)
{
  std::ofstream f(p);
  f << text;
}

std::string refusal(vpCaseConfig cfg, const std::string &assignment)
{
  try {
    applyOverrides(cfg, {assignment});
  } catch (const vpConfigError &e) {
    return e.what();
  }
  return "";
}

// An outcome whose calibrated extrinsics are the case-III model of the redundant array.
vpCalibrationOutcome fakeOutcome(const vpCaseConfig &cfg)
{
  vpCalibrationOutcome out;
  out.arrayName = "redundant";
  out.calibrated = cfg.caseById(3).estimatedExtrinsics(cfg.array("redundant"));
  return out;
}
}  // namespace

TEST(Calibration, CalibratedArrayFileRoundTrip)
{
  const TempDir dir("calibration", "roundtrip");
  const vpCaseConfig cfg = loadCaseConfig(kConfig);
  const vpCalibrationOutcome out = fakeOutcome(cfg);
  writeFile(dir / "a.yaml", vpCalibratedArrayYaml(cfg, out));
  const std::vector<vpCaseArrayConfig> arrays = vpLoadArraysFile((dir / "a.yaml").string());
  ASSERT_EQ(arrays.size(), 1u);
  EXPECT_EQ(arrays[0].name, "redundant");
  EXPECT_EQ(arrays[0].C, cfg.array("redundant").C);
  ASSERT_EQ(arrays[0].sensors.size(), out.calibrated.size());
  for (std::size_t i = 0; i < out.calibrated.size(); ++i) {
    EXPECT_EQ(arrays[0].sensors[i].r, out.calibrated[i].r) << "sensor " << i + 1;  // 17 digits: exact
    EXPECT_EQ(arrays[0].sensors[i].d, out.calibrated[i].d) << "sensor " << i + 1;
    // alpha goes through degrees: one rounding each way
    EXPECT_NEAR(arrays[0].sensors[i].alpha, out.calibrated[i].alpha, 4e-15 * std::fabs(out.calibrated[i].alpha)) << "sensor " << i + 1;
    EXPECT_EQ(arrays[0].sensors[i].ring, out.calibrated[i].ring);
  }
  // the case reads it as its estimated model of that array; the other array keeps its model_errors
  vpCaseConfig c2 = cfg;
  applyOverrides(c2, {"cases[id=1].estimated_array_file=" + (dir / "a.yaml").string()});
  const auto est = c2.caseById(1).estimatedExtrinsics(c2.array("redundant"));
  for (std::size_t i = 0; i < est.size(); ++i) EXPECT_EQ(est[i].r, arrays[0].sensors[i].r);
  const auto minimal = c2.caseById(1).estimatedExtrinsics(c2.array("minimal"));
  for (std::size_t i = 0; i < minimal.size(); ++i) EXPECT_EQ(minimal[i].alpha, c2.array("minimal").sensors[i].alpha);
  // and the servo library accepts it as the case's estimated array
  EXPECT_EQ(vpCaseScene::makeArray(c2, "redundant", 1).size(), 4u);
}

TEST(Calibration, EstimatedArrayFileIsValidatedAsAnyInput)
{
  const TempDir dir("calibration", "refusals");
  const vpCaseConfig cfg = loadCaseConfig(kConfig);
  const std::string key = "cases[id=3].estimated_array_file=";
  std::string m = refusal(cfg, key + (dir / "missing.yaml").string());
  EXPECT_NE(m.find("estimated_array_file"), std::string::npos) << m;
  EXPECT_NE(m.find("missing.yaml"), std::string::npos) << m;
  writeFile(dir / "three.yaml", "arrays:\n  redundant:\n    sensors:\n      - {r: 0.07, d: 0.055, alpha_deg: 250}\n"
                                "      - {r: 0.07, d: 0.055, alpha_deg: 290}\n      - {r: 0.07, d: -0.055, alpha_deg: 270}\n");
  m = refusal(cfg, key + (dir / "three.yaml").string());
  EXPECT_NE(m.find("has 3 sensors, 4 expected"), std::string::npos) << m;
  writeFile(dir / "other.yaml", "arrays:\n  plate:\n    sensors:\n      - {r: 0.07, d: 0.055, alpha_deg: 250}\n"
                                "      - {r: 0.07, d: 0.055, alpha_deg: 290}\n      - {r: 0.07, d: -0.055, alpha_deg: 270}\n");
  m = refusal(cfg, key + (dir / "other.yaml").string());
  EXPECT_NE(m.find("'plate' is not an array"), std::string::npos) << m;
  writeFile(dir / "bogus.yaml", "arrays:\n  minimal:\n    sensors:\n      - {r: 0.07, d: 0.055, alpha_deg: 250, bogus: 1}\n"
                                "      - {r: 0.07, d: 0.055, alpha_deg: 290}\n      - {r: 0.07, d: -0.055, alpha_deg: 270}\n");
  m = refusal(cfg, key + (dir / "bogus.yaml").string());
  EXPECT_NE(m.find("bogus"), std::string::npos) << m;
  writeFile(dir / "range.yaml", "arrays:\n  minimal:\n    sensors:\n      - {r: 7, d: 0.055, alpha_deg: 250}\n"
                                "      - {r: 0.07, d: 0.055, alpha_deg: 290}\n      - {r: 0.07, d: -0.055, alpha_deg: 270}\n");
  m = refusal(cfg, key + (dir / "range.yaml").string());
  EXPECT_NE(m.find(".r"), std::string::npos) << m;
  writeFile(dir / "c.yaml", "arrays:\n  redundant:\n    sensors:\n      - {r: 0.07, d: 0.055, alpha_deg: 250}\n"
                            "      - {r: 0.07, d: 0.055, alpha_deg: 290}\n      - {r: 0.07, d: -0.055, alpha_deg: 250}\n"
                            "      - {r: 0.07, d: -0.055, alpha_deg: 290}\n    C:\n      - [1, 1, 1, -1]\n"
                            "      - [1, 1, -1, -1]\n      - [1, 1, 1, 1]\n");
  m = refusal(cfg, key + (dir / "c.yaml").string());
  EXPECT_NE(m.find("another C"), std::string::npos) << m;
}

// The certificate takes a case's model errors as offsets and scales: it refuses an estimated array
// file for the array it certifies, naming the key, and still serves the other array.
TEST(Calibration, CertificateRefusesAnEstimatedArrayFile)
{
  const TempDir dir("calibration", "certificate");
  vpCaseConfig cfg = loadCaseConfig(kConfig);
  writeFile(dir / "a.yaml", vpCalibratedArrayYaml(cfg, fakeOutcome(cfg)));
  applyOverrides(cfg, {"cases[id=3].estimated_array_file=" + (dir / "a.yaml").string()});
  try {
    vpCaseCertificateProblem(cfg, 3, "redundant", vpCaseLaw::classical);
    ADD_FAILURE() << "no refusal";
  } catch (const vpConfigError &e) {
    EXPECT_NE(std::string(e.what()).find("estimated_array_file"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(vpCaseCertificateProblem(cfg, 3, "minimal", vpCaseLaw::classical));
}

TEST(Calibration, PlanFileSchemaRefusesNamingTheKey)
{
  const vpCaseConfig cfg = loadCaseConfig(kConfig);
  const std::string head = "calibration:\n  name: t\n  case: 3\n  array: redundant\n";
  const std::string poses = "  poses:\n    - q_rad: [0, -0.3, 0, -2.2, 0, 2.0, 0.785]\n    - q_rad: [0, -0.3, 0, -2.2, 0, 2.0, 0.7]\n";
  EXPECT_NO_THROW(loadCalibrationPlanFromString(head + poses, "p.yaml", cfg));
  auto msg = [&](const std::string &text) {
    try {
      loadCalibrationPlanFromString(text, "p.yaml", cfg);
    } catch (const vpConfigError &e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(msg(head + "  bogus: 1\n" + poses).find("bogus"), std::string::npos);
  EXPECT_NE(msg("calibration:\n  name: t\n  case: 9\n  array: redundant\n" + poses).find("calibration.case"), std::string::npos);
  EXPECT_NE(msg("calibration:\n  name: t\n  case: 3\n  array: plate\n" + poses).find("calibration.array"), std::string::npos);
  EXPECT_NE(msg(head + "  poses:\n    - q_rad: [0, -0.3, 0, -2.2, 0, 2.0]\n    - q_rad: [0, -0.3, 0, -2.2, 0, 2.0, 0.7]\n").find("q_rad"),
            std::string::npos);
  EXPECT_NE(msg(head + "  model: rings\n" + poses).find("calibration.model"), std::string::npos);
}

// The shipped plan on the simulated Panda from case III's model: every recovered parameter within
// 4 reported standard deviations of the truth (5 mm noise), and the residual RMS at the noise's
// (a / sqrt(3) = 2.89 mm for U[-5 mm, 5 mm]) within 15 %.
TEST(Calibration, ShippedPlanRecoversTheTrueArrayWithinItsUncertainty)
{
  const vpCaseConfig cfg = loadCaseConfig(kConfig);
  const vpCalibrationPlan plan = loadCalibrationPlan(kPlan, cfg);
  const vpCalibrationOutcome out = vpRunCalibration(cfg, plan);
  const vpProximityCalibration::Result &r = out.result;
  EXPECT_NEAR(r.residualRms, 0.005 / std::sqrt(3.0), 0.15 * 0.005 / std::sqrt(3.0));
  for (std::size_t i = 0; i < out.truth.size(); ++i) {
    const unsigned int k = static_cast<unsigned int>(3 * i);
    EXPECT_LT(std::fabs(r.rings[i].alpha - out.truth[i].alpha), 4.0 * r.stdDev[k]) << "alpha_" << i + 1;
    EXPECT_LT(std::fabs(r.rings[i].r - out.truth[i].r), 4.0 * r.stdDev[k + 1]) << "r_" << i + 1;
    EXPECT_LT(std::fabs(r.rings[i].d - out.truth[i].d), 4.0 * r.stdDev[k + 2]) << "d_" << i + 1;
  }
}
