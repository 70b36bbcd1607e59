/*!
  \file vpRobotPandaSim.h
  \brief Bullet-backed simulated Franka Panda with a planar target, modelled on FrankaSim's
  vpRobotFrankaSim (velocity control through ViSP types). Bullet stays inside src/sim.
*/
#pragma once

#include <array>
#include <memory>
#include <optional>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpPlane.h>
#include <visp3/core/vpTranslationVector.h>
#include <visp3/robot/vpRobot.h>

#include <visp_proximity/sim/vpPandaModel.h>
#include <visp_proximity/sim/vpSceneSnapshot.h>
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
  /*! Add a btMultiBodyJointLimitConstraint per joint as a backstop to the braking of the command
      (class description, step 3). Each adds two solver rows per joint at every step. */
  bool jointLimitConstraints{true};
  /*! Singularity handling of Cartesian commands: when the smallest singular value sigma_min of
      fJe (6x7, mixed units m and rad) is below this threshold, the pseudo-inverse is replaced by
      damped least squares with lambda^2 = (1 - (sigma_min / threshold)^2) maxDamping^2. > 0. */
  double singularValueThreshold{0.05};
  double maxDamping{0.05};  //!< lambda_max of the damped least squares, >= 0
  vpSimTargetShape targetShape{vpSimTargetShape::TriangleMesh};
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
  velocity tracking by joint motors, a planar target, and ray casting for the sensors.

  Frames: F_0 robot base, F_fl flange, F_E the proximity array's frame (fixed flMe, set_flMe()),
  F_T the target board (its plane is z = 0 of F_T, its normal +z of F_T must face the robot).

  Low-level control (one physics step, step()):
  1. the stored command is turned into joint velocities qdot*: JOINT_STATE directly; for
     END_EFFECTOR_FRAME / REFERENCE_FRAME the twist of F_E is mapped to F_0 and solved with the
     current fJe(q): qdot* = fJe^T (fJe fJe^T + lambda^2 I)^-1 v (lambda = 0, i.e. the
     pseudo-inverse, unless sigma_min(fJe) < singularValueThreshold, see vpRobotPandaSimParams);
     the twist is re-solved at every physics step, so it is held constant in its frame;
  2. qdot* is scaled as a whole so that |qdot*_i| <= qdot_max_i;
  3. joint-limit blocking: the command of joint i toward its limit is clamped to
     min(sqrt(2 qddot_max_i d_i), d_i / dt), d_i the distance to the limit: the largest speed from
     which the joint can still stop at the limit with its maximum deceleration, and 0 once there.
     jointLimitReached() then returns its index (so the runner sees the limit coming, while
     braking, before it is touched). The other joints keep their command, so the F_E twist is no longer the commanded
     one (the caller is expected to stop). A btMultiBodyJointLimitConstraint per joint backs this up;
  4. one btMultiBodyJointMotor per joint tracks qdot* with max impulse tau_max * dt, so the motor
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

  Cartesian commands are first saturated by scaling the whole twist so that |v| <= 1.7 m/s and
  |omega| <= 2.5 rad/s (the model's v_max, w_max); getCommandScale() reports the factor.

  Not thread-safe. All methods throw vpSimException on bad input (size, non-finite values, joints
  out of limits) naming the quantity.
*/
class vpRobotPandaSim : public vpSimSensorPlatform
{
public:
  /*! \throw vpSimException::badParameter on a bad parameter. The robot starts at
      vpPandaModel::getQNeutral() at rest, with flMe = identity and no target. */
  explicit vpRobotPandaSim(const vpPandaModel &model, const vpRobotPandaSimParams &params = vpRobotPandaSimParams());
  ~vpRobotPandaSim() override;
  vpRobotPandaSim(const vpRobotPandaSim &) = delete;
  vpRobotPandaSim &operator=(const vpRobotPandaSim &) = delete;

  const vpPandaModel &getModel() const;
  const vpRobotPandaSimParams &getParams() const;

  // ---- configuration ----
  /*! Teleports the arm to \p q (7, rad, within the limits) with zero velocity; the command is
      reset to zero joint velocity. \throw vpSimException when q is out of the limits. */
  void setPosition(const vpColVector &q);
  /*! Fixed pose of F_E (the array) in the flange frame. */
  void set_flMe(const vpHomogeneousMatrix &flMe);
  const vpHomogeneousMatrix &get_flMe() const;

  // ---- command ----
  /*! Velocity command, held until the next call:
      - vpRobot::JOINT_STATE: 7 joint velocities (rad/s);
      - vpRobot::END_EFFECTOR_FRAME: twist (v, omega) of F_E expressed in F_E (m/s, rad/s);
      - vpRobot::REFERENCE_FRAME: twist of F_E (velocity of its origin, angular velocity)
        expressed in F_0.
      Saturation scales the whole command (see the class description).
      \throw vpSimException::badDimension / badParameter (other frames are refused). */
  void setVelocity(const vpRobot::vpControlFrameType frame, const vpColVector &vel);
  /*! Factor (0, 1] applied to the last command by the saturation (Cartesian and joint). */
  double getCommandScale() const;
  /*! Joint velocity targets sent to the motors at the last step (after saturation and blocking). */
  vpColVector getJointVelocityCommand() const;

  // ---- simulation ----
  void step();                                       //!< one physics step of dt
  void step(unsigned int n);                          //!< n physics steps
  double getTime() const override;                    //!< simulated time (s), n_steps * dt
  unsigned long long getStepCount() const;

  // ---- state ----
  /*! JOINT_STATE: q (7, rad). END_EFFECTOR_FRAME or REFERENCE_FRAME: pose of F_E in F_0 as a
      vpPoseVector (t, theta u), 6. */
  void getPosition(const vpRobot::vpControlFrameType frame, vpColVector &position) const;
  vpHomogeneousMatrix get_fMe() const;       //!< pose of F_E in F_0 (from the model's FK at the current q)
  /*! Same, written into \p fMe: no allocation (for the 100 Hz loop; a vpHomogeneousMatrix
      allocates when constructed). */
  void get_fMe(vpHomogeneousMatrix &fMe) const override;
  vpHomogeneousMatrix get_fMflange() const;  //!< pose of the flange in F_0
  /*! JOINT_STATE: measured qdot (7); END_EFFECTOR_FRAME: eJe qdot (twist of F_E in F_E);
      REFERENCE_FRAME: fJe qdot (twist of F_E in F_0). */
  void getVelocity(const vpRobot::vpControlFrameType frame, vpColVector &velocity) const;
  vpMatrix get_fJe() const;                      //!< 6x7 Jacobian of F_E in F_0 at the current q
  vpMatrix get_eJe() const;                      //!< 6x7 Jacobian of F_E in F_E at the current q
  vpMatrix get_fJe(const vpColVector &q) const;  //!< same at \p q
  vpMatrix get_eJe(const vpColVector &q) const;  //!< same at \p q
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
      see (it should face the robot). Replaces any previous target.
      \throw vpSimException::badParameter when a size is not finite and > 0. */
  void setTarget(const vpHomogeneousMatrix &fMt, double width, double height);
  bool hasTarget() const override;
  vpHomogeneousMatrix getTargetPose() const;  //!< fMt. \throw vpSimException::badState without target
  /*! Target plane in F_0, ViSP/servo-library convention (A, B, C) = +z of F_T, D such that
      n . x + D = 0. \throw badState without target. */
  vpPlane getTargetPlane() const;
  /*! Target plane in F_E, same convention (the normal points toward the sensors when the robot
      is on the +z side of the board). \throw badState without target. */
  vpPlane getTargetPlaneInE() const;
  /*! The paper's target pose (section IV): a board facing the robot (normal -x of F_0) at \p center
      (F_0, m), tilted by \p tilt (rad) about the base's lateral axis y_0, leaning back for tilt > 0:
      n = (-cos tilt, 0, sin tilt). */
  static vpHomogeneousMatrix tiltedTargetPose(const vpTranslationVector &center, double tilt);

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
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};
