// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpRobotPandaSim.h
  \brief Bullet-backed simulated Franka Panda with a planar target: a vpRobot with the frames,
  states and calls of ViSP's vpRobotFranka (and FrankaSim's vpRobotFrankaSim), so that servo code
  written against vpRobot runs on it unchanged. Bullet stays inside src/sim.
*/
#pragma once

#include <array>
#include <memory>
#include <optional>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpPlane.h>
#include <visp3/core/vpPoseVector.h>
#include <visp3/robot/vpRobot.h>

#include <visp_proximity/sim/vpPandaModel.h>
#include <visp_proximity/sim/vpSceneSnapshot.h>
#include <visp_proximity/sim/vpSimBoard.h>
#include <visp_proximity/sim/vpSimSensorPlatform.h>

/*! Constraint solver of the physics step (the 7 joint motors, the 7 joint-limit constraints and,
    when enabled, the arm-board contacts).
    - MLCP_Dantzig (default): Bullet's direct solver, btMultiBodyMLCPConstraintSolver with
      btDantzigSolver. It solves the boxed LCP of all rows exactly (motor impulses within
      +-tau_max dt, limit impulses >= 0). Measured by test_sim_robot
      (VelocityTrackingErrorMLCP): velocity tracking error at rounding level (about 1e-15 rad/s),
      at 0.4-0.5 times the cost of 50 PGS iterations. When the Dantzig solver reports a failure,
      Bullet falls back to PGS with solverIterations for that step (getSolverFallbackCount()):
      measured once as a joint settles on its limit (test LimitConstraintHoldsASaggingJoint), and
      at most steps with arm-board contact rows (robotTargetContact, ArmBoardContactIsOptional),
      where the result is then PGS's.
    - PGS: projected Gauss-Seidel, btMultiBodyConstraintSolver, solverIterations sweeps
      (tracking error about 3e-5 rad/s at 50 iterations, 3-5e-3 at 10). */
enum class vpSimSolver { MLCP_Dantzig, PGS };

/*! Bullet shape of the target board (the triangle mesh is the one validated to 1e-9 m by
    test_sim_sensors; the box is kept only to measure why it was not chosen). */
enum class vpSimTargetShape { TriangleMesh, Box };

/*! Settings of the simulated robot. The defaults are those used by the case study. */
struct vpRobotPandaSimParams {
  double dt{1e-3};  //!< physics step (s), FrankaSim-like 1 kHz, in (0, 0.01]
  /*! Constraint solver (see vpSimSolver). The default MLCP_Dantzig was chosen from
      test_sim_robot's VelocityTrackingErrorMLCP and VelocityTrackingErrorVsSolverIterations. */
  vpSimSolver solver{vpSimSolver::MLCP_Dantzig};
  /*! Iterations of the PGS solver (solver = PGS), and of the PGS fallback of the MLCP solver
      (>= 1). 50 was chosen from test_sim_robot's VelocityTrackingErrorVsSolverIterations. */
  int solverIterations{50};
  /*! Bullet's m_leastSquaresResidualThreshold: the PGS solver stops before solverIterations once
      the squared residual is below it (0 = always run every iteration; unused by the MLCP
      solver unless it falls back). >= 0. */
  double solverResidualThreshold{0.0};
  double gravity{9.81};  //!< m/s^2 along -z of F_0, >= 0
  /*! Add the rows of a btMultiBodyJointLimitConstraint per joint as a backstop to the braking of
      the command (class description, step 3): a row only for a joint at or past a limit. */
  bool jointLimitConstraints{true};
  /*! Singularity handling of Cartesian commands: when the smallest singular value sigma_min of
      fJe (6x7, mixed units m and rad) is below this threshold, the pseudo-inverse is replaced by
      damped least squares with lambda^2 = (1 - (sigma_min / threshold)^2) maxDamping^2. > 0. */
  double singularValueThreshold{0.05};
  double maxDamping{0.05};  //!< lambda_max of the damped least squares, >= 0
  vpSimTargetShape targetShape{vpSimTargetShape::TriangleMesh};  //!< Bullet shape of the target board
  double targetThickness{0.01};  //!< m, box shape only (the board's back face is at z = -thickness)
  /*! When true the arm's capsules collide with the target board (contact dynamics: contact and
      friction rows in the constraint solver, GJK/EPA of the capsules against the board). Off by
      default: touching the board is not part of the case study (its runner detects a capsule
      touching the board geometrically and stops with a status), and the contact pairs cost
      about 40-60 % of a bare step whenever the links come near the board, touching or not
      (docs/benchmarks.md). Turn it on to simulate pushing against the board. The sensor rays
      never see the arm either way. */
  bool robotTargetContact{false};
};

/*!
  \class vpRobotPandaSim
  \brief Simulated Panda: dynamics in Bullet (btMultiBody, double precision), 1 kHz joint
  velocity tracking by joint motors, a planar target, and ray casting for the sensors. A vpRobot:
  the calls of ViSP's vpRobotFranka work on it with the constructor changed.

  \code
  const vpPandaModel panda = vpPandaModel::loadDefault();
  vpRobotPandaSim sim(panda);
  vpRobot &robot = sim;                               // servo code sees a ViSP robot
  // the default sampling time is 10 ms: each setVelocity() = 10 physics steps of 1 ms
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  vpMatrix eJe;
  robot.get_eJe(eJe);                                 // 6x7, twist of F_E in F_E
  vpColVector v(6, 0.0);
  v[2] = 0.02;
  robot.setVelocity(vpRobot::END_EFFECTOR_FRAME, v);  // simulated time: +0.01 s
  vpPoseVector fPe;
  sim.getPosition(vpRobot::END_EFFECTOR_FRAME, fPe);
  \endcode

  Frames (ViSP's names): F_0 (REFERENCE_FRAME) the robot base; F_fl the flange; F_E
  (END_EFFECTOR_FRAME) the end effector, fixed on the flange by flMe (set_flMe(); identity by
  default, so that F_E is the flange, as vpRobotFranka's end-effector frame); F_C (CAMERA_FRAME =
  TOOL_FRAME) a tool frame fixed on F_E by eMc (set_eMc(), identity by default), as vpRobotFranka.
  The case study mounts the proximity array as F_E (flMe); a program meant for vpRobotFranka too
  mounts it as the tool (set_eMc), commands TOOL_FRAME, and simulates its sensors on that frame
  (vpSimProximitySensorsParams::mount = vpSimMountFrame::Tool; vpPandaPaperScene::setUp with
  vpPandaPaperScene::Mount::Tool does both mounts). F_T is the target board (plane z = 0
  of F_T, +z_T facing the robot).

  Robot states (vpRobot::setRobotState), as vpRobotFranka: the robot starts in STATE_STOP.
  - STATE_VELOCITY_CONTROL: setVelocity() is accepted. Entering it from another state zeroes the command.
  - STATE_STOP, STATE_POSITION_CONTROL: the command is zero joint velocity (the motors bring the
    arm to rest within their torque limits); setVelocity() throws vpRobotException::wrongStateError
    ("use setRobotState(vpRobot::STATE_VELOCITY_CONTROL) first"), as vpRobotFranka does: a velocity
    sent to a robot that is not in velocity control is a programming error, not a no-op.
  - STATE_ACCELERATION_CONTROL, STATE_FORCE_TORQUE_CONTROL: not simulated, refused with
    vpRobotException::wrongStateError (the state is unchanged).
  setPosition(frame, q) (vpRobot's) puts the robot in STATE_POSITION_CONTROL, as vpRobotFranka.

  Simulated time. Nothing advances with the wall clock: the time is the number of physics steps
  done times dt (getTime()), and physics steps are done only by explicit calls:
  - step() / step(n): one / n physics steps with the held command (any state);
  - setVelocity(): with a sampling time T > 0 (setSamplingTime(T), T a multiple of dt), the
    command is stored and then held for one control period: T / dt physics steps are done before
    setVelocity() returns (as ViSP's own simulators, vpSimulatorCamera, move by one sampling time
    per setVelocity()). The default T is 10 ms (the multiple of dt nearest it, at least dt), so a
    loop written against vpRobot alone moves. With T = 0, setVelocity() only stores the command
    and the caller steps (the case study does, to update its sensors after every physics step);
    setVelocity() then throws vpSimException::badState after 1000 calls in a row with no physics
    step between them (a loop that would never move).
  A loop written for a real robot then runs here without a wait: each setVelocity() is one control
  period of simulated time. Sensors with a latency or a sampling period shorter than T need an
  update after every physics step: drive those with T = 0 and step().

  Low-level control (one physics step, step(); steps 1-3 are vpPandaCommandResolver's, Bullet-free):
  1. the stored command is turned into joint velocities qdot*: JOINT_STATE directly; for
     END_EFFECTOR_FRAME / TOOL_FRAME / REFERENCE_FRAME the twist (a TOOL_FRAME twist is first
     expressed as the twist of F_E in F_E, eVc v_c, once per command) is mapped to F_0 and solved
     with the current fJe(q): qdot* = fJe^T (fJe fJe^T + lambda^2 I)^-1 v (lambda = 0, i.e. the
     pseudo-inverse, unless sigma_min(fJe) < singularValueThreshold, see vpRobotPandaSimParams);
     the twist is re-solved at every physics step, so it is held constant in its frame;
  2. qdot* is scaled as a whole so that |qdot*_i| <= qdot_max_i;
  3. joint-limit blocking: the command of joint i toward its limit is clamped to
     min(sqrt(2 qddot_max_i d_i), d_i / dt), d_i the distance to the limit: the largest speed from
     which the joint can still stop at the limit with its maximum deceleration, and 0 once there.
     jointLimitReached() then returns its index (so the runner sees the limit coming, while
     braking, before it is touched). The other joints keep their command, so the F_E twist is no longer the commanded
     one (the caller is expected to stop). The rows of a btMultiBodyJointLimitConstraint per joint back this up;
  4. the rows of one btMultiBodyJointMotor per joint track qdot* with max impulse tau_max * dt (the
     motor and limit rows of the 7 joints are built by one internal constraint, with the same numbers
     in the same order, and without Bullet's side-B pass whose result is zero), so the motor
     torque never exceeds tau_max (gravity is held by the same motors, as the real robot's
     internal gravity compensation would);
  5. Bullet steps once: stepSimulation(dt, 0, dt). The motor, limit (and contact) rows are solved
     by Bullet's direct MLCP solver by default (exact: the joint velocities reach qdot* within
     rounding whenever no torque bound or limit is active), or by projected Gauss-Seidel
     (vpRobotPandaSimParams::solver).

  The step does not factor fJe twice: sigma_min(fJe) is only needed for the damping decision,
  which a Cholesky factorization of fJe fJe^T - threshold^2 I settles away from the singular
  region; the eigen-solve runs only near it, and getSmallestSingularValue() computes sigma_min
  on demand otherwise (same value, same rule).

  Arm-board contact is off by default (vpRobotPandaSimParams::robotTargetContact).

  Cartesian commands are first saturated by scaling the whole twist (in the frame it is given in)
  so that |v| <= min(1.7 m/s, getMaxTranslationVelocity()) and |omega| <= min(2.5 rad/s,
  getMaxRotationVelocity()) (the model's v_max, w_max; vpRobot's limits start at these values and
  setMaxTranslationVelocity() / setMaxRotationVelocity() can lower them); getCommandScale()
  reports the factor. Joint commands are scaled to qdot_max (step 2).

  Not thread-safe. Methods throw vpSimException on bad input (size, non-finite values, joints out
  of limits, unsupported frame) naming the quantity, and vpRobotException::wrongStateError on a
  call the robot state does not allow.
*/
class vpRobotPandaSim : public vpRobot, public vpSimSensorPlatform
{
public:
  /*! \throw vpSimException::badParameter on a bad parameter. The robot starts at
      vpPandaModel::getQNeutral() at rest, in STATE_STOP, with flMe = eMc = identity, no target,
      sampling time 10 ms (the multiple of dt nearest it, at least dt). */
  explicit vpRobotPandaSim(const vpPandaModel &model, const vpRobotPandaSimParams &params = vpRobotPandaSimParams());
  ~vpRobotPandaSim() override;
  vpRobotPandaSim(const vpRobotPandaSim &) = delete;
  vpRobotPandaSim &operator=(const vpRobotPandaSim &) = delete;

  const vpPandaModel &getModel() const;           //!< the arm's model
  const vpRobotPandaSimParams &getParams() const;  //!< the simulation parameters

  // ---- vpRobot ----
  /*! vpRobot::init(): 7 dof, STATE_STOP (zero joint velocity command). The pose, mount, tool,
      target and time are kept. */
  void init() override;
  /*! See the class description (states). \throw vpRobotException::wrongStateError for
      STATE_ACCELERATION_CONTROL and STATE_FORCE_TORQUE_CONTROL. */
  vpRobot::vpRobotStateType setRobotState(const vpRobot::vpRobotStateType newState) override;
  /*! Control period T (s) of setVelocity(): T >= 0, a multiple of the physics step dt (to 1e-9 of
      dt). Each setVelocity() then does T / dt physics steps (class description, simulated time);
      0 = setVelocity() does no step (the caller steps). Default 10 ms. \throw vpSimException::badParameter. */
  void setSamplingTime(const double &delta_t);
  double getSamplingTime() const;  //!< s

  // ---- configuration ----
  /*! Teleports the arm to \p q (7, rad, within the limits) with zero velocity; the command is
      reset to zero joint velocity, the robot state is unchanged (the call the case study uses to
      place the arm). \throw vpSimException when q is out of the limits. */
  void setPosition(const vpColVector &q);
  /*! vpRobot's setPosition: the simulated counterpart of vpRobotFranka's blocking move, done at
      once (no simulated time passes): the robot enters STATE_POSITION_CONTROL and is placed at
      rest at
      - JOINT_STATE: \p position = q (7, rad, within the limits);
      - END_EFFECTOR_FRAME / REFERENCE_FRAME: \p position = the pose of F_E in F_0 as a
        vpPoseVector (t, theta u), 6; TOOL_FRAME: the pose of F_C. The joints are found by
        vpPandaModel::inverseKinematics from the current q.
      \throw vpSimException::badParameter (other frames, q out of limits), badDimension, badState
      (a pose that the inverse kinematics does not reach within the joint limits). */
  void setPosition(const vpRobot::vpControlFrameType frame, const vpColVector &position) override;
  /*! Fixed pose of F_E in the flange frame (the end effector's mount). */
  void set_flMe(const vpHomogeneousMatrix &flMe);
  const vpHomogeneousMatrix &get_flMe() const;  //!< the pose of F_E in the flange frame
  /*! Fixed pose of the tool / camera frame F_C in F_E (vpRobotFranka::set_eMc). Applies to
      commands given after the call. \throw vpSimException::badParameter when not a rigid transform. */
  void set_eMc(const vpHomogeneousMatrix &eMc);
  vpHomogeneousMatrix get_eMc() const;  //!< the pose of F_C in F_E
  vpColVector getJointMin() const;  //!< rad, 7 (vpRobotFranka::getJointMin)
  vpColVector getJointMax() const;  //!< rad, 7

  // ---- command ----
  /*! Velocity command (vpRobot's), held until the next call; only in STATE_VELOCITY_CONTROL:
      - vpRobot::JOINT_STATE: 7 joint velocities (rad/s);
      - vpRobot::END_EFFECTOR_FRAME: twist (v, omega) of F_E expressed in F_E (m/s, rad/s);
      - vpRobot::CAMERA_FRAME / TOOL_FRAME: twist of F_C expressed in F_C;
      - vpRobot::REFERENCE_FRAME: twist of F_E (velocity of its origin, angular velocity)
        expressed in F_0.
      Saturation scales the whole command (see the class description). With a sampling time
      (setSamplingTime), the command is then held for that time (physics steps) before returning.
      \throw vpRobotException::wrongStateError outside STATE_VELOCITY_CONTROL;
      vpSimException::badDimension / badParameter (MIXT_FRAME is refused). */
  void setVelocity(const vpRobot::vpControlFrameType frame, const vpColVector &vel) override;
  /*! Factor (0, 1] applied to the last command by the saturation (Cartesian and joint). */
  double getCommandScale() const;
  /*! Joint velocity targets sent to the motors at the last step (after saturation and blocking). */
  vpColVector getJointVelocityCommand() const;

  // ---- simulation ----
  void step();                                       //!< one physics step of dt
  void step(unsigned int n);                          //!< n physics steps
  double getTime() const override;                    //!< simulated time (s), n_steps * dt
  unsigned long long getStepCount() const;            //!< physics steps done

  // ---- state ----
  using vpRobot::getPosition;  // vpColVector getPosition(frame)
  /*! JOINT_STATE: q (7, rad). END_EFFECTOR_FRAME or REFERENCE_FRAME: pose of F_E in F_0 as a
      vpPoseVector (t, theta u), 6; TOOL_FRAME / CAMERA_FRAME: pose of F_C in F_0. */
  void getPosition(const vpRobot::vpControlFrameType frame, vpColVector &position) const;
  void getPosition(const vpRobot::vpControlFrameType frame, vpColVector &position) override;  //!< same (vpRobot's)
  /*! END_EFFECTOR_FRAME / REFERENCE_FRAME: pose of F_E in F_0; TOOL_FRAME / CAMERA_FRAME: pose of
      F_C in F_0 (vpRobotFranka's). \throw vpSimException::badParameter for JOINT_STATE. */
  void getPosition(const vpRobot::vpControlFrameType frame, vpPoseVector &pose) const;
  /*! Displacement since the previous call (or since construction / the last setPosition):
      JOINT_STATE: q - q_prev (7, rad); END_EFFECTOR_FRAME: the pose of F_E now in F_E then, as
      (t, theta u) (6); TOOL_FRAME / CAMERA_FRAME: same for F_C. \throw vpSimException::badParameter
      for the other frames. */
  void getDisplacement(const vpRobot::vpControlFrameType frame, vpColVector &displacement) override;
  vpHomogeneousMatrix get_fMe() const;       //!< pose of F_E in F_0 (from the model's FK at the current q)
  /*! Same, written into \p fMe: no allocation (for the 100 Hz loop; a vpHomogeneousMatrix
      allocates when constructed). */
  void get_fMe(vpHomogeneousMatrix &fMe) const override;
  /*! Pose in F_0 of the frame a simulated array is mounted on (vpSimProximitySensorsParams::mount):
      F_E, the tool frame F_C (fMe eMc) or the flange, written into \p fMx (no allocation). */
  void getMountPose(vpSimMountFrame frame, vpHomogeneousMatrix &fMx) const override;
  vpHomogeneousMatrix get_fMe(const vpColVector &q) const;  //!< pose of F_E in F_0 at \p q (vpRobotFranka's)
  vpHomogeneousMatrix get_fMc(const vpColVector &q) const;  //!< pose of F_C in F_0 at \p q
  vpHomogeneousMatrix get_fMflange() const;  //!< pose of the flange in F_0
  /*! JOINT_STATE: measured qdot (7); END_EFFECTOR_FRAME: eJe qdot (twist of F_E in F_E);
      TOOL_FRAME / CAMERA_FRAME: twist of F_C in F_C; REFERENCE_FRAME: fJe qdot (twist of F_E in F_0). */
  void getVelocity(const vpRobot::vpControlFrameType frame, vpColVector &velocity) const;
  /*! vpRobot's: 6x7 Jacobian of F_E in F_E at the current q (twist of F_E in F_E = eJe qdot). */
  void get_eJe(vpMatrix &eJe_) override;
  /*! vpRobot's: 6x7 Jacobian of F_E in F_0 at the current q (velocity of the origin of F_E and
      angular velocity, in F_0). */
  void get_fJe(vpMatrix &fJe_) override;
  void get_eJe(const vpColVector &q, vpMatrix &eJe_) const;  //!< same at \p q (vpRobotFranka's)
  void get_fJe(const vpColVector &q, vpMatrix &fJe_) const;  //!< same at \p q (vpRobotFranka's)
  vpMatrix get_fJe() const;                      //!< 6x7 Jacobian of F_E in F_0 at the current q
  vpMatrix get_eJe() const;                      //!< 6x7 Jacobian of F_E in F_E at the current q
  /*! Joint torques applied by the motors during the last step (Nm): motor impulse / dt. The joint
      limit constraints' reaction (a mechanical stop) is not included. */
  vpColVector getMotorTorques() const;
  /*! Number of physics steps at which the MLCP solver failed and Bullet solved the step with
      PGS instead (solverIterations). Always 0 with vpSimSolver::PGS. */
  unsigned long long getSolverFallbackCount() const;
  /*! Index (0..6) of the first joint whose command was blocked by its position limit at the last
      step, or nullopt. */
  std::optional<int> jointLimitReached() const;
  /*! sigma_min of fJe at the last Cartesian-to-joint conversion (nullopt before any). Computed on
      demand (a 6x6 symmetric eigen-solve) when that step could decide the damping without it. */
  std::optional<double> getSmallestSingularValue() const;
  /*! True when the last Cartesian conversion used damping (sigma_min < threshold). */
  bool isNearSingularity() const;
  /*! Poses of the DH frames F_0..F_7 and the flange as Bullet has them (from the link colliders'
      COM frames); for validation against the model's FK. */
  std::vector<vpHomogeneousMatrix> getBulletLinkPoses() const;

  // ---- scene ----
  /*! Places a rectangular board of \p width (along x of F_T) by \p height (along y of F_T),
      centred at the origin of F_T, in the plane z = 0 of F_T; +z of F_T is the face the sensors
      see (it should face the robot; vpSimBoard::tiltedPose gives the paper's). Replaces any
      previous target. \throw vpSimException::badParameter when a size is not finite and > 0. */
  void setTarget(const vpHomogeneousMatrix &fMt, double width, double height);
  /*! Same with the board's geometry. \throw vpSimException::badParameter on an empty board. */
  void setTarget(const vpSimBoard &board);
  bool hasTarget() const override;
  vpHomogeneousMatrix getTargetPose() const;  //!< fMt. \throw vpSimException::badState without target
  /*! The target's geometry (for vpSimBoard::firstCapsuleTouching). \throw badState without target. */
  vpSimBoard getTarget() const;
  /*! Target plane in F_0, ViSP/servo-library convention (A, B, C) = +z of F_T, D such that
      n . x + D = 0. \throw badState without target. */
  vpPlane getTargetPlane() const;
  /*! Target plane in F_E, same convention (the normal points toward the sensors when the robot
      is on the +z side of the board). \throw badState without target. */
  vpPlane getTargetPlaneInE() const;

  /*! Closest hit of the ray fOrigin + s fDir, s in [0, length], against the scene objects that
      sensor rays can see (the target only; the arm is filtered out both ways). \p fDir unit (F_0).
      \return s (m) or nullopt. When \p seeRobot is true the arm's capsules are also hit
      (validation only). */
  std::optional<double> castRay(const vpColVector &fOrigin, const vpColVector &fDir, double length,
                                bool seeRobot = false) const;
  /*! Allocation-free variant of castRay with raw 3-arrays. */
  std::optional<double> castRay(const double *fOrigin, const double *fDir, double length, bool seeRobot = false) const;
  /*! The sensors' ray: castRay(fOrigin, fDir, length) against the target alone. */
  std::optional<double> castSensorRay(const double *fOrigin, const double *fDir, double length) const override
  {
    return castRay(fOrigin, fDir, length, false);
  }

  /*! Fills \p snap with time, fMe, the arm's capsules in F_0 (from the model data, plus a capsule
      for the array mount, link 8) and the target's corners. Rays are cleared (the sensors add them). */
  void fillSnapshot(vpSceneSnapshot &snap) const;

private:
  void stopCommand();
  void checkVelocityState() const;

  struct Impl;
  std::unique_ptr<Impl> m_impl;
};
