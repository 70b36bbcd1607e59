// SPDX-License-Identifier: GPL-2.0-or-later
// Tests of the case-study configuration: the real config/paper.yaml holds the paper's numbers
// (Tables I-III, case IV, Section IV text), and every kind of bad input is rejected with a message
// naming the file, the key, the value and what is allowed.
#include <casestudy/vpCaseConfig.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "vpTestCaseConfig.h"

namespace
{
const double kDeg = 3.14159265358979323846 / 180.0;
const std::string kPaperPath = std::string(VPPROX_CONFIG_DIR) + "/paper.yaml";

std::string readText(const std::string &path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string paperText()
{
  static const std::string text = readText(kPaperPath);
  return text;
}

// The paper's text with the first occurrence of `from` replaced by `to` (which must exist).
std::string edited(const std::string &from, const std::string &to)
{
  std::string t = paperText();
  const std::size_t p = t.find(from);
  EXPECT_NE(p, std::string::npos) << "test setup: '" << from << "' not in paper.yaml";
  if (p != std::string::npos)
    t.replace(p, from.size(), to);
  return t;
}

std::string tempPath(const std::string &name)
{
  return std::string(VPPROX_BINARY_DIR) + "/test_config_" + name + ".yaml";
}

// Writes `text` to a temporary file, loads it and returns the error message ("" if no error).
std::string loadError(const std::string &text, const std::string &name)
{
  const std::string path = tempPath(name);
  {
    std::ofstream out(path, std::ios::binary);
    out << text;
  }
  try {
    loadCaseConfig(path);
  } catch (const vpConfigError &e) {
    std::remove(path.c_str());
    return e.what();
  }
  std::remove(path.c_str());
  return "";
}

// Expects an error whose message holds the file name and every one of `parts`.
void expectError(const std::string &text, const std::string &name, const std::vector<std::string> &parts)
{
  const std::string msg = loadError(text, name);
  ASSERT_FALSE(msg.empty()) << "no error for " << name;
  EXPECT_NE(msg.find(tempPath(name)), std::string::npos) << "file not named: " << msg;
  for (const auto &p : parts)
    EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' missing in: " << msg;
}

vpCaseConfig paper() { return loadCaseConfig(kPaperPath); }

// The paper's own text, when available (shared/ beside the repository), to cross-check numbers.
std::string paperMarkdown()
{
  for (const std::string &p : {std::string(VPPROX_SOURCE_DIR) + "/../shared/paper/thomas-chaumette-ral2023-plane-to-plane.md",
                              std::string("/work/shared/paper/thomas-chaumette-ral2023-plane-to-plane.md")}) {
    const std::string t = readText(p);
    if (!t.empty())
      return t;
  }
  return "";
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// The real configuration
// ---------------------------------------------------------------------------------------------

TEST(CaseConfigPaper, TableIExtrinsics)
{
  const vpCaseConfig cfg = paper();
  ASSERT_EQ(cfg.arrays.size(), 2u);
  const auto &m = cfg.array("minimal");
  ASSERT_EQ(m.sensors.size(), 3u);
  const double alphaM[3] = {250, 290, 270};
  const double dM[3] = {0.055, 0.055, -0.055};
  const int ringM[3] = {1, 1, 2};
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(m.sensors[i].r, 0.07) << i;
    EXPECT_DOUBLE_EQ(m.sensors[i].d, dM[i]) << i;
    EXPECT_NEAR(m.sensors[i].alpha, alphaM[i] * kDeg, 1e-12) << i;
    EXPECT_EQ(m.sensors[i].ring, ringM[i]) << i;
  }
  // C defaults to I3 (eq. (6))
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      EXPECT_EQ(m.C[i][j], i == j ? 1.0 : 0.0);

  const auto &r = cfg.array("redundant");
  ASSERT_EQ(r.sensors.size(), 4u);
  const double alphaR[4] = {250, 290, 250, 290};
  const double dR[4] = {0.055, 0.055, -0.055, -0.055};
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(r.sensors[i].r, 0.07) << i;
    EXPECT_DOUBLE_EQ(r.sensors[i].d, dR[i]) << i;
    EXPECT_NEAR(r.sensors[i].alpha, alphaR[i] * kDeg, 1e-12) << i;
  }
  // eq. (9)
  const double C[3][4] = {{1, -1, 1, -1}, {1, 1, -1, -1}, {1, 1, 1, 1}};
  ASSERT_EQ(r.C.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(r.C[i].size(), 4u);
    for (int j = 0; j < 4; ++j)
      EXPECT_EQ(r.C[i][j], C[i][j]) << i << "," << j;
  }
}

TEST(CaseConfigPaper, TableIICaseII)
{
  const vpCaseConfig cfg = paper();
  const auto &c = cfg.caseById(2);
  EXPECT_DOUBLE_EQ(c.normal_error_deg, 10.0);
  const auto m = c.estimatedExtrinsics(cfg.array("minimal"));
  const double alphaM[3] = {260, 300, 260};  // +10, +10 on ring 1; -10 on ring 2
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(m[i].alpha, alphaM[i] * kDeg, 1e-12) << i;
    EXPECT_NEAR(m[i].r, 1.2 * 0.07, 1e-15) << i;
    EXPECT_NEAR(m[i].d, 1.2 * cfg.array("minimal").sensors[i].d, 1e-15) << i;
  }
  const auto r = c.estimatedExtrinsics(cfg.array("redundant"));
  const double alphaR[4] = {260, 300, 240, 280};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(r[i].alpha, alphaR[i] * kDeg, 1e-12) << i;
    EXPECT_NEAR(r[i].r, 0.084, 1e-15) << i;
    EXPECT_NEAR(std::fabs(r[i].d), 0.066, 1e-15) << i;
  }
}

TEST(CaseConfigPaper, TableIIICaseIII)
{
  const vpCaseConfig cfg = paper();
  const auto &c = cfg.caseById(3);
  EXPECT_DOUBLE_EQ(c.normal_error_deg, 0.0);
  const auto m = c.estimatedExtrinsics(cfg.array("minimal"));
  const double alphaM[3] = {268, 308, 252};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(m[i].alpha, alphaM[i] * kDeg, 1e-12) << i;
    EXPECT_NEAR(m[i].r, 0.084, 1e-15) << i;
  }
  const auto r = c.estimatedExtrinsics(cfg.array("redundant"));
  const double alphaR[4] = {268, 308, 232, 272};
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(r[i].alpha, alphaR[i] * kDeg, 1e-12) << i;
}

TEST(CaseConfigPaper, CasesIandIVExactExtrinsics)
{
  const vpCaseConfig cfg = paper();
  EXPECT_DOUBLE_EQ(cfg.caseById(1).normal_error_deg, 0.0);
  EXPECT_DOUBLE_EQ(cfg.caseById(4).normal_error_deg, 27.0);
  for (int id : {1, 4})
    for (const auto &a : cfg.arrays) {
      const auto est = cfg.caseById(id).estimatedExtrinsics(a);
      for (std::size_t i = 0; i < est.size(); ++i) {
        EXPECT_EQ(est[i].alpha, a.sensors[i].alpha);
        EXPECT_EQ(est[i].r, a.sensors[i].r);
        EXPECT_EQ(est[i].d, a.sensors[i].d);
      }
    }
  ASSERT_EQ(cfg.cases.size(), 4u);
}

TEST(CaseConfigPaper, SectionIVValues)
{
  const vpCaseConfig cfg = paper();
  EXPECT_DOUBLE_EQ(cfg.control.lambda, 0.8);
  EXPECT_DOUBLE_EQ(cfg.sensors.noise_amplitude_m, 0.005);
  EXPECT_DOUBLE_EQ(cfg.desired_distance_m, 0.20);
  EXPECT_DOUBLE_EQ(cfg.scene.tilt_deg, 30.0);
  ASSERT_EQ(cfg.control.laws.size(), 2u);
  EXPECT_EQ(cfg.control.laws[0], vpCaseLaw::classical);
  EXPECT_EQ(cfg.control.laws[1], vpCaseLaw::newLaw);
  EXPECT_EQ(cfg.control.interaction, vpCaseInteraction::current);
  EXPECT_EQ(cfg.robot.model_file, "data/panda.yaml");
  for (int j = 0; j < 7; ++j) {
    EXPECT_GE(cfg.robot.q0_rad[j], kPandaQMin[j]);
    EXPECT_LE(cfg.robot.q0_rad[j], kPandaQMax[j]);
  }
  // period a multiple of the physics step
  const double k = cfg.control.period_s / cfg.robot.physics_dt_s;
  EXPECT_NEAR(k, std::round(k), 1e-9);
}

// Cross-check against the paper's text itself (Section IV, Tables I-III).
TEST(CaseConfigPaper, MatchesPaperText)
{
  const std::string md = paperMarkdown();
  if (md.empty())
    GTEST_SKIP() << "paper text not found beside the repository";
  const vpCaseConfig cfg = paper();
  auto number = [&](const std::string &re) {
    std::smatch m;
    EXPECT_TRUE(std::regex_search(md, m, std::regex(re))) << re;
    return m.size() > 1 ? std::stod(m[1].str()) : std::nan("");
  };
  EXPECT_DOUBLE_EQ(cfg.control.lambda, number(R"(set to  \$\\lambda = ([0-9.]+)\$)"));
  EXPECT_DOUBLE_EQ(cfg.array("minimal").sensors[0].d * 100, number(R"(d_1 = ([0-9.]+)\\text\{ cm\})"));
  EXPECT_DOUBLE_EQ(cfg.array("minimal").sensors[2].d * 100, number(R"(d_2 = (-[0-9.]+)\\text\{ cm\})"));
  EXPECT_DOUBLE_EQ(cfg.array("minimal").sensors[0].r * 100, number(R"(r_1 = ([0-9.]+)\\text\{ cm\})"));
  EXPECT_DOUBLE_EQ(cfg.sensors.noise_amplitude_m, number(R"(\[-([0-9.]+)\\text\{ m\})"));
  EXPECT_DOUBLE_EQ(cfg.desired_distance_m * 100, number(R"(distance of ([0-9.]+) cm)"));
  EXPECT_DOUBLE_EQ(cfg.scene.tilt_deg, number(R"(orientation of  \$([0-9.]+)\^\\circ)"));
  EXPECT_DOUBLE_EQ(cfg.caseById(4).normal_error_deg, number(R"(\\theta = ([0-9.]+)\^\\circ\$ , while)"));
  // Table I angles in print order: e_m alpha_1, alpha_3, e_r alpha_1, alpha_3, then alpha_2, alpha_2, alpha_4
  std::vector<double> angles;
  const std::regex re(R"(\\alpha_[1-4] = ([0-9]+)\^\\circ)");
  for (auto it = std::sregex_iterator(md.begin(), md.end(), re); it != std::sregex_iterator(); ++it)
    angles.push_back(std::stod((*it)[1].str()));
  ASSERT_GE(angles.size(), 7u);
  const auto &m = cfg.array("minimal").sensors;
  const auto &r = cfg.array("redundant").sensors;
  EXPECT_NEAR(m[0].alpha, angles[0] * kDeg, 1e-12);
  EXPECT_NEAR(m[2].alpha, angles[1] * kDeg, 1e-12);
  EXPECT_NEAR(r[0].alpha, angles[2] * kDeg, 1e-12);
  EXPECT_NEAR(r[2].alpha, angles[3] * kDeg, 1e-12);
  EXPECT_NEAR(m[1].alpha, angles[4] * kDeg, 1e-12);
  EXPECT_NEAR(r[1].alpha, angles[5] * kDeg, 1e-12);
  EXPECT_NEAR(r[3].alpha, angles[6] * kDeg, 1e-12);
  // Tables II and III: offsets "+ 10^\circ" / "- 10^\circ", "1.2 d_i", theta.
  for (const auto &tc : {std::make_pair(2, std::string("10")), std::make_pair(3, std::string("18"))}) {
    const double off = std::stod(tc.second);
    EXPECT_NE(md.find("\\alpha_1 + " + tc.second + "^\\circ"), std::string::npos);
    EXPECT_NE(md.find("\\alpha_3 - " + tc.second + "^\\circ"), std::string::npos);
    const auto &c = cfg.caseById(tc.first);
    EXPECT_EQ(c.modelError("minimal", 3).alpha_offset_deg, (std::vector<double>{off, off, -off}));
    EXPECT_EQ(c.modelError("redundant", 4).alpha_offset_deg, (std::vector<double>{off, off, -off, -off}));
    EXPECT_DOUBLE_EQ(c.modelError("minimal", 3).r_scale, 1.2);
    EXPECT_DOUBLE_EQ(c.modelError("redundant", 4).d_scale, 1.2);
  }
  EXPECT_NE(md.find(R"(\hat{d}_i = 1.2 d_i, \hat{r}_i = 1.2 r_i, (i = 1, 2), \theta = 10^\circ)"), std::string::npos);
  EXPECT_NE(md.find(R"(\hat{d}_i = 1.2 d_i, \hat{r}_i = 1.2 r_i, (i = 1, 2), \theta = 0^\circ)"), std::string::npos);
}

/* The same text from a file or from memory gives the same configuration, every field (names,
   extrinsics, C, model errors, each setting), only the source name differs; and a configuration
   that differs in one field is told apart (the comparison can fail). Catches a key that one
   entry point reads and the other ignores or defaults. */
TEST(CaseConfigPaper, LoadFromStringSameAsFile)
{
  const vpCaseConfig a = paper();
  const vpCaseConfig b = loadCaseConfigFromString(paperText(), "memory");
  EXPECT_EQ(b.source_name, "memory");
  EXPECT_EQ(vpprox_test::configDifference(a, b), "");
  EXPECT_EQ(a.source_text, b.source_text);
  vpCaseConfig c = b;
  applyOverride(c, "cases[id=2].model_errors.redundant.d_scale=1.3");
  EXPECT_NE(vpprox_test::configDifference(a, c).find("d_scale"), std::string::npos) << vpprox_test::configDifference(a, c);
}

// ---------------------------------------------------------------------------------------------
// One test per kind of bad input
// ---------------------------------------------------------------------------------------------

TEST(CaseConfigErrors, OutOfRange)
{
  expectError(edited("lambda: 0.8", "lambda: -1"), "neg_lambda",
              {"key 'control.lambda'", "value -1 is out of range", "allowed: in (0, 1000]"});
  expectError(edited("lambda: 0.8", "lambda: 0"), "zero_lambda", {"key 'control.lambda'", "value 0", "(0, 1000]"});
  expectError(edited("noise_amplitude_m: 0.005", "noise_amplitude_m: -0.001"), "neg_noise",
              {"key 'sensors.noise_amplitude_m'", "value -0.001", "allowed: in [0, 0.1]"});
  expectError(edited("duration_s: 10.0", "duration_s: 0"), "zero_duration",
              {"key 'control.duration_s'", "value 0", "allowed: in (0, 3600]"});
  expectError(edited("latency_s: 0.0", "latency_s: -0.01"), "neg_latency",
              {"key 'sensors.latency_s'", "value -0.01", "allowed: in [0, 1]"});
  expectError(edited("normal_error_deg: 27", "normal_error_deg: 90"), "theta90",
              {"key 'cases[3].normal_error_deg'", "value 90", "allowed: in (-90, 90)"});
  expectError(edited("tilt_deg: 30", "tilt_deg: 95"), "tilt", {"key 'scene.target.tilt_deg'", "value 95", "(-90, 90)"});
  expectError(edited("{r: 0.07, d: 0.055, alpha_deg: 250, ring: 1}", "{r: -0.07, d: 0.055, alpha_deg: 250, ring: 1}"),
              "neg_r", {"key 'arrays.minimal.sensors[0].r'", "value -0.07", "allowed: in [0, 1]"});
  expectError(edited("alpha_deg: 250", "alpha_deg: 400"), "alpha400",
              {"key 'arrays.minimal.sensors[0].alpha_deg'", "value 400", "[-360, 360]"});
  expectError(edited("r_scale: 1.2", "r_scale: 0"), "rscale0",
              {"key 'cases[1].model_errors.minimal.r_scale'", "value 0", "(0, 10]"});
  expectError(edited("divergence_factor: 3.0", "divergence_factor: 1"), "divfactor",
              {"key 'stop.divergence_factor'", "value 1", "(1, 1000000)"});
}

TEST(CaseConfigErrors, LineNumberOfTheKey)
{
  const std::string text = edited("lambda: 0.8", "lambda: -1");
  const std::size_t pos = text.find("lambda: -1");
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
  expectError(text, "line", {":" + std::to_string(line) + ": key 'control.lambda'"});
}

TEST(CaseConfigErrors, NotFinite)
{
  expectError(edited("noise_amplitude_m: 0.005", "noise_amplitude_m: .nan"), "nan",
              {"key 'sensors.noise_amplitude_m'", "value .nan is not finite", "allowed: in [0, 0.1]"});
  expectError(edited("lambda: 0.8", "lambda: .inf"), "inf", {"key 'control.lambda'", ".inf is not finite", "(0, 1000]"});
  expectError(edited("lambda: 0.8", "lambda: -.Inf"), "minf", {"key 'control.lambda'", "-.Inf is not finite"});
  expectError(edited("lambda: 0.8", "lambda: 1e999"), "overflow", {"key 'control.lambda'", "1e999 is not finite"});
  expectError(edited("position_m: [0.60, 0.0, 0.25]", "position_m: [0.60, .NaN, 0.25]"), "pos_nan",
              {"key 'scene.target.position_m[1]'", ".NaN is not finite"});
}

TEST(CaseConfigErrors, WrongType)
{
  expectError(edited("lambda: 0.8", "lambda: abc"), "abc",
              {"key 'control.lambda'", "value 'abc' is not a number", "allowed: in (0, 1000]"});
  expectError(edited("lambda: 0.8", "lambda: [0.8]"), "list", {"key 'control.lambda'", "expected a number, got a list"});
  expectError(edited("lambda: 0.8", "lambda: 0x10"), "hex", {"key 'control.lambda'", "'0x10' is not a number"});
  expectError(edited("lambda: 0.8", "lambda:"), "empty", {"key 'control.lambda'", "has no value"});
  expectError(edited("end_on_convergence: false", "end_on_convergence: maybe"), "bool",
              {"key 'stop.end_on_convergence'", "'maybe' is not a boolean", "allowed: true or false"});
  expectError(edited("solver_iterations: 50", "solver_iterations: 5.5"), "int",
              {"key 'robot.solver_iterations'", "5.5 is not an integer", "[1, 1000]"});
  {
    auto cfg = paper();
    try {
      applyOverride(cfg, "control", "3");
      FAIL() << "control: 3 accepted";
    } catch (const vpConfigError &e) {
      EXPECT_NE(std::string(e.what()).find("key 'control': expected a map of keys, got '3'"), std::string::npos) << e.what();
    }
  }
  expectError(edited("name: perfect", "name: \"Perfect Case\""), "name",
              {"key 'cases[0].name'", "'Perfect Case'", "a-z 0-9 _ -"});
}

TEST(CaseConfigErrors, Seed)
{
  expectError(edited("seed: 1", "seed: -1"), "seed_neg", {"key 'sensors.seed'", "-1 is out of range", "[0, 4294967295]"});
  expectError(edited("seed: 1", "seed: 1.5"), "seed_frac", {"key 'sensors.seed'", "1.5 is not an integer"});
  expectError(edited("seed: 1", "seed: 4294967296"), "seed_big", {"key 'sensors.seed'", "4294967296 is out of range"});
  expectError(edited("seed: 1", "seed: x"), "seed_x", {"key 'sensors.seed'", "'x' is not an integer"});
  expectError(edited("seed: 1", "seed: 123456789012345678901234"), "seed_huge",
              {"key 'sensors.seed'", "is out of range"});
  const auto cfg = loadCaseConfigFromString(edited("seed: 1", "seed: 4294967295"), "max_seed");
  EXPECT_EQ(cfg.sensors.seed, 4294967295u);
}

TEST(CaseConfigErrors, MissingKey)
{
  expectError(edited("  lambda: 0.8\n", ""), "missing_lambda",
              {"key 'control.lambda'", "missing required key", "allowed: in (0, 1000]"});
  expectError(edited("desired:\n  distance_m: 0.20\n", ""), "missing_desired", {"key 'desired'", "missing required key"});
  expectError("", "empty_file", {"the file is empty"});
  EXPECT_THROW(loadCaseConfig(tempPath("does_not_exist")), vpConfigError);
}

TEST(CaseConfigErrors, UnknownKeySuggestsClosest)
{
  expectError(edited("lambda: 0.8", "lamda: 0.8"), "lamda",
              {"unknown key 'control.lamda'; did you mean 'control.lambda'?"});
  expectError(edited("\ncontrol:\n", "\ncontrl:\n"), "contrl", {"unknown key 'contrl'; did you mean 'control'?"});
  expectError(edited("alpha_deg: 250", "alpha_dg: 250"), "alpha_dg",
              {"unknown key 'arrays.minimal.sensors[0].alpha_dg'; did you mean 'arrays.minimal.sensors[0].alpha_deg'?"});
  expectError(edited("minimal:   {alpha_offset_deg: [10", "minimall:   {alpha_offset_deg: [10"), "array_name",
              {"unknown key 'cases[1].model_errors.minimall'", "did you mean 'cases[1].model_errors.minimal'?"});
  expectError(edited("interaction: current", "interaction: curent"), "enum",
              {"key 'control.interaction'", "'curent' is not allowed; did you mean 'current'?"});
  expectError(edited("laws: [classical, new]", "laws: [clasical, new]"), "law",
              {"key 'control.laws[0]'", "did you mean 'classical'?"});
}

TEST(CaseConfigErrors, YamlSyntaxWithLine)
{
  const std::string text = edited("lambda: 0.8", "lambda: [0.8");
  const std::string msg = loadError(text, "syntax");
  EXPECT_NE(msg.find("YAML syntax error"), std::string::npos) << msg;
  EXPECT_TRUE(std::regex_search(msg, std::regex(tempPath("syntax") + ":[0-9]+:[0-9]+: "))) << msg;
  expectError(edited("\ncontrol:\n", "\ncontrol:\n  lambda: 0.5\n"), "dup", {"key 'control.lambda'", "duplicate key"});
  expectError(std::string(200, '[') + std::string(200, ']'), "deep_flow", {"nesting too deep"});
  std::string block;
  for (int i = 0; i < 300; ++i)
    block += "- ";
  expectError(block + "x\n", "deep_block", {"nesting too deep"});
}

TEST(CaseConfigErrors, CombinationMatrix)
{
  expectError(edited("- [1, 1, 1, 1]", "- [1, 1, 1]"), "c_row",
              {"key 'arrays.redundant.C[2]'", "a list of 3 entries", "allowed: a list of 4 numbers"});
  expectError(edited("- [1, 1, 1, 1]", "- [1, -1, 1, -1]"), "c_rank",
              {"key 'arrays.redundant.C'", "rank < 3", "allowed: a 3x4 matrix of rank 3"});
  expectError(edited("      - [1, 1, 1, 1]\n", ""), "c_rows", {"key 'arrays.redundant.C'", "a list of 2 entries", "3 rows"});
  expectError(edited("    C:\n      - [1, -1, 1, -1]\n      - [1, 1, -1, -1]\n      - [1, 1, 1, 1]\n", ""), "c_missing",
              {"key 'arrays.redundant.C'", "missing required key for an array of 4 sensors"});
}

TEST(CaseConfigErrors, SensorCount)
{
  auto cfg = paper();
  try {
    applyOverride(cfg, "arrays.minimal.sensors", "[{r: 0.07, d: 0.055, alpha_deg: 250}, {r: 0.07, d: 0.055, alpha_deg: 290}]");
    FAIL() << "2 sensors accepted";
  } catch (const vpConfigError &e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("key 'arrays.minimal.sensors'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("a list of 2 entries; allowed: a list of 3 to 16"), std::string::npos) << msg;
  }
  std::string many = "[";
  for (int i = 0; i < 17; ++i)
    many += std::string(i ? ", " : "") + "{r: 0.07, d: 0.055, alpha_deg: 270}";
  many += "]";
  EXPECT_THROW(applyOverride(cfg, "arrays.minimal.sensors", many), vpConfigError);
  // model errors must have one offset per sensor of the array
  expectError(edited("[10, 10, -10, -10]", "[10, 10, -10]"), "offsets",
              {"key 'cases[1].model_errors.redundant.alpha_offset_deg'", "a list of 3 entries",
               "allowed: a list of 4 offsets"});
}

TEST(CaseConfigErrors, JointLimitsAndRobot)
{
  expectError(edited("q0_rad: [0.0, -0.3, 0.0, -2.2,", "q0_rad: [0.0, -0.3, 0.0, 0.0,"), "q4",
              {"key 'robot.q0_rad[3]'", "value 0.0 is out of range", "allowed: in [-3.0718, -0.0698] (Panda joint 4"});
  expectError(edited("q0_rad: [0.0, -0.3,", "q0_rad: [0.0, -1.9,"), "q2", {"key 'robot.q0_rad[1]'", "[-1.7628, 1.7628]"});
  expectError(edited("q0_rad: [0.0, -0.3, 0.0,", "q0_rad: [-0.3, 0.0,"), "q_count",
              {"key 'robot.q0_rad'", "a list of 6 entries", "allowed: a list of 7"});
  expectError(edited("physics_dt_s: 0.001", "physics_dt_s: 0.02"), "dt", {"key 'robot.physics_dt_s'", "(0, 0.01]"});
  expectError(edited("solver_iterations: 50", "solver_iterations: 0"), "iter", {"key 'robot.solver_iterations'"});
}

TEST(CaseConfigErrors, TimingConsistency)
{
  expectError(edited("period_s: 0.01", "period_s: 0.0105"), "period_mult",
              {"key 'control.period_s'", "value 0.0105 is not a multiple", "allowed: >= 0.001 s (robot.physics_dt_s)"});
  expectError(edited("period_s: 0.01", "period_s: 0.0005"), "period_small", {"key 'control.period_s'", "0.0005"});
  expectError(edited("sampling_period_s: 0.01", "sampling_period_s: 0.0125"), "sampling",
              {"key 'sensors.sampling_period_s'", "not a multiple"});
  expectError(edited("latency_s: 0.0", "latency_s: 0.0005"), "latency", {"key 'sensors.latency_s'", "not a multiple"});
  expectError(edited("duration_s: 10.0", "duration_s: 0.005"), "duration_period",
              {"key 'control.duration_s'", "shorter than one control period"});
  expectError(edited("convergence_hold_s: 1.0", "convergence_hold_s: 20"), "hold",
              {"key 'stop.convergence_hold_s'", "allowed: <= 10"});
  expectError(edited("distance_m: 0.20", "distance_m: 1.5"), "distance",
              {"key 'desired.distance_m'", "allowed: < 1 (sensors.max_range_m)"});
}

TEST(CaseConfigErrors, Geometry)
{
  expectError(edited("alpha_deg: 250", "alpha_deg: 90"), "facing",
              {"key 'arrays.minimal.sensors[0].alpha_deg'", "value 90", "does not face the plane"});
  // theta 80 with alpha 250 + 10: sin(260 - 80) = 0 -> the estimated sensor is parallel to the plane
  expectError(edited("normal_error_deg: 10", "normal_error_deg: 80"), "est_facing",
              {"key 'cases[1].model_errors.minimal.alpha_offset_deg[0]'", "does not face the estimated plane"});
  expectError(edited("id: 4", "id: 3"), "dup_id", {"key 'cases[3].id'", "repeated"});
}

TEST(CaseConfig, RingOffsetsEqualPerSensorOffsets)
{
  const auto cfg = loadCaseConfigFromString(
    edited("redundant: {alpha_offset_deg: [10, 10, -10, -10]", "redundant: {ring_alpha_offset_deg: [10, -10]"), "ring");
  const auto ref = paper();
  const auto a = cfg.caseById(2).estimatedExtrinsics(cfg.array("redundant"));
  const auto b = ref.caseById(2).estimatedExtrinsics(ref.array("redundant"));
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_DOUBLE_EQ(a[i].alpha, b[i].alpha) << i;
  expectError(edited("redundant: {alpha_offset_deg: [10, 10, -10, -10]",
                     "redundant: {ring_alpha_offset_deg: [10, -10], alpha_offset_deg: [10, 10, -10, -10]"),
              "both", {"ring_alpha_offset_deg", "at most one of the two"});
}

// ---------------------------------------------------------------------------------------------
// Overrides (--set key=value)
// ---------------------------------------------------------------------------------------------

TEST(CaseConfigOverride, AppliedAndRecorded)
{
  auto cfg = paper();
  applyOverride(cfg, "control.lambda", "0.5");
  EXPECT_DOUBLE_EQ(cfg.control.lambda, 0.5);
  applyOverride(cfg, "cases[id=4].normal_error_deg=20");
  EXPECT_DOUBLE_EQ(cfg.caseById(4).normal_error_deg, 20.0);
  applyOverride(cfg, "cases.0.normal_error_deg", "5");
  EXPECT_DOUBLE_EQ(cfg.caseById(1).normal_error_deg, 5.0);
  applyOverride(cfg, "arrays.redundant.sensors[3].r=0.08");
  EXPECT_DOUBLE_EQ(cfg.array("redundant").sensors[3].r, 0.08);
  applyOverride(cfg, "robot.q0_rad", "[0, 0, 0, -1.5, 0, 1.5, 0]");
  EXPECT_DOUBLE_EQ(cfg.robot.q0_rad[3], -1.5);
  EXPECT_DOUBLE_EQ(cfg.control.lambda, 0.5) << "earlier overrides kept";
  ASSERT_EQ(cfg.overrides.size(), 5u);
  EXPECT_EQ(cfg.overrides[0].first, "control.lambda");
  EXPECT_EQ(cfg.overrides[0].second, "0.5");
}

TEST(CaseConfigOverride, ValidatedTheSameWay)
{
  auto cfg = paper();
  try {
    applyOverride(cfg, "control.lambda=-1");
    FAIL() << "negative lambda accepted";
  } catch (const vpConfigError &e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(kPaperPath + " (--set control.lambda=-1): key 'control.lambda': value -1 is out of range; "
                                    "allowed: in (0, 1000]"),
              std::string::npos)
      << msg;
  }
  EXPECT_DOUBLE_EQ(cfg.control.lambda, 0.8) << "unchanged after a failed override";
  EXPECT_TRUE(cfg.overrides.empty());
  try {
    applyOverride(cfg, "control.lamda", "0.5");
    FAIL() << "unknown key accepted";
  } catch (const vpConfigError &e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'control.lambda'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(applyOverride(cfg, "control.lambda", ".nan"), vpConfigError);
  EXPECT_THROW(applyOverride(cfg, "control.lambda", "[0.8"), vpConfigError);
  EXPECT_THROW(applyOverride(cfg, "cases[9].name", "x"), vpConfigError);
  EXPECT_THROW(applyOverride(cfg, "cases[id=7].name", "x"), vpConfigError);
  EXPECT_THROW(applyOverride(cfg, "control.lambda.x", "1"), vpConfigError);
  EXPECT_THROW(applyOverride(cfg, "no_equal_sign"), vpConfigError);
  EXPECT_THROW(applyOverride(cfg, "robot.q0_rad[3]", "0"), vpConfigError);
  EXPECT_THROW(applyOverride(cfg, "sensors.seed", "-3"), vpConfigError);
}

TEST(CaseConfigUtil, EditDistance)
{
  EXPECT_EQ(vpEditDistance("lamda", "lambda"), 1u);
  EXPECT_EQ(vpEditDistance("", "abc"), 3u);
  EXPECT_EQ(vpEditDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(vpEditDistance("same", "same"), 0u);
}
