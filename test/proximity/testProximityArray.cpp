// vpProximityArray: Table I readings, L_e (eq. 7-8, 10-11) against central finite differences of
// the ray/plane readings under a motion exp(v t) of F_E, construction checks.
#include <gtest/gtest.h>

#include <functional>
#include <random>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpProximityException.h>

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

// d(C delta)/dt along v by central differences, compared with L_e v, over random configurations.
void checkLeAgainstFiniteDifferences(const vpProximityArray &array, std::mt19937 &rng, int trials)
{
  std::uniform_real_distribution<double> Uv(-1.0, 1.0);
  const double h = 1e-6;
  for (int t = 0; t < trials; ++t) {
    const Config c = randomConfig(array, rng);
    const vpMatrix L = array.interactionMatrix(c.delta, c.n);
    for (int dir = 0; dir < 3; ++dir) {
      vpColVector v(6);
      for (unsigned int k = 0; k < 6; ++k)
        v[k] = Uv(rng);
      const vpColVector dp = array.measure(movePlane(c.plane, v, h));
      const vpColVector dm = array.measure(movePlane(c.plane, v, -h));
      const vpColVector fd = array.getC() * (dp - dm) / (2.0 * h);
      const vpColVector Lv = L * v;
      for (unsigned int i = 0; i < 3; ++i)
        ASSERT_NEAR(Lv[i], fd[i], 1e-7 * (1.0 + std::fabs(fd[i]))) << "trial " << t << " row " << i;
    }
  }
}
}  // namespace

TEST(ProximityArray, TableIDesiredReadings)
{
  // Plane y = -0.2: delta_i = -r - 0.2 / sin(alpha_i) (hand computation).
  const vpProximityArray a = vpProximityArray::paperMinimal();
  const vpColVector d = a.desiredReadings(0.2);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_NEAR(d[0], -0.07 - 0.2 / std::sin(vpMath::rad(250.0)), 1e-15);
  EXPECT_NEAR(d[1], -0.07 - 0.2 / std::sin(vpMath::rad(290.0)), 1e-15);
  EXPECT_NEAR(d[2], 0.13, 1e-15);
  EXPECT_NEAR(a.getExtrinsics()[2].d, -0.055, 0.0);
  const vpProximityArray r = vpProximityArray::paperRedundant();
  ASSERT_EQ(r.size(), 4u);
  EXPECT_NEAR(r.getExtrinsics()[2].alpha, vpMath::rad(250.0), 1e-15);
  EXPECT_NEAR(r.getExtrinsics()[3].d, -0.055, 0.0);
  EXPECT_EQ(r.getC()[0][1], -1.0);
  EXPECT_EQ(r.getC()[1][2], -1.0);
}

TEST(ProximityArray, InteractionIsCTimesStackedSensorRows)
{
  // eq. (10): L_e = C [L_Si(E)] with L_Si(E) the sensor screws shifted to the origin of F_E (eq. 5).
  std::mt19937 rng(7);
  const vpProximityArray a = vpProximityArray::paperRedundant();
  for (int t = 0; t < 20; ++t) {
    const Config c = randomConfig(a, rng);
    vpMatrix stack(a.size(), 6);
    for (unsigned int i = 0; i < a.size(); ++i) {
      const vpRowVector row = a.getSensor(i).interactionAt(c.delta[i], c.n, vec3(0, 0, 0));
      for (unsigned int k = 0; k < 6; ++k)
        stack[i][k] = row[k];
    }
    const vpMatrix expected = a.getC() * stack;
    EXPECT_TRUE(nearVp(a.interactionMatrix(c.delta, c.n), expected, 3, 6, 1e-12, 1e-14));
  }
}

TEST(ProximityArray, LeMatchesFiniteDifferencesMinimal)
{
  std::mt19937 rng(1);
  checkLeAgainstFiniteDifferences(vpProximityArray::paperMinimal(), rng, 200);
}

TEST(ProximityArray, LeMatchesFiniteDifferencesRedundant)
{
  std::mt19937 rng(2);
  checkLeAgainstFiniteDifferences(vpProximityArray::paperRedundant(), rng, 200);
}

TEST(ProximityArray, LeMatchesFiniteDifferencesRandomCAndPerturbedExtrinsics)
{
  std::mt19937 rng(3);
  for (int k = 0; k < 20; ++k) {
    const vpProximityArray a(perturb(randomExtrinsics(5, rng), rng), randomC(5, rng));
    checkLeAgainstFiniteDifferences(a, rng, 10);
  }
}

TEST(ProximityArray, BadConstructionThrows)
{
  const auto x3 = vpProximityArray::paperMinimal().getExtrinsics();
  const auto x4 = vpProximityArray::paperRedundant().getExtrinsics();
  EXPECT_EQ(errorCode([&] { vpProximityArray({x3[0], x3[1]}); }), vpProximityException::badDimension);
  EXPECT_EQ(errorCode([&] { vpProximityArray a(x4); }), vpProximityException::badDimension);
  vpMatrix C = vpProximityArray::redundantC();
  for (unsigned int j = 0; j < 4; ++j)
    C[2][j] = C[0][j];  // rank 2
  EXPECT_EQ(errorCode([&] { vpProximityArray(x4, C); }), vpProximityException::badCombination);
  EXPECT_EQ(errorCode([&] { vpProximityArray(x4, vpMatrix(3, 3, 1.0)); }), vpProximityException::badCombination);
  auto bad = x3;
  bad[1].r = -0.07;
  EXPECT_EQ(errorCode([&] { vpProximityArray a(bad); }), vpProximityException::badParameter);
  bad = x3;
  bad[0].alpha = std::nan("");
  EXPECT_EQ(errorCode([&] { vpProximityArray a(bad); }), vpProximityException::badParameter);
  const vpProximityArray a = vpProximityArray::paperMinimal();
  EXPECT_EQ(errorCode([&] { a.desiredReadings(0.0); }), vpProximityException::badParameter);
  EXPECT_EQ(errorCode([&] { a.desiredReadings(-0.2); }), vpProximityException::badParameter);
  EXPECT_EQ(errorCode([&] { a.measure(vpPlane(0, -1, 0, 0.2)); }), vpProximityException::noIntersection);
  EXPECT_EQ(errorCode([&] { a.interactionMatrix(vpColVector(4, 0.1), vec3(0, 1, 0)); }),
            vpProximityException::badDimension);
  EXPECT_EQ(errorCode([&] { a.interactionMatrix(vpColVector(3, 0.1), vec3(0, 1.1, 0)); }),
            vpProximityException::invalidNormal);
  EXPECT_EQ(errorCode([&] { a.interactionMatrix(vpColVector(3, 0.1), vec3(0, 0, 1)); }),
            vpProximityException::sensorNotFacing);
}
