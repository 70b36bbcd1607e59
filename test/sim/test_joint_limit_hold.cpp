// SPDX-License-Identifier: GPL-2.0-or-later
// Joint-limit avoidance that holds a limit, on the simulated Panda: the paper's case I (minimal
// array, new law, lambda = 0.8, noise-free readings, the true normal) commanded in joint space
// with a soft upper limit of 2.5 rad on joint 6 (the unconstrained run takes it to about 2.7 rad).
// ViSP's secondary task (vpServo::secondaryTaskJointLimitAvoidance's formulation) slows the joint
// but lets it pass the limit; saturation in the null space (computeJointLimitSaturation) keeps it
// there, and the task still converges.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpServoProximity.h>
#include <visp_proximity/sim/vpPandaPaperScene.h>
#include <visp_proximity/sim/vpRobotPandaSim.h>
#include <visp_proximity/sim/vpSimProximitySensors.h>

namespace
{
enum class Avoid { None, ViSP, ViSPThenSaturation };

struct Outcome {
  double maxQ6{-HUGE_VAL};
  double finalError{HUGE_VAL};  // |e| at the end (noise-free readings), m
  double t{0.0};                // s, simulated time reached (10 s unless the sensors lost the board)
  unsigned scaledSteps{0};      // steps where the task's speed was scaled
};

constexpr double kSoftMax6 = 2.5;

Outcome run(Avoid avoid)
{
  const vpPandaModel panda = vpPandaModel::load(std::string(VPPROX_DATA_DIR) + "/panda.yaml");
  vpRobotPandaSim sim(panda);  // the default sampling time: each setVelocity() = 10 ms
  const vpPandaPaperScene scene;
  scene.setUp(sim);
  sim.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  vpSimProximitySensorsParams sp;
  sp.noiseAmplitude = 0.0;
  sp.searchLength = 2.0;
  const vpProximityArray array = vpProximityArray::paperMinimal();
  const vpSimProximitySensors sensors(array, sp);
  vpServoProximity task(array);
  task.setLambda(0.8);
  task.setControlLaw(vpServoProximity::NEW_GENERALIZED_INVERSE);
  task.setDesiredDistance(0.2);
  vpColVector qMin = panda.getQMin(), qMax = panda.getQMax();
  qMax[5] = kSoftMax6;
  const vpColVector qdMax = panda.getQdotMax();
  const double T = sim.getSamplingTime();
  Outcome o;
  vpColVector q, qdot(7), qdot2(7), cmd(7);
  for (int k = 0; k < 1000; ++k) {
    const vpSimProximityScan scan = sensors.sampleNow(sim);
    if (!scan.allHit()) break;
    const vpPlane plane = sim.getTargetPlaneInE();
    const vpColVector n = vpColVector(std::vector<double>{plane.getA(), plane.getB(), plane.getC()});
    task.set_eJe(sim.get_eJe());
    task.computeJointControlLaw(*scan.measuredVector(), n, qdot);
    sim.getPosition(vpRobot::JOINT_STATE, q);
    cmd = qdot;
    if (avoid != Avoid::None) {
      task.computeJointLimitAvoidance(q, qdot, qMin, qMax, qdot2);
      cmd += qdot2;
    }
    if (avoid == Avoid::ViSPThenSaturation) {
      const vpColVector want = cmd;
      if (!task.computeJointLimitSaturation(q, want, qMin, qMax, qdMax, T, cmd).taskPreserved()) ++o.scaledSteps;
    }
    sim.setVelocity(vpRobot::JOINT_STATE, cmd);
    sim.getPosition(vpRobot::JOINT_STATE, q);
    o.maxQ6 = std::max(o.maxQ6, q[5]);
    o.finalError = task.getError().frobeniusNorm();
    o.t = sim.getTime();
  }
  return o;
}
}  // namespace

TEST(JointLimitHold, SaturationInTheNullSpaceHoldsASoftLimitThatViSPsFormulationPasses)
{
  const Outcome none = run(Avoid::None), visp = run(Avoid::ViSP), sns = run(Avoid::ViSPThenSaturation);
  std::printf("joint 6, soft limit %.2f rad: max q6 without avoidance %.4f, ViSP's formulation %.4f, with saturation "
              "%.6f (task speed scaled at %u steps); final |e| %.2e, %.2e, %.2e m at t = %.2f, %.2f, %.2f s\n",
              kSoftMax6, none.maxQ6, visp.maxQ6, sns.maxQ6, sns.scaledSteps, none.finalError, visp.finalError,
              sns.finalError, none.t, visp.t, sns.t);
  ASSERT_GT(none.maxQ6, kSoftMax6 + 0.1);  // the scenario: the task alone takes joint 6 past 2.5 rad
  EXPECT_GT(visp.maxQ6, kSoftMax6);        // the gain-based secondary task slows it, does not hold it
  EXPECT_LE(sns.maxQ6, kSoftMax6 + 1e-6);  // held (motor tracking within rounding)
  EXPECT_NEAR(sns.t, 10.0, 1e-9);           // the whole run, the board seen throughout
  EXPECT_LT(sns.finalError, 5e-3);         // and the task converges on the other joints
}
