// SPDX-License-Identifier: GPL-2.0-or-later
// Tests of the closed loop on its two plants (issue 13, item 1): the Bullet Panda and the ideal
// kinematic end effector run the same law on the same scene and must give the same noise-free
// task error where the Panda tracks the twist; on the kinematic plant, the perfect model of
// case I decays as e(0) exp(-lambda t), and each control period moves F_E by exactly exp(v T).
#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCaseRunner.h>
#include <casestudy/vpCaseScene.h>

#include <visp3/core/vpExponentialMap.h>

#include <gtest/gtest.h>

#include "vpTestCaseStudy.h"
#include "vpTestTempDir.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using vpprox_test::CsvTable;
using vpprox_test::paperConfig;
using vpprox_test::readCsvTable;
using vpprox_test::runSpec;

namespace
{
struct TempDir : vpprox_test::TempDir {
  explicit TempDir(const std::string &name) : vpprox_test::TempDir("closed-loop", name) {}
};

const char *const kArrays[] = {"minimal", "redundant"};
const vpCaseLaw kLaws[] = {vpCaseLaw::classical, vpCaseLaw::newLaw};

}  // namespace

// ------------------------------------------------------------------------------------------------
// Bullet Panda vs kinematic end effector
// ------------------------------------------------------------------------------------------------

/* Cases I-IV, both arrays, both laws, noise off, the paper's 10 s: the noise-free task error e_true
   of the two plants over the rows both logged (a run that stops, case III minimal new at its joint
   limit on the Panda, is compared up to its stop). Both start at the same pose (the Panda at the
   inverse kinematics of the kinematic plant's initial pose, to 1e-9), and every 1 ms both hold the
   twist, re-solved by the Panda at the current Jacobian.

   Measured (printed): the whole difference is made in the first control period. The Panda starts
   at rest and its motors are at their torque bound (87 Nm) for the first 5 physics steps while
   the joints accelerate to the commanded velocities; from the 6th step on the MLCP solver tracks
   them to ~1e-17 rad/s. The twist deficit over those ~5 ms is ~half the command, so
   |de(T)| ~ lambda |e(0)| t_acc / 2 = 0.8 x 5.5 ms / 2 = 0.22 % of |e(0)|: measured 0.055-0.19 %
   (0.74-2.95 mm). After that the Panda executes the twist exactly and the loop rejects the start-up
   difference like any error: |de| decreases from the first row on (|de(2T)| / |de(T)| = 0.989-0.993,
   ~1 - lambda T; the joint-space integration of Bullet, q += qdot dt, against the SE(3) exponential
   adds O(|qdot|^2 dt^2) per step, below what the decay removes). Bounds, with their reasons:
   - start-up: |de(T)| <= 0.4 % |e(0)| (the torque-limited estimate above, with a factor 2);
   - tracking: |de(t_k)| <= |de(T)| for every later row (the difference never grows once the Panda
     tracks: a Panda that lost the twist, a twist in another frame or a plant with another step
     would make it grow);
   - in all: every |de_i| <= 0.4 % |e(0)| (largest measured: 2.88 mm for e(0) = 1.67 m). */
TEST(ClosedLoopPlants, BulletAndKinematicGiveTheSameTrueError)
{
  const TempDir dir("plants");
  const vpCaseConfig cfg = paperConfig({"sensors.noise_amplitude_m=0"});
  const double kStartUp = 4e-3;  // |de(T)| / |e(0)|
  double worstAll = 0.0;
  for (int caseId = 1; caseId <= 4; ++caseId)
    for (const char *array : kArrays)
      for (vpCaseLaw law : kLaws) {
        const std::string name = "case" + std::to_string(caseId) + "-" + array + "-" + toString(law);
        SCOPED_TRACE(name);
        const std::string pb = (dir / (name + "-bullet.csv")).string(), pk = (dir / (name + "-kinematic.csv")).string();
        const vpRunResult rb = runCase(cfg, runSpec(caseId, array, law, vpCasePlantKind::bullet, pb));
        const vpRunResult rk = runCase(cfg, runSpec(caseId, array, law, vpCasePlantKind::kinematic, pk));
        const CsvTable cb = readCsvTable(pb), ck = readCsvTable(pk);
        ASSERT_EQ(cb.size(), static_cast<std::size_t>(rb.steps));
        ASSERT_EQ(ck.size(), static_cast<std::size_t>(rk.steps));
        const std::size_t rows = std::min(cb.size(), ck.size());
        ASSERT_GE(rows, 100u) << "at least 1 s in common (bullet: " << toString(rb.status) << " " << rb.message
                              << "; kinematic: " << toString(rk.status) << " " << rk.message << ")";
        if (rb.status != vpRunStatus::JointLimit) {
          EXPECT_EQ(rk.status, rb.status) << "the same outcome where the Panda does not stop";
        }
        double worst = 0.0, worstT = 0.0, de1 = 0.0, deAfter = 0.0, tAfter = 0.0;
        for (std::size_t r = 0; r < rows; ++r) {
          ASSERT_EQ(cb.at(r, "t"), ck.at(r, "t")) << "row " << r;
          double n2 = 0.0;
          for (int i = 1; i <= 3; ++i) {
            const double d = cb.at(r, "e_true_", i) - ck.at(r, "e_true_", i);
            n2 += d * d;
            if (std::fabs(d) > worst) {
              worst = std::fabs(d);
              worstT = cb.at(r, "t");
            }
          }
          if (r == 0) {
            EXPECT_LT(std::sqrt(n2), 1e-8) << "same initial pose (inverse kinematics to 1e-9)";
          }
          if (r == 1) de1 = std::sqrt(n2);
          if (r >= 2 && std::sqrt(n2) > deAfter) {
            deAfter = std::sqrt(n2);
            tAfter = cb.at(r, "t");
          }
        }
        const double e0 = rk.initialErrorTrue;
        std::printf("[ info ] %-27s bullet %-13s kinematic %-13s %4zu rows: max |de_i| %.3g m (t = %.2f s); "
                    "|de(T)| %.3g m = %.3f %% |e(0)|; later max %.3g m (t = %.2f s, x %.4f)\n",
                    name.c_str(), toString(rb.status), toString(rk.status), rows, worst, worstT, de1, 100.0 * de1 / e0,
                    deAfter, tAfter, deAfter / de1);
        EXPECT_LE(de1, kStartUp * e0) << "start-up difference";
        EXPECT_LE(deAfter, de1) << "the difference grew after the start-up, at t = " << tAfter << " s";
        EXPECT_LE(worst, kStartUp * e0);
        worstAll = std::max(worstAll, worst);
      }
  std::printf("[ info ] largest |e_true_i| difference between the plants over the 16 pairs: %.3g m\n", worstAll);
}

// ------------------------------------------------------------------------------------------------
// Kinematic plant, case I: exponential decay
// ------------------------------------------------------------------------------------------------

/* Case I (perfect model, M = L L^+ = I) on the kinematic plant, noise off, both arrays and laws,
   the paper's 10 s: e_true_i(t) = e_i(0) exp(-lambda t) up to two terms, measured and explained:
   - the sampled law: v_k = -lambda L^+ e_k is held over T (zero-order hold), so to first order
     e_{k+1} = (1 - lambda T) e_k, and (1 - lambda T)^k = exp(-lambda t (1 + lambda T / 2 + ...)):
     it lags the exponential by e(0) exp(-lambda t) lambda^2 T t / 2, at most
     e(0) lambda T / (2e) = 0.15 % of e(0) at t = 1/lambda. Measured deviation from the exponential:
     0.57-0.59 mm (minimal, |e(0)| = 0.70 m) and 2.3 mm (redundant, 1.67 m) at t = 1.28-1.30 s: this term;
   - the readings are not linear in the pose: along exp(v s) the error moves by L v s plus a
     second-order term in the motion over the period, which the law does not see. Measured from
     (1 - lambda T)^k: 6.5e-5 - 2.2e-4 m, <= 1.3e-4 |e(0)|.
   Bound: |e_i - e_i(0) exp(-lambda t)| <= |e_i(0)| |(1 - lambda T)^k - exp(-lambda t)| + 3e-4 |e(0)|
   (the second term 2.3x the measured nonlinearity). A gain of 0.79 instead of 0.8 moves e by
   |e_i(0)| 0.007 t exp(-0.8 t), 2x the margin at t ~ 1.25 s: the test checks that such a trajectory
   violates the bound. A first-order update fMe (I + v dt) in place of exp(v dt) changes e by ~1e-5 m
   only, below this bound: the pose of every row is therefore checked to be the previous row's pose
   moved by exp(v T) of its logged command (1e-12; the first-order update is off by ~5 |v|^2 dt^2 =
   4e-7 per period), and delta_true the analytic reading at that pose. */
TEST(ClosedLoopKinematic, CaseIDecaysAsTheExponential)
{
  const TempDir dir("decay");
  const vpCaseConfig cfg = paperConfig({"sensors.noise_amplitude_m=0"});
  const vpCaseScene scene(cfg, false);
  const double lambda = cfg.control.lambda, T = cfg.control.period_s;
  for (const char *array : kArrays)
    for (vpCaseLaw law : kLaws) {
      const std::string name = std::string(array) + "-" + toString(law);
      SCOPED_TRACE(name);
      const vpCaseArrayConfig &a = cfg.array(array);
      const vpProximityArray trueArray = vpCaseScene::makeArray(a, a.sensors);
      const int N = static_cast<int>(a.sensors.size());
      const std::string p = (dir / (name + ".csv")).string();
      const vpRunResult res = runCase(cfg, runSpec(1, array, law, vpCasePlantKind::kinematic, p));
      const CsvTable c = readCsvTable(p);
      ASSERT_EQ(c.size(), 1001u) << res.message;
      EXPECT_EQ(res.status, vpRunStatus::Converged) << res.message;
      const double e0n = res.initialErrorTrue, eta = 3e-4 * e0n;
      double devExp = 0.0, devDisc = 0.0, tExp = 0.0, excess = -INFINITY, excessWrongGain = -INFINITY;
      for (std::size_t k = 0; k < c.size(); ++k) {
        const double t = c.at(k, "t");
        ASSERT_NEAR(t, k * T, 1e-12);
        const double disc = std::pow(1.0 - lambda * T, static_cast<double>(k)), ex = std::exp(-lambda * t);
        const double wrong = std::pow(1.0 - 0.79 * T, static_cast<double>(k));
        for (int i = 1; i <= 3; ++i) {
          const double e0 = c.at(0, "e_true_", i), e = c.at(k, "e_true_", i);
          const double bound = std::fabs(e0) * std::fabs(disc - ex) + eta;
          const double d = std::fabs(e - e0 * ex);
          if (d > devExp) {
            devExp = d;
            tExp = t;
          }
          devDisc = std::max(devDisc, std::fabs(e - e0 * disc));
          excess = std::max(excess, d - bound);
          // The same run with lambda = 0.79: its first-order trajectory, with the same nonlinearity.
          excessWrongGain = std::max(excessWrongGain, std::fabs(e0 * wrong + (e - e0 * disc) - e0 * ex) - bound);
        }
      }
      std::printf("[ info ] %-20s |e(0)| %.4f m: max |e - e(0) exp(-lambda t)| %.3g m (t = %.2f s), "
                  "max |e - e(0) (1 - lambda T)^k| %.3g m = %.2g |e(0)|\n",
                  name.c_str(), e0n, devExp, tExp, devDisc, devDisc / e0n);
      EXPECT_LE(excess, 0.0) << "deviation from e(0) exp(-lambda t) beyond the bound";
      EXPECT_GT(excessWrongGain, 0.0) << "a gain of 0.79 would pass: the bound is too loose";

      // One control period: the pose of row k+1 is the pose of row k moved by exp(v_k T), and its
      // noise-free readings are the analytic ones at that pose.
      double worstPose = 0.0, worstDelta = 0.0;
      for (std::size_t k = 0; k + 1 < c.size(); ++k) {
        vpColVector v(6);
        const char *vc[6] = {"v_x", "v_y", "v_z", "w_x", "w_y", "w_z"};
        for (unsigned j = 0; j < 6; ++j) v[j] = c.at(k, vc[j]);
        const vpHomogeneousMatrix pred = vpprox_test::poseOfRow(c, k) * vpExponentialMap::direct(v, T);
        const vpHomogeneousMatrix next = vpprox_test::poseOfRow(c, k + 1);
        for (unsigned r = 0; r < 3; ++r)
          for (unsigned j = 0; j < 4; ++j) worstPose = std::max(worstPose, std::fabs(pred[r][j] - next[r][j]));
        const std::vector<std::optional<double>> d =
            vpprox_test::analyticReadings(trueArray, pred, scene.fMt(), scene.targetWidth(), scene.targetHeight());
        for (int i = 0; i < N; ++i) {
          ASSERT_TRUE(d[static_cast<std::size_t>(i)].has_value()) << "row " << k + 1;
          worstDelta = std::max(worstDelta, std::fabs(*d[static_cast<std::size_t>(i)] - c.at(k + 1, "delta_true_", i + 1)));
        }
      }
      EXPECT_LE(worstPose, 1e-12) << "F_E not moved by exp(v T) over a control period";
      EXPECT_LE(worstDelta, 1e-12) << "delta_true not the analytic reading of the pose";
    }
}
