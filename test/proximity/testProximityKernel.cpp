// SPDX-License-Identifier: GPL-2.0-or-later
// vpProximityKernel: the one-pass controlStep() against the separate kernels it fuses, the
// compile-time paths of reduce() (C = I through eq. (8); N = 3, 4 unrolled) against a direct
// evaluation of eq. (8)/(11), and the statuses of both on degenerate inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "vpProximityKernel.h"
#include <visp_proximity/vpProximityArray.h>

#include "vpProxTestUtils.h"
#include "vpTestCompare.h"

using namespace vpprox_test;
namespace K = vpProximityKernel;

namespace
{
K::Vec3 toK(const vpColVector &v) { return K::Vec3(v[0], v[1], v[2]); }

// eq. (8)/(11) written out with Eigen, sensor by sensor: the reference of reduce()'s paths.
K::Reduced reduceByDefinition(const K::Geometry &g, const double *delta, const K::Vec3 &n)
{
  K::Reduced r;
  r.n_T = n;
  for (int j = 0; j < g.n; ++j) {
    const double c = n.dot(g.axes.col(j));
    const K::Vec3 m = g.origins.col(j) + delta[j] * g.axes.col(j);
    for (int i = 0; i < 3; ++i) {
      r.beta(i) += -g.C(i, j) / c;
      r.m_beta.col(i) += (-g.C(i, j) / c) * m;
    }
  }
  return r;
}

// The arrays whose paths differ: the minimal array (C = I, eq. (8)), the redundant one (N = 4),
// a random C with N = 3 (unrolled, eq. (11)), and N = 5, 6 (the run-time loop).
std::vector<vpProximityArray> arrays(std::mt19937 &rng)
{
  std::vector<vpProximityArray> a{vpProximityArray::paperMinimal(), vpProximityArray::paperRedundant()};
  a.emplace_back(randomExtrinsics(3, rng), randomC(3, rng));
  a.emplace_back(randomExtrinsics(5, rng), randomC(5, rng));
  a.emplace_back(randomExtrinsics(6, rng), randomC(6, rng));
  return a;
}

::testing::AssertionResult sameReduced(const K::Reduced &a, const K::Reduced &b, double rel)
{
  ::testing::AssertionResult r = nearMatrix(a.beta, b.beta, 3, 1, rel);
  if (!r)
    return r << " (beta)";
  r = nearMatrix(a.m_beta, b.m_beta, 3, 3, rel, rel * b.m_beta.cwiseAbs().maxCoeff());
  if (!r)
    return r << " (m_beta)";
  return nearMatrix(a.n_T, b.n_T, 3, 1, 0.0);
}
}  // namespace

TEST(ProximityKernel, OnlyTheExactIdentityTakesTheEq8Path)
{
  EXPECT_TRUE(vpProximityArray::paperMinimal().geometry().identityC);
  EXPECT_FALSE(vpProximityArray::paperRedundant().geometry().identityC);
  vpMatrix nearlyI(3, 3);
  nearlyI.eye();
  nearlyI[1][2] = 1e-300;
  EXPECT_FALSE(vpProximityArray(vpProximityArray::paperMinimal().getExtrinsics(), nearlyI).geometry().identityC);
}

TEST(ProximityKernel, ReducePathsMatchTheDefinition)
{
  std::mt19937 rng(300);
  for (const vpProximityArray &array : arrays(rng))
    for (int t = 0; t < 200; ++t) {
      const Config c = randomConfig(array, rng);
      K::Reduced r;
      ASSERT_EQ(K::reduce(array.geometry(), c.delta.data, toK(c.n), r), K::Status::Ok);
      ASSERT_TRUE(sameReduced(r, reduceByDefinition(array.geometry(), c.delta.data, toK(c.n)), 1e-13))
          << "N = " << array.size() << ", config " << t;
    }
}

TEST(ProximityKernel, Eq8PathGivesTheBitsOfTheSumOverC)
{
  // C = I: the eq. (11) sums add exact zeros, so leaving them out (eq. (8)) changes no value.
  std::mt19937 rng(301);
  const vpProximityArray array = vpProximityArray::paperMinimal();
  K::Geometry sums = array.geometry();
  sums.identityC = false;  // same C = I, through the sums of eq. (11)
  const vpColVector ds = array.desiredReadings(0.2);
  for (int t = 0; t < 500; ++t) {
    const Config c = randomConfig(array, rng);
    K::Reduced a, b;
    ASSERT_EQ(K::reduce(array.geometry(), c.delta.data, toK(c.n), a), K::Status::Ok);
    ASSERT_EQ(K::reduce(sums, c.delta.data, toK(c.n), b), K::Status::Ok);
    ASSERT_TRUE(sameReduced(a, b, 0.0)) << "config " << t;
    K::Vec3 ea, eb;
    K::taskError(array.geometry(), c.delta.data, ds.data, ea);
    K::taskError(sums, c.delta.data, ds.data, eb);
    ASSERT_TRUE(nearMatrix(ea, eb, 3, 1, 0.0)) << "config " << t;
  }
}

TEST(ProximityKernel, ControlStepMatchesTheSeparateKernels)
{
  std::mt19937 rng(302);
  for (const vpProximityArray &array : arrays(rng)) {
    const K::Geometry &g = array.geometry();
    const vpColVector ds = array.desiredReadings(0.2);
    for (int t = 0; t < 200; ++t) {
      const Config c = randomConfig(array, rng);
      const Config at = randomConfig(array, rng);  // L_e taken at other readings (vpServo::DESIRED)
      const K::Vec3 n = toK(c.n);
      K::Step s;
      int bad = -1;
      ASSERT_EQ(K::controlStep(g, at.delta.data, c.delta.data, ds.data, n, s, &bad), K::Status::Ok);
      EXPECT_EQ(bad, -1);

      K::Reduced r;
      ASSERT_EQ(K::reduce(g, at.delta.data, n, r), K::Status::Ok);
      K::Vec3 e;
      K::taskError(g, c.delta.data, ds.data, e);
      K::Mat36 L;
      K::interaction(r, L);
      K::Mat63 Lm, Lp;
      double l = 0.0;
      ASSERT_EQ(K::generalizedInverse(r, Lm, &l), K::Status::Ok);
      K::pseudoInverseFromGeneralized(n, Lm, Lp);

      // the same operations in the same order: the same bits
      ASSERT_TRUE(sameReduced(s.reduced, r, 0.0)) << "N = " << g.n << ", config " << t;
      ASSERT_TRUE(nearMatrix(s.e, e, 3, 1, 0.0));
      ASSERT_TRUE(nearMatrix(s.L, L, 3, 6, 0.0));
      ASSERT_TRUE(nearMatrix(s.Lminus, Lm, 6, 3, 0.0));
      EXPECT_EQ(s.l, l);
      // L^+'s top block from t_j / l instead of n_T . L^-_j: equal up to rounding
      ASSERT_TRUE(nearMatrix(s.Lplus, Lp, 6, 3, 1e-13, 1e-13 * Lp.cwiseAbs().maxCoeff()))
          << "N = " << g.n << ", config " << t;
      // and the Moore-Penrose pseudo-inverse of L (rank 3): L L^+ = I, L^+ L symmetric
      ASSERT_TRUE(nearMatrix(L * s.Lplus, K::Mat3::Identity(), 3, 3, 0.0, 1e-12));
      const K::Mat6 PL = s.Lplus * L;
      ASSERT_TRUE(nearMatrix(PL, PL.transpose(), 6, 6, 0.0, 1e-12));
    }
  }
}

TEST(ProximityKernel, ControlStepFailsAsTheSeparateKernels)
{
  std::mt19937 rng(303);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const vpProximityArray &array : arrays(rng)) {
    const K::Geometry &g = array.geometry();
    const vpColVector ds = array.desiredReadings(0.2);
    const Config c = randomConfig(array, rng);
    const K::Vec3 n = toK(c.n);
    auto expectSame = [&](const double *delta, const K::Vec3 &nT, K::Status expected, int expectedBad) {
      K::Step s;
      K::Reduced r;
      int badStep = -1, badReduce = -1;
      EXPECT_EQ(K::controlStep(g, delta, delta, ds.data, nT, s, &badStep), expected) << "N = " << g.n;
      EXPECT_EQ(K::reduce(g, delta, nT, r, &badReduce), expected) << "N = " << g.n;
      EXPECT_EQ(badStep, expectedBad) << "N = " << g.n;
      EXPECT_EQ(badReduce, expectedBad) << "N = " << g.n;
    };
    for (int j = 0; j < g.n; ++j) {
      vpColVector d = c.delta;
      d[static_cast<unsigned int>(j)] = nan;
      expectSame(d.data, n, K::Status::NonFinite, j);
    }
    expectSame(c.delta.data, 1.01 * n, K::Status::InvalidNormal, -1);
    expectSame(c.delta.data, K::Vec3(nan, 0.0, 1.0), K::Status::InvalidNormal, -1);
    // a normal that every axis n_Sj = (cos a, sin a, 0) is orthogonal to: the first sensor fails
    expectSame(c.delta.data, K::Vec3(0.0, 0.0, 1.0), K::Status::SensorNotFacing, 0);
  }
}

TEST(ProximityKernel, ControlStepReportsSingularAsGeneralizedInverse)
{
  // The three rays meet on the plane y = -0.2: every hit is the same point, l = 0 (rank 1).
  const vpProximityArray array = convergingArray();
  Config c;
  c.plane = convergingPlane();
  c.n = vec3(0, 1, 0);
  c.delta = array.measure(c.plane);
  const vpColVector ds = array.desiredReadings(0.2);
  K::Step s;
  ASSERT_EQ(K::controlStep(array.geometry(), c.delta.data, c.delta.data, ds.data, toK(c.n), s), K::Status::Singular);
  K::Reduced r;
  ASSERT_EQ(K::reduce(array.geometry(), c.delta.data, toK(c.n), r), K::Status::Ok);
  K::Mat63 Lm;
  EXPECT_EQ(K::generalizedInverse(r, Lm), K::Status::Singular);
  EXPECT_TRUE(s.Lminus.isZero(0.0));
  EXPECT_TRUE(s.Lplus.isZero(0.0));
}
