// SPDX-License-Identifier: GPL-2.0-or-later
// vpProximityArray: Table I readings, L_e (eq. 7-8, 10-11) against central finite differences of
// the ray/plane readings under a motion exp(v t) of F_E, construction checks.
#include <gtest/gtest.h>

#include <functional>
#include <algorithm>
#include <random>

#include <visp_proximity/vpProximityArray.h>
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

// ---------------------------------------------------------------- any sensor layout
namespace
{
// The non-ring layouts of the tests: a flat plate (minimal, with eq. (9)'s C, with a random C),
// the prototype-like layout, and random layouts of 3 to 8 sensors.
std::vector<vpProximityArray> nonRingArrays(std::mt19937 &rng)
{
  std::vector<vpProximityArray> a;
  const std::vector<vpThinFieldSensor> plate = plateSensors();
  a.emplace_back(std::vector<vpThinFieldSensor>(plate.begin(), plate.begin() + 3));
  a.emplace_back(plate, vpProximityArray::redundantC());
  a.emplace_back(plate, randomC(4, rng));
  a.emplace_back(prototypeSensors(), vpProximityArray::redundantC());
  a.emplace_back(randomLayout(3, rng));
  for (unsigned int n = 3; n <= 8; ++n)
    a.emplace_back(randomLayout(n, rng), randomC(n, rng));
  return a;
}
}  // namespace

TEST(ProximityArray, RingConstructorEqualsTheSensorConstructorBitForBit)
{
  // The paper's arrays through the ring constructor keep their geometry; the same sensors given
  // as a list give the same bits (eq. (8): S = (r cos a, r sin a, d), n_S = (cos a, sin a, 0)).
  for (const vpProximityArray &ring : {vpProximityArray::paperMinimal(), vpProximityArray::paperRedundant()}) {
    EXPECT_TRUE(ring.isRingArray());
    const vpProximityArray list(ring.getSensors(), ring.getC());
    EXPECT_FALSE(list.isRingArray());
    EXPECT_EQ(errorCode([&] { list.getExtrinsics(); }), vpProximityException::badParameter);
    const auto &g = ring.geometry(), &h = list.geometry();
    ASSERT_EQ(g.n, h.n);
    EXPECT_EQ(g.identityC, h.identityC);
    for (int j = 0; j < g.n; ++j) {
      const vpRingExtrinsics &x = ring.getExtrinsics()[static_cast<std::size_t>(j)];
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(g.origins(k, j), h.origins(k, j));
        EXPECT_EQ(g.axes(k, j), h.axes(k, j));
        EXPECT_EQ(g.C(k, j), h.C(k, j));
      }
      EXPECT_EQ(g.origins(0, j), x.r * std::cos(x.alpha));
      EXPECT_EQ(g.origins(1, j), x.r * std::sin(x.alpha));
      EXPECT_EQ(g.origins(2, j), x.d);
      EXPECT_EQ(g.axes(2, j), 0.0);
    }
    std::mt19937 rng(8);
    for (int t = 0; t < 50; ++t) {
      const Config c = randomConfig(ring, rng);
      EXPECT_TRUE(nearVp(ring.interactionMatrix(c.delta, c.n), list.interactionMatrix(c.delta, c.n), 3, 6, 0.0, 0.0));
    }
  }
}

TEST(ProximityArray, FacingMarginOfThePaperArrays)
{
  // Axes at 250, 290 (and 270) deg in the x-y plane: the hull point nearest 0 is the middle of the
  // 250-290 chord, (0, -cos 20 deg, 0); the best facing normal is (0, 1, 0).
  for (const vpProximityArray &a : {vpProximityArray::paperMinimal(), vpProximityArray::paperRedundant()}) {
    EXPECT_NEAR(a.getFacingMargin(), std::cos(vpMath::rad(20.0)), 1e-9);
    EXPECT_TRUE(nearVp(a.getFacingNormal(), vec3(0, 1, 0), 3, 1, 0.0, 1e-6));
  }
  // The margin is reached: min_i (-n* . n_Si) equals it, and no sampled normal does better.
  std::mt19937 rng(9);
  for (int t = 0; t < 20; ++t) {
    const vpProximityArray a(randomLayout(6, rng), randomC(6, rng));
    const vpColVector &n = a.getFacingNormal();
    double m = 1e9;
    for (const vpThinFieldSensor &s : a.getSensors())
      m = std::min(m, -vpColVector::dotProd(n, s.getAxis()));
    EXPECT_NEAR(m, a.getFacingMargin(), 1e-12);
    for (int k = 0; k < 2000; ++k) {
      const vpColVector nk = tiltedFrom(n, 20.0 * std::uniform_real_distribution<double>(0.0, 1.0)(rng),
                                        std::uniform_real_distribution<double>(0.0, 2 * M_PI)(rng));
      double mk = 1e9;
      for (const vpThinFieldSensor &s : a.getSensors())
        mk = std::min(mk, -vpColVector::dotProd(nk, s.getAxis()));
      ASSERT_LE(mk, a.getFacingMargin() + 1e-9) << "layout " << t;
    }
  }
}

TEST(ProximityArray, LayoutValidationNamesTheError)
{
  const std::vector<vpThinFieldSensor> plate = plateSensors();
  // an axis that is not unit (a default-constructed sensor has the zero axis)
  std::vector<vpThinFieldSensor> s = plate;
  s[2] = vpThinFieldSensor();
  EXPECT_EQ(errorCode([&] { vpProximityArray(s, vpProximityArray::redundantC()); }), vpProximityException::axisNotUnit);
  // axes that cannot all face one plane: two opposite axes (0 on the hull's segment), and three
  // axes at 120 deg in the x-y plane (0 inside their triangle)
  s = plate;
  s[1] = vpThinFieldSensor(vec3(0, 0, 0), vec3(0, 1, 0));
  EXPECT_EQ(errorCode([&] { vpProximityArray(s, vpProximityArray::redundantC()); }), vpProximityException::noFacingPlane);
  std::vector<vpThinFieldSensor> star;
  for (double a : {90.0, 210.0, 330.0})
    star.push_back(vpThinFieldSensor::fromRing(0.07, a > 200 ? 0.05 : -0.05, vpMath::rad(a)));
  EXPECT_EQ(errorCode([&] { vpProximityArray a(star); }), vpProximityException::noFacingPlane);
  const std::vector<vpRingExtrinsics> starRings{{0.07, -0.05, vpMath::rad(90.0)}, {0.07, 0.05, vpMath::rad(210.0)},
                                                {0.07, 0.05, vpMath::rad(330.0)}};
  EXPECT_EQ(errorCode([&] { vpProximityArray a(starRings); }), vpProximityException::noFacingPlane);
  // axes in a half-space but only just: all at 90 deg from (0, 1, 0) cannot face a plane with margin
  std::vector<vpThinFieldSensor> flat;
  for (double a : {0.0, 90.0, 180.0})
    flat.push_back(vpThinFieldSensor(vec3(0, 0, 0.01 * a / 90.0), vec3(std::cos(vpMath::rad(a)), 0, -std::sin(vpMath::rad(a)))));
  EXPECT_EQ(errorCode([&] { vpProximityArray a(flat); }), vpProximityException::noFacingPlane);
  // rank < 3 of L_e: rays in one plane (one ring, one height: the hits are always collinear)
  const std::vector<vpRingExtrinsics> oneRing{{0.07, 0.05, vpMath::rad(250.0)}, {0.07, 0.05, vpMath::rad(270.0)},
                                              {0.07, 0.05, vpMath::rad(290.0)}};
  EXPECT_EQ(errorCode([&] { vpProximityArray a(oneRing); }), vpProximityException::degenerateGeometry);
  // rank < 3 of L_e: the same alpha on three heights (parallel rays from origins on a line)
  const std::vector<vpRingExtrinsics> sameAlpha{{0.07, 0.05, vpMath::rad(270.0)}, {0.07, 0.0, vpMath::rad(270.0)},
                                                {0.07, -0.05, vpMath::rad(270.0)}};
  EXPECT_EQ(errorCode([&] { vpProximityArray a(sameAlpha); }), vpProximityException::degenerateGeometry);
  // rank 3 of C alone is not enough: C of rank 3 that only combines two distinct sensors
  std::vector<vpThinFieldSensor> dup = plate;
  dup[2] = dup[0];
  dup[3] = dup[1];
  vpMatrix Cdup(3, 4, 0.0);
  Cdup[0][0] = Cdup[1][1] = Cdup[2][2] = 1.0;
  Cdup[2][3] = 1.0;
  EXPECT_EQ(errorCode([&] { vpProximityArray(dup, Cdup); }), vpProximityException::degenerateGeometry);
  // rank < 3 of C, wrong sizes, non-finite origin
  vpMatrix C2 = vpProximityArray::redundantC();
  for (unsigned int j = 0; j < 4; ++j)
    C2[2][j] = C2[0][j];
  EXPECT_EQ(errorCode([&] { vpProximityArray(plate, C2); }), vpProximityException::badCombination);
  EXPECT_EQ(errorCode([&] { vpProximityArray a(plate); }), vpProximityException::badDimension);
  EXPECT_EQ(errorCode([&] { vpProximityArray(std::vector<vpThinFieldSensor>(plate.begin(), plate.begin() + 2), vpMatrix(3, 2, 1.0)); }),
            vpProximityException::badDimension);
  // messages name the sensor
  try {
    s = plate;
    s[2] = vpThinFieldSensor();
    vpProximityArray(s, vpProximityArray::redundantC());
  } catch (const vpProximityException &e) {
    EXPECT_NE(e.getStringMessage().find("sensor 3"), std::string::npos) << e.getStringMessage();
  }
  // withSensors keeps C and validates
  const vpProximityArray a(plate, vpProximityArray::redundantC());
  EXPECT_TRUE(nearVp(a.withSensors(plateSensors(0.1, 5.0)).getC(), a.getC(), 3, 4, 0.0, 0.0));
  EXPECT_EQ(errorCode([&] { a.withSensors(star); }), vpProximityException::badDimension);
}

TEST(ProximityArray, LeMatchesFiniteDifferencesOnNonRingLayouts)
{
  std::mt19937 rng(10);
  for (const vpProximityArray &a : nonRingArrays(rng))
    checkLeAgainstFiniteDifferences(a, rng, 30);
}

TEST(ProximityArray, ClosedFormInversesOnNonRingLayouts)
{
  // eq. (19)-(21) against the SVD pseudo-inverse, and the defining properties of the generalized
  // inverse (eq. (24)-(26)) and of the pseudo-inverse (Moore-Penrose), on every non-ring layout.
  std::mt19937 rng(11);
  for (const vpProximityArray &a : nonRingArrays(rng)) {
    vpServoProximity task(a);
    task.setDesiredReadings(a.measure(vpPlane(0, 1, 0, 0.2)));
    for (int t = 0; t < 30; ++t) {
      const Config c = randomConfig(a, rng);
      task.computeControlLaw(c.delta, c.n);
      const vpMatrix L = task.getInteractionMatrix();
      const vpMatrix Lp = task.getInverse(), Lm = task.getGeneralizedInverse();
      const vpMatrix Lsvd = L.pseudoInverse(1e-12);
      ASSERT_TRUE(nearVp(Lp, Lsvd, 6, 3, 1e-8, 1e-8 * maxAbs(Lsvd))) << "N = " << a.size() << ", config " << t;
      const double sL = maxAbs(L), sM = maxAbs(Lm);
      ASSERT_TRUE(nearVp(L * Lm * L, L, 3, 6, 1e-9, 1e-9 * sL));            // eq. (24)
      ASSERT_TRUE(nearVp(Lm * L * Lm, Lm, 6, 3, 1e-9, 1e-9 * sM));          // eq. (25)
      ASSERT_TRUE(nearVp((L * Lm).t(), L * Lm, 3, 3, 1e-9, 1e-9));          // eq. (26)
      ASSERT_TRUE(nearVp((Lp * L).t(), Lp * L, 6, 6, 1e-9, 1e-9));          // L^+ L symmetric
    }
  }
}
