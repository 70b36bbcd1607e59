// vpServoProximity: closed-form L^+ = P L^- (eq. 19-21) against the SVD pseudo-inverse, the
// generalized-inverse properties (eq. 24-27), the paper's sanity check, degenerate inputs.
#include <gtest/gtest.h>

#include <functional>
#include <random>

#include <visp_proximity/vpProximityException.h>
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

  // l = 0: three sensors on one radial line (same alpha, same d): the m_Si are collinear, rank 2.
  const vpProximityArray line({{0.05, 0.05, vpMath::rad(270.0)}, {0.07, 0.05, vpMath::rad(270.0)},
                               {0.09, 0.05, vpMath::rad(270.0)}});
  vpServoProximity t2(line);
  t2.setDesiredDistance(0.2);
  const vpColVector n = vec3(0.2, 0.9, 0.1).normalize();
  const vpColVector dl = line.measure(vpPlane(n[0], n[1], n[2], 0.3));
  EXPECT_EQ(errorCode([&] { t2.computeControlLaw(dl, n, v); }), vpProximityException::degenerateGeometry);
}

TEST(ServoProximity, OutputIsFiniteOrThrows)
{
  // Random (often inconsistent) readings and unit normals: every step either throws a
  // vpProximityException or returns a finite velocity.
  std::mt19937 rng(300);
  std::uniform_real_distribution<double> Ud(-2.0, 2.0), Un(-1.0, 1.0), Ue(-12.0, 3.0);
  int thrown = 0, finite = 0;
  for (int t = 0; t < 20000; ++t) {
    const vpProximityArray a = (t % 2) ? vpProximityArray::paperRedundant() : vpProximityArray::paperMinimal();
    vpServoProximity task(a);
    task.setDesiredDistance(0.2);
    task.setControlLaw((t % 4) < 2 ? vpServoProximity::CLASSICAL_PSEUDO_INVERSE
                                   : vpServoProximity::NEW_GENERALIZED_INVERSE);
    vpColVector delta(a.size());
    for (unsigned int i = 0; i < a.size(); ++i)
      delta[i] = Ud(rng) * std::pow(10.0, Ue(rng));
    vpColVector n = vec3(Un(rng), Un(rng), Un(rng));
    if (n.frobeniusNorm() < 1e-3)
      continue;
    n.normalize();
    try {
      vpColVector v(6);
      task.computeControlLaw(delta, n, v);
      for (unsigned int k = 0; k < 6; ++k)
        ASSERT_TRUE(std::isfinite(v[k]));
      ++finite;
    } catch (const vpProximityException &) {
      ++thrown;
    }
  }
  EXPECT_GT(finite, 1000);
  EXPECT_GT(thrown, 1000);
}
