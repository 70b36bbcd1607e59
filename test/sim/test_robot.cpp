// SPDX-License-Identifier: GPL-2.0-or-later
// Simulated Panda: Bullet vs model kinematics, velocity tracking vs solver iterations, joint and
// torque limits, command frames and saturation, singularity handling, determinism.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include <visp3/core/vpExponentialMap.h>

#include <visp_proximity/sim/vpRobotPandaSim.h>
#include <visp_proximity/sim/vpSimException.h>

#include "vpSimTestUtil.h"

namespace
{
const std::string kPandaFile = std::string(VPPROX_DATA_DIR) + "/panda.yaml";

const vpPandaModel &panda()
{
  static const vpPandaModel m = vpPandaModel::load(kPandaFile);
  return m;
}

// Random q inside the limits with a margin (rad) so that short motions stay inside.
vpColVector randomQ(std::mt19937 &rng, double margin)
{
  vpColVector q(7);
  for (unsigned i = 0; i < 7; ++i)
    q[i] = std::uniform_real_distribution<double>(panda().data().qMin[i] + margin, panda().data().qMax[i] - margin)(rng);
  return q;
}

vpColVector sixVec(double a, double b, double c, double d, double e, double f)
{
  return vpColVector(std::vector<double>{a, b, c, d, e, f});
}

// A sample flange -> F_E transform: the array 10 cm in front of the flange, turned.
vpHomogeneousMatrix sampleFlMe() { return vpHomogeneousMatrix(0.01, -0.02, 0.10, 0.3, -0.2, 0.5); }

// Max over steps and joints of |qdot_measured - qdot_command| for a smooth joint-space trajectory
// under gravity, with the given solver and iterations. Also returns the wall time per step.
struct TrackingResult {
  double maxError{0.0};
  double rmsError{0.0};
  double usPerStep{0.0};
  double maxTorqueRatio{0.0};  // max |tau_i| / tau_max_i
  unsigned long long fallbacks{0};
};

TrackingResult trackingError(vpSimSolver solver, int iterations, double seconds)
{
  vpRobotPandaSimParams p;
  p.solver = solver;
  p.solverIterations = iterations;
  vpRobotPandaSim robot(panda(), p);
  robot.setSamplingTime(0.0);  // these tests step by hand
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  const vpColVector q0 = vpPandaModel::getQNeutral();
  robot.setPosition(q0);
  const double amp[7] = {0.4, 0.3, 0.4, 0.3, 0.6, 0.5, 0.8};  // rad/s, under qdot_max
  const double freq[7] = {0.5, 0.7, 0.6, 0.4, 0.9, 0.8, 1.0};  // Hz
  const unsigned n = static_cast<unsigned>(seconds / p.dt);
  TrackingResult r;
  double sum2 = 0.0;
  vpColVector qd(7), qdm;
  const auto t0 = std::chrono::steady_clock::now();
  for (unsigned k = 0; k < n; ++k) {
    const double t = robot.getTime();
    for (unsigned i = 0; i < 7; ++i)
      qd[i] = amp[i] * std::sin(2 * M_PI * freq[i] * t) * ((i % 2) ? 1.0 : -1.0);
    robot.setVelocity(vpRobot::JOINT_STATE, qd);
    robot.step();
    robot.getVelocity(vpRobot::JOINT_STATE, qdm);
    const vpColVector tau = robot.getMotorTorques();
    for (unsigned i = 0; i < 7; ++i) {
      const double e = std::fabs(qdm[i] - qd[i]);
      r.maxError = std::max(r.maxError, e);
      sum2 += e * e;
      r.maxTorqueRatio = std::max(r.maxTorqueRatio, std::fabs(tau[i]) / panda().data().tauMax[i]);
    }
  }
  const auto t1 = std::chrono::steady_clock::now();
  r.rmsError = std::sqrt(sum2 / (7.0 * n));
  r.usPerStep = std::chrono::duration<double, std::micro>(t1 - t0).count() / n;
  r.fallbacks = robot.getSolverFallbackCount();
  return r;
}

// Velocity steps under gravity: every `hold` steps each joint's command jumps to a new random value
// in [-amp, amp] (a fraction of qdot_max). Steps whose jump needs more than tau_max (some motor at
// its bound, |tau_i| >= (1 - 1e-9) tau_max_i) cannot be tracked in one step by any solver; they are
// counted apart and the error is taken over the others.
struct StepTrackingResult {
  double maxError{0.0};          // over the steps with no motor at its bound
  double maxErrorSaturated{0.0}; // over the steps with a motor at its bound
  int saturatedSteps{0};
  int steps{0};
  double maxTorqueRatio{0.0};
  unsigned long long fallbacks{0};
};

StepTrackingResult stepTrackingError(vpSimSolver solver, double ampFraction, int hold, int nSteps, unsigned seed)
{
  vpRobotPandaSimParams p;
  p.solver = solver;
  vpRobotPandaSim robot(panda(), p);
  robot.setSamplingTime(0.0);  // these tests step by hand
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  robot.setPosition(vpPandaModel::getQNeutral());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  StepTrackingResult r;
  vpColVector qd(7, 0.0), qdm;
  for (int k = 0; k < nSteps; ++k) {
    if (k % hold == 0) {
      // stay inside the joint limits: reverse the command once the joint is beyond mid-range
      vpColVector q;
      robot.getPosition(vpRobot::JOINT_STATE, q);
      for (unsigned i = 0; i < 7; ++i) {
        const double mid = 0.5 * (panda().data().qMin[i] + panda().data().qMax[i]);
        const double half = 0.5 * (panda().data().qMax[i] - panda().data().qMin[i]);
        double v = ampFraction * panda().data().qdotMax[i] * u(rng);
        if (std::fabs(q[i] - mid) > 0.5 * half && v * (q[i] - mid) > 0.0)
          v = -v;
        qd[i] = v;
      }
      robot.setVelocity(vpRobot::JOINT_STATE, qd);
    }
    robot.step();
    EXPECT_FALSE(robot.jointLimitReached()) << "step " << k << ": the test motion should stay off the limits";
    robot.getVelocity(vpRobot::JOINT_STATE, qdm);
    const vpColVector tau = robot.getMotorTorques();
    bool saturated = false;
    double err = 0.0;
    for (unsigned i = 0; i < 7; ++i) {
      const double ratio = std::fabs(tau[i]) / panda().data().tauMax[i];
      r.maxTorqueRatio = std::max(r.maxTorqueRatio, ratio);
      saturated = saturated || ratio >= 1.0 - 1e-9;
      err = std::max(err, std::fabs(qdm[i] - qd[i]));
    }
    ++r.steps;
    if (saturated) {
      ++r.saturatedSteps;
      r.maxErrorSaturated = std::max(r.maxErrorSaturated, err);
    } else {
      r.maxError = std::max(r.maxError, err);
    }
  }
  r.fallbacks = robot.getSolverFallbackCount();
  return r;
}

// Twist of F_E in F_E from two poses dt apart (exponential map).
vpColVector measuredTwistE(const vpHomogeneousMatrix &M0, const vpHomogeneousMatrix &M1, double dt)
{
  return vpExponentialMap::inverse(M0.inverse() * M1) / dt;
}
}  // namespace

TEST(RobotPandaSim, ModelKinematicsMatchBulletLinkPoses)
{
  vpRobotPandaSim robot(panda());
  robot.setSamplingTime(0.0);  // these tests step by hand
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  std::mt19937 rng(11);
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    const vpColVector q = randomQ(rng, 0.0);
    robot.setPosition(q);
    const std::vector<vpHomogeneousMatrix> bt = robot.getBulletLinkPoses();
    const std::vector<vpHomogeneousMatrix> fk = panda().getLinkPoses(q);
    for (unsigned i = 0; i < 9; ++i) {
      ASSERT_TRUE(vpsim_test::near(bt[i], fk[i], 1e-12)) << "q sample " << k << ", frame " << i;
      for (unsigned r = 0; r < 3; ++r)
        for (unsigned c = 0; c < 4; ++c)
          worst = std::max(worst, std::fabs(bt[i][r][c] - fk[i][r][c]));
    }
  }
  // also after the dynamics has moved the arm
  robot.setPosition(vpPandaModel::getQNeutral());
  robot.setVelocity(vpRobot::JOINT_STATE, vpColVector(std::vector<double>{0.3, -0.2, 0.4, 0.3, -0.5, 0.4, 0.6}));
  robot.step(300);
  vpColVector q;
  robot.getPosition(vpRobot::JOINT_STATE, q);
  const std::vector<vpHomogeneousMatrix> bt = robot.getBulletLinkPoses(), fk = panda().getLinkPoses(q);
  for (unsigned i = 0; i < 9; ++i)
    EXPECT_TRUE(vpsim_test::near(bt[i], fk[i], 1e-12)) << "frame " << i;
  std::printf("max |Bullet - FK| over 200 poses x 9 frames: %.3g\n", worst);
}

// The test that chose vpRobotPandaSimParams::solverIterations for the PGS solver (and the MLCP
// solver's PGS fallback). See README for the table.
TEST(RobotPandaSim, VelocityTrackingErrorVsSolverIterations)
{
  const int its[] = {5, 10, 20, 50, 100};
  double errDefault = 0.0, err5 = 0.0;
  std::printf("PGS iterations  max|qdot-qdot*| (rad/s)  rms (rad/s)  us/step\n");
  for (int it : its) {
    const TrackingResult r = trackingError(vpSimSolver::PGS, it, 3.0);
    std::printf("%14d  %22.3g  %11.3g  %7.1f\n", it, r.maxError, r.rmsError, r.usPerStep);
    if (it == vpRobotPandaSimParams().solverIterations)
      errDefault = r.maxError;
    if (it == 5)
      err5 = r.maxError;
    EXPECT_EQ(r.fallbacks, 0u);
  }
  ASSERT_GT(errDefault, 0.0) << "the default iteration count is not in the table";
  // Bound used by the case study: 1e-4 rad/s, i.e. < 1e-4 of the paper's joint speeds
  // (~0.1-1 rad/s), negligible against the 5 mm sensor noise.
  EXPECT_LT(errDefault, 1e-4);
  EXPECT_GT(err5, errDefault);  // iterations matter: the test can tell the settings apart
  const TrackingResult m = trackingError(vpSimSolver::MLCP_Dantzig, vpRobotPandaSimParams().solverIterations, 3.0);
  std::printf("MLCP (Dantzig)  %21.3g  %11.3g  %7.1f   fallbacks to PGS: %llu\n", m.maxError, m.rmsError, m.usPerStep,
              m.fallbacks);
  EXPECT_LT(m.maxError, errDefault) << "the direct solver should beat the default PGS";
}

// The test that chose the default solver, vpSimSolver::MLCP_Dantzig: its velocity tracking error
// under gravity, on the smooth trajectory above and under random velocity steps.
TEST(RobotPandaSim, VelocityTrackingErrorMLCP)
{
  ASSERT_EQ(vpRobotPandaSimParams().solver, vpSimSolver::MLCP_Dantzig);
  // Bound: measured 1.1e-16-2.2e-16 rad/s, i.e. one or two ulps of qdot ~ 1 rad/s (max over 3 s
  // of the sine trajectory and over the steps off the torque bound of the velocity-step runs, all 7
  // joints, seeds 1-3). 1e-12 allows for the conditioning of the 21-row LCP (7 motor rows, 14
  // limit rows; the joint-space inertia spans ~3 decades between joint 1 and joint 7) in other
  // configurations, and stays 2.5e5 times below the 50-iteration PGS's 2.5e-7 rad/s measured
  // above: a silent fallback to PGS fails it.
  const double kBound = 1e-12;
  const TrackingResult sine = trackingError(vpSimSolver::MLCP_Dantzig, vpRobotPandaSimParams().solverIterations, 3.0);
  std::printf("MLCP, sine trajectory: max |qdot - qdot*| = %.3g rad/s, rms %.3g, max |tau|/tau_max %.3f, %.1f us/step, "
              "fallbacks %llu\n", sine.maxError, sine.rmsError, sine.maxTorqueRatio, sine.usPerStep, sine.fallbacks);
  EXPECT_LT(sine.maxError, kBound);
  EXPECT_EQ(sine.fallbacks, 0u);
  EXPECT_LT(sine.maxTorqueRatio, 1.0);  // this trajectory never needs the torque bound
  for (unsigned seed = 1; seed <= 3; ++seed) {
    // small steps (jumps up to 1 % of qdot_max every 50 ms, i.e. <= 50 rad/s^2 for one step):
    // feasible within tau_max at every step (5 % already saturates joint 1 or 2 now and then)
    const StepTrackingResult small = stepTrackingError(vpSimSolver::MLCP_Dantzig, 0.005, 50, 1500, seed);
    // large steps (60 % of qdot_max every 100 ms): the first step after a jump saturates motors
    const StepTrackingResult large = stepTrackingError(vpSimSolver::MLCP_Dantzig, 0.6, 100, 1500, seed);
    std::printf("MLCP, velocity steps (seed %u): 0.5 %% of qdot_max: max error %.3g rad/s, %d/%d steps at a torque bound; "
                "60 %%: max error %.3g rad/s off the bound, %.3g at the bound (%d/%d steps), max |tau|/tau_max %.6f; "
                "fallbacks %llu, %llu\n",
                seed, small.maxError, small.saturatedSteps, small.steps, large.maxError, large.maxErrorSaturated,
                large.saturatedSteps, large.steps, large.maxTorqueRatio, small.fallbacks, large.fallbacks);
    EXPECT_EQ(small.saturatedSteps, 0) << "seed " << seed;
    EXPECT_LT(small.maxError, kBound) << "seed " << seed;
    EXPECT_LT(large.maxError, kBound) << "seed " << seed;
    EXPECT_GT(large.saturatedSteps, 0) << "seed " << seed << ": the large steps should hit the torque bound";
    EXPECT_GT(large.maxErrorSaturated, 1e-3) << "seed " << seed << ": a saturated step cannot be tracked exactly";
    EXPECT_LE(large.maxTorqueRatio, 1.0 + 1e-9) << "seed " << seed;  // the Dantzig solver honours the motor bounds
    EXPECT_EQ(small.fallbacks + large.fallbacks, 0u) << "seed " << seed;
  }
}

TEST(RobotPandaSim, JointPositionLimitIsEnforced)
{
  vpRobotPandaSim robot(panda());
  robot.setSamplingTime(0.0);  // these tests step by hand
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  vpColVector q = vpPandaModel::getQNeutral();
  q[3] = panda().data().qMax[3] - 0.05;  // joint 4 near its upper limit (-0.0698)
  robot.setPosition(q);
  vpColVector qd(7, 0.0);
  qd[3] = 1.0;
  qd[0] = 0.2;
  robot.setVelocity(vpRobot::JOINT_STATE, qd);
  double qmax4 = -10.0;
  bool reached = false;
  vpColVector qm;
  for (int k = 0; k < 500; ++k) {
    robot.step();
    robot.getPosition(vpRobot::JOINT_STATE, qm);
    qmax4 = std::max(qmax4, qm[3]);
    if (robot.jointLimitReached()) {
      EXPECT_EQ(*robot.jointLimitReached(), 3);
      reached = true;
    }
  }
  EXPECT_TRUE(reached);
  EXPECT_LE(qmax4, panda().data().qMax[3] + 1e-6);
  EXPECT_NEAR(qm[3], panda().data().qMax[3], 1e-4);  // it went all the way to the limit
  EXPECT_NEAR(qm[0], q[0] + 0.2 * 0.5, 1e-3);         // joint 1 kept moving
  // lower limit of joint 6 (-0.0175)
  q = vpPandaModel::getQNeutral();
  q[5] = panda().data().qMin[5] + 0.02;
  robot.setPosition(q);
  EXPECT_FALSE(robot.jointLimitReached());
  qd = 0.0;
  qd[5] = -2.0;
  robot.setVelocity(vpRobot::JOINT_STATE, qd);
  double qmin6 = 10.0;
  for (int k = 0; k < 200; ++k) {
    robot.step();
    robot.getPosition(vpRobot::JOINT_STATE, qm);
    qmin6 = std::min(qmin6, qm[5]);
  }
  EXPECT_GE(qmin6, panda().data().qMin[5] - 1e-6);
  ASSERT_TRUE(robot.jointLimitReached());
  EXPECT_EQ(*robot.jointLimitReached(), 5);
  std::printf("joint limits by command blocking (default solver): fallbacks to PGS %llu\n", robot.getSolverFallbackCount());
  EXPECT_EQ(robot.getSolverFallbackCount(), 0u);  // the direct solver handled every step
  // teleporting outside the limits is refused
  q[5] = panda().data().qMin[5] - 0.01;
  EXPECT_THROW(robot.setPosition(q), vpSimException);
}

TEST(RobotPandaSim, MotorTorquesStayWithinLimits)
{
  // Aggressive commands (steps to qdot_max) with the real limits: |tau| <= tau_max always.
  {
    vpRobotPandaSim robot(panda());
    robot.setSamplingTime(0.0);  // these tests step by hand
    robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
    vpColVector qd(7);
    double ratio = 0.0;
    for (int k = 0; k < 600; ++k) {
      if (k % 100 == 0)
        for (unsigned i = 0; i < 7; ++i)
          qd[i] = ((k / 100 + i) % 2 ? 1.0 : -1.0) * panda().data().qdotMax[i];
      robot.setVelocity(vpRobot::JOINT_STATE, qd);
      robot.step();
      const vpColVector tau = robot.getMotorTorques();
      for (unsigned i = 0; i < 7; ++i)
        ratio = std::max(ratio, std::fabs(tau[i]) / panda().data().tauMax[i]);
    }
    EXPECT_LE(ratio, 1.0 + 1e-9);
    EXPECT_GT(ratio, 0.5) << "the velocity steps should load the motors";  // the test exercises the limit
    EXPECT_EQ(robot.getSolverFallbackCount(), 0u);  // the bounds were the Dantzig solver's, not PGS's
    std::printf("max |tau_i| / tau_max_i under velocity steps: %.4f\n", ratio);
  }
  // A weak joint 2 (5 Nm instead of 87) cannot hold the arm against gravity: its torque
  // saturates at exactly 5 Nm and the arm sags.
  {
    vpPandaModelData d = panda().data();
    d.tauMax[1] = 5.0;
    const vpPandaModel weak(d);
    vpRobotPandaSim robot(weak);
    robot.setSamplingTime(0.0);  // these tests step by hand
    robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
    // arm stretched forward: joint 2 carries the whole arm's weight (~40 Nm)
    const vpColVector q0(std::vector<double>{0.0, 1.0, 0.0, -0.5, 0.0, 1.5, 0.0});
    robot.setPosition(q0);
    double maxTau = 0.0;
    for (int k = 0; k < 300; ++k) {
      robot.step();
      maxTau = std::max(maxTau, std::fabs(robot.getMotorTorques()[1]));
    }
    vpColVector q;
    robot.getPosition(vpRobot::JOINT_STATE, q);
    EXPECT_LE(maxTau, 5.0 * (1 + 1e-9));
    EXPECT_NEAR(maxTau, 5.0, 1e-6);
    EXPECT_EQ(robot.getSolverFallbackCount(), 0u);
    EXPECT_GT(std::fabs(q[1] - q0[1]), 0.05) << "joint 2 should sag under gravity";
  }
}

TEST(RobotPandaSim, CommandFramesAreConsistent)
{
  vpRobotPandaSim robot(panda());
  robot.setSamplingTime(0.0);  // these tests step by hand
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  robot.set_flMe(sampleFlMe());
  const double dt = robot.getParams().dt;
  const unsigned n = 20;
  // END_EFFECTOR_FRAME: twist in F_E held constant in F_E -> fMe(t + T) = fMe(t) exp(v T).
  {
    const vpColVector v = sixVec(0.05, -0.03, 0.02, 0.1, 0.05, -0.15);
    robot.setVelocity(vpRobot::END_EFFECTOR_FRAME, v);
    robot.step(50);  // settle
    const vpHomogeneousMatrix M0 = robot.get_fMe();
    robot.step(n);
    const vpColVector meas = measuredTwistE(M0, robot.get_fMe(), n * dt);
    for (unsigned i = 0; i < 6; ++i)
      EXPECT_NEAR(meas[i], v[i], 1e-4) << "component " << i;
    vpColVector vr;
    robot.getVelocity(vpRobot::END_EFFECTOR_FRAME, vr);
    for (unsigned i = 0; i < 6; ++i)
      EXPECT_NEAR(vr[i], v[i], 1e-4) << "component " << i;
    EXPECT_DOUBLE_EQ(robot.getCommandScale(), 1.0);
    EXPECT_FALSE(robot.isNearSingularity());
  }
  // REFERENCE_FRAME: twist of F_E in F_0, constant in F_0.
  {
    const vpColVector v = sixVec(-0.04, 0.03, -0.05, -0.1, 0.08, 0.12);
    robot.setVelocity(vpRobot::REFERENCE_FRAME, v);
    robot.step(50);
    const vpHomogeneousMatrix M0 = robot.get_fMe();
    robot.step(n);
    const vpHomogeneousMatrix M1 = robot.get_fMe();
    vpHomogeneousMatrix dR;
    dR.insert(M1.getRotationMatrix() * M0.getRotationMatrix().t());
    const vpColVector w = vpExponentialMap::inverse(dR) / (n * dt);
    for (unsigned i = 0; i < 3; ++i) {
      EXPECT_NEAR((M1[i][3] - M0[i][3]) / (n * dt), v[i], 2e-4) << "v" << i;
      EXPECT_NEAR(w[i + 3], v[i + 3], 1e-4) << "w" << i;
    }
    vpColVector vr;
    robot.getVelocity(vpRobot::REFERENCE_FRAME, vr);
    for (unsigned i = 0; i < 6; ++i)
      EXPECT_NEAR(vr[i], v[i], 1e-4) << "component " << i;
  }
  // JOINT_STATE
  {
    const vpColVector qd(std::vector<double>{0.1, -0.2, 0.15, 0.1, -0.3, 0.2, 0.25});
    robot.setVelocity(vpRobot::JOINT_STATE, qd);
    robot.step(50);
    vpColVector q0, q1;
    robot.getPosition(vpRobot::JOINT_STATE, q0);
    robot.step(n);
    robot.getPosition(vpRobot::JOINT_STATE, q1);
    for (unsigned i = 0; i < 7; ++i)
      EXPECT_NEAR((q1[i] - q0[i]) / (n * dt), qd[i], 1e-4) << "joint " << i;
  }
  // getPosition(END_EFFECTOR_FRAME) is the pose vector of fMe
  vpColVector p;
  robot.getPosition(vpRobot::END_EFFECTOR_FRAME, p);
  EXPECT_TRUE(vpsim_test::near(vpHomogeneousMatrix(vpPoseVector(p[0], p[1], p[2], p[3], p[4], p[5])), robot.get_fMe(), 1e-12));
}

TEST(RobotPandaSim, SaturationScalesTheWholeCommand)
{
  vpRobotPandaSim robot(panda());
  robot.setSamplingTime(0.0);  // these tests step by hand
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  robot.set_flMe(sampleFlMe());
  // Cartesian: |v| = 3 m/s -> scaled by 1.7 / 3, direction kept (rotation scaled too).
  const vpColVector v = sixVec(3.0, 0.0, 0.0, 0.0, 0.0, 1.0);
  robot.setVelocity(vpRobot::END_EFFECTOR_FRAME, v);
  EXPECT_NEAR(robot.getCommandScale(), 1.7 / 3.0, 1e-15);
  const vpColVector w = sixVec(0.0, 0.0, 0.0, 4.0, 3.0, 0.0);  // |omega| = 5 rad/s -> 0.5
  robot.setVelocity(vpRobot::REFERENCE_FRAME, w);
  EXPECT_NEAR(robot.getCommandScale(), 0.5, 1e-15);
  // Joint: joint 1 at 5 rad/s -> scale 2.175 / 5 applied to every joint.
  vpColVector qd(7, 0.0);
  qd[0] = 5.0;
  qd[4] = 1.0;
  robot.setVelocity(vpRobot::JOINT_STATE, qd);
  robot.step(100);
  const double s = 2.175 / 5.0;
  EXPECT_NEAR(robot.getCommandScale(), s, 1e-12);
  const vpColVector cmd = robot.getJointVelocityCommand();
  EXPECT_NEAR(cmd[0], 5.0 * s, 1e-12);
  EXPECT_NEAR(cmd[4], 1.0 * s, 1e-12);
  vpColVector qm;
  robot.getVelocity(vpRobot::JOINT_STATE, qm);
  EXPECT_NEAR(qm[0], 5.0 * s, 1e-4);
  EXPECT_NEAR(qm[4], 1.0 * s, 1e-4);
  // A fast Cartesian command whose joint solution exceeds qdot_max is scaled in joint space
  // too, keeping the twist's direction.
  robot.setPosition(vpPandaModel::getQNeutral());
  robot.setVelocity(vpRobot::END_EFFECTOR_FRAME, sixVec(1.7, 0.0, 0.0, 0.0, 0.0, 0.0));
  const vpMatrix eJe = robot.get_eJe();  // at the q the step uses
  robot.step();
  const vpColVector c2 = robot.getJointVelocityCommand();
  double r = 0.0;
  for (unsigned i = 0; i < 7; ++i)
    r = std::max(r, std::fabs(c2[i]) / panda().data().qdotMax[i]);
  EXPECT_NEAR(r, 1.0, 1e-12);
  const vpColVector tw = eJe * c2;  // twist realised by the command
  EXPECT_LT(robot.getCommandScale(), 1.0);
  EXPECT_NEAR(tw[0], 1.7 * robot.getCommandScale(), 1e-12);
  for (unsigned i = 1; i < 6; ++i)
    EXPECT_NEAR(tw[i], 0.0, 1e-12) << i;
}

TEST(RobotPandaSim, SingularityUsesDampedLeastSquares)
{
  vpRobotPandaSim robot(panda());
  robot.setSamplingTime(0.0);  // these tests step by hand
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  // Regular configuration: the pseudo-inverse solves J qdot = v exactly.
  robot.setVelocity(vpRobot::REFERENCE_FRAME, sixVec(0.05, 0.0, 0.0, 0.0, 0.0, 0.0));
  robot.step();
  ASSERT_TRUE(robot.getSmallestSingularValue());
  EXPECT_GT(*robot.getSmallestSingularValue(), robot.getParams().singularValueThreshold);
  EXPECT_FALSE(robot.isNearSingularity());
  // Stretched arm (q2 = q4 ~ 0, q6 ~ 0): close to the boundary singularity.
  vpColVector q(std::vector<double>{0.0, 0.0, 0.0, -0.0698, 0.0, 0.0, 0.0});
  robot.setPosition(q);
  robot.setVelocity(vpRobot::REFERENCE_FRAME, sixVec(0.0, 0.0, 0.1, 0.0, 0.0, 0.0));  // pull up, out of reach
  robot.step();
  ASSERT_TRUE(robot.getSmallestSingularValue());
  std::printf("sigma_min at the stretched pose: %.4g\n", *robot.getSmallestSingularValue());
  EXPECT_LT(*robot.getSmallestSingularValue(), robot.getParams().singularValueThreshold);
  EXPECT_TRUE(robot.isNearSingularity());
  const vpColVector c = robot.getJointVelocityCommand();
  for (unsigned i = 0; i < 7; ++i) {
    EXPECT_TRUE(std::isfinite(c[i]));
    EXPECT_LE(std::fabs(c[i]), panda().data().qdotMax[i] + 1e-12);
  }
}

TEST(RobotPandaSim, DeterministicAndBadInputRefused)
{
  auto run = [] {
    vpRobotPandaSim robot(panda());
    robot.setSamplingTime(0.0);  // these tests step by hand
    robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
    robot.set_flMe(sampleFlMe());
    robot.setVelocity(vpRobot::END_EFFECTOR_FRAME, sixVec(0.05, -0.03, 0.02, 0.1, 0.05, -0.15));
    robot.step(500);
    vpColVector q;
    robot.getPosition(vpRobot::JOINT_STATE, q);
    return q;
  };
  const vpColVector a = run(), b = run();
  for (unsigned i = 0; i < 7; ++i)
    EXPECT_EQ(a[i], b[i]);
  vpRobotPandaSim robot(panda());
  robot.setSamplingTime(0.0);  // these tests step by hand
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  EXPECT_NEAR(robot.getTime(), 0.0, 0.0);
  robot.step(7);
  EXPECT_NEAR(robot.getTime(), 0.007, 1e-15);
  EXPECT_THROW(robot.setVelocity(vpRobot::JOINT_STATE, vpColVector(6)), vpSimException);
  EXPECT_THROW(robot.setVelocity(vpRobot::MIXT_FRAME, vpColVector(6)), vpSimException);
  vpColVector bad(6, 0.0);
  bad[2] = std::nan("");
  EXPECT_THROW(robot.setVelocity(vpRobot::END_EFFECTOR_FRAME, bad), vpSimException);
  vpRobotPandaSimParams p;
  p.dt = 0.0;
  EXPECT_THROW(vpRobotPandaSim(panda(), p), vpSimException);
  EXPECT_THROW(robot.setTarget(vpHomogeneousMatrix(), -1.0, 1.0), vpSimException);
  EXPECT_THROW(robot.getTargetPlane(), vpSimException);
}

TEST(RobotPandaSim, TargetPlaneFollowsThePose)
{
  vpRobotPandaSim robot(panda());
  robot.setSamplingTime(0.0);  // these tests step by hand
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  // 60 deg from the horizontal (vpSimBoard's convention): n = (-sin 60, 0, cos 60).
  const vpHomogeneousMatrix fMt = vpSimBoard::tiltedPose(vpTranslationVector(0.8, 0.0, 0.4), vpMath::rad(60));
  robot.setTarget(fMt, 1.0, 1.0);
  const vpPlane P = robot.getTargetPlane();
  EXPECT_NEAR(P.getA(), -std::sin(vpMath::rad(60)), 1e-15);
  EXPECT_NEAR(P.getB(), 0.0, 1e-15);
  EXPECT_NEAR(P.getC(), std::cos(vpMath::rad(60)), 1e-15);
  EXPECT_NEAR(P.getA() * 0.8 + P.getC() * 0.4 + P.getD(), 0.0, 1e-15);  // the centre is on the plane
  EXPECT_GT(P.getD(), 0.0);  // the base origin is on the side the normal points to
  // plane in F_E: same plane, other frame
  robot.set_flMe(sampleFlMe());
  const vpPlane Pe = robot.getTargetPlaneInE();
  const vpHomogeneousMatrix fMe = robot.get_fMe();
  const vpColVector c = fMe.inverse() * vpColVector(std::vector<double>{0.8, 0.0, 0.4, 1.0});
  EXPECT_NEAR(Pe.getA() * c[0] + Pe.getB() * c[1] + Pe.getC() * c[2] + Pe.getD(), 0.0, 1e-14);
}

// The MLCP solver at the joint limits: a weak joint 2 (5 Nm, the arm needs ~40 Nm) sags under
// gravity onto its upper limit, which only the joint-limit constraint can hold (the command
// blocking of step 3 cannot: the motor has no torque left). The constraint's rows are then active
// in the LCP. With Bullet's own btMultiBodyJointLimitConstraint the MLCP solver made the joint
// chatter on the limit at +-0.087 rad/s with the motor alternating between -5 and +5 Nm, and fell
// back to PGS 34 times (see src/sim/vpSimJointConstraint.h); the joint must now
// come to rest on the limit like it does with PGS.
TEST(RobotPandaSim, LimitConstraintHoldsASaggingJoint)
{
  for (vpSimSolver solver : {vpSimSolver::MLCP_Dantzig, vpSimSolver::PGS}) {
    vpPandaModelData d = panda().data();
    d.tauMax[1] = 5.0;
    const vpPandaModel weak(d);
    vpRobotPandaSimParams p;
    p.solver = solver;
    vpRobotPandaSim robot(weak, p);
    robot.setSamplingTime(0.0);  // these tests step by hand
    robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
    const vpColVector q0(std::vector<double>{0.0, 1.5, 0.0, -0.5, 0.0, 1.5, 0.0});
    robot.setPosition(q0);
    double qMax2 = -10.0;
    vpColVector q, qd;
    for (int k = 0; k < 1500; ++k) {
      robot.step();
      robot.getPosition(vpRobot::JOINT_STATE, q);
      qMax2 = std::max(qMax2, q[1]);
    }
    robot.getVelocity(vpRobot::JOINT_STATE, qd);
    const double over = qMax2 - d.qMax[1];
    std::printf("%s: weak joint 2 sagging onto its limit %.4f rad: max overshoot %.3g rad, final q2 - qmax %.3g rad, "
                "final |qdot2| %.3g rad/s, fallbacks to PGS %llu\n",
                solver == vpSimSolver::PGS ? "PGS " : "MLCP", d.qMax[1], over, q[1] - d.qMax[1], std::fabs(qd[1]),
                robot.getSolverFallbackCount());
    EXPECT_GT(qMax2, d.qMax[1] - 1e-3) << "the joint should reach its limit";  // the test exercises the constraint
    // Bound: measured overshoot 1.37e-3 rad for both solvers: the joint hits the limit at 2.7 rad/s
    // and Bullet adds the limit rows only once the limit is passed (one step of 2.7e-3 rad at most),
    // then pushes back by Baumgarte feedback (erp 0.2 per step). 5e-3 rad (0.3 deg) keeps a margin.
    EXPECT_LT(over, 5e-3);
    EXPECT_LT(std::fabs(q[1] - d.qMax[1]), 1e-5) << "the joint should rest on its limit";
    EXPECT_LT(std::fabs(qd[1]), 1e-6) << "the joint should rest on its limit";
    for (unsigned i = 0; i < 7; ++i)
      EXPECT_LE(std::fabs(robot.getMotorTorques()[i]), d.tauMax[i] * (1 + 1e-9)) << "joint " << i + 1;
    // The Dantzig solver fails (and Bullet solves that step by PGS) when the motor row and the limit
    // row of the same joint, which have the same Jacobian up to the sign, are both unbounded in its
    // pivoting: measured once in the 1500 steps, as the joint settles. The chattering version
    // above fell back 34 times.
    EXPECT_LE(robot.getSolverFallbackCount(), 5u);
  }
}

// robotTargetContact: off by default, the arm passes through the board; on, the board stops it,
// with either solver. Measured: with contact rows the Dantzig solver fails at most steps in
// contact (1032 of the 1281 steps here) and Bullet solves those steps by PGS, so with contact on
// the MLCP setting is PGS plus a failed attempt (still 42 vs 52 us/step here, loop included).
TEST(RobotPandaSim, ArmBoardContactIsOptional)
{
  ASSERT_FALSE(vpRobotPandaSimParams().robotTargetContact);
  struct Setting {
    bool contact;
    vpSimSolver solver;
  };
  for (const Setting &st : {Setting{false, vpSimSolver::MLCP_Dantzig}, Setting{true, vpSimSolver::MLCP_Dantzig},
                            Setting{true, vpSimSolver::PGS}}) {
    const bool contact = st.contact;
    vpRobotPandaSimParams p;
    p.robotTargetContact = contact;
    p.solver = st.solver;
    vpRobotPandaSim robot(panda(), p);
    robot.setSamplingTime(0.0);  // these tests step by hand
    robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
    // Horizontal 0.3 m x 0.3 m board 5 cm below the flange (neutral pose: the flange points down),
    // facing up; only the hand end of the arm (links 6 and 7) is above it.
    const vpHomogeneousMatrix fMfl = robot.get_fMflange();
    const double zBoard = fMfl[2][3] - 0.05;
    robot.setTarget(vpHomogeneousMatrix(fMfl[0][3], fMfl[1][3], zBoard, 0, 0, 0), 0.3, 0.3);
    robot.setVelocity(vpRobot::REFERENCE_FRAME, sixVec(0.0, 0.0, -0.05, 0.0, 0.0, 0.0));  // down, 0.1 m in 2 s
    double penetration = -1.0;  // max over steps and arm capsules of (radius - height above the board)
    int touching = 0;           // steps with a capsule within 1 mm of the board
    vpSceneSnapshot snap;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < 2000; ++k) {
      robot.step();
      robot.fillSnapshot(snap);
      double pen = -1.0;
      for (const vpSnapshotCapsule &c : snap.capsules)
        if (c.link == 6 || c.link == 7)
          pen = std::max(pen, c.radius - (std::min(c.p0[2], c.p1[2]) - zBoard));
      penetration = std::max(penetration, pen);
      touching += pen > -1e-3 ? 1 : 0;
    }
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / 2000;
    std::printf("arm-board contact %s, %s: max penetration of the arm's capsules into the board %.4f m, flange height "
                "above the board %.4f m, %d steps touching, fallbacks to PGS %llu, %.1f us/step\n",
                contact ? "on " : "off", st.solver == vpSimSolver::PGS ? "PGS " : "MLCP", penetration,
                robot.get_fMflange()[2][3] - zBoard, touching, robot.getSolverFallbackCount(), us);
    if (contact) {
      // Bound: Bullet resolves penetration by Baumgarte feedback; measured ~1 mm. 5 mm is well
      // below the 50 mm the arm would go through without contact.
      EXPECT_LT(penetration, 5e-3);
      EXPECT_GT(penetration, -1e-3) << "the arm should be pressing on the board";
    } else {
      EXPECT_GT(penetration, 0.05) << "without contact the arm goes through the board";
    }
  }
}

// The Cartesian-to-joint conversion (class description, step 1) against the DLS formula computed
// independently with ViSP: sigma_min from vpMatrix::svd of get_fJe(), lambda^2 = (1 - (sigma_min /
// threshold)^2) maxDamping^2 below the threshold, qdot* = fJe^T (fJe fJe^T + lambda^2 I)^-1 v.
// The step decides the damping by a Cholesky test and computes sigma_min on demand; the result
// must be the formula's on both sides of the threshold. A threshold of 0.12 (instead of 0.05)
// puts part of the random poses on each side.
TEST(RobotPandaSim, CartesianConversionMatchesTheDlsFormula)
{
  vpRobotPandaSimParams p;
  p.singularValueThreshold = 0.12;
  p.maxDamping = 0.08;
  vpRobotPandaSim robot(panda(), p);
  robot.setSamplingTime(0.0);  // these tests step by hand
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int damped = 0, undamped = 0;
  double worstCmd = 0.0, worstSigma = 0.0;
  for (int k = 0; k < 300; ++k) {
    vpColVector q = randomQ(rng, 0.2);
    if (k % 3 == 0) {  // near the stretched-arm singularity: q2, q4, q6 close to 0 (q4 within its range)
      q[1] = 0.3 * u(rng);
      q[3] = -0.0698 - 0.2 - 0.3 * std::fabs(u(rng));
      q[5] = 0.3 * u(rng) + 0.3;
    }
    robot.setPosition(q);
    const vpColVector v = sixVec(0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng), 0.02 * u(rng), 0.02 * u(rng), 0.02 * u(rng));
    const vpMatrix J = robot.get_fJe();
    robot.setVelocity(vpRobot::REFERENCE_FRAME, v);
    robot.step();
    if (robot.jointLimitReached() || robot.getCommandScale() < 1.0)
      continue;  // blocking or saturation changed the command: not this test's subject
    vpMatrix U = J.t();  // 7x6: svd of J^T gives the 6 singular values of J
    vpColVector w;
    vpMatrix V;
    U.svd(w, V);
    const double smin = *std::min_element(w.data, w.data + w.size());
    const bool near = smin < p.singularValueThreshold;
    const double r = smin / p.singularValueThreshold;
    const double lambda2 = near ? (1.0 - r * r) * p.maxDamping * p.maxDamping : 0.0;
    vpMatrix A = J * J.t();
    for (unsigned i = 0; i < 6; ++i)
      A[i][i] += lambda2;
    const vpColVector ref = J.t() * (A.inverseByLU() * v);
    const vpColVector cmd = robot.getJointVelocityCommand();
    ASSERT_TRUE(robot.getSmallestSingularValue());
    EXPECT_EQ(robot.isNearSingularity(), near) << "pose " << k << ", sigma_min " << smin;
    worstSigma = std::max(worstSigma, std::fabs(*robot.getSmallestSingularValue() - smin));
    for (unsigned i = 0; i < 7; ++i)
      worstCmd = std::max(worstCmd, std::fabs(cmd[i] - ref[i]) / (1e-3 + std::fabs(ref[i])));
    (near ? damped : undamped)++;
  }
  std::printf("DLS conversion vs formula: %d damped, %d undamped poses; max relative command difference %.3g, "
              "max |sigma_min - svd| %.3g\n", damped, undamped, worstCmd, worstSigma);
  EXPECT_GT(damped, 20);
  EXPECT_GT(undamped, 20);
  EXPECT_LT(worstCmd, 1e-9);  // rounding (LDLT/LU of a matrix with condition number up to ~1e3)
  // sigma_min as sqrt(lambda_min(fJe fJe^T)) carries an absolute error ~ eps ||fJe||^2 / sigma_min
  // (measured 5e-13 against the SVD); 5e-12 is far below any threshold one would set.
  EXPECT_LT(worstSigma, 5e-12);
}
