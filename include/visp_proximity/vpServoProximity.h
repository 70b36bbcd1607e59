// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpServoProximity.h
  \brief Task class modelled on vpServo for plane-to-plane positioning by proximity-based control
  (Thomas & Chaumette, RA-L 2023, eq. (12), (19)-(21)), in Cartesian or in joint space, with a
  secondary task in the null space of the proximity task.
*/
#pragma once

#include <iosfwd>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpVelocityTwistMatrix.h>
#include <visp3/vs/vpAdaptiveGain.h>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpProximityTypes.h>

/*!
  \class vpServoProximity
  \brief The task of the classical law v = -lambda L^+ e (eq. (12)) or of the new law
  v = -lambda L^- e (eq. (19)-(20)), and their joint-space counterparts.

  The two laws, for the twist \f$\mathbf{v} = (\boldsymbol{\upsilon}, \boldsymbol{\omega})\f$ of
  F_E expressed in F_E:
  \f[ \mathbf{v} = -\lambda\, \widehat{\mathbf{L}}_e^{+}\, \mathbf{e} \quad \text{(classical, eq. (12))},
      \qquad \mathbf{v} = -\lambda\, \widehat{\mathbf{L}}_e^{-}\, \mathbf{e} \quad \text{(new, eq. (19)-(20))}, \f]
  with \f$\mathbf{e} = \mathbf{C}(\boldsymbol{\delta} - \boldsymbol{\delta}^*)\f$ and the interaction
  matrix \f$\widehat{\mathbf{L}}_e\f$ of the estimated model. The pseudo-inverse is computed in
  closed form, \f$\mathbf{L}^{+} = \mathbf{P}\,\mathbf{L}^{-}\f$ (eq. (19)-(21)), not by SVD.
  computeControlLaw() does not allocate on the heap once \p v has size 6.

  \code
  vpServoProximity task(estimatedArray);
  task.setLambda(0.8);
  task.setControlLaw(vpServoProximity::NEW_GENERALIZED_INVERSE);
  task.setDesiredReadings(trueArray.desiredReadings(0.2), nStar);   // delta*, n*_T (F_E)
  vpColVector v(6);
  task.computeControlLaw(delta_measured, nhat_T, v);   // v = (v, omega) of F_E in F_E
  \endcode

  <b>Joint space</b> (as vpServo::EYEINHAND_L_cVe_eJe). With the robot Jacobian eJe (6xn: the
  twist of the robot's end-effector frame F_e, expressed in F_e, is eJe q_dot) and the mount EVe
  of the array on it (twist of F_E in F_E = EVe times the twist of F_e in F_e; identity by
  default, i.e. eJe already of F_E), let W = EVe eJe (6xn) and the task Jacobian J = L_e W (3xn),
  so that de/dt = J q_dot (eq. (1), (7)/(10)).
  - classical: q_dot = -lambda J^+ e, J^+ = J^T (J J^T)^-1 the minimum-norm inverse (vpServo's law
    with the pseudo-inverse of the whole task Jacobian);
  - new: q_dot = -lambda W^+ L^- e with W^+ = W^T (W W^T)^-1 (needs rank W = 6, a 6-DOF or redundant
    arm). J^- = W^+ L^- is a generalized inverse of J: W W^+ = I_6 and L L^- L = L (eq. (24)) give
    J J^- J = L (W W^+) L^- L W = J; the twist sent is W q_dot = -lambda L^- e exactly, so the
    joint-space new law has the closed loop of the Cartesian one, M_n = L L^-^ (eq. (29)), and the
    stability analysis of section III applies unchanged. (The classical joint-space law is
    vpServo's: its twist W J^+ e = (W W^T) L^T (L (W W^T) L^T)^-1 e is the inverse of L weighted by
    the metric (W W^T)^-1, equal to L^+ e only when W W^T = I_6; its closed loop is L_true W J^+,
    see vpProximityStability::evaluate with getCartesianInverse().)
  - secondary task: q_dot += P z with P = I_n - J^+ J, the orthogonal projector on the null space
    of J (n - 3 dimensional for rank J = 3). Since J P = 0 for both laws, de/dt = J q_dot is the
    same with and without it: the proximity task is not disturbed to first order. The null space
    is that of the full task J = L_e W (not of W or L_e alone): it is what leaves e unchanged.
  computeJointControlLaw() and the secondary tasks do not allocate once their outputs have size n.

  \code
  vpMatrix eJe;
  robot.get_eJe(eJe);                                    // each step, through vpRobot &: 6xn
  task.set_eJe(eJe);
  vpColVector qdot(n), q2(n);
  task.computeJointControlLaw(delta, nhat_T, qdot);      // primary task
  task.computeJointLimitAvoidance(q, qdot, qmin, qmax, q2);   // P-projected, ViSP's formulation
  qdot += q2;
  robot.setVelocity(vpRobot::JOINT_STATE, qdot);
  \endcode
*/
class vpServoProximity
{
public:
  /*! The control law (Section III). */
  enum vpControlLaw {
    CLASSICAL_PSEUDO_INVERSE,  //!< v = -lambda L^+ e, eq. (12), L^+ = P L^- (19)
    NEW_GENERALIZED_INVERSE    //!< v = -lambda L^- e, eq. (20)
  };
  /*! Where L_e is evaluated, as vpServo's vpServoIteractionMatrixType. */
  enum vpInteractionAt {
    CURRENT,  //!< L_e at the current readings and normal estimate (the paper's choice)
    DESIRED   //!< L_e at delta* and n*_T, the desired readings and normal (as vpServo::DESIRED)
  };

  static constexpr unsigned int kMaxJoints = vpProximity::kMaxJoints;  //!< largest n of set_eJe()

  /*! A task on \p array (the model the law uses: the estimated extrinsics and C), classical law,
      L_e at the current readings, gain 0.5; give delta* by setDesiredReadings() or setDesiredDistance(). */
  explicit vpServoProximity(const vpProximityArray &array);

  void setLambda(double lambda);                //!< constant gain (1/s, default 0.5); \throw badParameter if <= 0 or not finite
  void setLambda(const vpAdaptiveGain &gain);   //!< adaptive gain of ||e||_inf, as vpServo
  void setControlLaw(vpControlLaw law) { m_law = law; }                 //!< the law (default CLASSICAL_PSEUDO_INVERSE)
  void setInteractionMatrixType(vpInteractionAt at) { m_at = at; }     //!< where L_e is taken (default CURRENT)
  /*! delta* (N readings, m) and n*_T, the unit normal of the plane at the desired pose (F_E,
      toward the sensors): DESIRED evaluates L_e at (delta*, n*_T), as vpServo::DESIRED evaluates
      L(s*) of the desired feature. \throw badDimension, badParameter (non-finite), invalidNormal. */
  void setDesiredReadings(const vpColVector &delta_star, const vpColVector &eN_T_star);
  /*! delta* only, without a desired normal: DESIRED then evaluates L_e at delta* with the normal
      passed to each computeControlLaw() call (the current estimate; the case-study runner's
      `control.interaction: desired` reading). \throw badDimension, badParameter (non-finite). */
  void setDesiredReadings(const vpColVector &delta_star);
  /*! delta* = array.desiredReadings(distance) of the task's array and n*_T = (0, 1, 0), the
      paper's desired pose (the plane y = -distance in F_E). */
  void setDesiredDistance(double distance);

  /*! One control step from the readings \p delta (N, m) and the estimated unit normal \p eN_T
      (F_E, toward the sensors). Writes the 6-vector velocity of F_E in F_E into \p v (resized
      to 6 if needed). With DESIRED, L_e is evaluated at delta* and n*_T (at eN_T when no n*_T
      was given); the task error always uses \p delta.
      \throw vpProximityException: badDimension, invalidNormal, sensorNotFacing, degenerateGeometry
      (l close to 0, eq. (21)), noIntersection for non-finite readings, badParameter when no
      desired readings were set. Never returns NaN or inf; on error \p v is left unchanged. */
  void computeControlLaw(const vpColVector &delta, const vpColVector &eN_T, vpColVector &v);
  /*! The same step, returning the velocity (allocates it). */
  vpColVector computeControlLaw(const vpColVector &delta, const vpColVector &eN_T);

  /*! Robot Jacobian eJe (6xn, 1 <= n <= kMaxJoints, finite): twist of F_e in F_e = eJe q_dot, as
      vpRobot::get_eJe. \throw badDimension, badParameter. */
  void set_eJe(const vpMatrix &eJe);
  /*! Mount of the array: twist of F_E in F_E = EVe (twist of F_e in F_e). Identity by default. */
  void set_EVe(const vpVelocityTwistMatrix &EVe);
  /*! Same from the pose EMe of F_e in F_E. */
  void set_EVe(const vpHomogeneousMatrix &EMe);
  /*! One joint-space control step (see the class description): q_dot = -lambda J^+ e (classical) or
      -lambda W^+ L^- e (new), written into \p qdot (resized to n if needed), and the projector P.
      \throw as computeControlLaw(), and badParameter when set_eJe() was not called,
      degenerateGeometry when J (or, for the new law, W) has a singular value below 1e-6 times its
      largest (the threshold of vpServo's pseudo-inverse): rank J < 3 or rank W < 6. */
  void computeJointControlLaw(const vpColVector &delta, const vpColVector &eN_T, vpColVector &qdot);
  /*! The same joint step, returning q_dot (allocates it). */
  vpColVector computeJointControlLaw(const vpColVector &delta, const vpColVector &eN_T);

  /*! Secondary task P de2dt (vpServo::secondaryTask(de2dt) with the projector I - J^+ J), \p de2dt
      of size n. Call after computeJointControlLaw(). \throw badDimension, badParameter. */
  vpColVector secondaryTask(const vpColVector &de2dt) const;
  /*! Secondary task -lambda P e2 + P de2dt (vpServo::secondaryTask(e2, de2dt), the gain of the
      primary task). */
  vpColVector secondaryTask(const vpColVector &e2, const vpColVector &de2dt) const;
  /*! secondaryTask(de2dt) written into \p qdot2 (no heap allocation once it has size n). */
  void computeSecondaryTask(const vpColVector &de2dt, vpColVector &qdot2) const;
  /*! secondaryTask(e2, de2dt) written into \p qdot2 (no heap allocation once it has size n). */
  void computeSecondaryTask(const vpColVector &e2, const vpColVector &de2dt, vpColVector &qdot2) const;
  /*! Joint-limit avoidance in the formulation of vpServo::secondaryTaskJointLimitAvoidance
      (Marey & Chaumette, "New strategies for avoiding robot joint limits", IROS 2010), projected by
      P = I - J^+ J. For each joint i with range R_i = qmax_i - qmin_i: the activation thresholds
      q_l0 = qmin + rho R, qmax - rho R and the outer ones q_l1 = q_l0 -/+ rho rho1 R; beyond q_l0,
      g_i = -1 (low side) or +1 (high side), b_i = |dq_i| / |(P g_i e_i)_i| and, when b_i < 1, the
      term -k_i (1 + lambda_tune) b_i P g_i e_i with k_i = 1 beyond q_l1 and the sigmoid
      1 / (1 + exp(-12 (q_i - q_l0) / (q_l1 - q_l0) + 6)) between q_l0 and q_l1. Its i-th entry is
      -k_i (1 + lambda_tune) |dq_i| g_i: it cancels the approach of the limit at rate |dq_i| and
      pushes back by lambda_tune |dq_i|. \p dq is the joint velocity of the primary task (or the
      measured one), as in vpServo. (ViSP blends P with its large projection operator for task
      errors above 0.1 task units; proximity errors are a few cm, where the blend is I - W^+W, and
      the task always leaves n - 3 DOF free: P alone is used.)
      \throw badDimension, badParameter (rho not in ]0, 0.5], rho1 not in ]0, 1], lambda_tune < 0,
      qmax <= qmin). */
  vpColVector secondaryTaskJointLimitAvoidance(const vpColVector &q, const vpColVector &dq, const vpColVector &qmin,
                                               const vpColVector &qmax, double rho = 0.1, double rho1 = 0.3,
                                               double lambda_tune = 0.7) const;
  /*! secondaryTaskJointLimitAvoidance() written into \p qdot2 (no heap allocation once it has size n). */
  void computeJointLimitAvoidance(const vpColVector &q, const vpColVector &dq, const vpColVector &qmin,
                                  const vpColVector &qmax, vpColVector &qdot2, double rho = 0.1, double rho1 = 0.3,
                                  double lambda_tune = 0.7) const;

  /*! Outcome of computeJointLimitSaturation(). */
  struct JointSaturation {
    unsigned int saturated{0};  //!< joints held at a bound of their velocity
    /*! s in [0, 1]: the task velocity J q_dot is s times the desired one, J q_dot_d (1: the task is
        kept exactly; below 1: no joint velocity within the bounds keeps it, its speed is scaled). */
    double taskScale{1.0};
    /*! The whole twist of F_E was kept, W q_dot = W qdot_d (not only the task): the motion the
        task leaves free (along the plane, about its normal) is unchanged too. */
    bool twistPreserved{false};
    /*! No held set kept even s = 0 with the command as given: its part in the null space of J
        (a secondary task, the new law's own) was dropped, the task's J^+ J qdot_d kept. */
    bool nullSpaceDropped{false};
    /*! A joint beyond its limit by more than qdotMax T: no velocity within the bounds keeps any
        task velocity; the command is clamped to the bounds (J q_dot is then not s J qdot_d). */
    bool clamped{false};
    bool taskPreserved() const { return taskScale == 1.0; }  //!< s = 1 (a clamped command has s = 0)
  };
  /*! Hard joint limits: the joint velocity nearest in the task's terms to \p qdotDesired (the law's
      q_dot plus any secondary task) that keeps every joint within [qmin, qmax] at the next control
      period, by saturation in the null space (SNS: Flacco, De Luca and Khatib, "Control of
      redundant robots under hard joint constraints: saturation in the null space", IEEE T-RO
      31(3), 2015, Algorithm 1 with task scaling). Call after computeJointControlLaw() (it uses
      J = L_e EVe eJe of that step). The bounds of joint i are
        qdot_i in [max((qmin_i - q_i) / T, -qdotMax_i), min((qmax_i - q_i) / T, qdotMax_i)],
      T = \p period, so that q_i + T qdot_i stays within the limits (a joint already beyond one is
      brought back at most at qdotMax_i). A joint whose desired velocity leaves its bounds is held at
      the bound it crosses and the velocity is solved again with the other joints
      (qdot = qN + Jf^+ (s J qdot_d - J qN - Jf zf) + zf, Jf = J with the held joints' columns
      zeroed, zf = qdot_d on the free joints, qN the held joints' velocities), the most critical
      joint first, until none leaves its bounds. The whole twist W q_dot = W qdot_d (W = EVe eJe) is
      kept first, as long as the free joints span its six directions (one joint held on a 7-joint
      arm): the task alone would let the held joint's share move F_E along the plane, off the
      board. Otherwise the task J q_dot = J qdot_d is kept. When no set of held joints keeps the task (the free
      joints' Jf of rank < 3, or its speed would break a bound), the largest task scale s found is
      used: the direction of the task velocity is kept, its speed scaled. When not even s = 0 holds
      because of the command's part in the null space of J, that part is dropped first
      (JointSaturation::nullSpaceDropped). Without any bound in the
      way qdot = qdot_d exactly. Unlike the secondary task of computeJointLimitAvoidance(), which
      slows a joint by a gain, this holds the limit; the two can be combined (its output as part
      of \p qdotDesired). \p qdot is written (size n; no heap allocation once it has size n).
      \throw badParameter before computeJointControlLaw(), on a non-finite input, qmax <= qmin,
      qdotMax <= 0 or period <= 0; badDimension when a vector does not have n entries. */
  JointSaturation computeJointLimitSaturation(const vpColVector &q, const vpColVector &qdotDesired,
                                              const vpColVector &qmin, const vpColVector &qmax,
                                              const vpColVector &qdotMax, double period, vpColVector &qdot) const;

  vpColVector getError() const;              //!< e (3) of the last step
  vpMatrix getInteractionMatrix() const;     //!< L_e (3x6) of the last step
  vpMatrix getInverse() const;               //!< the inverse used (6x3): L^+ or L^-
  vpMatrix getGeneralizedInverse() const;    //!< L^- (6x3) of the last step
  vpMatrix getTaskJacobian() const;          //!< J = L_e EVe eJe (3xn) of the last joint step
  vpMatrix getTaskJacobianInverse() const;   //!< J^+ (classical) or W^+ L^- (new), nx3, of the last joint step
  vpMatrix getI_WpW() const;                 //!< P = I - J^+ J (nxn) of the last joint step
  vpInteractionAt getInteractionMatrixType() const { return m_at; }  //!< where L_e is taken
  double getLambda() const { return m_lambdaValue; }  //!< gain used at the last step
  vpControlLaw getControlLaw() const { return m_law; }                  //!< the law in use
  const vpProximityArray &getArray() const { return m_array; }          //!< the array the law uses
  const vpColVector &getDesiredReadings() const { return m_deltaStar; } //!< delta* (empty if not given)
  bool hasDesiredNormal() const { return m_hasDesiredNormal; }          //!< n*_T was given (setDesiredReadings)
  const vpProximity::Vec3 &getDesiredNormal() const { return m_nStar; }  //!< n*_T (zero if not given)

  /*! Fast-path access to the last step's quantities (no copy). */
  const vpProximity::Mat36 &L() const { return m_step.L; }
  //! L^+ or L^-, the inverse the last step used (Cartesian laws: v = -lambda inverse() e)
  const vpProximity::Mat63 &inverse() const { return m_usedPlus ? m_step.Lplus : m_step.Lminus; }
  //! e = C (delta - delta*) of the last step
  const vpProximity::Vec3 &e() const { return m_step.e; }
  //! The whole last step (reduced model, e, L_e, L^-, L^+, l)
  const vpProximity::Step &step() const { return m_step; }
  /*! The map from e to the twist of F_E of the last joint step, W J^+ (classical) or W W^+ L^- = L^-
      (new), 6x3: the twist sent is -lambda times it times e; M = L_true times it is that law's
      closed-loop matrix (vpProximityStability::evaluate). */
  const vpProximity::Mat63 &getCartesianInverse() const { return m_joint.WJinv; }

  /*! Prints the law, the gain, delta*, and the last step's e and L_e to \p os. */
  void print(std::ostream &os) const;
  /*! print() to std::cout. */
  void print() const;

private:
  //! eq. (6)/(9), (7)/(10), (19)-(21) into m_step, and the gain; throws on any degenerate input.
  void primaryStep(const vpColVector &delta, const vpColVector &eN_T, const char *where);
  //! Checks that a joint step was made and \p v has n entries.
  void checkJointVector(const vpColVector &v, const char *name, const char *where) const;

  //! Joint-space state (fixed maximum sizes: no heap).
  struct Joint {
    bool hasJacobian{false}, stepped{false};
    int n{0};
    vpProximity::Mat6Q eJe;
    vpProximity::Mat6 EVe{vpProximity::Mat6::Identity()};
    vpProximity::Mat6Q W;        //!< EVe eJe
    vpProximity::Mat3Q J;        //!< L_e W
    vpProximity::MatQ3 Jplus;    //!< J^+
    vpProximity::MatQ3 Jinv;     //!< the inverse used: J^+ or W^+ L^-
    vpProximity::MatQQ P;        //!< I - J^+ J
    vpProximity::Mat63 WJinv{vpProximity::Mat63::Zero()};  //!< W Jinv
  };

  vpProximityArray m_array;
  vpColVector m_deltaStar;
  vpControlLaw m_law{CLASSICAL_PSEUDO_INVERSE};
  vpInteractionAt m_at{CURRENT};
  vpAdaptiveGain m_gain{};
  bool m_constantGain{true};   //!< true: m_lambdaConst, false: m_gain.value(||e||_inf)
  double m_lambdaConst{0.5};   //!< constant gain (default 0.5, 1/s)
  double m_lambdaValue{0.0};
  bool m_hasDesired{false};
  bool m_hasDesiredNormal{false};
  vpProximity::Vec3 m_nStar{vpProximity::Vec3::Zero()};
  vpProximity::VecN m_deltaStarK;
  vpProximity::Step m_step;  //!< the last step's reduced model, e, L, L^-, L^+ (one-pass kernel)
  bool m_usedPlus{true};     //!< the last step used L^+ (classical law), else L^-
  Joint m_joint;
};
