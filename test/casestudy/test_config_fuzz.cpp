// SPDX-License-Identifier: GPL-2.0-or-later
// Regression tests for inputs that stress the configuration loader: deep nesting (yaml-cpp's
// parser recurses per level), quotes that hide brackets, aliases, huge maps, binary bytes, and
// the inputs the fuzzer (test/fuzz/fuzz_config.cpp) kept in test/fuzz/corpus/. Each must give a
// vpConfigError (or load), never a crash or another exception type.
#include <casestudy/vpCaseConfig.h>

#include <visp_proximity/sim/vpPandaModel.h>
#include <visp_proximity/sim/vpSimException.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <dirent.h>
#include <fstream>
#include <sstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "vpTestCaseConfig.h"

namespace
{
std::string rep(const std::string &s, int n)
{
  std::string out;
  for (int i = 0; i < n; ++i)
    out += s;
  return out;
}

// Loads `text`; returns the vpConfigError message, or "" if it loaded. Any other exception fails.
std::string errorOf(const std::string &text)
{
  try {
    loadCaseConfigFromString(text, "adversarial.yaml");
  } catch (const vpConfigError &e) {
    return e.what();
  } catch (const std::exception &e) {
    ADD_FAILURE() << "not a vpConfigError: " << e.what();
    return "other";
  }
  return "";
}

std::string readText(const std::string &path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST(CaseConfigAdversarial, DeepFlowNestingRejectedBeforeParsing)
{
  const std::string msg = errorOf(std::string(100000, '['));
  EXPECT_NE(msg.find("adversarial.yaml:1: YAML nesting too deep"), std::string::npos) << msg;
  EXPECT_NE(msg.find("allowed: at most 64"), std::string::npos) << msg;
  EXPECT_NE(errorOf(rep("{a: ", 5000)).find("nesting too deep"), std::string::npos);
}

TEST(CaseConfigAdversarial, QuotesCannotHideNesting)
{
  // an apostrophe inside a word does not open a quote
  EXPECT_NE(errorOf("a: it's\n" + std::string(20000, '[')).find("nesting too deep"), std::string::npos);
  // closers inside quoted scalars do not reduce the depth
  EXPECT_NE(errorOf(rep("[ ']]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]', " + std::string(40, '['), 200)).find("nesting too deep"),
            std::string::npos);
  EXPECT_NE(errorOf(rep("[ \"]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]\\\"]]]]]]\", " + std::string(40, '['), 200))
              .find("nesting too deep"),
            std::string::npos);
  // a quote inside a block scalar, then real flow nesting
  EXPECT_NE(errorOf("a: |\n  '\nb: " + std::string(20000, '[') + "\n").find("nesting too deep"), std::string::npos);
  // a quote after a space in a flow plain scalar
  EXPECT_NE(errorOf("[a 'b " + std::string(20000, '[')).find("nesting too deep"), std::string::npos);
  // an escaped bracket in a false double quote
  EXPECT_NE(errorOf("[a \"" + rep("\\[", 20000)).find("nesting too deep"), std::string::npos);
}

TEST(CaseConfigAdversarial, DeepBlockNestingRejected)
{
  EXPECT_NE(errorOf(rep("- ", 50000) + "x\n").find("nesting too deep"), std::string::npos);
  EXPECT_NE(errorOf(rep("? ", 20000) + "x\n").find("nesting too deep"), std::string::npos);
  std::string indent;
  for (int i = 0; i < 300; ++i)
    indent += std::string(static_cast<std::size_t>(i), ' ') + "k" + std::to_string(i) + ":\n";
  EXPECT_NE(errorOf(indent).find("nesting too deep"), std::string::npos);
  std::string mixed;
  for (int i = 0; i < 2000; ++i)
    mixed += "-" + std::string(static_cast<std::size_t>(i % 7), ' ') + "[";
  EXPECT_NE(errorOf(mixed).find("nesting too deep"), std::string::npos);
}

TEST(CaseConfigAdversarial, SizeBinaryAliasesTags)
{
  EXPECT_NE(errorOf(std::string(2u << 20, 'a')).find("allowed: at most 1048576"), std::string::npos);
  EXPECT_NE(errorOf(std::string("arrays: {}\0", 11)).find("NUL byte"), std::string::npos);
  EXPECT_FALSE(errorOf("\xff\xfe\x00\x01garbage").empty());
  EXPECT_FALSE(errorOf("a: &x [*x]\nb: *x\n").empty());
  EXPECT_FALSE(errorOf("arrays: &x {minimal: *x}\n").empty());
  EXPECT_FALSE(errorOf("!!map {" + rep("!!seq [", 30)).empty());
  EXPECT_FALSE(errorOf("--- 1\n--- 2\n").empty());
  EXPECT_FALSE(errorOf("- 1\n- 2\n").empty());
  EXPECT_FALSE(errorOf("? [a]\n: 1\n").empty());
}

TEST(CaseConfigAdversarial, HugeMapIsFast)
{
  std::string text;
  for (int i = 0; i < 60000; ++i)
    text += "k" + std::to_string(i) + ": 1\n";
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_NE(errorOf(text).find("unknown key 'k0'"), std::string::npos);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // a quadratic duplicate check took 75 s here; linear-log parsing takes well under a second
  EXPECT_LT(s, 20.0);
}

/* Every input kept by the fuzzer (and the seed corpus) loads or gives a vpConfigError, and what
   loads satisfies the fuzz target's invariants (test/fuzz/fuzz_config.cpp checkInvariants, which
   aborts the fuzzer) and the README's ranges (vpTestCaseConfig.h); an override that is refused
   leaves the configuration unchanged, field by field (applyOverride's contract). Catches a
   validation rule lost from the loader (a corpus input then loads out of range, e.g. a negative
   noise or a latency beyond the run) and an override applied before it is validated. */
TEST(CaseConfigAdversarial, FuzzCorpus)
{
  const std::string dir = std::string(VPPROX_SOURCE_DIR) + "/test/fuzz/corpus";
  DIR *d = opendir(dir.c_str());
  ASSERT_NE(d, nullptr) << dir;
  const vpCaseConfig paper = loadCaseConfig(std::string(VPPROX_CONFIG_DIR) + "/paper.yaml");
  ASSERT_EQ(vpprox_test::configInvariantViolation(paper), "");
  int n = 0, loaded = 0, applied = 0, refused = 0;
  while (dirent *e = readdir(d)) {
    const std::string name = e->d_name;
    if (name == "." || name == "..")
      continue;
    const std::string text = readText(dir + "/" + name);
    if (!text.empty() && text[0] == '!') {
      vpCaseConfig cfg = paper;
      std::istringstream lines(text.substr(1));
      std::string line;
      while (std::getline(lines, line)) {
        const vpCaseConfig before = cfg;
        try {
          applyOverride(cfg, line);
          ++applied;
          const std::string bad = vpprox_test::configInvariantViolation(cfg);
          EXPECT_EQ(bad, "") << name << ": --set " << line << " accepted, breaks " << bad;
        } catch (const vpConfigError &) {
          ++refused;
          const std::string diff = vpprox_test::configDifference(before, cfg);
          EXPECT_EQ(diff, "") << name << ": refused --set " << line << " changed " << diff;
          EXPECT_EQ(cfg.overrides.size(), before.overrides.size()) << name << ": refused override recorded";
        }
      }
    } else if (!text.empty() && text[0] == '%') {
      // a robot data file (fuzz_config's '%' mode): loads, or a vpSimException naming the file
      const std::string path = std::string(VPPROX_BINARY_DIR) + "/test_config_fuzz_panda.yaml";
      std::ofstream(path, std::ios::binary) << text.substr(1);
      try {
        vpPandaModel::load(path);
        ++loaded;
      } catch (const vpSimException &ex) {
        EXPECT_NE(ex.getStringMessage().find(path), std::string::npos) << name << ": " << ex.getStringMessage();
      }
      std::remove(path.c_str());
    } else {
      try {
        const vpCaseConfig cfg = loadCaseConfigFromString(text, "corpus.yaml");
        ++loaded;
        const std::string bad = vpprox_test::configInvariantViolation(cfg);
        EXPECT_EQ(bad, "") << name << " loads and breaks " << bad;
      } catch (const vpConfigError &) {
      }
    }
    ++n;
  }
  closedir(d);
  std::printf("[ info ] corpus: %d inputs, %d loaded, %d overrides applied, %d refused\n", n, loaded, applied, refused);
  EXPECT_GE(n, 1);
  EXPECT_GT(applied + loaded, 0) << "the corpus exercises accepted inputs too";
}

// The validator's joint limits are those of the robot description data/panda.yaml.
TEST(CaseConfigAdversarial, JointLimitsMatchRobotData)
{
  const std::string path = std::string(VPPROX_DATA_DIR) + "/panda.yaml";
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(path);
  } catch (const YAML::Exception &) {
    GTEST_SKIP() << path << " not readable";
  }
  ASSERT_TRUE(doc["limits"]["q_min"].IsSequence());
  for (int j = 0; j < 7; ++j) {
    EXPECT_DOUBLE_EQ(doc["limits"]["q_min"][j].as<double>(), kPandaQMin[j]) << j;
    EXPECT_DOUBLE_EQ(doc["limits"]["q_max"][j].as<double>(), kPandaQMax[j]) << j;
  }
}
