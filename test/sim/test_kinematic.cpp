// SPDX-License-Identifier: GPL-2.0-or-later
// Tests of the ideal velocity-resolved end effector (vpSimKinematicEndEffector), the `kinematic`
// plant of the case study: its motion is the exact SE(3) exponential of the held twist, its ray
// casts are the analytic ray/rectangle intersection (and agree with the Bullet Panda's), and the
// array's body it reports for the collision check moves with F_E.
#include <cmath>
#include <optional>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpRxyzVector.h>
#include <visp3/core/vpTranslationVector.h>

#include <visp_proximity/sim/vpRobotPandaSim.h>
#include <visp_proximity/sim/vpSimException.h>
#include <visp_proximity/sim/vpSimKinematicEndEffector.h>

#include "vpTestCompare.h"

namespace
{
const vpPandaModel &panda()
{
  static const vpPandaModel m = vpPandaModel::load(std::string(VPPROX_DATA_DIR) + "/panda.yaml");
  return m;
}

vpHomogeneousMatrix randomPose(std::mt19937 &rng, double tMax)
{
  std::uniform_real_distribution<double> t(-tMax, tMax), a(-M_PI, M_PI);
  return vpHomogeneousMatrix(vpTranslationVector(t(rng), t(rng), t(rng)), vpRotationMatrix(vpRxyzVector(a(rng), a(rng), a(rng))));
}

vpColVector randomTwist(std::mt19937 &rng, double vMax, double wMax)
{
  std::uniform_real_distribution<double> uv(-vMax, vMax), uw(-wMax, wMax);
  vpColVector v(6);
  for (unsigned i = 0; i < 3; ++i) v[i] = uv(rng);
  for (unsigned i = 3; i < 6; ++i) v[i] = uw(rng);
  return v;
}

struct M4 {  // operator()(i, j) view of a vpHomogeneousMatrix for vpprox_test::nearMatrix
  const vpHomogeneousMatrix &M;
  double operator()(unsigned i, unsigned j) const { return M[i][j]; }
};

// The analytic intersection, written independently of the class: the plane through the origin of
// F_T with normal z_T, s = z_T . (p_T - o) / (z_T . u), kept when 0 <= s <= length and the hit
// point's coordinates along x_T and y_T are within the half sizes.
std::optional<double> analyticHit(const vpHomogeneousMatrix &fMt, double w, double h, const double *o, const double *u,
                                  double length)
{
  double zu = 0.0, zd = 0.0;
  for (unsigned r = 0; r < 3; ++r) {
    zu += fMt[r][2] * u[r];
    zd += fMt[r][2] * (fMt[r][3] - o[r]);
  }
  if (zu == 0.0) return std::nullopt;
  const double s = zd / zu;
  if (!(s >= 0.0 && s <= length)) return std::nullopt;
  double x = 0.0, y = 0.0;
  for (unsigned r = 0; r < 3; ++r) {
    const double p = o[r] + s * u[r] - fMt[r][3];
    x += fMt[r][0] * p;
    y += fMt[r][1] * p;
  }
  if (std::fabs(x) > 0.5 * w || std::fabs(y) > 0.5 * h) return std::nullopt;
  return s;
}

// Distance of the analytic hit point to the board's edge (in its plane), or -1 without a plane hit.
double edgeDistance(const vpHomogeneousMatrix &fMt, double w, double h, const double *o, const double *u)
{
  double zu = 0.0, zd = 0.0;
  for (unsigned r = 0; r < 3; ++r) {
    zu += fMt[r][2] * u[r];
    zd += fMt[r][2] * (fMt[r][3] - o[r]);
  }
  if (zu == 0.0) return -1.0;
  const double s = zd / zu;
  double x = 0.0, y = 0.0;
  for (unsigned r = 0; r < 3; ++r) {
    const double p = o[r] + s * u[r] - fMt[r][3];
    x += fMt[r][0] * p;
    y += fMt[r][1] * p;
  }
  return std::min(std::fabs(std::fabs(x) - 0.5 * w), std::fabs(std::fabs(y) - 0.5 * h));
}

void randomUnit(std::mt19937 &rng, double *u)
{
  std::normal_distribution<double> g;
  double n = 0.0;
  do {
    for (int r = 0; r < 3; ++r) u[r] = g(rng);
    n = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  } while (n < 1e-3);
  for (int r = 0; r < 3; ++r) u[r] /= n;
}
}  // namespace

// ------------------------------------------------------------------------------------------------
// Motion: fMe <- fMe exp(v dt) at each step
// ------------------------------------------------------------------------------------------------

/* A twist held over n steps moves F_E by exp(v n dt) (the exponential of a constant body twist:
   exp(v dt)^n = exp(v n dt)), from a non-identity pose: catches a first-order update fMe (I + v dt)
   (off by ~(n/2) |v|^2 dt^2 per component after n steps: 5e-5 here for n = 1000, |v| ~ 1, dt = 1 ms),
   the twist applied in F_0 (exp(v dt) fMe), a missing or doubled dt, and a time not advanced.
   Rounding: n products of unit-norm matrices, ~n 1e-16; 1e-12 leaves a factor 10 at n = 1000. */
TEST(SimKinematicEndEffector, HeldTwistEqualsTheExponential)
{
  std::mt19937 rng(41);
  const double dt = 1e-3;
  for (int trial = 0; trial < 20; ++trial) {
    const vpHomogeneousMatrix fMe0 = randomPose(rng, 1.0);
    const vpColVector v = randomTwist(rng, 1.0, 1.5);
    for (int n : {1, 10, 1000}) {
      vpSimKinematicEndEffector ee(dt);
      ee.setPosition(fMe0);
      ee.setVelocity(v);
      for (int k = 0; k < n; ++k) ee.step();
      vpHomogeneousMatrix fMe;
      ee.get_fMe(fMe);
      const vpHomogeneousMatrix ref = fMe0 * vpExponentialMap::direct(v, n * dt);
      EXPECT_TRUE(vpprox_test::nearMatrix(M4{fMe}, M4{ref}, 4, 4, 0.0, 1e-12)) << "trial " << trial << ", n = " << n;
      EXPECT_NEAR(ee.getTime(), n * dt, 1e-15 * n);
    }
  }
}

/* A new command replaces the old one (piecewise-constant twists compose), setPosition() resets the
   twist to zero (the next steps do not move F_E) and keeps the time. */
TEST(SimKinematicEndEffector, CommandsComposeAndSetPositionStops)
{
  std::mt19937 rng(42);
  const double dt = 1e-3;
  vpSimKinematicEndEffector ee(dt);
  const vpHomogeneousMatrix fMe0 = randomPose(rng, 0.5);
  ee.setPosition(fMe0);
  const vpColVector v1 = randomTwist(rng, 0.5, 1.0), v2 = randomTwist(rng, 0.5, 1.0);
  ee.setVelocity(v1);
  for (int k = 0; k < 10; ++k) ee.step();
  ee.setVelocity(v2);
  for (int k = 0; k < 25; ++k) ee.step();
  vpHomogeneousMatrix fMe;
  ee.get_fMe(fMe);
  const vpHomogeneousMatrix ref = fMe0 * vpExponentialMap::direct(v1, 10 * dt) * vpExponentialMap::direct(v2, 25 * dt);
  EXPECT_TRUE(vpprox_test::nearMatrix(M4{fMe}, M4{ref}, 4, 4, 0.0, 1e-13));

  const vpHomogeneousMatrix fMe1 = randomPose(rng, 0.5);
  ee.setPosition(fMe1);
  for (int k = 0; k < 5; ++k) ee.step();
  ee.get_fMe(fMe);
  EXPECT_TRUE(vpprox_test::nearMatrix(M4{fMe}, M4{fMe1}, 4, 4, 0.0, 0.0)) << "setPosition resets the twist to zero";
  EXPECT_NEAR(ee.getTime(), 40 * dt, 1e-15);

  EXPECT_THROW(vpSimKinematicEndEffector(0.0), vpSimException);
  EXPECT_THROW(vpSimKinematicEndEffector(std::nan("")), vpSimException);
  EXPECT_THROW(ee.setVelocity(vpColVector(5, 0.0)), vpSimException);
  vpColVector bad(6, 0.0);
  bad[4] = INFINITY;
  EXPECT_THROW(ee.setVelocity(bad), vpSimException);
}

// ------------------------------------------------------------------------------------------------
// Ray casts
// ------------------------------------------------------------------------------------------------

/* castSensorRay against the analytic intersection, written independently (plane equation in F_0,
   hit point projected on x_T, y_T): random boards (pose, size) and rays that start on either side
   of the board, point toward it or away (behind the origin: s < 0), hit it inside or outside the
   rectangle, beyond the ray length, and rays parallel to the board. Same answer (hit or not) for
   every ray whose hit point is not within 1e-9 m of an edge, same distance to 1e-12 m. Catches a
   missing edge test, a one-sided test (both faces are seen, as Bullet's triangle mesh), s < 0
   accepted, the length not applied, the board's axes swapped (width along y_T). */
TEST(SimKinematicEndEffector, CastSensorRayIsTheAnalyticIntersection)
{
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> U(-1.0, 1.0), size(0.2, 1.5);
  int hits = 0, outside = 0, behind = 0, tooFar = 0, backFace = 0, parallel = 0;
  for (int b = 0; b < 50; ++b) {
    const vpHomogeneousMatrix fMt = randomPose(rng, 1.0);
    const double w = size(rng), h = size(rng);
    vpSimKinematicEndEffector ee(1e-3);
    EXPECT_FALSE(ee.castSensorRay(std::array<double, 3>{0, 0, 0}.data(), std::array<double, 3>{0, 0, 1}.data(), 10.0))
        << "no target yet";
    ee.setTarget(fMt, w, h);
    for (int k = 0; k < 200; ++k) {
      // A target point around the board (inside or outside it, |x| up to 0.8 w), an origin up to
      // 1 m from the plane on either side; the ray toward the point, or away from it.
      double pT[3] = {0.8 * w * U(rng), 0.8 * h * U(rng), 0.0};
      double oT[3] = {U(rng), U(rng), U(rng)};
      double o[3], p[3], u[3];
      for (unsigned r = 0; r < 3; ++r) {
        o[r] = fMt[r][3];
        p[r] = fMt[r][3];
        for (unsigned c = 0; c < 3; ++c) {
          o[r] += fMt[r][c] * oT[c];
          p[r] += fMt[r][c] * pT[c];
        }
      }
      const double sign = (k % 5 == 4) ? -1.0 : 1.0;
      double n = 0.0;
      for (int r = 0; r < 3; ++r) {
        u[r] = sign * (p[r] - o[r]);
        n += u[r] * u[r];
      }
      n = std::sqrt(n);
      for (int r = 0; r < 3; ++r) u[r] /= n;
      const double length = (k % 7 == 6) ? 0.5 * n : 10.0;
      if (edgeDistance(fMt, w, h, o, u) < 1e-9) continue;
      const std::optional<double> ref = analyticHit(fMt, w, h, o, u, length);
      const std::optional<double> got = ee.castSensorRay(o, u, length);
      ASSERT_EQ(got.has_value(), ref.has_value()) << "board " << b << " ray " << k;
      if (ref) {
        EXPECT_NEAR(*got, *ref, 1e-12) << "board " << b << " ray " << k;
        ++hits;
        if (oT[2] < 0.0) ++backFace;
      } else if (sign < 0.0) {
        ++behind;
      } else if (length < 10.0 && (std::fabs(pT[0]) <= 0.5 * w && std::fabs(pT[1]) <= 0.5 * h)) {
        ++tooFar;
      } else {
        ++outside;
      }
    }
    // Rays parallel to the board (along x_T or y_T, 10 cm in front of it or behind it): no hit.
    for (int c = 0; c < 2; ++c) {
      const double u[3] = {fMt[0][c], fMt[1][c], fMt[2][c]};
      for (double off : {0.1, -0.1}) {
        const double o[3] = {fMt[0][3] + off * fMt[0][2] - 2.0 * u[0], fMt[1][3] + off * fMt[1][2] - 2.0 * u[1],
                             fMt[2][3] + off * fMt[2][2] - 2.0 * u[2]};
        EXPECT_FALSE(ee.castSensorRay(o, u, 10.0).has_value()) << "parallel ray, board " << b << ", offset " << off;
        ++parallel;
      }
    }
  }
  // Every kind of ray occurred (the sample is not degenerate).
  EXPECT_GT(hits, 1000);
  EXPECT_GT(outside, 500);
  EXPECT_GT(behind, 500);
  EXPECT_GT(tooFar, 100);
  EXPECT_GT(backFace, 300);
  EXPECT_EQ(parallel, 200);
}

/* The kinematic plant and the Bullet Panda see the same board the same way: for the same board
   pose and size (setTarget of both) and the same rays, castSensorRay agrees (hit or not, and the
   distance to 1e-12 m; the README measures 1.1e-15 m between Bullet's two-triangle mesh and the
   analytic intersection). Rays whose hit point is within 1e-6 m of an edge are skipped (Bullet's
   edge test has its own margin). The arm is at a random configuration: neither sees it. */
TEST(SimKinematicEndEffector, CastSensorRayMatchesTheBulletPanda)
{
  std::mt19937 rng(44);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  vpRobotPandaSim robot(panda());
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  vpSimKinematicEndEffector ee(1e-3);
  int compared = 0, hits = 0;
  double worst = 0.0;
  for (int b = 0; b < 10; ++b) {
    const vpHomogeneousMatrix fMt(vpTranslationVector(0.5 + 0.2 * U(rng), 0.3 * U(rng), 0.3 + 0.2 * U(rng)),
                                  vpRotationMatrix(vpRxyzVector(0.5 * U(rng), -0.5 + 0.5 * U(rng), 0.5 * U(rng))));
    const double w = 0.8 + 0.3 * U(rng), h = 0.8 + 0.3 * U(rng);
    robot.setTarget(fMt, w, h);
    ee.setTarget(fMt, w, h);
    for (int k = 0; k < 300; ++k) {
      double o[3] = {0.3 * U(rng), 0.3 * U(rng), 0.5 + 0.4 * U(rng)}, u[3];
      randomUnit(rng, u);
      if (k % 2 == 0) {  // half the rays aimed at the board (the other half mostly miss)
        double n = 0.0;
        for (int r = 0; r < 3; ++r) {
          u[r] = fMt[r][3] + 0.4 * w * U(rng) * fMt[r][0] + 0.4 * h * U(rng) * fMt[r][1] - o[r];
          n += u[r] * u[r];
        }
        for (int r = 0; r < 3; ++r) u[r] /= std::sqrt(n);
      }
      const double d = edgeDistance(fMt, w, h, o, u);
      if (d >= 0.0 && d < 1e-6) continue;
      const std::optional<double> a = ee.castSensorRay(o, u, 10.0), r = robot.castSensorRay(o, u, 10.0);
      ASSERT_EQ(a.has_value(), r.has_value()) << "board " << b << " ray " << k;
      ++compared;
      if (a) {
        ++hits;
        worst = std::max(worst, std::fabs(*a - *r));
        EXPECT_NEAR(*a, *r, 1e-12) << "board " << b << " ray " << k;
      }
    }
  }
  std::printf("[ info ] kinematic vs Bullet ray casts: %d rays, %d hits, largest difference %.3g m\n", compared, hits, worst);
  EXPECT_GT(hits, 1000);
  EXPECT_GT(compared - hits, 500);
}

// ------------------------------------------------------------------------------------------------
// The array's body
// ------------------------------------------------------------------------------------------------

/* fillSnapshot's capsules are the array's body of vpRobotPandaSim's link 8 and follow fMe: with
   the paper's mount (flange -> F_E 5 cm along the flange axis), at random arm configurations the
   kinematic end effector placed at the robot's fMe gives the robot's link-8 capsules (same
   segments and radii, to 1e-12 m), the same board corners and fMe; after a held twist they are the
   same capsules moved by exp(v t). Catches capsules frozen at the initial pose or expressed in F_E
   instead of F_0, which would let the collision check miss the array's body going through the board. */
TEST(SimKinematicEndEffector, ArrayBodyFollowsFMe)
{
  std::mt19937 rng(45);
  const vpHomogeneousMatrix flMe(vpTranslationVector(0.0, 0.0, 0.05), vpRotationMatrix(vpRxyzVector(-M_PI / 2, 0.0, 0.0)));
  const vpHomogeneousMatrix fMt(vpTranslationVector(0.6, 0.0, 0.25), vpRotationMatrix(vpRxyzVector(0.0, -0.5, 0.0)));
  vpRobotPandaSim robot(panda());
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  robot.set_flMe(flMe);
  robot.setTarget(fMt, 0.8, 0.8);
  auto link8 = [](const vpSceneSnapshot &s) {
    std::vector<vpSnapshotCapsule> c;
    for (const vpSnapshotCapsule &k : s.capsules)
      if (k.link == 8) c.push_back(k);
    return c;
  };
  auto expectSame = [](const std::vector<vpSnapshotCapsule> &a, const std::vector<vpSnapshotCapsule> &b, const char *what) {
    ASSERT_EQ(a.size(), b.size()) << what;
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].radius, b[i].radius) << what << " capsule " << i;
      for (int r = 0; r < 3; ++r) {
        EXPECT_NEAR(a[i].p0[r], b[i].p0[r], 1e-12) << what << " capsule " << i;
        EXPECT_NEAR(a[i].p1[r], b[i].p1[r], 1e-12) << what << " capsule " << i;
      }
    }
  };
  for (int trial = 0; trial < 10; ++trial) {
    vpColVector q(7);
    for (unsigned i = 0; i < 7; ++i)
      q[i] = std::uniform_real_distribution<double>(panda().data().qMin[i] + 0.1, panda().data().qMax[i] - 0.1)(rng);
    robot.setPosition(q);
    const vpHomogeneousMatrix fMe = robot.get_fMe();
    vpSimKinematicEndEffector ee(1e-3);
    ee.set_flMe(flMe);
    ee.setTarget(fMt, 0.8, 0.8);
    ee.setPosition(fMe);
    vpSceneSnapshot sr, sk;
    robot.fillSnapshot(sr);
    sk.rays.resize(2);
    ee.fillSnapshot(sk);
    EXPECT_TRUE(sk.rays.empty()) << "rays cleared";
    const std::vector<vpSnapshotCapsule> body = link8(sr);
    ASSERT_EQ(body.size(), 2u) << "the mount (flange to F_E) and the array's body";
    EXPECT_EQ(link8(sk).size(), sk.capsules.size()) << "the kinematic plant has no arm";
    expectSame(sk.capsules, body, "at the robot's pose");
    EXPECT_TRUE(vpprox_test::nearMatrix(M4{sk.fMe}, M4{fMe}, 4, 4, 0.0, 0.0));
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 3; ++r) EXPECT_NEAR(sk.targetCorners[c][r], sr.targetCorners[c][r], 1e-12);

    // After 200 steps of a held twist: the same capsules moved rigidly by fMe exp(v t) fMe^-1.
    const vpColVector v = randomTwist(rng, 0.3, 0.5);
    ee.setVelocity(v);
    for (int k = 0; k < 200; ++k) ee.step();
    const vpHomogeneousMatrix fM1 = fMe * vpExponentialMap::direct(v, 0.2);
    const vpHomogeneousMatrix move = fM1 * fMe.inverse();
    std::vector<vpSnapshotCapsule> moved = body;
    for (vpSnapshotCapsule &c : moved)
      for (std::array<double, 3> *p : {&c.p0, &c.p1}) {
        const std::array<double, 3> x = *p;
        for (unsigned r = 0; r < 3; ++r)
          (*p)[r] = move[r][0] * x[0] + move[r][1] * x[1] + move[r][2] * x[2] + move[r][3];
      }
    ee.fillSnapshot(sk);
    expectSame(sk.capsules, moved, "after the motion");
    EXPECT_NEAR(sk.time, 0.2, 1e-12);
  }
}
