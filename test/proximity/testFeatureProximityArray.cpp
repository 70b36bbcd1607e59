// SPDX-License-Identifier: GPL-2.0-or-later
// vpFeatureProximityArray inside ViSP's vpServo gives the velocity of vpServoProximity's classical law.
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include <visp3/vs/vpServo.h>

#include <visp_proximity/vpFeatureProximityArray.h>
#include <visp_proximity/vpProximityException.h>
#include <visp_proximity/vpServoProximity.h>

#include "vpProxTestUtils.h"

using namespace vpprox_test;

namespace
{
void compareWithVpServo(const vpProximityArray &a, vpServo::vpServoIteractionMatrixType vpAt,
                        vpServoProximity::vpInteractionAt ourAt, std::mt19937 &rng, int n)
{
  const double lambda = 0.8;
  const vpColVector delta_star = a.desiredReadings(0.2);
  for (int t = 0; t < n; ++t) {
    const Config c = randomConfig(a, rng);
    // With DESIRED both evaluate L_e at delta* and the same normal (here the current estimate).
    vpFeatureProximityArray s(a), s_star(a);
    s.buildFrom(c.delta, c.n);
    s_star.buildFrom(delta_star, c.n);
    vpServo task;
    task.setServo(vpServo::EYEINHAND_CAMERA);
    task.setInteractionMatrixType(vpAt, vpServo::PSEUDO_INVERSE);
    task.setLambda(lambda);
    task.addFeature(s, s_star);
    const vpColVector v_visp = task.computeControlLaw();

    vpServoProximity ours(a);
    ours.setLambda(lambda);
    ours.setControlLaw(vpServoProximity::CLASSICAL_PSEUDO_INVERSE);
    ours.setInteractionMatrixType(ourAt);
    ours.setDesiredReadings(delta_star);
    const vpColVector v = ours.computeControlLaw(c.delta, c.n);
    ASSERT_TRUE(nearVp(v, v_visp, 6, 1, 1e-9, 1e-9 * v_visp.frobeniusNorm())) << "config " << t;
    ASSERT_TRUE(nearVp(task.getError(), ours.getError(), 3, 1, 1e-12, 1e-15));
  }
}
}  // namespace

TEST(FeatureProximityArray, VpServoCurrentEqualsServoProximityClassical)
{
  std::mt19937 rng(400);
  compareWithVpServo(vpProximityArray::paperMinimal(), vpServo::CURRENT, vpServoProximity::CURRENT, rng, 200);
  compareWithVpServo(vpProximityArray::paperRedundant(), vpServo::CURRENT, vpServoProximity::CURRENT, rng, 200);
}

TEST(FeatureProximityArray, VpServoDesiredEqualsServoProximityClassical)
{
  std::mt19937 rng(401);
  compareWithVpServo(vpProximityArray::paperMinimal(), vpServo::DESIRED, vpServoProximity::DESIRED, rng, 200);
  compareWithVpServo(vpProximityArray::paperRedundant(), vpServo::DESIRED, vpServoProximity::DESIRED, rng, 200);
}

TEST(FeatureProximityArray, FeatureInterfaceAndSelection)
{
  const vpProximityArray a = vpProximityArray::paperRedundant();
  vpFeatureProximityArray s(a), s_star(a);
  EXPECT_EQ(s.getDimension(), 3u);
  EXPECT_THROW(s.interaction(), vpProximityException);  // buildFrom not called
  const vpColVector n = vec3(0.1, 0.99, 0.0).normalize();
  const vpColVector d = a.measure(vpPlane(n[0], n[1], n[2], 0.35));
  s.buildFrom(d, n);
  s_star.buildFrom(a.desiredReadings(0.2), vec3(0, 1, 0));
  const vpMatrix L = s.interaction();
  EXPECT_TRUE(nearVp(L, a.interactionMatrix(d, n), 3, 6, 0.0, 0.0));
  const vpMatrix L2 = s.interaction(vpBasicFeature::FEATURE_LINE[2]);
  ASSERT_EQ(L2.getRows(), 1u);
  for (unsigned int k = 0; k < 6; ++k)
    EXPECT_EQ(L2[0][k], L[2][k]);
  const vpColVector e = s.error(s_star);
  EXPECT_TRUE(nearVp(e, a.error(d, a.desiredReadings(0.2)), 3, 1, 1e-14, 1e-15));
  const vpColVector e1 = s.error(s_star, vpBasicFeature::FEATURE_LINE[1]);
  ASSERT_EQ(e1.size(), 1u);
  EXPECT_DOUBLE_EQ(e1[0], e[1]);
  std::unique_ptr<vpFeatureProximityArray> dup(s.duplicate());
  EXPECT_TRUE(nearVp(dup->interaction(), L, 3, 6, 0.0, 0.0));
  EXPECT_TRUE(nearVp(dup->get_s(), s.get_s(), 3, 1, 0.0, 0.0));
  EXPECT_THROW(s.buildFrom(vpColVector(3, 0.1), n), vpProximityException);
}

TEST(FeatureProximityArray, VpServoDesiredWithTheDesiredNormal)
{
  // vpServo::DESIRED evaluates L(s*) of the desired feature, built from (delta*, n*_T); so does
  // vpServoProximity::DESIRED with setDesiredReadings(delta*, n*_T), whatever the current normal.
  std::mt19937 rng(402);
  for (const vpProximityArray &a : {vpProximityArray::paperMinimal(), vpProximityArray::paperRedundant()})
    for (int t = 0; t < 200; ++t) {
      const Config star = randomConfig(a, rng, 20.0), c = randomConfig(a, rng);
      vpFeatureProximityArray s(a), s_star(a);
      s.buildFrom(c.delta, c.n);
      s_star.buildFrom(star.delta, star.n);
      vpServo task;
      task.setServo(vpServo::EYEINHAND_CAMERA);
      task.setInteractionMatrixType(vpServo::DESIRED, vpServo::PSEUDO_INVERSE);
      task.setLambda(0.8);
      task.addFeature(s, s_star);
      const vpColVector v_visp = task.computeControlLaw();

      vpServoProximity ours(a);
      ours.setLambda(0.8);
      ours.setInteractionMatrixType(vpServoProximity::DESIRED);
      ours.setDesiredReadings(star.delta, star.n);
      const vpColVector v = ours.computeControlLaw(c.delta, c.n);
      ASSERT_TRUE(nearVp(v, v_visp, 6, 1, 1e-12, 1e-12 * v_visp.frobeniusNorm())) << "config " << t;
    }
  // setDesiredDistance stores the paper's desired normal (0, 1, 0)
  vpServoProximity t(vpProximityArray::paperMinimal());
  t.setDesiredDistance(0.2);
  EXPECT_TRUE(t.hasDesiredNormal());
  EXPECT_EQ(t.getDesiredNormal()(1), 1.0);
  t.setDesiredReadings(vpProximityArray::paperMinimal().desiredReadings(0.2));
  EXPECT_FALSE(t.hasDesiredNormal());
  EXPECT_THROW(t.setDesiredReadings(vpProximityArray::paperMinimal().desiredReadings(0.2), vec3(0, 2, 0)),
               vpProximityException);
}
