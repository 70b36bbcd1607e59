// SPDX-License-Identifier: GPL-2.0-or-later
// The joint-space command and its secondary task in the case-study loop (issue 16, item 3), and the
// rule that picks the initial joint configuration among inverse-kinematics solutions.
//  - control.command / control.secondary_task / robot.ik_seed: defaults, values, the cross-key
//    rule, the kinematic plant refusing a joint command;
//  - case III, minimal array, new law: the paper's twist command stops at a joint limit; joint-limit
//    avoidance in the null space of the task lets it converge;
//  - the secondary task leaves de/dt unchanged to first order, at the Panda's own Jacobian where
//    the paper's run stopped (J q_dot2 = 0 while q_dot2 is not);
//  - the logged twist and criterion of a joint-space run, recomputed row by row from the paper's
//    model written out in vpTestPaperModel.h: the twist is eJe(q) q_dot (linear and angular parts),
//    the criterion that of M = L_e W J^+ (the joint-space law's inverse, not the twist law's L^_e^+);
//  - robot.ik_seed: max_margin reaches the initial pose, never has a smaller joint-limit margin than
//    q0's solution, and finds a larger one when q0 is a poor seed.
#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCaseRunner.h>
#include <casestudy/vpCaseScene.h>

#include <visp_proximity/vpServoProximity.h>

#include <gtest/gtest.h>

#include "vpTestCaseStudy.h"
#include "vpTestPaperModel.h"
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
  explicit TempDir(const std::string &name) : vpprox_test::TempDir("joint-space", name) {}
};

const std::vector<std::string> kJointLimits = {"control.command=joint_velocities", "control.secondary_task=joint_limits"};

double margin(const vpColVector &q, const vpColVector &qMin, const vpColVector &qMax)
{
  double m = 0.5;
  for (unsigned int j = 0; j < q.size(); ++j) m = std::min(m, std::min(q[j] - qMin[j], qMax[j] - q[j]) / (qMax[j] - qMin[j]));
  return m;
}

void expectConfigError(const std::vector<std::string> &sets, const std::string &needle)
{
  try {
    paperConfig(sets);
    ADD_FAILURE() << "accepted: " << sets.back();
  } catch (const vpConfigError &e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(JointSpaceConfig, DefaultsAreThePapersTwistCommand)
{
  const vpCaseConfig cfg = paperConfig();
  EXPECT_EQ(cfg.control.command, vpCaseCommand::twist);
  EXPECT_EQ(cfg.control.secondary_task, vpCaseSecondaryTask::none);
  EXPECT_EQ(cfg.robot.ik_seed, vpCaseIkSeed::q0);
  const vpCaseConfig j = paperConfig(kJointLimits);
  EXPECT_EQ(j.control.command, vpCaseCommand::joint_velocities);
  EXPECT_EQ(j.control.secondary_task, vpCaseSecondaryTask::joint_limits);
  EXPECT_EQ(paperConfig({"robot.ik_seed=max_margin"}).robot.ik_seed, vpCaseIkSeed::max_margin);
}

TEST(JointSpaceConfig, BadValuesAndTheCrossKeyRuleAreRefused)
{
  expectConfigError({"control.command=joints"}, "control.command");
  expectConfigError({"control.secondary_task=posture"}, "control.secondary_task");
  expectConfigError({"robot.ik_seed=random"}, "robot.ik_seed");
  // A secondary task needs the joint-space command.
  expectConfigError({"control.secondary_task=joint_limits"}, "needs control.command: joint_velocities");
}

TEST(JointSpaceConfig, TheKinematicPlantRefusesAJointCommand)
{
  const vpCaseConfig cfg = paperConfig({"control.command=joint_velocities", "stop.convergence_hold_s=0.05", "control.duration_s=0.1"});
  TempDir dir("kinematic");
  try {
    runCase(cfg, runSpec(1, "minimal", vpCaseLaw::newLaw, vpCasePlantKind::kinematic, (dir / "run.csv").string()));
    ADD_FAILURE() << "a joint command ran on the kinematic plant";
  } catch (const vpConfigError &e) {
    EXPECT_NE(std::string(e.what()).find("control.command"), std::string::npos) << e.what();
  }
}

// The run the issue reports: case III, minimal array, new law, twist command, stops at a joint
// limit; the same with joint-limit avoidance converges (noise-free |e| below the threshold for the
// hold time) and never reaches a limit.
TEST(JointSpaceRun, JointLimitAvoidanceLetsCaseIIIMinimalNewConverge)
{
  TempDir dir("case3");
  const vpRunResult paper = runCase(paperConfig(), runSpec(3, "minimal", vpCaseLaw::newLaw, vpCasePlantKind::bullet,
                                                           (dir / "twist.csv").string()));
  EXPECT_EQ(paper.status, vpRunStatus::JointLimit) << paper.message;

  const vpCaseConfig cfg = paperConfig(kJointLimits);
  const vpRunResult jla =
    runCase(cfg, runSpec(3, "minimal", vpCaseLaw::newLaw, vpCasePlantKind::bullet, (dir / "jla.csv").string()));
  EXPECT_EQ(jla.status, vpRunStatus::Converged) << jla.message;
  EXPECT_LT(jla.finalErrorTrue, cfg.stop.convergence_threshold_m);
  const CsvTable c = readCsvTable((dir / "jla.csv").string());
  ASSERT_GT(c.size(), 100u);
  // The logged twist is eJe q_dot: finite, and the whole 10 s were run.
  EXPECT_NEAR(c.at(c.size() - 1, "t"), cfg.control.duration_s, 1e-9);
}

// J P = 0: the secondary task's joint velocities do not move e to first order. Checked with the
// Panda's Jacobian at the configuration where the paper's run reached the limit (where the
// avoidance term is active), the readings and normal estimate of that row.
TEST(JointSpaceRun, TheSecondaryTaskDoesNotMoveTheTaskError)
{
  TempDir dir("projector");
  const vpCaseConfig cfg = paperConfig();
  runCase(cfg, runSpec(3, "minimal", vpCaseLaw::newLaw, vpCasePlantKind::bullet, (dir / "twist.csv").string()));
  const CsvTable c = readCsvTable((dir / "twist.csv").string());
  ASSERT_GT(c.size(), 2u);
  const std::size_t r = c.size() - 1;
  const vpCaseScene scene(cfg);
  vpColVector q(7), delta(3), nHat(3);
  for (int j = 0; j < 7; ++j) q[j] = c.at(r, "q_", j + 1);
  for (int i = 0; i < 3; ++i) delta[i] = c.at(r, "delta_", i + 1);
  nHat[0] = c.at(r, "nhat_x");
  nHat[1] = c.at(r, "nhat_y");
  nHat[2] = c.at(r, "nhat_z");
  const vpProximityArray est = vpCaseScene::makeArray(cfg, "minimal", 3);
  vpServoProximity task(est);
  task.setLambda(cfg.control.lambda);
  task.setControlLaw(vpServoProximity::NEW_GENERALIZED_INVERSE);
  task.setDesiredReadings(est.desiredReadings(cfg.desired_distance_m));
  task.set_eJe(scene.model().get_eJe(q, scene.flMe()));
  vpColVector qdot(7), qdot2(7);
  task.computeJointControlLaw(delta, nHat, qdot);
  task.computeJointLimitAvoidance(q, qdot, scene.model().getQMin(), scene.model().getQMax(), qdot2);
  ASSERT_GT(qdot2.frobeniusNorm(), 1e-3 * qdot.frobeniusNorm()) << "the avoidance term is not active at the limit";
  const vpColVector de2 = task.getTaskJacobian() * qdot2;
  const vpColVector de1 = task.getTaskJacobian() * qdot;
  EXPECT_LT(de2.frobeniusNorm(), 1e-12 * task.getTaskJacobian().frobeniusNorm() * qdot2.frobeniusNorm())
    << "J q_dot2 = " << de2.t();
  EXPECT_GT(de1.frobeniusNorm(), 1e3 * de2.frobeniusNorm());  // the primary task does move e
}

/* A joint-space run's output against the paper's model written out (vpTestPaperModel.h), not the
   library's: case II (every model error of Tables II-III and theta), classical law, both arrays, on
   the Bullet plant (the kinematic plant has no joints), 2 s with the paper's noise. For every row,
   from its logged q, readings delta, delta_true, normals n_T, n^_T and error e:
   - e = C (delta - delta*), delta* the true array's readings at the desired pose;
   - W = eJe(q) (the robot model's Jacobian of F_E, EVe = I), J = L^_e W with L^_e of the estimated
     sensors at delta and n^_T (eq. (7), (10)), J^+ its pseudo-inverse computed numerically, and
     q_dot = -lambda J^+ e (the classical law in joint space): the logged twist (v, omega) is
     W q_dot, both its linear and its angular part;
   - the logged criterion and lambda_min are those of M = L_e W J^+ (eq. (14), (16)-(18); L_e of the
     true sensors at delta_true and n_T), the closed loop of the joint-space law. The twist law's
     M = L_e L^_e^+ differs from it (W W^T is not I_6) by more than 1e-3 somewhere in each run, and
     the angular part of the twist exceeds 1e-3 rad/s: a criterion of the wrong inverse or a twist
     without its angular part fails these checks by far more than their tolerances. The largest
     differences found are printed. */
TEST(JointSpaceRun, LoggedTwistAndCriterionAreThoseOfTheJointSpaceLaw)
{
  using namespace vpprox_test::paper;
  using MatX = Eigen::MatrixXd;
  TempDir dir("logged");
  const vpCaseConfig cfg = paperConfig({"control.command=joint_velocities", "control.duration_s=2"});
  const vpCaseScene scene(cfg);
  const int caseId = 2;
  const vpCaseDefinition &k = cfg.caseById(caseId);
  for (const char *arrayName : {"minimal", "redundant"}) {
    SCOPED_TRACE(arrayName);
    const std::string csv = (dir / (std::string(arrayName) + ".csv")).string();
    const vpRunResult res = runCase(cfg, runSpec(caseId, arrayName, vpCaseLaw::classical, vpCasePlantKind::bullet, csv));
    const CsvTable c = readCsvTable(csv);
    ASSERT_GT(c.size(), 100u) << res.message;
    const vpCaseArrayConfig &a = cfg.array(arrayName);
    const vpCaseModelError err = k.modelError(a.name, a.sensors.size());
    const std::vector<Sensor> sTrue = sensorsOf(a), sEst = sensorsOf(a, &err);
    const MatX C = cOf(a);
    const Eigen::VectorXd deltaStar = readings(sTrue, Plane{Vec3(0.0, 1.0, 0.0), cfg.desired_distance_m});
    const int n = static_cast<int>(a.sensors.size());
    double eDiff = 0.0, vDiff = 0.0, vMax = 0.0, wMax = 0.0, critDiff = 0.0, lambdaDiff = 0.0, twistLawDiff = 0.0;
    for (std::size_t r = 0; r < c.size(); ++r) {
      vpColVector q(7);
      for (int j = 0; j < 7; ++j) q[j] = c.at(r, "q_", j + 1);
      Eigen::VectorXd delta(n), deltaTrue(n);
      for (int i = 0; i < n; ++i) {
        delta(i) = c.at(r, "delta_", i + 1);
        deltaTrue(i) = c.at(r, "delta_true_", i + 1);
      }
      const Vec3 nT(c.at(r, "n_x"), c.at(r, "n_y"), c.at(r, "n_z"));
      const Vec3 nHat(c.at(r, "nhat_x"), c.at(r, "nhat_y"), c.at(r, "nhat_z"));
      const Vec3 e(c.at(r, "e_1"), c.at(r, "e_2"), c.at(r, "e_3"));
      eDiff = std::max(eDiff, (e - C * (delta - deltaStar)).cwiseAbs().maxCoeff());

      const vpMatrix eJe = scene.model().get_eJe(q, scene.flMe());
      MatX W(6, 7);
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 7; ++j) W(i, j) = eJe[static_cast<unsigned int>(i)][static_cast<unsigned int>(j)];
      const Interaction est = interaction(sEst, C, delta, nHat);
      const Interaction truth = interaction(sTrue, C, deltaTrue, nT);
      const MatX J = est.L * W;
      const MatX Jplus = Eigen::CompleteOrthogonalDecomposition<MatX>(J).pseudoInverse();
      const Eigen::VectorXd qdot = -cfg.control.lambda * Jplus * e;
      const Eigen::VectorXd twist = W * qdot;
      const char *const cols[6] = {"v_x", "v_y", "v_z", "w_x", "w_y", "w_z"};
      for (int i = 0; i < 6; ++i) {
        vDiff = std::max(vDiff, std::fabs(c.at(r, cols[i]) - twist(i)));
        double &largest = i < 3 ? vMax : wMax;
        largest = std::max(largest, std::fabs(twist(i)));
      }
      const Gershgorin joint = gershgorin(Mat3(truth.L * W * Jplus));
      const Gershgorin cartesian = gershgorin(Mat3(truth.L * pseudoInverse(est.L)));
      critDiff = std::max(critDiff, std::fabs(c.at(r, "criterion") - joint.criterion));
      lambdaDiff = std::max(lambdaDiff, std::fabs(c.at(r, "lambda_min") - joint.lambdaMin));
      twistLawDiff = std::max(twistLawDiff, std::fabs(joint.criterion - cartesian.criterion));
    }
    std::printf("[ info ] case II, %s, classical, joint space, %zu rows: max |e - C (delta - delta*)| %.3g m, "
                "max |v - W q_dot| %.3g (max |v| %.3g m/s, max |omega| %.3g rad/s), max |criterion - that of L_e W J^+| "
                "%.3g, max |lambda_min - that of L_e W J^+| %.3g; the twist law's criterion differs by up to %.3g\n",
                arrayName, c.size(), eDiff, vDiff, vMax, wMax, critDiff, lambdaDiff, twistLawDiff);
    EXPECT_LT(eDiff, 1e-12);
    EXPECT_LT(vDiff, 1e-9 * vMax);
    EXPECT_LT(critDiff, 1e-9);
    EXPECT_LT(lambdaDiff, 1e-9);
    // The checks can fail: the wrong inverse and a missing angular part would show.
    EXPECT_GT(twistLawDiff, 1e-3);
    EXPECT_GT(wMax, 1e-3);
  }
}

TEST(IkSeedRule, MaxMarginReachesThePoseWithTheLargestMargin)
{
  const vpCaseConfig cfg = paperConfig();
  const vpCaseScene fromQ0(cfg);
  const vpCaseScene maxMargin(paperConfig({"robot.ik_seed=max_margin"}));
  const vpColVector qMin = fromQ0.model().getQMin(), qMax = fromQ0.model().getQMax();
  const vpHomogeneousMatrix fMe = maxMargin.model().get_fMflange(maxMargin.initialJoints()) * maxMargin.flMe();
  const vpHomogeneousMatrix err = fMe.inverse() * maxMargin.fMe_initial();
  EXPECT_LT(err.getTranslationVector().frobeniusNorm(), 1e-9);
  EXPECT_LT(vpColVector(vpThetaUVector(err.getRotationMatrix())).frobeniusNorm(), 1e-9);
  EXPECT_GE(margin(maxMargin.initialJoints(), qMin, qMax), margin(fromQ0.initialJoints(), qMin, qMax));
  // The figures of the README ("the initial joints"): the margins of both rules at the paper's pose.
  std::printf("joint-limit margin at the paper's initial pose: q0 rule %.4f, max_margin rule %.4f\n",
              margin(fromQ0.initialJoints(), qMin, qMax), margin(maxMargin.initialJoints(), qMin, qMax));
}

// Poor seeds: joint 1 at 2.5 rad (limit 2.8973) leads q0's solution to a margin of 5.7 %; joint 7
// at 2.7 rad (limit 2.8973) leads it nowhere within 500 iterations. The rule finds a solution
// farther from the limits in the first case, and one at all in the second.
TEST(IkSeedRule, PoorSeedsAreImprovedUpon)
{
  const std::string joint1 = "robot.q0_rad=[2.5, -0.3, 0, -2.2, 0, 2.0, 0.785]";
  const vpCaseScene poor(paperConfig({joint1}));
  const vpCaseScene rule(paperConfig({joint1, "robot.ik_seed=max_margin"}));
  const vpColVector qMin = poor.model().getQMin(), qMax = poor.model().getQMax();
  const double mPoor = margin(poor.initialJoints(), qMin, qMax), mRule = margin(rule.initialJoints(), qMin, qMax);
  EXPECT_GT(mRule, mPoor + 0.05) << "q0 rule margin " << mPoor << ", max_margin rule " << mRule;

  const std::string joint7 = "robot.q0_rad=[0, -0.3, 0, -2.2, 0, 2.0, 2.7]";
  EXPECT_THROW(vpCaseScene{paperConfig({joint7})}, vpConfigError);
  EXPECT_NO_THROW(vpCaseScene{paperConfig({joint7, "robot.ik_seed=max_margin"})});
  // Where q0 reaches nothing, the rule's solution is the best of the 24 fixed seeds alone.
  const vpCaseScene seedsOnly(paperConfig({joint7, "robot.ik_seed=max_margin"}));
  std::printf("joint-limit margin: joint 1 at 2.5 rad, q0 rule %.4f, max_margin rule %.4f; best of the 24 fixed seeds "
              "%.4f\n", mPoor, mRule, margin(seedsOnly.initialJoints(), qMin, qMax));
}
