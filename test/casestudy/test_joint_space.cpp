// SPDX-License-Identifier: GPL-2.0-or-later
// The joint-space command and its secondary task in the case-study loop (issue 16, item 3), and the
// rule that picks the initial joint configuration among inverse-kinematics solutions.
//  - control.command / control.secondary_task / robot.ik_seed: defaults, values, the cross-key
//    rule, the kinematic plant refusing a joint command;
//  - case III, minimal array, new law: the paper's twist command stops at a joint limit; joint-limit
//    avoidance in the null space of the task lets it converge;
//  - the secondary task leaves de/dt unchanged to first order, at the Panda's own Jacobian where
//    the paper's run stopped (J q_dot2 = 0 while q_dot2 is not);
//  - robot.ik_seed: max_margin reaches the initial pose, never has a smaller joint-limit margin than
//    q0's solution, and finds a larger one when q0 is a poor seed.
#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCaseRunner.h>
#include <casestudy/vpCaseScene.h>

#include <visp_proximity/vpServoProximity.h>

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
