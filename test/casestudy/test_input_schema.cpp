// SPDX-License-Identifier: GPL-2.0-or-later
// One schema for every input file (issue 15, item 1 and Why 4, 5): regressions of each input
// that was once accepted or misreported, in config/paper.yaml, --set, the command line and
// data/panda.yaml; and the generated documentation and fuzz dictionary equal the committed ones.
#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpSchemaDoc.h>
#include <casestudy/vpSweep.h>

#include <visp_proximity/sim/vpPandaModel.h>
#include <visp_proximity/sim/vpSimException.h>

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "vpTestProcess.h"
#include "vpTestTempDir.h"

namespace fs = std::filesystem;
using vpprox_test::AppRun;
using vpprox_test::readBytes;
using vpprox_test::shellQuote;

namespace
{
const std::string kPaperPath = std::string(VPPROX_CONFIG_DIR) + "/paper.yaml";
const std::string kPandaPath = std::string(VPPROX_DATA_DIR) + "/panda.yaml";

struct TempDir : vpprox_test::TempDir {
  explicit TempDir(const std::string &name) : vpprox_test::TempDir("schema", name) {}
};

bool contains(const std::string &s, const std::string &what) { return s.find(what) != std::string::npos; }

// \p text with the first \p from replaced by \p to (which must be there).
std::string edited(std::string text, const std::string &from, const std::string &to)
{
  const std::size_t p = text.find(from);
  EXPECT_NE(p, std::string::npos) << "test setup: '" << from << "' not found";
  if (p != std::string::npos) text.replace(p, from.size(), to);
  return text;
}

int lineOf(const std::string &text, const std::string &what)
{
  const std::size_t p = text.find(what);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(p), '\n'));
}

std::string configError(const std::string &text)
{
  try {
    loadCaseConfigFromString(text, "cfg.yaml");
  } catch (const vpConfigError &e) {
    return e.what();
  }
  return "";
}

std::string overrideError(const std::vector<std::string> &sets)
{
  vpCaseConfig cfg = loadCaseConfig(kPaperPath);
  try {
    applyOverrides(cfg, sets);
  } catch (const vpConfigError &e) {
    return e.what();
  }
  return "";
}

AppRun runCase(const std::string &args, const fs::path &dir) { return vpprox_test::runExe(VPPROX_CASE_EXE, args, dir); }
}  // namespace

// ---- config/paper.yaml ----------------------------------------------------------------------

// Why 4: quoted numbers ("0.8") passed as numbers.
TEST(InputSchemaConfig, QuotedNumbersAreRefusedWithKeyAndLine)
{
  const std::string paper = readBytes(kPaperPath);
  const std::string t = edited(paper, "lambda: 0.8", "lambda: \"0.8\"");
  const std::string msg = configError(t);
  EXPECT_TRUE(contains(msg, "cfg.yaml:" + std::to_string(lineOf(t, "lambda: \"0.8\"")) + ": key 'control.lambda'")) << msg;
  EXPECT_TRUE(contains(msg, "quoted")) << msg;
  EXPECT_TRUE(contains(configError(edited(paper, "seed: 1", "seed: '1'")), "key 'sensors.seed'"));
  EXPECT_TRUE(contains(configError(edited(paper, "end_on_convergence: false", "end_on_convergence: \"false\"")),
                       "is not a boolean"));
  EXPECT_TRUE(contains(overrideError({"control.lambda=\"0.8\""}), "quoted"));
}

// A scalar tagged !!str is a text too, as a quoted one.
TEST(InputSchemaConfig, StrTaggedNumbersAreTexts)
{
  const std::string paper = readBytes(kPaperPath);
  const std::string t = edited(paper, "lambda: 0.8", "lambda: !!str 0.8");
  const std::string msg = configError(t);
  EXPECT_TRUE(contains(msg, "cfg.yaml:" + std::to_string(lineOf(t, "lambda: !!str")) + ": key 'control.lambda'")) << msg;
  EXPECT_TRUE(contains(msg, "tagged !!str, a text, not a number")) << msg;
  EXPECT_TRUE(contains(configError(edited(paper, "seed: 1", "seed: !!str 1")), "not an integer"));
  EXPECT_TRUE(contains(overrideError({"control.lambda=!!str 0.8"}), "tagged !!str"));
}

// A second YAML document was ignored: its keys (here a negative gain) never seen.
TEST(InputSchemaConfig, SecondDocumentIsRefused)
{
  const std::string paper = readBytes(kPaperPath);
  const std::string t = paper + "---\ncontrol:\n  lambda: -5\n";
  const std::string msg = configError(t);
  const long secondLine = std::count(paper.begin(), paper.end(), '\n') + 1;  // the '---' after the file
  EXPECT_TRUE(contains(msg, "cfg.yaml:" + std::to_string(secondLine) + ": a second YAML document")) << msg;
  EXPECT_TRUE(contains(msg, "allowed: one document per file")) << msg;
  EXPECT_TRUE(contains(configError(paper + "---\n"), "a second YAML document")) << "an empty one too";
  EXPECT_EQ(configError("---\n" + paper), "") << "a document start marker alone is one document";
  EXPECT_EQ(configError(paper + "...\n"), "") << "a document end marker alone is one document";
}

// An array name that is not a valid name was refused without the line it is on.
TEST(InputSchemaConfig, InvalidArrayNameIsReportedOnItsLine)
{
  const std::string t = edited(readBytes(kPaperPath), "  redundant:\n", "  Redundant:\n");
  const std::string msg = configError(t);
  EXPECT_TRUE(contains(msg, "cfg.yaml:" + std::to_string(lineOf(t, "  Redundant:")) + ": key 'arrays.Redundant'"))
      << msg;
  EXPECT_TRUE(contains(msg, "a-z 0-9 _ -")) << msg;
}

// Why 4: 1e-400 was called an overflow.
TEST(InputSchemaConfig, UnderflowIsReportedAsUnderflow)
{
  const std::string msg = configError(edited(readBytes(kPaperPath), "noise_amplitude_m: 0.005", "noise_amplitude_m: 1e-400"));
  EXPECT_TRUE(contains(msg, "key 'sensors.noise_amplitude_m'")) << msg;
  EXPECT_TRUE(contains(msg, "underflow")) << msg;
  EXPECT_FALSE(contains(msg, "overflow")) << msg;
  EXPECT_TRUE(contains(configError(edited(readBytes(kPaperPath), "lambda: 0.8", "lambda: 1e400")), "overflow"));
}

// Why 4: control.lambda=1e300 overflowed the speed limit's norm and the robot silently never moved.
TEST(InputSchemaConfig, LambdaIsBoundedSoTheTwistStaysFinite)
{
  const std::string msg = overrideError({"control.lambda=1e300"});
  EXPECT_TRUE(contains(msg, "(--set control.lambda=1e300): key 'control.lambda': value 1e300 is out of range; allowed: in (0, 1000]"))
      << msg;
  EXPECT_EQ(overrideError({"control.lambda=1000"}), "");
}

// Why 4: -c /dev/zero read without bound before the 1 MiB check; -c <folder> said "the file is empty".
TEST(InputSchemaConfig, ReadsAreBoundedAndFoldersNamed)
{
  try {
    loadCaseConfig("/dev/zero");
    FAIL() << "/dev/zero accepted";
  } catch (const vpConfigError &e) {
    EXPECT_TRUE(contains(e.what(), "/dev/zero: the file has more than 1048576 bytes")) << e.what();
  }
  try {
    loadCaseConfig(VPPROX_CONFIG_DIR);
    FAIL() << "a folder accepted";
  } catch (const vpConfigError &e) {
    EXPECT_TRUE(contains(e.what(), "is a folder")) << e.what();
    EXPECT_FALSE(contains(e.what(), "empty")) << e.what();
  }
  const TempDir dir("bounded");
  const std::string exact = (dir / "exact.yaml").string();
  std::ofstream(exact, std::ios::binary) << std::string(1048576, '#');
  try {
    loadCaseConfig(exact);
    FAIL() << "a file of comments accepted";
  } catch (const vpConfigError &e) {
    EXPECT_TRUE(contains(e.what(), "the file is empty")) << "1 MiB exactly is read: " << e.what();
  }
  std::ofstream(exact, std::ios::binary | std::ios::app) << "#";
  try {
    loadCaseConfig(exact);
    FAIL() << "1 MiB + 1 accepted";
  } catch (const vpConfigError &e) {
    EXPECT_TRUE(contains(e.what(), "more than 1048576 bytes")) << e.what();
  }
}

// Why 4: --set overrides were validated one at a time: two values valid only together were
// accepted in one order and refused in the other.
TEST(InputSchemaConfig, OverridesAreAppliedThenValidatedOnce)
{
  const std::vector<std::string> a = {"control.duration_s=0.5", "stop.convergence_hold_s=0.2"};
  const std::vector<std::string> b = {a[1], a[0]};
  EXPECT_NE(overrideError({a[0]}), "") << "the duration alone is shorter than the hold: refused";
  for (const auto &sets : {a, b}) {
    vpCaseConfig cfg = loadCaseConfig(kPaperPath);
    ASSERT_NO_THROW(applyOverrides(cfg, sets)) << sets[0];
    EXPECT_DOUBLE_EQ(cfg.control.duration_s, 0.5);
    EXPECT_DOUBLE_EQ(cfg.stop.convergence_hold_s, 0.2);
  }
  vpCaseConfig cfg = loadCaseConfig(kPaperPath);
  EXPECT_THROW(applyOverrides(cfg, {a[0], "control.lambda=-1"}), vpConfigError);
  EXPECT_DOUBLE_EQ(cfg.control.duration_s, 10.0) << "unchanged after a refused set";
}

// Why 4: an unknown section given by --set was reported without naming the --set.
TEST(InputSchemaConfig, UnknownSectionOrKeyBySetNamesTheSet)
{
  const std::string msg = overrideError({"control.lambda=0.5", "contrl.lambda=1"});
  EXPECT_TRUE(contains(msg, "(--set contrl.lambda=1)")) << msg;
  EXPECT_TRUE(contains(msg, "unknown key 'contrl'; did you mean 'control'?")) << msg;
  const std::string key = overrideError({"control.lamda=1"});
  EXPECT_TRUE(contains(key, "(--set control.lamda=1)")) << key;
  EXPECT_TRUE(contains(key, "did you mean 'control.lambda'?")) << key;
}

// Why 5: robot.model_file outside the repository was accepted.
TEST(InputSchemaConfig, ModelFileOutsideTheRepositoryIsRefused)
{
  for (const char *f : {"/etc/passwd", "../panda.yaml", "data/../../x.yaml"}) {
    const std::string msg = overrideError({std::string("robot.model_file=") + f});
    EXPECT_TRUE(contains(msg, "key 'robot.model_file'")) << f << ": " << msg;
    EXPECT_TRUE(contains(msg, "outside the repository")) << f << ": " << msg;
  }
  EXPECT_EQ(overrideError({"robot.model_file=data/panda.yaml"}), "");
}

// ---- data/panda.yaml ------------------------------------------------------------------------

namespace
{
// The load error of panda.yaml edited from -> to ("" if it loads).
std::string pandaError(const std::string &from, const std::string &to, int *line = nullptr)
{
  const TempDir dir("panda");
  const std::string text = edited(readBytes(kPandaPath), from, to);
  if (line) *line = lineOf(text, to);
  const std::string path = (dir / "panda.yaml").string();
  std::ofstream(path, std::ios::binary) << text;
  try {
    vpPandaModel::load(path);
  } catch (const vpSimException &e) {
    return e.getStringMessage();
  }
  return "";
}
}  // namespace

// Why 5: data/panda.yaml was checked far less strictly than config/paper.yaml.
TEST(InputSchemaPanda, AsStrictAsTheConfiguration)
{
  struct Bad {
    const char *from, *to, *key, *what;
  };
  const Bad bad[] = {
      {"  v_max: 1.7", "  v_mx: 1.7", "limits.v_mx", "did you mean 'limits.v_max'"},
      {"  v_max: 1.7", "  v_max: 1.7\n  v_max: 1.8", "limits.v_max", "duplicate key"},
      {"  v_max: 1.7", "  v_max: \"1.7\"", "limits.v_max", "quoted"},
      {"mass: 4.970684", "mass: 1e30", "links[0].mass", "out of range"},
      {"qdot_max: [2.175,", "qdot_max: [1e300,", "limits.qdot_max[0]", "out of range"},
      {"tau_max:  [87.0,", "tau_max:  [1e-9,", "limits.tau_max[0]", "out of range"},
      {"  w_max: 2.5", "  w_max: .nan", "limits.w_max", "not finite"},
      {"axis: x, radius: 0.06,  length: 0.03", "axis: w, radius: 0.06,  length: 0.03", "capsules[0].axis", "did you mean"},
  };
  for (const Bad &b : bad) {
    int line = 0;
    const std::string msg = pandaError(b.from, b.to, &line);
    EXPECT_TRUE(contains(msg, "key '" + std::string(b.key) + "'")) << b.to << ": " << msg;
    EXPECT_TRUE(contains(msg, b.what)) << b.to << ": " << msg;
    EXPECT_TRUE(contains(msg, "panda.yaml:")) << "a line number: " << msg;
  }
  // capsules: [] silently turned collision detection off
  const std::string text = readBytes(kPandaPath);
  const std::string caps = text.substr(0, text.find("\ncapsules:") + 1) + "capsules: []\n";
  const TempDir dir("panda-caps");
  std::ofstream(dir / "panda.yaml", std::ios::binary) << caps;
  try {
    vpPandaModel::load((dir / "panda.yaml").string());
    FAIL() << "capsules: [] accepted";
  } catch (const vpSimException &e) {
    EXPECT_TRUE(contains(e.getStringMessage(), "key 'capsules': a list of 0 entries; allowed: a list of 1 to 64"))
        << e.getStringMessage();
  }
  EXPECT_EQ(pandaError("name: franka_panda", "name: franka_panda"), "") << "the real file loads";
  // A second document (here a much lower speed limit) was ignored.
  int line = 0;
  const std::string second = pandaError("name: franka_panda", "name: franka_panda\n---\nlimits: {v_max: 0.02}", &line);
  EXPECT_TRUE(contains(second, "panda.yaml:" + std::to_string(line + 1) + ": a second YAML document")) << second;
}

// ---- sweep files ----------------------------------------------------------------------------

// The sweep files are read by the same machinery: bounded, quoted numbers refused, line numbers.
TEST(InputSchemaSweep, SameReadersAsTheConfiguration)
{
  const vpCaseConfig cfg = loadCaseConfig(kPaperPath);
  const std::string theta = readBytes(std::string(VPPROX_CONFIG_DIR) + "/sweeps/theta.yaml");
  ASSERT_NO_THROW(loadSweepFromString(theta, "sweep.yaml", cfg));
  struct Bad {
    const char *from, *to, *key, *what;
  };
  const Bad bad[] = {
      {"  case: 4", "  case: \"4\"", "sweep.case", "quoted"},
      {"count: 121", "count: '121'", "sweep.axes[0].range.count", "quoted"},
      {"start: -60", "start: 1e-400", "sweep.axes[0].range.start", "underflow"},
      {"  seed: 1", "  seed: 1\n  seed: 2", "sweep.seed", "duplicate key"},
  };
  for (const Bad &b : bad) {
    const std::string t = edited(theta, b.from, b.to);
    try {
      loadSweepFromString(t, "sweep.yaml", cfg);
      ADD_FAILURE() << b.to << " accepted";
    } catch (const vpConfigError &e) {
      const std::string msg = e.what();
      EXPECT_TRUE(contains(msg, "key '" + std::string(b.key) + "'")) << b.to << ": " << msg;
      EXPECT_TRUE(contains(msg, b.what)) << b.to << ": " << msg;
      EXPECT_TRUE(contains(msg, "sweep.yaml:")) << "a line number: " << msg;
    }
  }
  try {
    loadSweep("/dev/zero", cfg);
    ADD_FAILURE() << "/dev/zero accepted";
  } catch (const vpConfigError &e) {
    EXPECT_TRUE(contains(e.what(), "more than 1048576 bytes")) << e.what();
  }
}

// ---- the command line -----------------------------------------------------------------------

// Why 4: --case 500 and an array named tri, both valid in a configuration, could not be selected.
TEST(InputSchemaCli, AnyValidCaseIdAndArrayNameCanBeSelected)
{
  const TempDir dir("cli-select");
  std::string t = readBytes(kPaperPath);
  t = edited(t, "id: 4", "id: 500");
  for (std::size_t p; (p = t.find("redundant:")) != std::string::npos;) t.replace(p, 10, "tri:");
  const fs::path cfg = dir / "tri.yaml";
  std::ofstream(cfg, std::ios::binary) << t;
  // The two --set are valid only together (duration shorter than the paper's 1 s hold).
  const AppRun r = runCase("-c " + shellQuote(cfg) + " --case 500 --array tri --law new --plant kinematic -q" +
                               " --set control.duration_s=0.3 --set stop.convergence_hold_s=0.1 -o " +
                               shellQuote(dir / "out"),
                           dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "case500-tri-new.csv")) << r.err;
}

TEST(InputSchemaCli, BadInputFilesExit2AndWriteNothing)
{
  const TempDir dir("cli-files");
  const AppRun zero = runCase("-c /dev/zero --all -o " + shellQuote(dir / "a"), dir);
  EXPECT_EQ(zero.code, 2) << zero.err;
  EXPECT_TRUE(contains(zero.err, "/dev/zero: the file has more than 1048576 bytes")) << zero.err;
  const AppRun folder = runCase("-c " + shellQuote(VPPROX_CONFIG_DIR) + " --all -o " + shellQuote(dir / "b"), dir);
  EXPECT_EQ(folder.code, 2) << folder.err;
  EXPECT_TRUE(contains(folder.err, "is a folder")) << folder.err;
  const AppRun set = runCase("--all --set contrl.lambda=1 -o " + shellQuote(dir / "c"), dir);
  EXPECT_EQ(set.code, 2) << set.err;
  EXPECT_TRUE(contains(set.err, "(--set contrl.lambda=1)")) << set.err;
  // A FIFO as -c is refused at once (it blocked forever, waiting for a writer).
  const fs::path fifo = dir / "paper.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const AppRun pipe = vpprox_test::runExe("/usr/bin/timeout", "20 " + shellQuote(VPPROX_CASE_EXE) + " -c " + shellQuote(fifo) +
                                                                  " --all -o " + shellQuote(dir / "d"), dir);
  EXPECT_EQ(pipe.code, 2) << pipe.err;
  EXPECT_TRUE(contains(pipe.err, "paper.fifo: is a FIFO (named pipe), not a file")) << pipe.err;
  for (const char *o : {"a", "b", "c", "d"}) EXPECT_FALSE(fs::exists(dir / o)) << o;
}

// ---- generated documentation ----------------------------------------------------------------

// The reference tables of docs/configuration.md and the fuzz dictionary are generated from the
// schemas (vpprox_case --print-schema config|panda|sweep|dict); the committed text must be the
// generated one. vpSchemaUpdateReadme replaces the text between a table's markers in any file.
TEST(InputSchemaDocs, ReferenceTablesAndFuzzDictionaryAreTheGeneratedOnes)
{
  const std::string doc = readBytes(std::string(VPPROX_SOURCE_DIR) + "/docs/configuration.md");
  for (const char *which : {"config", "panda", "sweep"}) {
    EXPECT_TRUE(contains(doc, std::string("<!-- schema:") + which + " begin -->\n")) << which;
    EXPECT_EQ(vpSchemaUpdateReadme(doc, which), doc)
        << "docs/configuration.md's " << which
        << " table differs from the schema: regenerate it with scripts/update_schema_docs.sh";
  }
  // A stale table is seen (and rewritten to the generated one).
  const std::string stale = edited(doc, "| `control.lambda` | number | in (0, 1000]", "| `control.lambda` | number | in (0, 10]");
  EXPECT_NE(vpSchemaUpdateReadme(stale, "config"), stale);
  EXPECT_EQ(vpSchemaUpdateReadme(stale, "config"), doc);
  // The README no longer holds the tables (one copy of each).
  const std::string readme = readBytes(std::string(VPPROX_SOURCE_DIR) + "/README.md");
  EXPECT_FALSE(contains(readme, "<!-- schema:")) << "README.md: the generated tables live in docs/configuration.md";
  EXPECT_EQ(readBytes(std::string(VPPROX_SOURCE_DIR) + "/test/fuzz/config.dict"), vpSchemaFuzzDictionary())
      << "regenerate: scripts/update_schema_docs.sh";
  // Every entry is documented.
  for (const char *which : {"config", "panda", "sweep"})
    EXPECT_FALSE(contains(vpSchemaMarkdown(which), "|  |")) << which << ": an entry without a doc";
}

// The comments of config/paper.yaml that say what each key accepts are generated from the schema:
// written by hand, they had drifted from the loader (noise_amplitude_m "a >= 0" where [0, 0.1] is
// allowed; control.command, control.secondary_task and robot.ik_seed not mentioned).
TEST(InputSchemaDocs, PaperYamlKeyCommentsAreTheGeneratedOnes)
{
  const std::string paper = readBytes(kPaperPath);
  EXPECT_EQ(vpSchemaUpdateYamlFile(kPaperPath), paper)
      << "regenerate: scripts/update_schema_docs.sh";
  for (const char *b : {"rules", "arrays", "cases", "control", "sensors", "desired", "initial", "scene", "robot", "stop",
                        "output"})
    EXPECT_TRUE(contains(paper, std::string("# schema:") + b + " begin\n")) << b;
  // A stale block is rewritten; the rest of the file (values, hand-written comments) is kept.
  const std::string stale = edited(paper, "#   lambda: number, in (0, 1000]", "#   lambda: number, in (0, 10]");
  EXPECT_EQ(vpCaseConfigUpdateComments(stale, "cfg.yaml"), paper);
  EXPECT_TRUE(contains(vpCaseConfigUpdateComments(edited(paper, "  lambda: 0.8", "  lambda: 0.5"), "cfg.yaml"),
                       "  lambda: 0.5"));
  // A section without its block is named.
  try {
    vpCaseConfigUpdateComments(edited(paper, "# schema:stop end\n", ""), "cfg.yaml");
    ADD_FAILURE() << "a missing marker accepted";
  } catch (const vpConfigError &e) {
    EXPECT_TRUE(contains(e.what(), "cfg.yaml: no comment markers '# schema:stop begin'")) << e.what();
  }
}
