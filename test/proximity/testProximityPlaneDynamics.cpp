// SPDX-License-Identifier: GPL-2.0-or-later
// The reduced plane dynamics (vpProximityPlaneDynamics): its readings against the array's ray /
// plane intersection, its exact map against ViSP's exponential map, its vector field against
// finite differences of the map, its law against vpServoProximity, its refusals and stop rules.
// The comparison with the kinematic plant of the case study is test_casestudy_dynamics.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpRxyzVector.h>

#include <visp_proximity/vpProximityException.h>
#include <visp_proximity/vpProximityPlaneDynamics.h>
#include <visp_proximity/vpServoProximity.h>

#include "vpProxTestUtils.h"

using namespace vpprox_test;
using vpProximity::Vec3;
using vpProximity::Vec6;

namespace
{
const std::vector<vpProximityArray> &arrays()
{
  static const std::vector<vpProximityArray> a{vpProximityArray::paperMinimal(), vpProximityArray::paperRedundant()};
  return a;
}

vpProximityPlaneDynamicsSettings settingsFor(const vpProximityArray &a)
{
  vpProximityPlaneDynamicsSettings s(a, a);
  s.deltaStar = a.desiredReadings(0.2);
  return s;
}

Vec6 randomTwist(std::mt19937 &rng, double scale)
{
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Vec6 v;
  for (int i = 0; i < 6; ++i) v(i) = scale * U(rng);
  return v;
}

vpColVector toVp(const Vec6 &v)
{
  vpColVector out(6);
  for (unsigned int i = 0; i < 6; ++i) out[i] = v(static_cast<int>(i));
  return out;
}
}  // namespace

TEST(ProximityPlaneDynamics, ReadingsEqualTheArraysMeasure)
{
  std::mt19937 rng(600);
  for (const auto &a : arrays()) {
    vpProximityPlaneDynamicsSettings s = settingsFor(a);
    s.maxRange = 10.0;  // the random planes' readings reach ~1.3 m
    const vpProximityPlaneDynamics dyn(s);
    for (int t = 0; t < 500; ++t) {
      const Config c = randomConfig(a, rng, 40.0);
      const vpColVector ref = a.measure(c.plane);
      double d[vpProximity::kMaxSensors];
      ASSERT_TRUE(dyn.readings(vpProximityPlaneDynamics::stateOf(c.plane), d));
      for (unsigned int i = 0; i < a.size(); ++i) ASSERT_NEAR(d[i], ref[i], 1e-15) << "trial " << t;
    }
    // beyond maxRange: lost, the sensor named; a plane behind the sensors: lost
    int bad = -1;
    double d[vpProximity::kMaxSensors];
    EXPECT_FALSE(dyn.readings(vpProximityPlaneDynamics::stateOf(vpPlane(0, 1, 0, 10.5)), d, &bad));
    EXPECT_EQ(bad, 0);
    EXPECT_FALSE(dyn.readings(vpProximityPlaneDynamics::stateOf(vpPlane(0, -1, 0, 0.2)), d, &bad));
  }
}

TEST(ProximityPlaneDynamics, FlowIsTheExponentialMapOfTheTwist)
{
  std::mt19937 rng(601);
  for (int t = 0; t < 1000; ++t) {
    const Config c = randomConfig(vpProximityArray::paperMinimal(), rng, 40.0);
    // small and large rotations (the series branch below 1e-4 rad and the closed form above)
    const double scale = t % 3 == 0 ? 1e-4 : (t % 3 == 1 ? 0.05 : 3.0);
    const Vec6 v = randomTwist(rng, scale);
    const double dt = 0.01 * (1 + t % 7);
    vpProximityPlaneState next;
    vpProximityPlaneDynamics::flow(vpProximityPlaneDynamics::stateOf(c.plane), v, dt, next);
    const vpPlane ref = movePlane(c.plane, toVp(v), dt);  // vpExponentialMap::direct
    ASSERT_NEAR(next.n(0), ref.getA(), 1e-14);
    ASSERT_NEAR(next.n(1), ref.getB(), 1e-14);
    ASSERT_NEAR(next.n(2), ref.getC(), 1e-14);
    ASSERT_NEAR(next.D, ref.getD(), 1e-14);
    // posed: the pose moves by the same displacement, and (n, D) stay its plane
    vpHomogeneousMatrix tMe(0.1, -0.2, 0.4, 0.3, -0.2, 0.5);
    const vpProximityPlaneState x = vpProximityPlaneDynamics::stateOf(tMe);
    vpProximityPlaneDynamics::flow(x, v, dt, next);
    const vpHomogeneousMatrix tMe2 = tMe * vpExponentialMap::direct(toVp(v), dt);
    const vpProximityPlaneState ref2 = vpProximityPlaneDynamics::stateOf(tMe2);
    ASSERT_LT((next.tRe - ref2.tRe).cwiseAbs().maxCoeff(), 1e-14);
    ASSERT_LT((next.tpe - ref2.tpe).cwiseAbs().maxCoeff(), 1e-14);
    ASSERT_LT((next.n - ref2.n).cwiseAbs().maxCoeff(), 1e-14);
    ASSERT_NEAR(next.D, ref2.D, 1e-14);
  }
}

/* The vector field is the derivative of the exact map at dt = 0: (flow(x, v, h) - x) / h - f(x)
   is O(h) (the second derivative of the map, |v|^2-sized), so it must shrink by 10 when h does,
   down to where rounding (1e-16 / h) takes over. */
TEST(ProximityPlaneDynamics, VectorFieldIsTheDerivativeOfTheMap)
{
  std::mt19937 rng(602);
  for (int t = 0; t < 200; ++t) {
    const Config c = randomConfig(vpProximityArray::paperMinimal(), rng, 40.0);
    const vpProximityPlaneState x = vpProximityPlaneDynamics::stateOf(c.plane);
    const Vec6 v = randomTwist(rng, 0.5);
    Vec3 dn;
    double dD;
    vpProximityPlaneDynamics::vectorField(x, v, dn, dD);
    double prev = 0.0;
    for (double h : {1e-3, 1e-4, 1e-5}) {
      vpProximityPlaneState y;
      vpProximityPlaneDynamics::flow(x, v, h, y);
      const double err = std::max(((y.n - x.n) / h - dn).cwiseAbs().maxCoeff(), std::fabs((y.D - x.D) / h - dD));
      ASSERT_LT(err, 2.0 * h) << "trial " << t << ", h = " << h;  // |v| <= 0.87: second derivative <= ~1
      if (prev > 0.0) {
        ASSERT_LT(err, 0.2 * prev) << "not first order, trial " << t;
      }
      prev = err;
    }
  }
  // signs: moving toward the plane along -n decreases D; n turns as n x omega
  vpProximityPlaneState x = vpProximityPlaneDynamics::stateOf(vpPlane(0, 1, 0, 0.3));
  Vec3 dn;
  double dD;
  Vec6 v = Vec6::Zero();
  v(1) = -0.1;  // v = -0.1 n
  vpProximityPlaneDynamics::vectorField(x, v, dn, dD);
  EXPECT_DOUBLE_EQ(dD, -0.1);
  v.setZero();
  v(5) = 1.0;  // omega = z: n = y turns to y x z = x
  vpProximityPlaneDynamics::vectorField(x, v, dn, dD);
  EXPECT_DOUBLE_EQ(dn(0), 1.0);
}

TEST(ProximityPlaneDynamics, StepIsTheServoLawThenTheMap)
{
  std::mt19937 rng(603);
  for (const auto &a : arrays()) {
    std::vector<vpRingExtrinsics> est = perturb(a.getExtrinsics(), rng);
    const vpProximityArray estArray = a.withExtrinsics(est);
    for (auto law : {vpServoProximity::CLASSICAL_PSEUDO_INVERSE, vpServoProximity::NEW_GENERALIZED_INVERSE})
      for (auto at : {vpServoProximity::CURRENT, vpServoProximity::DESIRED}) {
        vpProximityPlaneDynamicsSettings s(a, estArray);
        s.deltaStar = a.desiredReadings(0.2);
        s.law = law;
        s.interaction = at;
        s.theta = vpMath::rad(15.0);
        const vpProximityPlaneDynamics dyn(s);
        vpServoProximity task(estArray);
        task.setLambda(s.lambda);
        task.setControlLaw(law);
        task.setInteractionMatrixType(at);
        task.setDesiredReadings(s.deltaStar);
        vpProximityPlaneDynamics::Workspace ws = dyn.makeWorkspace();
        const vpRotationMatrix Rz(vpRxyzVector(0.0, 0.0, s.theta));
        for (int t = 0; t < 100; ++t) {
          const Config c = randomConfig(a, rng, 20.0);
          const vpProximityPlaneState x = vpProximityPlaneDynamics::stateOf(c.plane);
          vpProximityPlaneStep rec;
          vpProximityPlaneState next;
          const vpColVector nHat = Rz * c.n;
          vpColVector v(6);
          try {
            task.computeControlLaw(c.delta, nHat, v);
          } catch (const vpProximityException &) {
            EXPECT_NE(dyn.step(x, vpProximity::Mat3::Identity(), ws, rec, next), vpProximityPlaneDynamics::RUNNING);
            continue;
          }
          ASSERT_EQ(dyn.step(x, vpProximity::Mat3::Identity(), ws, rec, next), vpProximityPlaneDynamics::RUNNING);
          for (unsigned int k = 0; k < 6; ++k) ASSERT_NEAR(rec.v(static_cast<int>(k)), v[k], 1e-12 * (1 + std::fabs(v[k])));
          for (int k = 0; k < 3; ++k) ASSERT_NEAR(rec.nHat(k), nHat[static_cast<unsigned int>(k)], 1e-15);
          const vpPlane ref = movePlane(c.plane, v, s.period);
          ASSERT_NEAR(next.D, ref.getD(), 1e-12);
          ASSERT_NEAR(next.n(0), ref.getA(), 1e-12);
          // the stability values are those of vpProximityStability on the same pair
          vpProximityStabilityWorkspace sw;
          ASSERT_EQ(vpProximityStability::evaluate(a, c.delta, c.n, task, sw), vpProximityStability::OK);
          ASSERT_NEAR(rec.criterion, sw.criterion(), 1e-12);
          ASSERT_NEAR(rec.minReEig, sw.minReEig(), 1e-12);
        }
      }
  }
}

TEST(ProximityPlaneDynamics, SettingsAreValidated)
{
  const vpProximityArray a = vpProximityArray::paperMinimal();
  auto bad = [&](auto change) {
    vpProximityPlaneDynamicsSettings s = settingsFor(a);
    change(s);
    EXPECT_THROW(vpProximityPlaneDynamics{s}, vpProximityException);
  };
  bad([](vpProximityPlaneDynamicsSettings &s) { s.lambda = 0.0; });
  bad([](vpProximityPlaneDynamicsSettings &s) { s.period = NAN; });
  bad([](vpProximityPlaneDynamicsSettings &s) { s.duration = -1.0; });
  bad([](vpProximityPlaneDynamicsSettings &s) { s.maxRange = 0.0; });
  bad([](vpProximityPlaneDynamicsSettings &s) { s.deltaStar.resize(2); });
  bad([](vpProximityPlaneDynamicsSettings &s) { s.nStar = Vec3(0, 2, 0); });
  bad([](vpProximityPlaneDynamicsSettings &s) { s.board = vpProximityPlaneBoard{0.0, 0.4}; });
  bad([](vpProximityPlaneDynamicsSettings &s) { s.estArray = vpProximityArray::paperRedundant(); });
  // the board and fixed_in_base need the pose
  vpProximityPlaneDynamicsSettings s = settingsFor(a);
  s.board = vpProximityPlaneBoard{0.4, 0.4};
  EXPECT_THROW(vpProximityPlaneDynamics(s).simulate(vpPlane(0, 1, 0, 0.4)), vpProximityException);
  s.board.reset();
  s.normalReading = vpProximityPlaneDynamicsSettings::FIXED_IN_BASE;
  EXPECT_THROW(vpProximityPlaneDynamics(s).simulate(vpPlane(0, 1, 0, 0.4)), vpProximityException);
}

TEST(ProximityPlaneDynamics, StopRules)
{
  const vpProximityArray a = vpProximityArray::paperMinimal();
  // the perfect model converges: |e| = |e0| (1 - lambda T)^k, below 5 mm after
  // ln(5e-3 / |e0|) / ln(1 - lambda T) steps, then held for 1 s
  vpProximityPlaneDynamicsSettings s = settingsFor(a);
  const vpProximityPlaneDynamics dyn(s);
  const vpProximityPlaneRun r = dyn.simulate(vpPlane(0, 1, 0, 0.3));
  EXPECT_EQ(r.status, vpProximityPlaneDynamics::CONVERGED);
  EXPECT_EQ(r.steps, 1001);
  ASSERT_TRUE(r.timeToConverge.has_value());
  // e_i = 0.1 / (-n.n_Si) for every sensor: the largest first crosses 5 mm at k T with
  // (1 - 0.008)^k e_max(0) < 5e-3
  double emax = 0.0;
  for (unsigned int i = 0; i < 3; ++i) emax = std::max(emax, 0.1 / -a.getSensor(i).getAxis()[1]);
  const int k = static_cast<int>(std::ceil(std::log(5e-3 / emax) / std::log(1 - 0.008)));
  EXPECT_NEAR(*r.timeToConverge, k * 0.01, 1e-9);
  EXPECT_NEAR(r.minMinReEig, 1.0, 1e-12);  // M = I
  // ends early when asked, at the first time the hold is met: every sample of [t - hold, t]
  // below the threshold, the first of them at timeToConverge
  s.endOnConvergence = true;
  const vpProximityPlaneRun early = vpProximityPlaneDynamics(s).simulate(vpPlane(0, 1, 0, 0.3));
  EXPECT_EQ(early.status, vpProximityPlaneDynamics::CONVERGED);
  EXPECT_NEAR(early.tEnd, *r.timeToConverge + 1.0, 1e-9);
  EXPECT_NEAR(*early.timeToConverge, *r.timeToConverge, 1e-12);
  // lost at t = 0: no step
  s.maxRange = 0.1;
  const vpProximityPlaneRun lost = vpProximityPlaneDynamics(s).simulate(vpPlane(0, 1, 0, 0.3));
  EXPECT_EQ(lost.status, vpProximityPlaneDynamics::TARGET_LOST);
  EXPECT_EQ(lost.steps, 0);
  EXPECT_EQ(lost.badSensor, 0);
  // a board smaller than the footprint of the rays: lost. F_E at tMe = (Trans(0, 0, 0.3), R_x(90
  // deg)): n = tRe^T z = y_E, D = 0.3 m; the rays of the minimal array hit 5.5 cm and up to 11 cm
  // from the board's centre, outside a 2 cm board, inside a 2 m one.
  s = settingsFor(a);
  s.board = vpProximityPlaneBoard{0.01, 0.01};
  const vpHomogeneousMatrix tMe(0, 0, 0.3, M_PI / 2, 0, 0);
  const vpProximityPlaneState x0 = vpProximityPlaneDynamics::stateOf(tMe);
  ASSERT_NEAR(x0.D, 0.3, 1e-15);
  ASSERT_NEAR(x0.n(1), 1.0, 1e-15);
  const vpProximityPlaneRun edge = vpProximityPlaneDynamics(s).simulate(tMe);
  EXPECT_EQ(edge.status, vpProximityPlaneDynamics::TARGET_LOST);
  s.board = vpProximityPlaneBoard{1.0, 1.0};
  EXPECT_EQ(vpProximityPlaneDynamics(s).simulate(tMe).status, vpProximityPlaneDynamics::CONVERGED);
}
