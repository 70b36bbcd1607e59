// SPDX-License-Identifier: GPL-2.0-or-later
// vpServoProximity: closed-form L^+ = P L^- (eq. 19-21) against the SVD pseudo-inverse, the
// generalized-inverse properties (eq. 24-27), the paper's sanity check, degenerate inputs.
#include <gtest/gtest.h>

#include <functional>
#include <cmath>
#include <cstdio>
#include <random>

#include <visp_proximity/vpProximityException.h>
#include <visp3/vs/vpServo.h>

#include <visp_proximity/vpFeatureProximityArray.h>
#include <visp_proximity/vpServoProximity.h>

#include "vpProxTestUtils.h"
#include "vpTestCompare.h"

using namespace vpprox_test;

namespace
{
int errorCode(const std::function<void()> &f)
{
  try {
    f();
  } catch (const vpProximityException &e) {
    return e.getCode();
  }
  return -1;
}

vpMatrix P6(const vpColVector &n)
{
  vpMatrix P(6, 6, 0.0);
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j) {
      P[i][j] = n[i] * n[j];
      P[i + 3][j + 3] = (i == j ? 1.0 : 0.0) - n[i] * n[j];
    }
  return P;
}

// >= n random valid configurations of \p array (readings consistent with the plane).
void checkPseudoInverse(const vpProximityArray &array, std::mt19937 &rng, int n)
{
  vpServoProximity task(array);
  task.setDesiredDistance(0.2);
  for (int t = 0; t < n; ++t) {
    const Config c = randomConfig(array, rng);
    task.computeControlLaw(c.delta, c.n);
    const vpMatrix L = task.getInteractionMatrix();
    const vpMatrix Lplus_svd = L.pseudoInverse(1e-12);
    const vpMatrix Lplus = task.getInverse();
    // relative to the largest entry of L^+ (entries can vanish, e.g. by symmetry)
    ASSERT_TRUE(nearVp(Lplus, Lplus_svd, 6, 3, 1e-9, 1e-9 * maxAbs(Lplus_svd))) << "config " << t;
  }
}
}  // namespace

TEST(ServoProximity, ClosedFormPseudoInverseMatchesSvdMinimal)
{
  std::mt19937 rng(100);
  checkPseudoInverse(vpProximityArray::paperMinimal(), rng, 1000);
}

TEST(ServoProximity, ClosedFormPseudoInverseMatchesSvdRedundant)
{
  std::mt19937 rng(101);
  checkPseudoInverse(vpProximityArray::paperRedundant(), rng, 1000);
}

TEST(ServoProximity, ClosedFormPseudoInverseMatchesSvdPerturbedAndRandomC)
{
  std::mt19937 rng(102);
  for (int k = 0; k < 100; ++k) {
    checkPseudoInverse(vpProximityArray(perturb(vpProximityArray::paperMinimal().getExtrinsics(), rng)), rng, 5);
    checkPseudoInverse(vpProximityArray(perturb(vpProximityArray::paperRedundant().getExtrinsics(), rng),
                                        vpProximityArray::redundantC()),
                       rng, 5);
    checkPseudoInverse(vpProximityArray(randomExtrinsics(5, rng), randomC(5, rng)), rng, 5);
  }
}

TEST(ServoProximity, GeneralizedInverseProperties)
{
  // eq. (24)-(26) hold, (27) generically fails: L^- L is not symmetric.
  std::mt19937 rng(200);
  int asymmetric = 0;
  const int n = 300;
  for (int t = 0; t < n; ++t) {
    const vpProximityArray a = (t % 2) ? vpProximityArray::paperRedundant() : vpProximityArray::paperMinimal();
    vpServoProximity task(a);
    task.setDesiredDistance(0.2);
    task.setControlLaw(vpServoProximity::NEW_GENERALIZED_INVERSE);
    const Config c = randomConfig(a, rng);
    task.computeControlLaw(c.delta, c.n);
    const vpMatrix L = task.getInteractionMatrix(), Lm = task.getGeneralizedInverse();
    EXPECT_TRUE(nearVp(task.getInverse(), Lm, 6, 3, 0.0, 0.0));
    vpMatrix I3;
    I3.eye(3);
    EXPECT_TRUE(nearVp(L * Lm, I3, 3, 3, 0.0, 1e-12));          // L L^- = I, hence (24) and (26)
    EXPECT_TRUE(nearVp(L * Lm * L, L, 3, 6, 1e-12, 1e-12));     // (24)
    EXPECT_TRUE(nearVp(Lm * L * Lm, Lm, 6, 3, 1e-12, 1e-10));   // (25)
    const vpMatrix LLm = L * Lm;
    EXPECT_TRUE(nearVp(LLm.t(), LLm, 3, 3, 0.0, 1e-12));        // (26)
    const vpMatrix LmL = Lm * L;
    if (!nearVp(LmL.t(), LmL, 6, 6, 0.0, 1e-6))                 // (27)
      ++asymmetric;
    // L P = L (eq. 22-23) and the pseudo-inverse is P L^-
    EXPECT_TRUE(nearVp(L * P6(c.n), L, 3, 6, 1e-12, 1e-14));
  }
  EXPECT_EQ(asymmetric, n);
}

TEST(ServoProximity, PaperSanityPerfectModel)
{
  // Table I arrays, desired pose 20 cm along y, initial readings near 50 cm (section IV),
  // perfect model: L_e v = -lambda e for both laws, and e = 0 at the desired pose.
  const double lambda = 0.8;
  for (const vpProximityArray &a : {vpProximityArray::paperMinimal(), vpProximityArray::paperRedundant()}) {
    for (auto law : {vpServoProximity::CLASSICAL_PSEUDO_INVERSE, vpServoProximity::NEW_GENERALIZED_INVERSE}) {
      for (auto at : {vpServoProximity::CURRENT, vpServoProximity::DESIRED}) {
        vpServoProximity task(a);
        task.setLambda(lambda);
        task.setControlLaw(law);
        task.setInteractionMatrixType(at);
        task.setDesiredDistance(0.2);
        // initial pose: plane tilted by 30 deg about z, 45 cm away
        const vpColVector n = vec3(std::sin(vpMath::rad(30.0)), std::cos(vpMath::rad(30.0)), 0.0);
        const vpPlane plane(n[0], n[1], n[2], 0.45);
        const vpColVector delta = a.measure(plane);
        const vpColVector nL = (at == vpServoProximity::CURRENT) ? n : vec3(0, 1, 0);
        const vpColVector v = task.computeControlLaw(delta, nL);
        const vpColVector e = a.error(delta, a.desiredReadings(0.2));
        ASSERT_GT(e.frobeniusNorm(), 0.1);
        const vpMatrix L = (at == vpServoProximity::CURRENT) ? a.interactionMatrix(delta, n)
                                                             : a.interactionMatrix(a.desiredReadings(0.2), nL);
        EXPECT_TRUE(nearVp(L * v, -lambda * e, 3, 1, 1e-12, 1e-12));
        EXPECT_TRUE(nearVp(task.getError(), e, 3, 1, 0.0, 1e-15));
        // at the desired pose: e = 0, v = 0
        const vpColVector v0 = task.computeControlLaw(a.desiredReadings(0.2), vec3(0, 1, 0));
        EXPECT_LT(v0.frobeniusNorm(), 1e-15);
      }
    }
  }
}

TEST(ServoProximity, AdaptiveGainUsesInfinityNormOfError)
{
  const vpProximityArray a = vpProximityArray::paperMinimal();
  vpServoProximity task(a);
  task.setDesiredDistance(0.2);
  vpAdaptiveGain g;
  g.initStandard(4.0, 0.4, 30.0);
  task.setLambda(g);
  const vpColVector n = vec3(0, 1, 0);
  const vpColVector delta = a.desiredReadings(0.3);
  const vpColVector v = task.computeControlLaw(delta, n);
  const vpColVector e = task.getError();
  const double lambda = g.value(e.infinityNorm());
  EXPECT_DOUBLE_EQ(task.getLambda(), lambda);
  EXPECT_GT(std::fabs(lambda - 4.0), 0.1);  // the gain really adapted (not lambda(0))
  task.setLambda(1.0);
  const vpColVector v1 = task.computeControlLaw(delta, n);
  EXPECT_TRUE(nearVp(v, v1 * lambda, 6, 1, 1e-14, 1e-15));
}

TEST(ServoProximity, DegenerateInputsThrowTheirCode)
{
  const vpProximityArray a = vpProximityArray::paperMinimal();
  vpServoProximity task(a);
  const vpColVector d = a.desiredReadings(0.3);
  vpColVector v(6, 0.0);
  EXPECT_EQ(errorCode([&] { task.computeControlLaw(d, vec3(0, 1, 0), v); }), vpProximityException::badParameter);
  task.setDesiredDistance(0.2);
  EXPECT_EQ(errorCode([&] { task.computeControlLaw(d, vec3(0, 1.01, 0), v); }), vpProximityException::invalidNormal);
  EXPECT_EQ(errorCode([&] { task.computeControlLaw(d, vec3(0, 0, 0), v); }), vpProximityException::invalidNormal);
  EXPECT_EQ(errorCode([&] { task.computeControlLaw(d, vec3(std::nan(""), 1, 0), v); }),
            vpProximityException::invalidNormal);
  EXPECT_EQ(errorCode([&] { task.computeControlLaw(d, vec3(1, 0, 0), v); }), vpProximityException::sensorNotFacing);
  EXPECT_EQ(errorCode([&] { task.computeControlLaw(d, vec3(0, -1, 0), v); }), vpProximityException::sensorNotFacing);
  EXPECT_EQ(errorCode([&] { task.computeControlLaw(vpColVector(4, 0.2), vec3(0, 1, 0), v); }),
            vpProximityException::badDimension);
  EXPECT_EQ(errorCode([&] { task.computeControlLaw(d, vpColVector(2, 0.5), v); }), vpProximityException::badDimension);
  vpColVector dn = d;
  dn[1] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(errorCode([&] { task.computeControlLaw(dn, vec3(0, 1, 0), v); }), vpProximityException::noIntersection);
  task.setInteractionMatrixType(vpServoProximity::DESIRED);
  EXPECT_EQ(errorCode([&] { task.computeControlLaw(dn, vec3(0, 1, 0), v); }), vpProximityException::noIntersection);
  for (unsigned int k = 0; k < 6; ++k)
    EXPECT_EQ(v[k], 0.0) << "v modified by a failed step";
  EXPECT_EQ(errorCode([&] { task.setLambda(0.0); }), vpProximityException::badParameter);
  EXPECT_EQ(errorCode([&] { task.setLambda(std::nan("")); }), vpProximityException::badParameter);
  EXPECT_EQ(errorCode([&] { task.setDesiredReadings(vpColVector(2, 0.1)); }), vpProximityException::badDimension);

  // l = 0: the three rays meet on the plane y = -0.2, every hit is the same point (rank 1).
  const vpProximityArray conv = convergingArray();
  vpServoProximity t2(conv);
  t2.setDesiredDistance(0.2);
  const vpColVector n = vec3(0, 1, 0);
  const vpColVector dl = conv.measure(convergingPlane());
  EXPECT_EQ(errorCode([&] { t2.computeControlLaw(dl, n, v); }), vpProximityException::degenerateGeometry);
}

/* Random (often inconsistent) readings over 15 decades and random unit normals: every step either
   throws the code the input calls for, or returns the velocity the law defines, checked against a
   computation that does not use the library's kernel: L_e = C L_delta with the rows L_S of
   vpThinFieldSensor::interaction (eq. 2-4) and the SVD of L_e.
   - some n_T . n_Si >= -1e-6: sensorNotFacing;
   - L_e of relative rank < 3 (sigma_3 / sigma_1 < 1e-13): degenerateGeometry;
   - else both laws give L_e v = -lambda e (L L^+ = L L^- = I for a full-rank 3x6 L: eq. (24)), and
     the classical law the minimum-norm solution -lambda L_e^+ e (SVD pseudo-inverse), to a
     tolerance of 1e-12 times the condition number.
   Inputs within a factor 10 of either threshold are not classified (the library's scale-free test
   on l of eq. (21) and the SVD do not draw the line at the same place). Catches a wrong exception
   code, a velocity that does not realise the law (sign, gain, a transposed or mis-ordered
   inverse, the other law's inverse) and a classical law that is not minimum-norm, none of which
   the former "finite or throws" check could see. */
TEST(ServoProximity, OutputIsTheLawOrTheRightException)
{
  std::mt19937 rng(300);
  std::uniform_real_distribution<double> Ud(-2.0, 2.0), Un(-1.0, 1.0), Ue(-12.0, 3.0);
  const double lambda = 0.8;
  int notFacing = 0, singular = 0, solved = 0;
  for (int t = 0; t < 20000; ++t) {
    const vpProximityArray a = (t % 2) ? vpProximityArray::paperRedundant() : vpProximityArray::paperMinimal();
    const bool classical = (t % 4) < 2;
    vpServoProximity task(a);
    task.setDesiredDistance(0.2);
    task.setLambda(lambda);
    task.setControlLaw(classical ? vpServoProximity::CLASSICAL_PSEUDO_INVERSE : vpServoProximity::NEW_GENERALIZED_INVERSE);
    const unsigned int N = a.size();
    vpColVector delta(N);
    for (unsigned int i = 0; i < N; ++i)
      delta[i] = Ud(rng) * std::pow(10.0, Ue(rng));
    vpColVector n = vec3(Un(rng), Un(rng), Un(rng));
    if (n.frobeniusNorm() < 1e-3)
      continue;
    n.normalize();
    // Expected outcome.
    double worstFacing = -INFINITY;
    for (unsigned int i = 0; i < N; ++i)
      worstFacing = std::max(worstFacing, vpColVector::dotProd(n, a.getSensor(i).getAxis()));
    int expected = -1;  // -1: a velocity
    if (worstFacing >= -1e-6) {
      if (worstFacing < -1e-7) continue;  // gray zone
      expected = vpProximityException::sensorNotFacing;
    }
    vpMatrix Le, U, V;
    vpColVector sv;
    if (expected < 0) {
      vpMatrix Ld(N, 6);
      for (unsigned int i = 0; i < N; ++i) {
        const vpRowVector Li = a.getSensor(i).interactionAt(delta[i], n, vec3(0.0, 0.0, 0.0));  // row of L_e at F_E (eq. 5)
        for (unsigned int j = 0; j < 6; ++j) Ld[i][j] = Li[j];
      }
      Le = a.getC() * Ld;
      U = Le;
      U.svd(sv, V);
      const double ratio = sv[2] / sv[0];
      if (!(ratio >= 1e-13)) {
        expected = vpProximityException::degenerateGeometry;
      } else if (ratio < 1e-6) {
        continue;  // gray zone
      }
    }
    vpColVector v(6);
    int code = -1;
    try {
      task.computeControlLaw(delta, n, v);
    } catch (const vpProximityException &ex) {
      code = ex.getCode();
    }
    ASSERT_EQ(code, expected) << "sample " << t << ": max n.n_S = " << worstFacing;
    if (expected == vpProximityException::sensorNotFacing) { ++notFacing; continue; }
    if (expected == vpProximityException::degenerateGeometry) { ++singular; continue; }
    ++solved;
    for (unsigned int k = 0; k < 6; ++k)
      ASSERT_TRUE(std::isfinite(v[k])) << "sample " << t;
    const vpColVector e = a.getC() * (delta - a.desiredReadings(0.2));
    const double kappa = sv[0] / sv[2];
    const vpColVector r = Le * v + lambda * e;
    ASSERT_LE(r.frobeniusNorm(), 1e-12 * kappa * lambda * e.frobeniusNorm() + 1e-300) << "sample " << t << ": L_e v != -lambda e";
    if (classical) {
      const vpColVector vMin = -lambda * (Le.pseudoInverse(1e-15) * e);
      ASSERT_LE((v - vMin).frobeniusNorm(), 1e-12 * kappa * kappa * vMin.frobeniusNorm() + 1e-300)
          << "sample " << t << ": not the minimum-norm velocity";
    }
  }
  EXPECT_GT(solved, 1000);
  EXPECT_GT(notFacing, 1000);
  std::printf("[ info ] %d velocities, %d not facing, %d singular\n", solved, notFacing, singular);
}

// ---------------------------------------------------------------- joint space
namespace
{
vpMatrix randomJacobian(unsigned int n, std::mt19937 &rng)
{
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  vpMatrix J(6, n);
  for (unsigned int i = 0; i < 6; ++i)
    for (unsigned int j = 0; j < n; ++j)
      J[i][j] = U(rng);
  return J;
}
vpColVector randomQ(unsigned int n, std::mt19937 &rng)
{
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  vpColVector q(n);
  for (unsigned int j = 0; j < n; ++j)
    q[j] = U(rng);
  return q;
}
vpMatrix toMatrix(const vpVelocityTwistMatrix &V)
{
  vpMatrix M(6, 6);
  for (unsigned int i = 0; i < 6; ++i)
    for (unsigned int j = 0; j < 6; ++j)
      M[i][j] = V[i][j];
  return M;
}
// e of the readings of the plane seen after F_E moved by exp(v t).
vpColVector errorAfter(const vpProximityArray &a, const vpPlane &plane, const vpColVector &v, double t,
                       const vpColVector &ds)
{
  return a.error(a.measure(movePlane(plane, v, t)), ds);
}
}  // namespace

TEST(ServoProximityJoint, ClassicalLawIsVpServosAndNewLawSendsTheCartesianTwist)
{
  std::mt19937 rng(600);
  for (const vpProximityArray &a : {vpProximityArray::paperMinimal(), vpProximityArray::paperRedundant()})
    for (int t = 0; t < 100; ++t) {
      const Config c = randomConfig(a, rng);
      const vpMatrix eJe = randomJacobian(7, rng);
      vpHomogeneousMatrix EMe(0.01 * t, -0.02, 0.05, 0.3, -0.2, 0.1 * (t % 7));
      const vpVelocityTwistMatrix EVe(EMe);
      const vpMatrix W = toMatrix(EVe) * eJe;
      vpServoProximity task(a);
      task.setLambda(0.8);
      task.setDesiredDistance(0.2);
      task.set_eJe(eJe);
      task.set_EVe(EMe);
      // classical: q_dot = -lambda (L_e EVe eJe)^+ e, the pseudo-inverse by SVD
      const vpColVector q1 = task.computeJointControlLaw(c.delta, c.n);
      const vpMatrix J = task.getInteractionMatrix() * W;
      ASSERT_TRUE(nearVp(task.getTaskJacobian(), J, 3, 7, 1e-12, 1e-12));
      const vpColVector q1svd = -0.8 * (J.pseudoInverse(1e-12) * task.getError());
      ASSERT_TRUE(nearVp(q1, q1svd, 7, 1, 1e-9, 1e-10 * q1svd.frobeniusNorm())) << "config " << t;
      vpMatrix I7;
      I7.eye(7);
      ASSERT_TRUE(nearVp(task.getI_WpW(), I7 - J.pseudoInverse(1e-12) * J, 7, 7, 1e-9, 1e-10));
      // new: the twist sent W q_dot is the Cartesian new law's v = -lambda L^- e
      task.setControlLaw(vpServoProximity::NEW_GENERALIZED_INVERSE);
      const vpColVector q2 = task.computeJointControlLaw(c.delta, c.n);
      const vpColVector vNew = task.computeControlLaw(c.delta, c.n);
      ASSERT_TRUE(nearVp(W * q2, vNew, 6, 1, 1e-9, 1e-10 * vNew.frobeniusNorm())) << "config " << t;
    }
}

TEST(ServoProximityJoint, JointLawEqualsVpServoEyeInHandWithFeature)
{
  // vpServo::EYEINHAND_L_cVe_eJe with vpFeatureProximityArray: q_dot = -lambda (L cVe eJe)^+ e.
  std::mt19937 rng(601);
  const vpProximityArray a = vpProximityArray::paperRedundant();
  for (int t = 0; t < 50; ++t) {
    const Config c = randomConfig(a, rng);
    const vpMatrix eJe = randomJacobian(7, rng);
    const vpHomogeneousMatrix EMe(0.02, 0.01, -0.1, 0.1, 0.2, -0.3);
    vpServoProximity ours(a);
    ours.setLambda(0.6);
    ours.setDesiredReadings(a.desiredReadings(0.2));
    ours.set_eJe(eJe);
    ours.set_EVe(EMe);
    const vpColVector q = ours.computeJointControlLaw(c.delta, c.n);

    vpFeatureProximityArray s(a), s_star(a);
    s.buildFrom(c.delta, c.n);
    s_star.buildFrom(a.desiredReadings(0.2), c.n);
    vpServo task;
    task.setServo(vpServo::EYEINHAND_L_cVe_eJe);
    task.setInteractionMatrixType(vpServo::CURRENT, vpServo::PSEUDO_INVERSE);
    task.setLambda(0.6);
    task.set_cVe(EMe);
    task.set_eJe(eJe);
    task.addFeature(s, s_star);
    const vpColVector qv = task.computeControlLaw();
    ASSERT_TRUE(nearVp(q, qv, 7, 1, 1e-9, 1e-10 * qv.frobeniusNorm())) << "config " << t;
  }
}

TEST(ServoProximityJoint, SecondaryTaskDoesNotChangeTheTaskErrorToFirstOrder)
{
  // L_e EVe eJe P = 0, and de/dt by central differences of the analytic readings of the plane moved
  // by the twist W q_dot is the same with and without the secondary term P z.
  std::mt19937 rng(602);
  std::vector<vpProximityArray> layouts{vpProximityArray::paperMinimal(), vpProximityArray::paperRedundant(),
                                        vpProximityArray(plateSensors(), vpProximityArray::redundantC())};
  const double h = 1e-6;
  for (const vpProximityArray &a : layouts)
    for (auto law : {vpServoProximity::CLASSICAL_PSEUDO_INVERSE, vpServoProximity::NEW_GENERALIZED_INVERSE})
      for (int t = 0; t < 30; ++t) {
        const Config c = randomConfig(a, rng);
        const vpMatrix eJe = randomJacobian(7, rng);
        vpServoProximity task(a);
        task.setLambda(0.8);
        task.setControlLaw(law);
        const vpColVector ds = a.measure(vpPlane(0, 1, 0, 0.2));
        task.setDesiredReadings(ds, vec3(0, 1, 0));
        task.set_eJe(eJe);
        const vpColVector q1 = task.computeJointControlLaw(c.delta, c.n);
        const vpMatrix J = task.getTaskJacobian(), P = task.getI_WpW();
        ASSERT_LT(maxAbs(J * P), 1e-12 * maxAbs(J)) << "J P != 0";
        ASSERT_TRUE(nearVp(P * P, P, 7, 7, 1e-10, 1e-10));  // a projector
        const vpColVector z = randomQ(7, rng) * 2.0;
        const vpColVector q2 = task.secondaryTask(z);
        const vpColVector v1 = eJe * q1, v12 = eJe * (q1 + q2);
        const vpColVector fd1 = (errorAfter(a, c.plane, v1, h, ds) - errorAfter(a, c.plane, v1, -h, ds)) / (2 * h);
        const vpColVector fd12 = (errorAfter(a, c.plane, v12, h, ds) - errorAfter(a, c.plane, v12, -h, ds)) / (2 * h);
        const vpColVector e = task.getError();
        // perfect model: de/dt = -lambda e (M = I), with and without the secondary term
        ASSERT_TRUE(nearVp(fd1, -0.8 * e, 3, 1, 1e-5, 1e-8)) << "config " << t;
        ASSERT_TRUE(nearVp(fd12, fd1, 3, 1, 1e-5, 1e-8)) << "config " << t;
        // the secondary term alone moves F_E (it is not zero) without changing e
        const vpColVector v2 = eJe * q2;
        ASSERT_GT(v2.frobeniusNorm(), 1e-3);
        const vpColVector fd2 = (errorAfter(a, c.plane, v2, h, ds) - errorAfter(a, c.plane, v2, -h, ds)) / (2 * h);
        ASSERT_LT(fd2.frobeniusNorm(), 1e-7 * (1.0 + v2.frobeniusNorm())) << "config " << t;
        // ViSP's two-argument form: -lambda P e2 + P de2dt
        const vpColVector e2 = randomQ(7, rng);
        ASSERT_TRUE(nearVp(task.secondaryTask(e2, z), P * z - 0.8 * (P * e2), 7, 1, 1e-12, 1e-14));
      }
}

TEST(ServoProximityJoint, JointLimitAvoidancePushesAwayFromTheLimit)
{
  std::mt19937 rng(603);
  const vpProximityArray a = vpProximityArray::paperMinimal();
  const Config c = randomConfig(a, rng);
  vpServoProximity task(a);
  task.setDesiredDistance(0.2);
  task.set_eJe(randomJacobian(7, rng));
  const vpColVector qdot = task.computeJointControlLaw(c.delta, c.n);
  const vpMatrix P = task.getI_WpW(), J = task.getTaskJacobian();
  vpColVector qmin(7, -2.0), qmax(7, 2.0), q(7, 0.0), dq(7, 0.0);
  // in the middle of the range: no term
  dq[3] = 0.1;
  EXPECT_LT(task.secondaryTaskJointLimitAvoidance(q, dq, qmin, qmax).frobeniusNorm(), 1e-15);
  for (int side : {+1, -1})
    for (double depth : {0.05, 0.2})  // into the smooth zone (sigmoid), beyond q_l1 (full gain)
    {
      q = 0.0;
      // q_l0 = qmax - 0.1 * 4 = 1.6, q_l1 = 1.6 + 0.1 * 0.3 * 4 = 1.72
      q[3] = side * (1.6 + depth);
      dq = 0.0;
      dq[3] = side * 0.5 * P[3][3];  // moving toward the limit, b = 0.5 < 1
      const vpColVector q2 = task.secondaryTaskJointLimitAvoidance(q, dq, qmin, qmax);
      EXPECT_LT(side * q2[3], 0.0) << "pushes away from the limit";
      const double k = depth > 0.12 ? 1.0 : 1.0 / (1.0 + std::exp(-12.0 * depth / 0.12 + 6.0));
      EXPECT_NEAR(q2[3], -k * 1.7 * dq[3], 1e-12) << "i-th entry -k (1 + lambda_tune) |dq_i| g_i";
      EXPECT_LT(maxAbs(J * vpMatrix(q2)), 1e-12 * (1.0 + q2.frobeniusNorm())) << "in the null space of J";
      // the sum with the primary task moves joint 3 away from the limit faster than the task alone
      dq = qdot;
      if (side * dq[3] > 0 && std::fabs(dq[3]) < P[3][3]) {
        const vpColVector q3 = task.secondaryTaskJointLimitAvoidance(q, dq, qmin, qmax);
        EXPECT_LT(side * (qdot[3] + q3[3]), side * qdot[3]);
      }
    }
  // a ratio b >= 1 does not activate it (vpServo's rule)
  q = 0.0;
  q[3] = 1.9;
  dq = 0.0;
  dq[3] = 2.0 * P[3][3];
  EXPECT_LT(task.secondaryTaskJointLimitAvoidance(q, dq, qmin, qmax).frobeniusNorm(), 1e-15);
}

TEST(ServoProximityJoint, DegenerateInputsThrowTheirCode)
{
  std::mt19937 rng(604);
  const vpProximityArray a = vpProximityArray::paperMinimal();
  const Config c = randomConfig(a, rng);
  vpServoProximity task(a);
  task.setDesiredDistance(0.2);
  vpColVector q;
  EXPECT_EQ(errorCode([&] { task.computeJointControlLaw(c.delta, c.n, q); }), vpProximityException::badParameter);
  EXPECT_EQ(errorCode([&] { task.secondaryTask(vpColVector(7, 0.0)); }), vpProximityException::badParameter);
  EXPECT_EQ(errorCode([&] { task.set_eJe(vpMatrix(5, 7)); }), vpProximityException::badDimension);
  EXPECT_EQ(errorCode([&] { task.set_eJe(vpMatrix(6, 17)); }), vpProximityException::badDimension);
  vpMatrix nanJ = randomJacobian(7, rng);
  nanJ[2][2] = std::nan("");
  EXPECT_EQ(errorCode([&] { task.set_eJe(nanJ); }), vpProximityException::badParameter);
  // rank J < 3: a robot that only translates along x_E and z_E
  vpMatrix eJe(6, 2, 0.0);
  eJe[0][0] = eJe[2][1] = 1.0;
  task.set_eJe(eJe);
  EXPECT_EQ(errorCode([&] { task.computeJointControlLaw(c.delta, c.n, q); }), vpProximityException::degenerateGeometry);
  // rank 3 J but rank W = 5: the classical law works, the new law needs rank W = 6
  task.set_eJe(randomJacobian(5, rng));
  EXPECT_NO_THROW(task.computeJointControlLaw(c.delta, c.n, q));
  EXPECT_EQ(q.size(), 5u);
  task.setControlLaw(vpServoProximity::NEW_GENERALIZED_INVERSE);
  EXPECT_EQ(errorCode([&] { task.computeJointControlLaw(c.delta, c.n, q); }), vpProximityException::degenerateGeometry);
  task.set_eJe(randomJacobian(7, rng));
  task.computeJointControlLaw(c.delta, c.n, q);
  EXPECT_EQ(errorCode([&] { task.secondaryTask(vpColVector(6, 0.0)); }), vpProximityException::badDimension);
  EXPECT_EQ(errorCode([&] { task.secondaryTaskJointLimitAvoidance(q, q, vpColVector(7, 1.0), vpColVector(7, -1.0)); }),
            vpProximityException::badParameter);
  EXPECT_EQ(errorCode([&] { task.secondaryTaskJointLimitAvoidance(q, q, vpColVector(7, -1.0), vpColVector(7, 1.0), 0.7); }),
            vpProximityException::badParameter);
}

// Saturation in the null space: every bound holds; without a bound in the way the command is
// unchanged; with one, the task velocity J q_dot is kept exactly (or scaled, direction kept, when
// no held set keeps it), checked with random Jacobians, commands and limits.
TEST(ServoProximityJoint, JointLimitSaturationHoldsTheBoundsAndKeepsTheTask)
{
  std::mt19937 rng(611);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const vpProximityArray a = vpProximityArray::paperMinimal();
  int kept = 0, scaled = 0, held = 0, dropped = 0;
  for (int t = 0; t < 400; ++t) {
    const Config c = randomConfig(a, rng);
    vpServoProximity task(a);
    task.setDesiredDistance(0.2);
    task.setControlLaw(t % 2 ? vpServoProximity::NEW_GENERALIZED_INVERSE : vpServoProximity::CLASSICAL_PSEUDO_INVERSE);
    task.set_eJe(randomJacobian(7, rng));
    vpColVector qd = task.computeJointControlLaw(c.delta, c.n);
    if (t % 3 == 0) qd += task.secondaryTask(randomQ(7, rng));  // with a secondary task in the null space
    const vpMatrix J = task.getTaskJacobian();
    vpColVector q(7), qmin(7), qmax(7), vmax(7, 0.0);
    const double T = 0.01;
    for (unsigned i = 0; i < 7; ++i) {
      qmin[i] = -2.0;
      qmax[i] = 2.0;
      // some joints near a limit the command moves them toward: the bound T qdot <= distance is active
      const double d = (t % 4 == 0) ? 0.5 : (std::fabs(u(rng)) < 0.4 ? std::fabs(qd[i]) * T * (0.2 + 0.6 * std::fabs(u(rng))) : 1.0);
      q[i] = qd[i] > 0 ? qmax[i] - d : qmin[i] + d;
      vmax[i] = (t % 5 == 0) ? 0.5 * std::fabs(qd[i]) + 1e-3 : 10.0;  // or a velocity bound below the command
    }
    vpColVector qdot;
    const vpServoProximity::JointSaturation r = task.computeJointLimitSaturation(q, qd, qmin, qmax, vmax, T, qdot);
    ASSERT_EQ(qdot.size(), 7u);
    bool anyActive = false;
    for (unsigned i = 0; i < 7; ++i) {
      const double lo = std::max((qmin[i] - q[i]) / T, -vmax[i]), hi = std::min((qmax[i] - q[i]) / T, vmax[i]);
      EXPECT_GE(qdot[i], lo - 1e-9) << "trial " << t << " joint " << i;
      EXPECT_LE(qdot[i], hi + 1e-9) << "trial " << t << " joint " << i;
      anyActive = anyActive || qd[i] > hi || qd[i] < lo;
    }
    const vpColVector xd = J * qd, x = J * qdot;
    EXPECT_GE(r.taskScale, 0.0);
    EXPECT_LE(r.taskScale, 1.0);
    EXPECT_FALSE(r.clamped);  // every joint within its limits here
    EXPECT_LT((x - r.taskScale * xd).frobeniusNorm(), 1e-9 * (1.0 + xd.frobeniusNorm())) << "trial " << t;
    if (r.nullSpaceDropped) ++dropped;
    if (!anyActive) {
      EXPECT_EQ(r.saturated, 0u);
      EXPECT_TRUE(r.taskPreserved());
      EXPECT_LT((qdot - qd).frobeniusNorm(), 1e-12 * (1.0 + qd.frobeniusNorm())) << "unchanged without a bound";
    } else {
      EXPECT_TRUE(r.saturated > 0u || r.nullSpaceDropped) << "trial " << t;
      ++held;
    }
    (r.taskPreserved() ? kept : scaled)++;
  }
  std::printf("SNS: %d of 400 with a bound in the way; task kept in %d, scaled in %d; null-space part dropped in %d\n",
              held, kept, scaled, dropped);
  EXPECT_GT(held, 100);
  EXPECT_GT(scaled, 0);  // the velocity-bound trials cannot keep it at full speed
}

// Everything at rest at its limits: the only admissible velocity is 0 (task scale 0); bad inputs
// throw their codes.
TEST(ServoProximityJoint, JointLimitSaturationAtTheLimitsAndBadInputs)
{
  std::mt19937 rng(612);
  const vpProximityArray a = vpProximityArray::paperMinimal();
  const Config c = randomConfig(a, rng);
  vpServoProximity task(a);
  task.setDesiredDistance(0.2);
  vpColVector qdot, q(7, 0.0), qmin(7, -1.0), qmax(7, 1.0), vmax(7, 1.0);
  EXPECT_EQ(errorCode([&] { task.computeJointLimitSaturation(q, q, qmin, qmax, vmax, 0.01, qdot); }),
            vpProximityException::badParameter);  // before computeJointControlLaw
  task.set_eJe(randomJacobian(7, rng));
  const vpColVector qd = task.computeJointControlLaw(c.delta, c.n);
  for (unsigned i = 0; i < 7; ++i) q[i] = qd[i] > 0 ? 1.0 : -1.0;  // every joint at the limit it moves toward
  const vpServoProximity::JointSaturation r = task.computeJointLimitSaturation(q, qd, qmin, qmax, vmax, 0.01, qdot);
  // no joint moves further toward its limit; the task velocity is a scaled copy of the desired one
  for (unsigned i = 0; i < 7; ++i) EXPECT_LE(qdot[i] * (qd[i] > 0 ? 1.0 : -1.0), 1e-12) << i;
  const vpMatrix J = task.getTaskJacobian();
  const vpColVector xd = J * qd;
  EXPECT_LT((J * qdot - r.taskScale * xd).frobeniusNorm(), 1e-9 * xd.frobeniusNorm());
  EXPECT_LT(r.taskScale, 1.0);  // measured for this seed: qdot_d is not admissible and no other q_dot keeps all of it
  // a joint beyond its limit by more than qdotMax T is brought back at qdotMax, the command clamped
  vpColVector far = q;
  far[0] = qd[0] > 0 ? 1.5 : -1.5;
  const vpServoProximity::JointSaturation rf = task.computeJointLimitSaturation(far, qd, qmin, qmax, vmax, 0.01, qdot);
  EXPECT_EQ(qdot[0], qd[0] > 0 ? -1.0 : 1.0);
  EXPECT_FALSE(rf.taskPreserved());
  EXPECT_EQ(errorCode([&] { task.computeJointLimitSaturation(q, qd, qmin, qmax, vmax, 0.0, qdot); }),
            vpProximityException::badParameter);
  EXPECT_EQ(errorCode([&] { task.computeJointLimitSaturation(q, qd, qmax, qmin, vmax, 0.01, qdot); }),
            vpProximityException::badParameter);
  EXPECT_EQ(errorCode([&] { task.computeJointLimitSaturation(q, qd, qmin, qmax, vpColVector(7, 0.0), 0.01, qdot); }),
            vpProximityException::badParameter);
  vpColVector nanQ = q;
  nanQ[2] = std::nan("");
  EXPECT_EQ(errorCode([&] { task.computeJointLimitSaturation(nanQ, qd, qmin, qmax, vmax, 0.01, qdot); }),
            vpProximityException::badParameter);
  EXPECT_EQ(errorCode([&] { task.computeJointLimitSaturation(vpColVector(6, 0.0), qd, qmin, qmax, vmax, 0.01, qdot); }),
            vpProximityException::badDimension);
}
