// SPDX-License-Identifier: GPL-2.0-or-later
// The arm's joint motors and limit rows as one constraint: see vpSimJointConstraint.h. The row
// values follow Bullet 3.24's btMultiBodyJointMotor, btMultiBodyJointLimitConstraint and
// btMultiBodyConstraint::fillMultiBodyConstraint operation for operation (same expressions, same
// order of the sums), so that the solver gets the same bits; only side B's unit-impulse response,
// exactly zero, is not computed.
#include "vpSimJointConstraint.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <LinearMath/btAlignedObjectArray.h>

namespace
{
// btMultiBodyJointMotor's fixed gains for a velocity target set with kd = 1: position gain 0,
// velocity gain 1, position ERP 1, desired position 0 (the position term is computed and
// multiplied by 0, as Bullet does).
constexpr btScalar kMotorKp = 0.0, kMotorKd = 1.0, kMotorErp = 1.0, kMotorDesiredPosition = 0.0;
// btMultiBodyConstraint's default bound on a row's impulse, which the limit constraints kept.
constexpr btScalar kLimitMaxImpulse = 100.0;

// The world's island sort sees only equal keys (one island): its comparison is always false.
struct vpSameIsland {
  bool operator()(int, int) const { return false; }
};
}  // namespace

vpSimJointConstraint::vpSimJointConstraint(btMultiBody *body, const double *maxMotorImpulse, const double *qMin,
                                           const double *qMax, bool withLimits)
  : btMultiBodyConstraint(body, body, 0, body->getLink(0).m_parent, kJoints * (withLimits ? 3 : 1), true,
                          MULTIBODY_CONSTRAINT_1DOF_JOINT_MOTOR),
    m_numUnits(withLimits ? 2 * kJoints : kJoints)
{
  for (std::size_t i = 0; i < kJoints; ++i) {
    m_maxMotorImpulse[i] = maxMotorImpulse[i];
    m_qMin[i] = qMin[i];
    m_qMax[i] = qMax[i];
  }
  // The former world's constraint array (motor 0, limit 0, motor 1, ... or the motors alone),
  // put in the order its island sort left it.
  btAlignedObjectArray<int> order;
  for (int j = 0; j < kJoints; ++j) {
    order.push_back(j);
    if (withLimits)
      order.push_back(kJoints + j);
  }
  order.quickSort(vpSameIsland());
  for (int k = 0; k < m_numUnits; ++k)
    m_order[static_cast<std::size_t>(k)] = order[k];
  finalizeMultiDof();
}

void vpSimJointConstraint::finalizeMultiDof()
{
  allocateJacobiansMultiDof();  // sizes m_data: the applied impulses per row (the Jacobians are built per step)
  m_numDofsFinalized = m_jacSizeBoth;
}

// As btMultiBodyJointMotor: the island of link 0's collider, else the base's (one island).
int vpSimJointConstraint::getIslandIdA() const
{
  const btMultiBodyLinkCollider *col = m_bodyA->getLink(0).m_collider;
  if (!col)
    col = m_bodyA->getBaseCollider();
  return col ? col->getIslandTag() : -1;
}
int vpSimJointConstraint::getIslandIdB() const
{
  const btMultiBodyLinkCollider *col = m_bodyB->getBaseCollider();
  return col ? col->getIslandTag() : -1;
}

btScalar vpSimJointConstraint::fillRow(btMultiBodySolverConstraint &row, btMultiBodyJacobianData &data, int link,
                                       btScalar sign, const btContactSolverInfo &info, btScalar lowerLimit,
                                       btScalar upperLimit, btScalar desiredVelocity)
{
  btMultiBody *mb = m_bodyA;
  const int ndof = mb->getNumDofs() + 6;
  row.m_multiBodyA = mb;
  row.m_multiBodyB = mb;
  row.m_linkA = link;
  row.m_linkB = mb->getLink(link).m_parent;
  row.m_solverBodyIdA = -1;  // multibody rows: no solver body (not read)
  row.m_solverBodyIdB = -1;

  // Side A: Jacobian sign e_(6 + dof offset), and the response to a unit impulse along it.
  row.m_deltaVelAindex = mb->getCompanionId();
  if (row.m_deltaVelAindex < 0) {
    row.m_deltaVelAindex = data.m_deltaVelocities.size();
    mb->setCompanionId(row.m_deltaVelAindex);
    data.m_deltaVelocities.resize(data.m_deltaVelocities.size() + ndof);
  }
  row.m_jacAindex = data.m_jacobians.size();
  data.m_jacobians.resize(data.m_jacobians.size() + ndof);  // zero-filled
  data.m_jacobians[row.m_jacAindex + 6 + mb->getLink(link).m_dofOffset] = sign;
  data.m_deltaVelocitiesUnitImpulse.resize(data.m_deltaVelocitiesUnitImpulse.size() + ndof);
  mb->calcAccelerationDeltasMultiDof(&data.m_jacobians[row.m_jacAindex], &data.m_deltaVelocitiesUnitImpulse[row.m_jacAindex],
                                     data.scratch_r, data.scratch_v);

  // Side B: zero Jacobian, so a zero response: the zero-filled entries are left as they are.
  row.m_deltaVelBindex = mb->getCompanionId();
  row.m_jacBindex = data.m_jacobians.size();
  data.m_jacobians.resize(data.m_jacobians.size() + ndof);
  data.m_deltaVelocitiesUnitImpulse.resize(data.m_deltaVelocitiesUnitImpulse.size() + ndof);

  // Effective mass 1 / (J_A dv_A + J_B dv_B), the sums in Bullet's order.
  const btScalar *jacA = &data.m_jacobians[row.m_jacAindex], *dvA = &data.m_deltaVelocitiesUnitImpulse[row.m_jacAindex];
  const btScalar *jacB = &data.m_jacobians[row.m_jacBindex], *dvB = &data.m_deltaVelocitiesUnitImpulse[row.m_jacBindex];
  btScalar denom0 = 0, denom1 = 0;
  for (int i = 0; i < ndof; ++i)
    denom0 += jacA[i] * dvA[i];
  for (int i = 0; i < ndof; ++i)
    denom1 += jacB[i] * dvB[i];
  const btScalar d = denom0 + denom1;
  row.m_jacDiagABInv = d > SIMD_EPSILON ? btScalar(1) / d : btScalar(0);

  // Relative velocity and right-hand side (no position error: penetration 0).
  const btScalar *v = mb->getVelocityVector();
  btScalar relVel = 0;
  for (int i = 0; i < ndof; ++i)
    relVel += v[i] * jacA[i];
  for (int i = 0; i < ndof; ++i)
    relVel += v[i] * jacB[i];
  row.m_friction = 0;
  row.m_appliedImpulse = 0;
  row.m_appliedPushImpulse = 0;
  const btScalar penetration = 0;
  const btScalar velocityError = (desiredVelocity - relVel) * btScalar(1);
  const btScalar positionalError = -penetration * info.m_erp / info.m_timeStep;
  row.m_rhs = positionalError * row.m_jacDiagABInv + velocityError * row.m_jacDiagABInv;
  row.m_rhsPenetration = 0;
  row.m_cfm = 0;
  row.m_lowerLimit = lowerLimit;
  row.m_upperLimit = upperLimit;

  row.m_angularComponentA.setZero();  // rigid-body fields, not read for multibody rows
  row.m_angularComponentB.setZero();
  row.m_contactNormal1.setZero();  // a revolute joint's row: angular only
  row.m_contactNormal2.setZero();
  return relVel;
}

void vpSimJointConstraint::motorRow(btMultiBodyConstraintArray &rows, btMultiBodyJacobianData &data,
                                    const btContactSolverInfo &info, int joint)
{
  const std::size_t j = static_cast<std::size_t>(joint);
  if (m_maxMotorImpulse[j] == 0.0)
    return;  // as Bullet's motor: no row
  const btScalar q = m_bodyA->getJointPos(joint), qd = m_bodyA->getJointVel(joint);
  const btScalar positionTerm = kMotorErp * (kMotorDesiredPosition - q) / info.m_timeStep;
  const btScalar velocityError = m_target[j] - qd;
  const btScalar rhs = kMotorKp * positionTerm + qd + kMotorKd * velocityError;  // Bullet's clamp is infinite
  btMultiBodySolverConstraint &row = rows.expandNonInitializing();
  fillRow(row, data, joint, btScalar(1), info, -m_maxMotorImpulse[j], m_maxMotorImpulse[j], rhs);
  row.m_orgConstraint = this;
  row.m_orgDofIndex = joint;
  const btMultibodyLink &L = m_bodyA->getLink(joint);
  const btVector3 axis = quatRotate(L.m_cachedWorldTransform.getRotation(), L.m_axes[0].m_topVec);
  row.m_relpos1CrossNormal = axis;
  row.m_relpos2CrossNormal = -axis;
}

void vpSimJointConstraint::limitRows(btMultiBodyConstraintArray &rows, btMultiBodyJacobianData &data,
                                     const btContactSolverInfo &info, int joint)
{
  const std::size_t j = static_cast<std::size_t>(joint);
  const btScalar q = m_bodyA->getJointPos(joint);
  for (int r = 0; r < 2; ++r) {
    const btScalar penetration = r == 0 ? q - m_qMin[j] : m_qMax[j] - q;
    if (penetration > 0)
      continue;  // strictly inside the range: no row, as Bullet's limit constraint
    const btScalar direction = r ? -1 : 1;
    btMultiBodySolverConstraint &row = rows.expandNonInitializing();
    row.m_orgConstraint = this;
    row.m_orgDofIndex = kJoints + 2 * joint + r;
    const btScalar relVel = fillRow(row, data, joint, direction, info, 0, kLimitMaxImpulse, 0);
    const btMultibodyLink &L = m_bodyA->getLink(joint);
    const btVector3 axis = direction * quatRotate(L.m_cachedWorldTransform.getRotation(), L.m_axes[0].m_topVec);
    row.m_relpos1CrossNormal = axis;
    row.m_relpos2CrossNormal = -axis;
    // Bullet's limit row: velocity error -J qdot, the penetration through the ERP (split impulse:
    // into m_rhsPenetration, which Bullet's multibody solvers do not use).
    const btScalar velocityError = -relVel;
    btScalar erp = info.m_erp2;
    const bool combined = !info.m_splitImpulse || penetration > info.m_splitImpulsePenetrationThreshold;
    if (combined)
      erp = info.m_erp;
    const btScalar positionalError = -penetration * erp / info.m_timeStep;
    const btScalar penetrationImpulse = positionalError * row.m_jacDiagABInv;
    const btScalar velocityImpulse = velocityError * row.m_jacDiagABInv;
    if (combined) {
      row.m_rhs = penetrationImpulse + velocityImpulse;
      row.m_rhsPenetration = 0;
    } else {
      row.m_rhs = velocityImpulse;
      row.m_rhsPenetration = penetrationImpulse;
    }
  }
}

void vpSimJointConstraint::createConstraintRows(btMultiBodyConstraintArray &constraintRows, btMultiBodyJacobianData &data,
                                                const btContactSolverInfo &infoGlobal)
{
  if (m_numDofsFinalized != m_jacSizeBoth)
    finalizeMultiDof();
  for (int k = 0; k < m_numUnits; ++k) {
    const int u = m_order[static_cast<std::size_t>(k)];
    if (u < kJoints)
      motorRow(constraintRows, data, infoGlobal, u);
    else
      limitRows(constraintRows, data, infoGlobal, u - kJoints);
  }
}
