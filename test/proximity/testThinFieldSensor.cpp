// SPDX-License-Identifier: GPL-2.0-or-later
// vpThinFieldSensor: readings against hand-computed ray/plane values, L_S (eq. 3-4) and the
// shifting law (eq. 5) against central finite differences of the geometric reading.
#include <gtest/gtest.h>

#include <random>

#include <visp_proximity/vpProximityException.h>
#include <visp_proximity/vpThinFieldSensor.h>

#include "vpProxTestUtils.h"
#include "vpTestCompare.h"

using namespace vpprox_test;

TEST(ThinFieldSensor, MeasureMatchesHandComputedValue)
{
  // Sensor at 250 deg on ring 1 of Table I, plane y = -0.2: delta = -r - 0.2 / sin(alpha).
  const double a = vpMath::rad(250.0);
  const vpThinFieldSensor s = vpThinFieldSensor::fromRing(0.07, 0.055, a);
  const std::optional<double> d = s.measure(vpPlane(0, 1, 0, 0.2));
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(*d, -0.07 - 0.2 / std::sin(a), 1e-15);
  // The plane behind the sensor (y = +0.2 with n toward the sensor = (0,-1,0)): no hit.
  EXPECT_FALSE(s.measure(vpPlane(0, -1, 0, 0.2)).has_value());
  // A ray parallel to the plane: no hit.
  EXPECT_FALSE(vpThinFieldSensor::fromRing(0.07, 0.0, 0.0).measure(vpPlane(0, 1, 0, 0.2)).has_value());
}

TEST(ThinFieldSensor, InteractionMatchesFiniteDifferences)
{
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> Ua(240.0, 300.0), Ur(0.03, 0.1), Ud(-0.08, 0.08), Uv(-1.0, 1.0);
  const double h = 1e-6;
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const vpThinFieldSensor s = vpThinFieldSensor::fromRing(Ur(rng), Ud(rng), vpMath::rad(Ua(rng)));
    const vpColVector n = randomNormal(rng);
    const vpPlane plane(n[0], n[1], n[2], 0.1 + 0.5 * (Uv(rng) + 1.0) / 2.0);
    const std::optional<double> d0 = s.measure(plane);
    if (!d0 || vpColVector::dotProd(n, s.getAxis()) > -0.05)
      continue;
    vpColVector v(6);
    for (unsigned int k = 0; k < 6; ++k)
      v[k] = Uv(rng);
    const std::optional<double> dp = s.measure(movePlane(plane, v, h)), dm = s.measure(movePlane(plane, v, -h));
    ASSERT_TRUE(dp && dm);
    const double fd = (*dp - *dm) / (2.0 * h);
    // eq. (5): L_S evaluated at the origin of F_E relates delta_dot to the velocity of F_E.
    const vpRowVector LE = s.interactionAt(*d0, n, vec3(0, 0, 0));
    EXPECT_NEAR(LE * v, fd, 1e-7 * (1.0 + std::fabs(fd))) << "trial " << trial;
    // eq. (3)-(4): L_S at S relates delta_dot to the velocity of S (v_E + omega x S, omega).
    const vpColVector w = vec3(v[3], v[4], v[5]);
    const vpColVector vS = vec3(v[0], v[1], v[2]) + vpColVector::crossProd(w, s.getOrigin());
    vpColVector vs6(6);
    for (unsigned int k = 0; k < 3; ++k) {
      vs6[k] = vS[k];
      vs6[k + 3] = w[k];
    }
    const vpRowVector LS = s.interaction(*d0, n);
    EXPECT_NEAR(LS * vs6, fd, 1e-7 * (1.0 + std::fabs(fd))) << "trial " << trial;
    ++checked;
  }
  EXPECT_GT(checked, 150);
}

TEST(ThinFieldSensor, ScrewIsASliderThroughT)
{
  // eq. (5): H(T) = 0 at T = S + delta n_S.
  const vpThinFieldSensor s = vpThinFieldSensor::fromRing(0.07, -0.055, vpMath::rad(270.0));
  const vpColVector n = vec3(0.3, 0.9, 0.1).normalize();
  const vpPlane plane(n[0], n[1], n[2], 0.3);
  const double d = *s.measure(plane);
  const vpColVector T = s.getOrigin() + s.getAxis() * d;
  const vpRowVector LT = s.interactionAt(d, n, T);
  for (unsigned int k = 3; k < 6; ++k)
    EXPECT_NEAR(LT[k], 0.0, 1e-15);
  // and the translational part is u = -n / (n . n_S)
  const double c = vpColVector::dotProd(n, s.getAxis());
  for (unsigned int k = 0; k < 3; ++k)
    EXPECT_NEAR(LT[k], -n[k] / c, 1e-15);
}

TEST(ThinFieldSensor, BadInputsThrow)
{
  const vpThinFieldSensor s = vpThinFieldSensor::fromRing(0.07, 0.055, vpMath::rad(270.0));
  auto code = [](auto f) {
    try {
      f();
    } catch (const vpProximityException &e) {
      return e.getCode();
    }
    return -1;
  };
  EXPECT_EQ(code([&] { s.interaction(0.1, vec3(0, 2, 0)); }), vpProximityException::invalidNormal);
  EXPECT_EQ(code([&] { s.interaction(0.1, vec3(0, 0, 0)); }), vpProximityException::invalidNormal);
  EXPECT_EQ(code([&] { s.interaction(0.1, vec3(1, 0, 0)); }), vpProximityException::sensorNotFacing);
  EXPECT_EQ(code([&] { s.interaction(0.1, vec3(0, -1, 0)); }), vpProximityException::sensorNotFacing);
  EXPECT_EQ(code([&] { s.interaction(0.1, vpColVector(2, 0.0)); }), vpProximityException::badDimension);
  EXPECT_EQ(code([&] { s.interaction(std::nan(""), vec3(0, 1, 0)); }), vpProximityException::noIntersection);
  EXPECT_EQ(code([&] { vpThinFieldSensor::fromRing(-0.1, 0, 0); }), vpProximityException::badParameter);
  EXPECT_EQ(code([&] { vpThinFieldSensor(vec3(0, 0, 0), vec3(0, 2, 0)); }), vpProximityException::axisNotUnit);
  EXPECT_EQ(code([&] { vpThinFieldSensor(vec3(0, std::nan(""), 0), vec3(0, 1, 0)); }), vpProximityException::badParameter);
}
