// SPDX-License-Identifier: GPL-2.0-or-later
// Tests of the set-up shared by runs (vpCaseSetup) and of the run CSV's row (vpRunRow): a set-up
// shared by several runs, by the prediction and by the reduced dynamics gives the same bytes and
// numbers as each built alone; a loop validates without writing; the row's columns are the file's.
#include <casestudy/vpCaseDynamics.h>
#include <casestudy/vpCasePrediction.h>
#include <casestudy/vpCaseRunner.h>
#include <casestudy/vpCaseSetup.h>
#include <casestudy/vpClosedLoop.h>
#include <casestudy/vpCsvLog.h>
#include <casestudy/vpRunRow.h>

#include <gtest/gtest.h>

#include "vpTestCaseStudy.h"
#include "vpTestTempDir.h"

#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

using vpprox_test::paperConfig;
using vpprox_test::readCsvTable;
using vpprox_test::runSpec;
namespace fs = std::filesystem;

namespace
{
struct TempDir : vpprox_test::TempDir {
  explicit TempDir(const std::string &name) : vpprox_test::TempDir("setup", name) {}
};

std::string fileText(const fs::path &p)
{
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void expectSameResult(const vpRunResult &a, const vpRunResult &b)
{
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.message, b.message);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.tEnd, b.tEnd);
  EXPECT_EQ(a.finalErrorTrue, b.finalErrorTrue);
  EXPECT_EQ(a.minCriterion, b.minCriterion);
  EXPECT_EQ(a.initialReadings, b.initialReadings);
}
}  // namespace

/* One set-up (one scene, one inverse kinematics) shared by two runs of each plant gives the bytes
   of the CSV that runCase(cfg, spec), which builds everything itself, writes: nothing of a run
   leaks into the set-up. Case II redundant, new law, 1 s with noise (the sensors' draws are per
   run). */
TEST(CaseSetup, SharedByRunsGivesTheBytesOfARunAlone)
{
  const TempDir dir("shared");
  const vpCaseConfig cfg = paperConfig({"control.duration_s=1"});
  const auto shared = std::make_shared<const vpCaseConfig>(cfg);
  for (vpCasePlantKind plant : {vpCasePlantKind::bullet, vpCasePlantKind::kinematic}) {
    SCOPED_TRACE(toString(plant));
    const auto scene = vpCaseSetup::makeScene(*shared, plant);
    ASSERT_EQ(scene->hasRobot(), plant == vpCasePlantKind::bullet);
    const vpCaseSetup setup(shared, 2, "redundant", vpCaseLaw::newLaw, plant, scene);
    const std::string name = toString(plant);
    const fs::path alone = dir / (name + "-alone.csv"), first = dir / (name + "-1.csv"), second = dir / (name + "-2.csv");
    const vpRunResult r0 = runCase(cfg, runSpec(2, "redundant", vpCaseLaw::newLaw, plant, alone.string()));
    const vpRunResult r1 = runCase(setup, runSpec(2, "redundant", vpCaseLaw::newLaw, plant, first.string()));
    const vpRunResult r2 = runCase(setup, runSpec(2, "redundant", vpCaseLaw::newLaw, plant, second.string()));
    ASSERT_GT(r0.steps, 50);
    const std::string text = fileText(alone);
    EXPECT_EQ(fileText(first), text) << "the first run on the shared set-up";
    EXPECT_EQ(fileText(second), text) << "the second run on the shared set-up";
    expectSameResult(r1, r0);
    expectSameResult(r2, r0);
  }
}

/* The prediction and the reduced dynamics on a set-up equal, bit for bit, the ones that build their
   own arrays and frames from the configuration (every case, array and law of the paper). */
TEST(CaseSetup, PredictionAndDynamicsOnTheSetUpEqualTheirOwn)
{
  const vpCaseConfig cfg = paperConfig({"sensors.noise_amplitude_m=0", "control.duration_s=2"});
  const auto shared = std::make_shared<const vpCaseConfig>(cfg);
  const auto scene = vpCaseSetup::makeScene(*shared, vpCasePlantKind::kinematic);
  const auto same = [](const std::optional<double> &a, const std::optional<double> &b) {
    return a.has_value() == b.has_value() && (!a || *a == *b);
  };
  for (const vpCaseDefinition &c : cfg.cases)
    for (const char *array : {"minimal", "redundant"})
      for (vpCaseLaw law : {vpCaseLaw::classical, vpCaseLaw::newLaw}) {
        SCOPED_TRACE("case " + std::to_string(c.id) + " " + array + " " + toString(law));
        const vpCaseSetup setup(shared, c.id, array, law, vpCasePlantKind::kinematic, scene);
        const vpCasePrediction a = vpPredictCase(setup), b = vpPredictCase(cfg, c.id, array, law);
        EXPECT_TRUE(same(a.criterionInitial, b.criterionInitial) && same(a.criterionDesired, b.criterionDesired));
        EXPECT_TRUE(same(a.lambdaMinInitial, b.lambdaMinInitial) && same(a.lambdaMinDesired, b.lambdaMinDesired));
        EXPECT_TRUE(same(a.minReEigInitial, b.minReEigInitial) && same(a.minReEigDesired, b.minReEigDesired));
        EXPECT_EQ(a.message, b.message);
        const vpProximityPlaneRun da = vpProximityPlaneDynamics(vpCaseDynamicsSettings(setup)).simulate(vpCaseDynamicsInitialPose(setup));
        const vpProximityPlaneRun db = vpProximityPlaneDynamics(vpCaseDynamicsSettings(cfg, c.id, array, law))
                                         .simulate(vpCaseDynamicsInitialPose(cfg));
        EXPECT_EQ(da.status, db.status);
        EXPECT_TRUE(same(da.timeToConverge, db.timeToConverge));
      }
}

/* A loop over a set-up is validated without writing: its CSV appears only once the outputs are
   attached and the run finished; a spec of another run is refused. */
TEST(CaseSetup, LoopValidatesWithoutWritingAndRefusesAnotherSpec)
{
  const TempDir dir("attach");
  const vpCaseConfig cfg = paperConfig({"control.duration_s=0.1", "stop.convergence_hold_s=0.05"});
  const vpCaseSetup setup(cfg, 1, "minimal", vpCaseLaw::classical, vpCasePlantKind::kinematic);
  const fs::path csv = dir / "run.csv";
  const vpRunSpec spec = runSpec(1, "minimal", vpCaseLaw::classical, vpCasePlantKind::kinematic, csv.string());
  {
    vpClosedLoop loop(setup, spec);
    EXPECT_FALSE(fs::exists(csv));
    for (const auto &e : fs::directory_iterator(static_cast<const fs::path &>(dir))) ADD_FAILURE() << "written before attachOutputs: " << e.path();
    loop.attachOutputs();
    while (loop.step()) {
    }
    EXPECT_EQ(loop.finish().status, vpRunStatus::NotConverged);
  }
  EXPECT_EQ(readCsvTable(csv.string()).size(), 11u);
  EXPECT_THROW(vpClosedLoop(setup, runSpec(1, "minimal", vpCaseLaw::newLaw, vpCasePlantKind::kinematic, {})), std::invalid_argument);
  EXPECT_THROW(vpClosedLoop(setup, runSpec(2, "minimal", vpCaseLaw::classical, vpCasePlantKind::kinematic, {})), std::invalid_argument);
  EXPECT_THROW(vpCaseSetup(std::make_shared<const vpCaseConfig>(cfg), 1, "minimal", vpCaseLaw::classical, vpCasePlantKind::bullet,
                           vpCaseSetup::makeScene(cfg, vpCasePlantKind::kinematic)),
               std::invalid_argument)
      << "a bullet set-up on a scene without the robot";
}

/* The run CSV's header is vpRunRow's columns (both plants), its width the row's size(); names are
   distinct; a row's text reads back to its values (vpNumberText round-trips) and a non-finite
   value is seen by allFinite(). */
TEST(RunRow, ColumnsAreTheFilesAndTextRoundTrips)
{
  const TempDir dir("row");
  const vpCaseConfig cfg = paperConfig({"control.duration_s=0.05", "stop.convergence_hold_s=0.05"});
  for (vpCasePlantKind plant : {vpCasePlantKind::bullet, vpCasePlantKind::kinematic})
    for (const char *array : {"minimal", "redundant"}) {
      SCOPED_TRACE(std::string(toString(plant)) + " " + array);
      const fs::path csv = dir / (std::string(toString(plant)) + "-" + array + ".csv");
      runCase(cfg, runSpec(1, array, vpCaseLaw::classical, plant, csv.string()));
      const vpprox_test::CsvTable t = readCsvTable(csv.string());
      const unsigned int N = std::string(array) == "minimal" ? 3u : 4u;
      const vpRunRow row(N, plant == vpCasePlantKind::bullet);
      EXPECT_EQ(t.header, row.columns());
      EXPECT_EQ(row.columns().size(), row.size());
      EXPECT_EQ(vpCsvLog::runColumns(static_cast<int>(N), row.withJoints()), row.columns());
      const std::vector<std::string> names = row.columns();
      EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size()) << "distinct names";
    }
  vpRunRow row(3, true);
  row.t = 0.1;
  row.delta = {0.3, 1.0 / 3.0, -2.2250738585072014e-308};
  row.q[6] = 0.785;
  row.tu[2] = 1e300;
  EXPECT_TRUE(row.allFinite());
  std::vector<double> back;
  std::istringstream in(row.text());
  std::string cell;
  while (std::getline(in, cell, ',')) back.push_back(std::stod(cell));
  std::vector<double> values;
  row.forEachColumn([&](const char *, int, double v) { values.push_back(v); });
  EXPECT_EQ(back, values);
  EXPECT_EQ(row.text().back(), '\n');
  row.q[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(row.allFinite());
  vpRunRow noJoints(3, false);
  noJoints.q[3] = std::numeric_limits<double>::quiet_NaN();  // not a column of a plant without joints
  EXPECT_TRUE(noJoints.allFinite());
}
