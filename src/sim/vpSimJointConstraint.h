// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpSimJointConstraint.h
  \brief The arm's joint motors and joint-limit rows as one Bullet multibody constraint (internal to
  the sim library).
*/
#pragma once

#include <array>

#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>

/*!
  The velocity motors of the arm's joints (the rows of btMultiBodyJointMotor) and, optionally,
  their position limits (the rows of btMultiBodyJointLimitConstraint, with the upper-bound row's
  Jacobian on side A: see below), as one constraint on a serial multibody with one revolute dof
  per link.

  It gives the solver the same rows, in the same order and with the same numbers, as seven
  btMultiBodyJointMotor and seven limit constraints added to the world motor, limit, motor, ...
  (the former vpRobotPandaSim set-up), and computes less:

  - Each of those constraints' rows is between the multibody and itself (side B = side A's body,
    B's link the parent) with a zero Jacobian on side B. Bullet still computes side B's response
    to a unit impulse along it (btMultiBody::calcAccelerationDeltasMultiDof, one articulated-body
    pass per row, as costly as side A's): that response is exactly zero (a linear map of a zero
    vector), and here it is written as zeros instead. It only ever enters sums and products as a
    zero (the diagonal of the LCP matrix, the velocity increments), so every other number is the
    same.
  - One constraint instead of fourteen: the world sorts, island-tags and visits one object per
    step instead of fourteen.

  Row order. Bullet's world sorts its multibody constraints by island before the solver sees
  them, with btAlignedObjectArray::quickSort, which is not stable; all of the arm's constraints
  are in one island, so their order was the permutation that this sort applies to equal keys
  (for 14 constraints: limit 5, motor 5, limit 4, motor 6, limit 7, ...). The constructor
  computes that permutation with the same sort, and the rows are created in it: the LCP, and so
  the Dantzig solver's pivoting and rounding, are as before. (This holds while every link has a
  collider: vpRobotPandaSim checks it.)

  Limit rows, as Bullet's limit constraint: the lower-bound row only when q <= q_min, the upper
  one only when q >= q_max; a joint strictly inside its range has no limit row. The upper-bound
  row's -1 is on side A, not on side B where Bullet's class puts it (of a constraint whose two
  sides are the same multibody). btMultiBodyMLCPConstraintSolver (Bullet 3.24) builds the LCP
  matrix entry between such a row and a later row from the side-A unit-impulse response only,
  which is zero for it: the upper limits were decoupled from the motors, and the exact solve of
  that wrong LCP made a joint resting on its upper limit chatter (test_sim_robot
  LimitConstraintHoldsASaggingJoint). On side A it is the same row (Bullet adds the two sides'
  J qdot and applies the impulse through each side's Jacobian), which both solvers see correctly.

  Applied impulses (getAppliedImpulse(row), written by the solver): motor of joint i at row i,
  limits of joint i at rows 7 + 2 i (lower) and 8 + 2 i (upper).
*/
class vpSimJointConstraint : public btMultiBodyConstraint
{
public:
  static constexpr int kJoints = 7;

  /*! \p body: a multibody of kJoints revolute links in a chain (link i's parent is i - 1).
      \p maxMotorImpulse: per joint, the bound on the motor's impulse per step (N m s).
      \p qMin, \p qMax: per joint, the limits (rad), used when \p withLimits. */
  vpSimJointConstraint(btMultiBody *body, const double *maxMotorImpulse, const double *qMin, const double *qMax,
                       bool withLimits);

  //! The motor's velocity target of \p joint (rad/s), as btMultiBodyJointMotor::setVelocityTarget(v, 1).
  void setVelocityTarget(int joint, double v) { m_target[static_cast<std::size_t>(joint)] = v; }

  void finalizeMultiDof() override;
  int getIslandIdA() const override;
  int getIslandIdB() const override;
  void createConstraintRows(btMultiBodyConstraintArray &constraintRows, btMultiBodyJacobianData &data,
                            const btContactSolverInfo &infoGlobal) override;
  void debugDraw(btIDebugDraw *) override {}

private:
  // One row on joint \p link with Jacobian jacA = sign e_dof (side B zero); the part of the row
  // that Bullet's btMultiBodyConstraint::fillMultiBodyConstraint computes for such a row.
  // Returns the relative velocity J qdot.
  btScalar fillRow(btMultiBodySolverConstraint &row, btMultiBodyJacobianData &data, int link, btScalar sign,
                   const btContactSolverInfo &info, btScalar lowerLimit, btScalar upperLimit, btScalar desiredVelocity);
  void motorRow(btMultiBodyConstraintArray &rows, btMultiBodyJacobianData &data, const btContactSolverInfo &info, int joint);
  void limitRows(btMultiBodyConstraintArray &rows, btMultiBodyJacobianData &data, const btContactSolverInfo &info, int joint);

  std::array<double, kJoints> m_target{};
  std::array<double, kJoints> m_maxMotorImpulse{};
  std::array<double, kJoints> m_qMin{}, m_qMax{};
  // The former constraints in solver order: joint j's motor as j, its limit as kJoints + j.
  std::array<int, 2 * kJoints> m_order{};
  int m_numUnits;
};
