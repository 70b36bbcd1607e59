// SPDX-License-Identifier: GPL-2.0-or-later
// The reduced plane dynamics of a configuration (vpCaseDynamics) against the case-study closed loop
// on the kinematic plant with noise-free readings: the same rows (e, v, readings, criterion, min Re
// eig M) at every step and the same summary (status, steps, time to converge, minima).
#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCaseDynamics.h>
#include <casestudy/vpCasePrediction.h>
#include <casestudy/vpCaseRunner.h>

#include <gtest/gtest.h>

#include "vpTestCaseStudy.h"
#include "vpTestTempDir.h"

#include <cmath>
#include <string>
#include <vector>

using vpprox_test::CsvTable;
using vpprox_test::paperConfig;
using vpprox_test::readCsvTable;
using vpprox_test::runSpec;

namespace
{
struct TempDir : vpprox_test::TempDir {
  explicit TempDir(const std::string &name) : vpprox_test::TempDir("dynamics", name) {}
};

const char *const kArrays[] = {"minimal", "redundant"};
const vpCaseLaw kLaws[] = {vpCaseLaw::classical, vpCaseLaw::newLaw};

struct Compared {
  double worst{0.0};  // largest |difference| over e, v, readings
  std::size_t rows{0};
};

// The dynamics' steps against the CSV rows of the same run.
Compared compareRows(const CsvTable &c, const std::vector<vpProximityPlaneStep> &steps, int N)
{
  Compared out;
  EXPECT_EQ(c.size(), steps.size());
  out.rows = std::min(c.size(), steps.size());
  const char *v[] = {"v_x", "v_y", "v_z", "w_x", "w_y", "w_z"};
  for (std::size_t r = 0; r < out.rows; ++r) {
    const vpProximityPlaneStep &s = steps[r];
    EXPECT_NEAR(c.at(r, "t"), s.t, 1e-12);
    double d = 0.0;
    for (int i = 0; i < 3; ++i) {
      d = std::max(d, std::fabs(c.at(r, "e_", i + 1) - s.e(i)));
      d = std::max(d, std::fabs(c.at(r, "e_true_", i + 1) - s.e(i)));
      d = std::max(d, std::fabs(c.at(r, "nhat_" + std::string(1, "xyz"[i])) - s.nHat(i)));
    }
    for (int k = 0; k < 6; ++k) d = std::max(d, std::fabs(c.at(r, v[k]) - s.v(k)));
    for (int i = 0; i < N; ++i) {
      d = std::max(d, std::fabs(c.at(r, "delta_", i + 1) - s.delta(i)));
      d = std::max(d, std::fabs(c.at(r, "delta_true_", i + 1) - s.delta(i)));
    }
    d = std::max(d, std::fabs(c.at(r, "criterion") - s.criterion));
    d = std::max(d, std::fabs(c.at(r, "min_re_eig") - s.minReEig));
    out.worst = std::max(out.worst, d);
  }
  return out;
}

void expectSameSummary(const vpRunResult &k, const vpProximityPlaneRun &d)
{
  EXPECT_EQ(toString(k.status), std::string(toString(toRunStatus(d.status)))) << k.message << " / " << d.reason;
  EXPECT_EQ(k.steps, d.steps);
  EXPECT_NEAR(k.tEnd, d.tEnd, 1e-12);
  EXPECT_EQ(k.timeToConverge.has_value(), d.timeToConverge.has_value());
  if (k.timeToConverge && d.timeToConverge) {
    EXPECT_NEAR(*k.timeToConverge, *d.timeToConverge, 1e-9);
  }
  EXPECT_NEAR(k.finalErrorTrue, d.finalError, 1e-9);
  EXPECT_NEAR(k.initialErrorTrue, d.initialError, 1e-9);
  EXPECT_NEAR(k.minCriterion, d.minCriterion, 1e-9);
  EXPECT_NEAR(k.minLambdaMin, d.minLambdaMin, 1e-9);
  EXPECT_NEAR(k.minMinReEig, d.minMinReEig, 1e-9);
}
}  // namespace

/* Cases I-IV, both arrays, both laws, the paper's 10 s, noise off: the kinematic plant on a board
   of 20 m x 20 m (no ray leaves it) against the reduced dynamics on the unbounded plane from
   vpCasePosePlane(initial). Both compute the same law on the same readings; the plant moves F_E
   by ten exp(v dt) per period and casts the rays in F_0, the dynamics maps the plane by one
   exp(v T) and intersects the rays in F_E: the same numbers up to rounding, which the
   contracting loop does not amplify. Bound 1e-9 on e, v, n^, the readings, the criterion and
   min Re eig at every row (measured worst printed). */
TEST(CaseDynamics, EqualsTheKinematicPlantOnAnUnboundedPlane)
{
  const TempDir dir("unbounded");
  vpCaseConfig cfg = paperConfig({"sensors.noise_amplitude_m=0"});
  cfg.scene.size_m[0] = cfg.scene.size_m[1] = 20.0;
  double worst = 0.0;
  for (int caseId = 1; caseId <= 4; ++caseId)
    for (const char *array : kArrays)
      for (vpCaseLaw law : kLaws) {
        const std::string name = "case" + std::to_string(caseId) + "-" + array + "-" + toString(law);
        SCOPED_TRACE(name);
        const std::string path = (dir / (name + ".csv")).string();
        const vpRunResult rk = runCase(cfg, runSpec(caseId, array, law, vpCasePlantKind::kinematic, path));
        const vpProximityPlaneDynamics dyn(vpCaseDynamicsSettings(cfg, caseId, array, law, false));
        std::vector<vpProximityPlaneStep> steps;
        const vpProximityPlaneRun rd =
            dyn.simulate(vpCaseDynamicsInitialPlane(cfg), [&](const vpProximityPlaneStep &s) { steps.push_back(s); });
        const Compared c = compareRows(readCsvTable(path), steps, static_cast<int>(dyn.settings().trueArray.size()));
        EXPECT_GT(c.rows, 1000u);
        EXPECT_LT(c.worst, 1e-9);
        worst = std::max(worst, c.worst);
        expectSameSummary(rk, rd);
      }
  std::printf("[ measured ] largest |difference| plant - reduced dynamics over 16 runs: %.3g\n", worst);
}

/* The paper's board (0.8 m x 0.8 m) from the scene's initial pose: the posed dynamics checks the
   board's edges; every run of the 16 keeps its rays on the board in both. */
TEST(CaseDynamics, EqualsTheKinematicPlantOnThePapersBoard)
{
  const TempDir dir("board");
  const vpCaseConfig cfg = paperConfig({"sensors.noise_amplitude_m=0"});
  const vpHomogeneousMatrix tMe0 = vpCaseDynamicsInitialPose(cfg);
  // its plane is vpCasePosePlane's
  const vpProximityPlaneState x0 = vpProximityPlaneDynamics::stateOf(tMe0);
  const vpPlane p0 = vpCaseDynamicsInitialPlane(cfg);
  EXPECT_NEAR(x0.D, p0.getD(), 1e-12);
  EXPECT_NEAR(x0.n(0), p0.getA(), 1e-12);
  EXPECT_NEAR(x0.n(1), p0.getB(), 1e-12);
  EXPECT_NEAR(x0.n(2), p0.getC(), 1e-12);
  for (int caseId = 1; caseId <= 4; ++caseId)
    for (const char *array : kArrays)
      for (vpCaseLaw law : kLaws) {
        const std::string name = "case" + std::to_string(caseId) + "-" + array + "-" + toString(law);
        SCOPED_TRACE(name);
        const std::string path = (dir / (name + ".csv")).string();
        const vpRunResult rk = runCase(cfg, runSpec(caseId, array, law, vpCasePlantKind::kinematic, path));
        const vpProximityPlaneDynamics dyn(vpCaseDynamicsSettings(cfg, caseId, array, law));
        std::vector<vpProximityPlaneStep> steps;
        const vpProximityPlaneRun rd = dyn.simulate(tMe0, [&](const vpProximityPlaneStep &s) { steps.push_back(s); });
        EXPECT_LT(compareRows(readCsvTable(path), steps, static_cast<int>(dyn.settings().trueArray.size())).worst, 1e-9);
        expectSameSummary(rk, rd);
      }
}

/* The four readings of theta and L_e at the desired pose (control.interaction desired), case II
   (theta = 10 deg, extrinsic errors), both arrays, both laws, on the paper's board from the scene's
   pose (fixed_in_base needs it): the same rows and summary as the kinematic plant. */
TEST(CaseDynamics, EqualsTheKinematicPlantForEveryReadingOfTheta)
{
  const TempDir dir("readings");
  for (const char *reading : {"rotated_true", "fixed_desired", "fixed_in_base", "fitted"})
    for (const char *at : {"current", "desired"})
      for (const char *array : kArrays)
        for (vpCaseLaw law : kLaws) {
          const std::string name = std::string(reading) + "-" + at + "-" + array + "-" + toString(law);
          SCOPED_TRACE(name);
          const vpCaseConfig cfg = paperConfig({"sensors.noise_amplitude_m=0", std::string("cases[id=2].normal_estimate=") + reading,
                                                std::string("control.interaction=") + at});
          const std::string path = (dir / (name + ".csv")).string();
          const vpRunResult rk = runCase(cfg, runSpec(2, array, law, vpCasePlantKind::kinematic, path));
          const vpProximityPlaneDynamics dyn(vpCaseDynamicsSettings(cfg, 2, array, law));
          std::vector<vpProximityPlaneStep> steps;
          const vpProximityPlaneRun rd =
              dyn.simulate(vpCaseDynamicsInitialPose(cfg), [&](const vpProximityPlaneStep &s) { steps.push_back(s); });
          EXPECT_LT(compareRows(readCsvTable(path), steps, static_cast<int>(dyn.settings().trueArray.size())).worst, 1e-9);
          expectSameSummary(rk, rd);
        }
}

/* Runs that stop: the same status, at the same step, as the kinematic plant (measured on the plant
   with vpprox_case --plant kinematic). Case IV's classical law: with theta = 40 deg the estimated
   plane turns until sensor 1 no longer faces it (the law's sensorNotFacing, target lost at t = 4.01
   s); with lambda T = 2 > 2 / max Re eig M* from near the goal the sampled loop diverges (|e| > 3
   |e(0)| at t = 0.03 s). A 60 cm board: the initial rays of case II's redundant array leave it
   (sensor 2 misses: the plant refuses to start, the posed dynamics is lost at t = 0). */
TEST(CaseDynamics, StopsAsTheKinematicPlant)
{
  const TempDir dir("stops");
  struct Trial {
    std::vector<std::string> sets;
    int caseId;
    const char *array;
    vpCaseLaw law;
    vpRunStatus expected;
  };
  const std::vector<Trial> trials{
      {{"sensors.noise_amplitude_m=0", "cases[id=4].normal_error_deg=40"}, 4, "minimal", vpCaseLaw::classical,
       vpRunStatus::TargetLost},
      {{"sensors.noise_amplitude_m=0", "control.lambda=200", "initial.distance_m=0.21", "initial.rx_deg=1",
        "initial.rz_deg=1"},
       4, "minimal", vpCaseLaw::classical, vpRunStatus::Diverged},
  };
  int k = 0;
  for (const Trial &t : trials) {
    SCOPED_TRACE("trial " + std::to_string(k));
    const vpCaseConfig cfg = paperConfig(t.sets);
    const std::string path = (dir / ("trial" + std::to_string(k++) + ".csv")).string();
    const vpRunResult rk = runCase(cfg, runSpec(t.caseId, t.array, t.law, vpCasePlantKind::kinematic, path));
    EXPECT_EQ(toString(rk.status), std::string(toString(t.expected))) << rk.message;
    const vpProximityPlaneDynamics dyn(vpCaseDynamicsSettings(cfg, t.caseId, t.array, t.law));
    std::vector<vpProximityPlaneStep> steps;
    const vpProximityPlaneRun rd =
        dyn.simulate(vpCaseDynamicsInitialPose(cfg), [&](const vpProximityPlaneStep &s) { steps.push_back(s); });
    EXPECT_LT(compareRows(readCsvTable(path), steps, static_cast<int>(dyn.settings().trueArray.size())).worst, 1e-9);
    expectSameSummary(rk, rd);
  }  const vpCaseConfig cfg = paperConfig({"sensors.noise_amplitude_m=0", "scene.target.size_m=[0.6, 0.6]"});
  EXPECT_THROW(runCase(cfg, runSpec(2, "redundant", vpCaseLaw::newLaw, vpCasePlantKind::kinematic, "")), vpConfigError);
  const vpProximityPlaneRun lost = vpProximityPlaneDynamics(vpCaseDynamicsSettings(cfg, 2, "redundant", vpCaseLaw::newLaw))
                                       .simulate(vpCaseDynamicsInitialPose(cfg));
  EXPECT_EQ(lost.status, vpProximityPlaneDynamics::TARGET_LOST);
  EXPECT_EQ(lost.steps, 0);
  EXPECT_EQ(lost.badSensor, 1);
  // and on the unbounded plane the same start runs
  EXPECT_GT(vpProximityPlaneDynamics(vpCaseDynamicsSettings(cfg, 2, "redundant", vpCaseLaw::newLaw, false))
                .simulate(vpCaseDynamicsInitialPlane(cfg))
                .steps,
            0);
}

TEST(CaseDynamics, RefusesWhatItDoesNotModel)
{
  EXPECT_THROW(vpCaseDynamicsSettings(paperConfig({"sensors.latency_s=0.02"}), 1, "minimal", vpCaseLaw::classical),
               vpConfigError);
  EXPECT_THROW(vpCaseDynamicsSettings(paperConfig({"sensors.sampling_period_s=0.03"}), 1, "minimal", vpCaseLaw::classical),
               vpConfigError);
  EXPECT_NO_THROW(vpCaseDynamicsSettings(paperConfig({"sensors.sampling_period_s=0.005"}), 1, "minimal", vpCaseLaw::classical));
  EXPECT_THROW(vpCaseDynamicsSettings(paperConfig(), 9, "minimal", vpCaseLaw::classical), vpConfigError);
}
