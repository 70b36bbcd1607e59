// SPDX-License-Identifier: GPL-2.0-or-later
// vpRobotPandaSim as a ViSP robot (issue 17, item 1): the usual vpRobot calls give the model's
// matrices and poses, the robot states and the sampling time behave as documented, the tool frame
// (set_eMc) and the conversion trap of get_eJe(vpMatrix &) is gone.
#include <cmath>
#include <type_traits>

#include <gtest/gtest.h>

#include <visp3/core/vpPoseVector.h>
#include <visp3/core/vpVelocityTwistMatrix.h>
#include <visp3/robot/vpRobotException.h>

#include <visp_proximity/sim/vpRobotPandaSim.h>
#include <visp_proximity/sim/vpSimException.h>

#include "vpSimTestUtil.h"

namespace
{
const vpPandaModel &panda()
{
  static const vpPandaModel m = vpPandaModel::load(std::string(VPPROX_DATA_DIR) + "/panda.yaml");
  return m;
}

vpColVector sixVec(double a, double b, double c, double d, double e, double f)
{
  return vpColVector(std::vector<double>{a, b, c, d, e, f});
}

vpColVector someQ() { return vpColVector(std::vector<double>{0.3, -0.5, 0.2, -2.0, 0.1, 1.8, 0.6}); }
const vpHomogeneousMatrix kFlMe(0.0, 0.0, 0.05, -M_PI / 2, 0.0, 0.0);  // the paper's mount
const vpHomogeneousMatrix kEMc(0.02, -0.01, 0.04, 0.2, -0.3, 0.4);     // a tool on F_E

// get_eJe(vpMatrix &) exists only for a non-const robot (vpRobot's signature); on a const robot
// the call must not compile (it used to bind to get_eJe(const vpColVector &q) through
// vpMatrix -> vpColVector and throw at run time).
template <typename T, typename = void> struct ConstGetEJeCompiles : std::false_type {};
template <typename T>
struct ConstGetEJeCompiles<T, std::void_t<decltype(std::declval<const T &>().get_eJe(std::declval<vpMatrix &>()))>>
  : std::true_type {};
static_assert(!ConstGetEJeCompiles<vpRobotPandaSim>::value, "get_eJe(vpMatrix&) must not bind to a joint-vector overload");
static_assert(std::is_base_of<vpRobot, vpRobotPandaSim>::value, "vpRobotPandaSim is a vpRobot");
}  // namespace

TEST(RobotPandaSimVpRobot, UsualViSPCallsGiveTheModelsMatrices)
{
  vpRobotPandaSim sim(panda());
  sim.set_flMe(kFlMe);
  sim.setPosition(someQ());
  vpRobot &robot = sim;
  vpMatrix eJe, fJe;
  robot.get_eJe(eJe);
  robot.get_fJe(fJe);
  EXPECT_TRUE(vpsim_test::near(eJe, panda().get_eJe(someQ(), kFlMe), 0.0));
  EXPECT_TRUE(vpsim_test::near(fJe, panda().get_fJe(someQ(), kFlMe), 0.0));
  vpMatrix eJe2;
  sim.get_eJe(eJe2);  // the same call on the concrete class
  EXPECT_TRUE(vpsim_test::near(eJe2, eJe, 0.0));
  sim.get_eJe(someQ(), eJe2);  // vpRobotFranka's form at a given q
  EXPECT_TRUE(vpsim_test::near(eJe2, eJe, 0.0));
  sim.get_fJe(someQ(), eJe2);
  EXPECT_TRUE(vpsim_test::near(eJe2, fJe, 0.0));

  const vpHomogeneousMatrix fMe = panda().get_fMflange(someQ()) * kFlMe;
  vpPoseVector fPe;
  sim.getPosition(vpRobot::END_EFFECTOR_FRAME, fPe);
  EXPECT_TRUE(vpsim_test::near(vpHomogeneousMatrix(fPe), fMe, 1e-15));
  EXPECT_TRUE(vpsim_test::near(sim.get_fMe(someQ()), fMe, 0.0));
  vpColVector q, p;
  robot.getPosition(vpRobot::JOINT_STATE, q);
  EXPECT_TRUE(vpsim_test::near(q, someQ(), 0.0));
  robot.getPosition(vpRobot::END_EFFECTOR_FRAME, p);
  EXPECT_TRUE(vpsim_test::near(p, vpColVector(fPe), 0.0));
  EXPECT_TRUE(vpsim_test::near(robot.getPosition(vpRobot::JOINT_STATE), someQ(), 0.0));  // vpRobot's by-value form

  sim.set_eMc(kEMc);
  vpPoseVector fPc;
  sim.getPosition(vpRobot::TOOL_FRAME, fPc);
  EXPECT_TRUE(vpsim_test::near(vpHomogeneousMatrix(fPc), fMe * kEMc, 1e-15));
  EXPECT_TRUE(vpsim_test::near(sim.get_fMc(someQ()), fMe * kEMc, 0.0));
  EXPECT_TRUE(vpsim_test::near(sim.get_eMc(), kEMc, 0.0));
  EXPECT_THROW(sim.getPosition(vpRobot::JOINT_STATE, fPc), vpSimException);
  EXPECT_TRUE(vpsim_test::near(sim.getJointMin(), panda().getQMin(), 0.0));
  EXPECT_TRUE(vpsim_test::near(sim.getJointMax(), panda().getQMax(), 0.0));
}

TEST(RobotPandaSimVpRobot, VelocityOnlyInVelocityControl)
{
  vpRobotPandaSim sim(panda());
  vpRobot &robot = sim;
  EXPECT_EQ(robot.getRobotState(), vpRobot::STATE_STOP);  // as vpRobotFranka after init()
  const vpColVector v = sixVec(0.02, 0.0, -0.01, 0.0, 0.05, 0.0);
  EXPECT_THROW(robot.setVelocity(vpRobot::END_EFFECTOR_FRAME, v), vpRobotException);
  try {
    robot.setVelocity(vpRobot::JOINT_STATE, vpColVector(7, 0.1));
    FAIL() << "no exception";
  } catch (const vpRobotException &ex) {
    EXPECT_EQ(ex.getCode(), vpRobotException::wrongStateError);
  }
  EXPECT_EQ(robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL), vpRobot::STATE_VELOCITY_CONTROL);
  robot.setVelocity(vpRobot::JOINT_STATE, vpColVector(7, 0.1));
  sim.step(50);
  vpColVector qd;
  sim.getVelocity(vpRobot::JOINT_STATE, qd);
  EXPECT_NEAR(qd[0], 0.1, 1e-9);
  // STATE_STOP: the command is zero joint velocity, the motors bring the arm to rest.
  robot.setRobotState(vpRobot::STATE_STOP);
  sim.step(200);
  sim.getVelocity(vpRobot::JOINT_STATE, qd);
  EXPECT_LT(qd.frobeniusNorm(), 1e-9);
  EXPECT_THROW(robot.setVelocity(vpRobot::JOINT_STATE, vpColVector(7, 0.1)), vpRobotException);
  // Not simulated: refused, the state unchanged.
  EXPECT_THROW(robot.setRobotState(vpRobot::STATE_FORCE_TORQUE_CONTROL), vpRobotException);
  EXPECT_EQ(robot.getRobotState(), vpRobot::STATE_STOP);
  // vpRobot's setPosition: placed at once, in position control.
  robot.setPosition(vpRobot::JOINT_STATE, someQ());
  EXPECT_EQ(robot.getRobotState(), vpRobot::STATE_POSITION_CONTROL);
  EXPECT_TRUE(vpsim_test::near(robot.getPosition(vpRobot::JOINT_STATE), someQ(), 0.0));
  EXPECT_THROW(robot.setVelocity(vpRobot::JOINT_STATE, vpColVector(7, 0.1)), vpRobotException);
  // init(): back to STATE_STOP.
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  robot.init();
  EXPECT_EQ(robot.getRobotState(), vpRobot::STATE_STOP);
}

TEST(RobotPandaSimVpRobot, SamplingTimeIsPhysicsStepsPerSetVelocity)
{
  vpRobotPandaSim a(panda()), b(panda());
  for (vpRobotPandaSim *r : {&a, &b}) {
    r->set_flMe(kFlMe);
    r->setPosition(someQ());
    r->setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  }
  EXPECT_EQ(a.getSamplingTime(), 0.01);  // the default: 10 ms, as ViSP's simulators move
  b.setSamplingTime(0.0);                 // b is stepped by hand
  a.setSamplingTime(0.0);
  const vpColVector v = sixVec(0.03, -0.02, 0.01, 0.1, -0.05, 0.08);
  a.setVelocity(vpRobot::END_EFFECTOR_FRAME, v);  // T = 0: stores the command only
  EXPECT_EQ(a.getStepCount(), 0u);
  a.setSamplingTime(0.01);
  EXPECT_EQ(a.getSamplingTime(), 0.01);
  for (int k = 0; k < 20; ++k) {
    a.setVelocity(vpRobot::END_EFFECTOR_FRAME, v);  // 10 physics steps of 1 ms each
    b.setVelocity(vpRobot::END_EFFECTOR_FRAME, v);
    b.step(10);
  }
  EXPECT_EQ(a.getStepCount(), 200u);
  EXPECT_NEAR(a.getTime(), 0.2, 1e-15);
  vpColVector qa, qb;
  a.getPosition(vpRobot::JOINT_STATE, qa);
  b.getPosition(vpRobot::JOINT_STATE, qb);
  EXPECT_TRUE(vpsim_test::near(qa, qb, 0.0));  // the same steps, the same bits
  EXPECT_THROW(a.setSamplingTime(0.0105), vpSimException);  // not a multiple of dt
  EXPECT_THROW(a.setSamplingTime(-0.01), vpSimException);
  EXPECT_THROW(a.setSamplingTime(std::nan("")), vpSimException);
}

TEST(RobotPandaSimVpRobot, TwistsAreExecutedInTheirFrames)
{
  vpRobotPandaSim sim(panda());
  sim.set_flMe(kFlMe);
  sim.set_eMc(kEMc);
  sim.setPosition(someQ());
  sim.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  sim.setSamplingTime(0.01);
  const vpColVector v = sixVec(0.03, -0.02, 0.01, 0.1, -0.05, 0.08);
  vpColVector measured;
  // The motors track each step's qdot* exactly, but qdot* is solved at the q of the step's start
  // and the measured twist is J(q) qdot at its end: a one-step lag, measured up to 1.3e-5 here
  // (about 1e-4 of the twist).
  const double tol = 5e-5;
  // END_EFFECTOR_FRAME: the twist of F_E in F_E.
  sim.setVelocity(vpRobot::END_EFFECTOR_FRAME, v);
  sim.getVelocity(vpRobot::END_EFFECTOR_FRAME, measured);
  EXPECT_TRUE(vpsim_test::near(measured, v, tol));
  // TOOL_FRAME: the twist of F_C in F_C, i.e. eVc v for F_E.
  sim.setVelocity(vpRobot::TOOL_FRAME, v);
  sim.getVelocity(vpRobot::TOOL_FRAME, measured);
  EXPECT_TRUE(vpsim_test::near(measured, v, tol));
  sim.getVelocity(vpRobot::END_EFFECTOR_FRAME, measured);
  EXPECT_TRUE(vpsim_test::near(measured, vpVelocityTwistMatrix(kEMc) * v, tol));
  // REFERENCE_FRAME: the twist of F_E in F_0.
  sim.setVelocity(vpRobot::REFERENCE_FRAME, v);
  sim.getVelocity(vpRobot::REFERENCE_FRAME, measured);
  EXPECT_TRUE(vpsim_test::near(measured, v, tol));
  EXPECT_THROW(sim.setVelocity(vpRobot::MIXT_FRAME, v), vpSimException);
  // vpRobot's translation limit lowers the saturation (whole twist scaled).
  sim.setMaxTranslationVelocity(0.01);
  sim.setVelocity(vpRobot::END_EFFECTOR_FRAME, v);
  EXPECT_NEAR(sim.getCommandScale(), 0.01 / std::sqrt(0.03 * 0.03 + 0.02 * 0.02 + 0.01 * 0.01), 1e-15);
}

TEST(RobotPandaSimVpRobot, DisplacementAndCartesianPositioning)
{
  vpRobotPandaSim sim(panda());
  sim.set_flMe(kFlMe);
  sim.setPosition(someQ());
  vpRobot &robot = sim;
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  sim.setSamplingTime(0.05);
  const vpHomogeneousMatrix fMe0 = sim.get_fMe();
  robot.setVelocity(vpRobot::JOINT_STATE, vpColVector(7, 0.05));
  vpColVector dq, de;
  robot.getDisplacement(vpRobot::JOINT_STATE, dq);
  EXPECT_TRUE(vpsim_test::near(dq, robot.getPosition(vpRobot::JOINT_STATE) - someQ(), 0.0));
  robot.setVelocity(vpRobot::JOINT_STATE, vpColVector(7, -0.05));
  const vpHomogeneousMatrix fMe1 = sim.get_fMe();
  robot.getDisplacement(vpRobot::END_EFFECTOR_FRAME, de);  // since the previous call
  const vpHomogeneousMatrix fMe_prev = sim.get_fMe(someQ() + dq);
  EXPECT_TRUE(vpsim_test::near(vpHomogeneousMatrix(vpPoseVector(de[0], de[1], de[2], de[3], de[4], de[5])), fMe_prev.inverse() * fMe1, 1e-12));
  EXPECT_THROW(robot.getDisplacement(vpRobot::REFERENCE_FRAME, de), vpSimException);

  // A Cartesian setPosition: inverse kinematics from the current joints, the pose reached.
  const vpHomogeneousMatrix target = fMe0 * vpHomogeneousMatrix(0.02, 0.01, -0.03, 0.1, 0.0, -0.1);
  robot.setPosition(vpRobot::END_EFFECTOR_FRAME, vpColVector(vpPoseVector(target)));
  EXPECT_TRUE(vpsim_test::near(sim.get_fMe(), target, 1e-9));
  EXPECT_EQ(robot.getRobotState(), vpRobot::STATE_POSITION_CONTROL);
  const vpHomogeneousMatrix far(5.0, 0.0, 0.0, 0.0, 0.0, 0.0);  // out of reach
  EXPECT_THROW(robot.setPosition(vpRobot::END_EFFECTOR_FRAME, vpColVector(vpPoseVector(far))), vpSimException);
}

// The default sampling time is the multiple of dt nearest 10 ms, at least dt.
TEST(RobotPandaSimVpRobot, DefaultSamplingTimeIsTenMillisecondsInPhysicsSteps)
{
  vpRobotPandaSimParams p;
  p.dt = 0.003;
  EXPECT_NEAR(vpRobotPandaSim(panda(), p).getSamplingTime(), 0.009, 1e-15);
  p.dt = 0.01;
  EXPECT_NEAR(vpRobotPandaSim(panda(), p).getSamplingTime(), 0.01, 1e-15);
  vpRobotPandaSim sim(panda());
  sim.setPosition(someQ());
  sim.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  vpRobot &robot = sim;  // a loop written against vpRobot alone moves
  robot.setVelocity(vpRobot::END_EFFECTOR_FRAME, sixVec(0.0, 0.0, 0.01, 0.0, 0.0, 0.0));
  EXPECT_EQ(sim.getStepCount(), 10u);
}

// With a sampling time of 0, a loop that only sends velocities never moves: refused after 1000
// calls with no physics step between them, with a message saying what to do; a step resets it.
TEST(RobotPandaSimVpRobot, FrozenLoopWithZeroSamplingTimeIsRefused)
{
  vpRobotPandaSim sim(panda());
  sim.setSamplingTime(0.0);
  sim.setPosition(someQ());
  sim.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  const vpColVector v = sixVec(0.0, 0.0, 0.01, 0.0, 0.0, 0.0);
  for (int k = 0; k < 3000; ++k) {  // stepped after each command: never refused
    sim.setVelocity(vpRobot::END_EFFECTOR_FRAME, v);
    sim.step();
  }
  int accepted = 0;
  try {
    for (int k = 0; k < 2000; ++k) {
      sim.setVelocity(vpRobot::END_EFFECTOR_FRAME, v);
      ++accepted;
    }
    FAIL() << "2000 setVelocity() with no step were accepted";
  } catch (const vpSimException &ex) {
    EXPECT_EQ(ex.getCode(), vpSimException::badState);
    EXPECT_NE(std::string(ex.getMessage()).find("setSamplingTime"), std::string::npos) << ex.getMessage();
  }
  EXPECT_EQ(accepted, 1000);  // the first call after the last step, then 999 frozen ones: the 1000th frozen one throws
}
