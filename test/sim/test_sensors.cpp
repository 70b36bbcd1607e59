// SPDX-License-Identifier: GPL-2.0-or-later
// Ray-cast proximity sensors: accuracy vs the analytic ray/plane intersection, no-hit and
// out-of-range, robot filtering, noise, sampling and latency, and the tie with the servo
// library's interaction matrix (finite differences of simulated readings vs L_S v).
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <random>

#include <gtest/gtest.h>

#include <visp_proximity/sim/vpPandaPaperScene.h>
#include <visp_proximity/sim/vpRobotPandaSim.h>
#include <visp_proximity/sim/vpSimException.h>
#include <visp_proximity/sim/vpSimProximitySensors.h>

#include "vpSimTestUtil.h"

namespace
{
const vpPandaModel &panda()
{
  static const vpPandaModel m = vpPandaModel::load(std::string(VPPROX_DATA_DIR) + "/panda.yaml");
  return m;
}

vpColVector randomQ(std::mt19937 &rng)
{
  vpColVector q(7);
  for (unsigned i = 0; i < 7; ++i)
    q[i] = std::uniform_real_distribution<double>(panda().data().qMin[i] + 0.1, panda().data().qMax[i] - 0.1)(rng);
  return q;
}

vpColVector vec3(double x, double y, double z) { return vpColVector(std::vector<double>{x, y, z}); }

// Pose with z axis n (unit) and origin p (both F_0).
vpHomogeneousMatrix frameWithZ(const vpColVector &n, const vpColVector &p)
{
  vpColVector x = (std::fabs(n[0]) < 0.9) ? vec3(1, 0, 0) : vec3(0, 1, 0);
  x = x - vpColVector::dotProd(x, n) * n;
  x.normalize();
  const vpColVector y = vpColVector::crossProd(n, x);
  vpHomogeneousMatrix M;
  for (unsigned r = 0; r < 3; ++r) {
    M[r][0] = x[r];
    M[r][1] = y[r];
    M[r][2] = n[r];
    M[r][3] = p[r];
  }
  return M;
}

vpColVector randomUnit(std::mt19937 &rng)
{
  std::normal_distribution<double> g;
  vpColVector v = vec3(g(rng), g(rng), g(rng));
  return v.normalize();
}

const vpHomogeneousMatrix kFlMe(0.0, 0.0, 0.1, 0.0, 0.0, 0.3);  // array 10 cm past the flange

struct RayAccuracy {
  double maxError{0.0};
  int compared{0};
  int missedExpectedHits{0};
};

// Random arm poses; a target placed in front of one sensor at a random distance and tilt (up to
// 60 deg from facing). Every sensor whose analytic intersection lies on the board within range
// is compared with the simulated noise-free reading.
RayAccuracy rayAccuracy(vpSimTargetShape shape, int poses, unsigned seed)
{
  vpRobotPandaSimParams rp;
  rp.targetShape = shape;
  vpRobotPandaSim robot(panda(), rp);
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  robot.set_flMe(kFlMe);
  const vpProximityArray array = vpProximityArray::paperRedundant();
  vpSimProximitySensorsParams sp;
  sp.maxRange = 1.0;
  vpSimProximitySensors sensors(array, sp);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double halfSize = 0.4;  // 0.8 m board
  RayAccuracy acc;
  for (int k = 0; k < poses; ++k) {
    robot.setPosition(randomQ(rng));
    const vpHomogeneousMatrix fMe = robot.get_fMe();
    const vpThinFieldSensor s0 = array.getSensor(static_cast<unsigned>(k) % array.size());
    const vpColVector O = fMe.getRotationMatrix() * s0.getOrigin() + vpColVector(fMe.getTranslationVector());
    const vpColVector u = fMe.getRotationMatrix() * s0.getAxis();
    vpColVector n;
    do {
      n = randomUnit(rng);
    } while (vpColVector::dotProd(n, u) > -std::cos(vpMath::rad(60)));
    const vpColVector P = O + (0.05 + 0.9 * u01(rng)) * u;
    vpHomogeneousMatrix fMt = frameWithZ(n, P);
    fMt = fMt * vpHomogeneousMatrix(0.2 * (u01(rng) - 0.5), 0.2 * (u01(rng) - 0.5), 0, 0, 0, 2 * M_PI * u01(rng));
    robot.setTarget(fMt, 2 * halfSize, 2 * halfSize);
    const vpSimProximityScan scan = sensors.sampleNow(robot);
    const vpPlane ePlane = robot.getTargetPlaneInE();
    for (unsigned i = 0; i < array.size(); ++i) {
      // analytic: the servo library's ray/plane intersection in F_E ...
      const std::optional<double> d = array.getSensor(i).measure(ePlane);
      if (!d)
        continue;
      // ... on the board (F_T coordinates of the hit) and within range
      const vpThinFieldSensor si = array.getSensor(i);
      const vpColVector eHit = si.getOrigin() + (*d) * si.getAxis();
      const vpColVector tHit = (fMt.inverse() * fMe) * vpColVector(std::vector<double>{eHit[0], eHit[1], eHit[2], 1.0});
      if (std::fabs(tHit[0]) > halfSize - 1e-6 || std::fabs(tHit[1]) > halfSize - 1e-6 || *d > sp.maxRange)
        continue;
      if (scan.readings[i].status != vpSimRangeStatus::Hit) {
        ++acc.missedExpectedHits;
        continue;
      }
      acc.maxError = std::max(acc.maxError, std::fabs(*scan.readings[i].trueDistance - *d));
      ++acc.compared;
    }
  }
  return acc;
}
}  // namespace

// The test that chose the target's Bullet shape: triangle mesh.
TEST(SimProximitySensors, NoiseFreeReadingsEqualAnalyticRayPlaneIntersection)
{
  const RayAccuracy mesh = rayAccuracy(vpSimTargetShape::TriangleMesh, 1200, 2023);
  std::printf("triangle mesh: %d readings compared, max |error| = %.3g m, missed = %d\n", mesh.compared, mesh.maxError,
              mesh.missedExpectedHits);
  EXPECT_GE(mesh.compared, 1000);
  EXPECT_EQ(mesh.missedExpectedHits, 0);
  EXPECT_LE(mesh.maxError, 1e-9);
  // For the record (not asserted: it is why the box was not chosen).
  const RayAccuracy box = rayAccuracy(vpSimTargetShape::Box, 1200, 2023);
  std::printf("box (1 cm):    %d readings compared, max |error| = %.3g m, missed = %d\n", box.compared, box.maxError,
              box.missedExpectedHits);
}

TEST(SimProximitySensors, NoHitAndOutOfRangeAreDistinct)
{
  vpRobotPandaSim robot(panda());
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  robot.set_flMe(kFlMe);
  const vpProximityArray array = vpProximityArray::paperMinimal();
  vpSimProximitySensorsParams sp;
  sp.maxRange = 1.0;
  vpSimProximitySensors sensors(array, sp);
  // no target at all
  vpSimProximityScan scan = sensors.sampleNow(robot);
  ASSERT_EQ(scan.readings.size(), 3u);
  for (const auto &r : scan.readings) {
    EXPECT_EQ(r.status, vpSimRangeStatus::NoHit);
    EXPECT_FALSE(r.trueDistance);
    EXPECT_FALSE(r.measured);
  }
  EXPECT_FALSE(scan.allHit());
  EXPECT_FALSE(scan.measuredVector());
  // the board in front of sensor 0 of F_E's plane y = -d, facing the array
  const vpHomogeneousMatrix fMe = robot.get_fMe();
  auto boardAtY = [&](double d, double size) {
    const vpHomogeneousMatrix eMt = frameWithZ(vec3(0, 1, 0), vec3(0, -d, 0));
    robot.setTarget(fMe * eMt, size, size);
  };
  boardAtY(0.5, 2.0);
  scan = sensors.sampleNow(robot);
  EXPECT_TRUE(scan.allHit());
  boardAtY(1.5, 4.0);  // beyond the 1 m range
  scan = sensors.sampleNow(robot);
  for (unsigned i = 0; i < 3; ++i) {
    EXPECT_EQ(scan.readings[i].status, vpSimRangeStatus::OutOfRange) << i;
    ASSERT_TRUE(scan.readings[i].trueDistance);
    EXPECT_GT(*scan.readings[i].trueDistance, 1.0);
    EXPECT_FALSE(scan.readings[i].measured);
  }
  boardAtY(-0.3, 2.0);  // behind the sensors
  scan = sensors.sampleNow(robot);
  for (unsigned i = 0; i < 3; ++i)
    EXPECT_EQ(scan.readings[i].status, vpSimRangeStatus::NoHit) << i;
  // a small board off the rays
  robot.setTarget(fMe * frameWithZ(vec3(0, 1, 0), vec3(1.0, -0.5, 0)), 0.1, 0.1);
  scan = sensors.sampleNow(robot);
  for (unsigned i = 0; i < 3; ++i)
    EXPECT_EQ(scan.readings[i].status, vpSimRangeStatus::NoHit) << i;
  vpSimProximitySensorsParams bad;
  bad.maxRange = -1.0;
  EXPECT_THROW(vpSimProximitySensors(array, bad), vpSimException);
  bad = vpSimProximitySensorsParams();
  bad.noiseAmplitude = std::nan("");
  EXPECT_THROW(vpSimProximitySensors(array, bad), vpSimException);
}

TEST(SimProximitySensors, RaysNeverSeeTheRobot)
{
  vpRobotPandaSim robot(panda());
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  const vpColVector q = vpPandaModel::getQNeutral();
  robot.setPosition(q);
  // A ray through the centre of link 4's capsule, perpendicular to its axis, toward a board behind.
  const vpPandaCapsule &cap = panda().data().capsules[4];
  ASSERT_EQ(cap.link, 4);
  const vpHomogeneousMatrix fM4 = panda().getLinkPoses(q)[4];
  const vpColVector c = fM4 * vpColVector(std::vector<double>{cap.center[0], cap.center[1], cap.center[2], 1.0});
  const vpColVector C = vec3(c[0], c[1], c[2]);
  vpColVector axis = fM4.getRotationMatrix() * vec3(cap.axis[0], cap.axis[1], cap.axis[2]);
  vpColVector perp = vpColVector::crossProd(axis, vec3(0, 0, 1));
  if (perp.frobeniusNorm() < 0.1)
    perp = vpColVector::crossProd(axis, vec3(1, 0, 0));
  perp.normalize();
  const vpColVector O = C + 0.3 * perp, u = -1.0 * perp;
  robot.setTarget(frameWithZ(perp, C - 0.5 * perp), 1.0, 1.0);
  const std::optional<double> withRobot = robot.castRay(O, u, 5.0, true);
  const std::optional<double> sensorRay = robot.castRay(O, u, 5.0);
  ASSERT_TRUE(withRobot) << "the capsule is in the Bullet world";
  // the arm is there (Bullet's convex ray cast against a capsule is only accurate to ~1 cm, see
  // the reference notes; the target mesh is exact) ...
  EXPECT_NEAR(*withRobot, 0.3 - cap.radius, 0.02);
  EXPECT_LT(*withRobot, 0.3);
  ASSERT_TRUE(sensorRay);
  EXPECT_NEAR(*sensorRay, 0.8, 1e-9);  // ... and the sensor group goes through it
  // The same ray as a sensor of the array: place F_E so that sensor 0 sits at O along u.
  const vpProximityArray array = vpProximityArray::paperMinimal();
  const vpThinFieldSensor s0 = array.getSensor(0);
  const vpHomogeneousMatrix fMaxis = frameWithZ(u, O), eMaxis = frameWithZ(s0.getAxis(), s0.getOrigin());
  robot.set_flMe(robot.get_fMflange().inverse() * fMaxis * eMaxis.inverse());
  vpSimProximitySensors sensors(array);
  const vpSimProximityScan scan = sensors.sampleNow(robot);
  ASSERT_EQ(scan.readings[0].status, vpSimRangeStatus::Hit);
  EXPECT_NEAR(*scan.readings[0].trueDistance, 0.8, 1e-9);
}

// A sensor ray is tested against the target alone (rayTestSingle); the validation ray goes through
// the whole world (broad phase, every collider). Away from the arm both must give the same hit, to
// the last bit, and the same misses (off the board, pointing away, too short).
TEST(SimProximitySensors, SensorRayAgainstTheTargetAloneIsTheWorldRayTest)
{
  vpRobotPandaSim robot(panda());
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  robot.setPosition(vpPandaModel::getQNeutral());
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int hits = 0, misses = 0;
  for (int k = 0; k < 400; ++k) {
    // board 2-3 m from the base, facing it, tilted up to 50 deg; rays from 1.8 m out (clear of the arm)
    const vpColVector dirOut = vec3(std::cos(2 * M_PI * u01(rng)), std::sin(2 * M_PI * u01(rng)), 0.0).normalize();
    const vpColVector P = (2.0 + u01(rng)) * dirOut + vec3(0, 0, 0.5);
    vpColVector n = -1.0 * dirOut;
    n = (n + 0.8 * u01(rng) * randomUnit(rng)).normalize();
    robot.setTarget(frameWithZ(n, P), 0.6, 0.6);
    const vpColVector O = 1.8 * dirOut + vec3(0, 0, 0.5);
    vpColVector u = (P - O + 0.6 * (u01(rng) - 0.5) * randomUnit(rng)).normalize();
    if (k % 10 == 0) u = (vec3(0, 0, 1) + 0.3 * randomUnit(rng)).normalize();  // up, away from board and arm
    const double length = 0.3 + 1.5 * u01(rng);
    const std::optional<double> sensor = robot.castRay(O, u, length);
    const std::optional<double> world = robot.castRay(O, u, length, true);
    ASSERT_EQ(sensor.has_value(), world.has_value()) << "ray " << k;
    if (sensor) {
      EXPECT_EQ(*sensor, *world) << "ray " << k;
      ++hits;
    } else {
      ++misses;
    }
  }
  EXPECT_GT(hits, 100);
  EXPECT_GT(misses, 100);
}

TEST(SimProximitySensors, NoiseIsUniformWithinAmplitudeAndSeeded)
{
  vpRobotPandaSim robot(panda());
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  robot.set_flMe(kFlMe);
  robot.setTarget(robot.get_fMe() * frameWithZ(vec3(0, 1, 0), vec3(0, -0.4, 0)), 2.0, 2.0);
  const vpProximityArray array = vpProximityArray::paperRedundant();
  vpSimProximitySensorsParams sp;
  sp.noiseAmplitude = 0.005;
  sp.seed = 77;
  auto run = [&](unsigned seed, int n) {
    vpRobotPandaSim r(panda());
    r.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
    r.set_flMe(kFlMe);
    r.setTarget(robot.getTargetPose(), 2.0, 2.0);
    vpSimProximitySensorsParams p = sp;
    p.seed = seed;
    vpSimProximitySensors s(array, p);
    std::vector<double> noise;
    for (int k = 0; k < n; ++k) {
      r.step();
      const auto &scan = s.read(r);
      for (const auto &rd : scan->readings)
        noise.push_back(*rd.measured - *rd.trueDistance);
    }
    return noise;
  };
  const std::vector<double> a = run(77, 1000), b = run(77, 1000), c = run(78, 1000);
  ASSERT_EQ(a.size(), 4000u);
  double lo = 1, hi = -1, mean = 0;
  for (double e : a) {
    lo = std::min(lo, e);
    hi = std::max(hi, e);
    mean += e / a.size();
  }
  EXPECT_GE(lo, -0.005);
  EXPECT_LE(hi, 0.005);
  EXPECT_LT(lo, -0.0049);  // the whole interval is used: the noise is there
  EXPECT_GT(hi, 0.0049);
  EXPECT_LT(std::fabs(mean), 4 * 0.005 / std::sqrt(3.0 * a.size()));  // 4 sigma of the mean
  EXPECT_EQ(a, b);  // same seed, same readings
  EXPECT_NE(a, c);
  // reset() restarts the same sequence
  vpSimProximitySensors s(array, sp);
  const auto &firstScan = s.read(robot);
  ASSERT_TRUE(firstScan);
  const vpSimProximityReading first = firstScan->readings[0];
  robot.step();
  s.reset();
  const auto &againScan = s.read(robot);
  ASSERT_TRUE(againScan);
  const vpSimProximityReading again = againScan->readings[0];
  ASSERT_TRUE(first.measured && first.trueDistance && again.measured && again.trueDistance);
  EXPECT_EQ(*first.measured - *first.trueDistance, *again.measured - *again.trueDistance);
}

TEST(SimProximitySensors, SamplingPeriodAndLatency)
{
  vpRobotPandaSim robot(panda());
  robot.setSamplingTime(0.0);  // stepped by hand, the sensors updated after every physics step
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  robot.set_flMe(kFlMe);
  robot.setTarget(robot.get_fMe() * frameWithZ(vec3(0.1, 1, 0).normalize(), vec3(0, -0.4, 0)), 2.0, 2.0);
  robot.setVelocity(vpRobot::END_EFFECTOR_FRAME, vpColVector(std::vector<double>{0.02, 0.05, 0.0, 0.0, 0.0, 0.1}));
  const vpProximityArray array = vpProximityArray::paperMinimal();
  vpSimProximitySensorsParams pa;
  pa.noiseAmplitude = 0.0;
  pa.samplingPeriod = 0.01;
  pa.latency = 0.025;
  vpSimProximitySensors delayed(array, pa);
  vpSimProximitySensorsParams pb;
  pb.noiseAmplitude = 0.0;
  vpSimProximitySensors immediate(array, pb);
  std::map<long, vpColVector> history;  // step index -> readings
  int outputs = 0;
  for (int k = 0; k < 300; ++k) {
    const double t = robot.getTime();
    const auto &now = immediate.read(robot);
    ASSERT_TRUE(now && now->trueVector()) << "t = " << t;
    history[std::lround(t / 1e-3)] = *now->trueVector();
    const auto &out = delayed.read(robot);
    if (t < pa.latency - 1e-9) {
      EXPECT_FALSE(out) << "t = " << t;
    } else {
      ASSERT_TRUE(out) << "t = " << t;
      const double ts = out->sampleTime;
      EXPECT_NEAR(std::remainder(ts, pa.samplingPeriod), 0.0, 1e-9) << "t = " << t;  // on the sampling grid
      EXPECT_LE(ts, t - pa.latency + 1e-9);
      EXPECT_GT(ts, t - pa.latency - pa.samplingPeriod - 1e-9);  // the newest sample old enough
      const auto ref = history.find(std::lround(ts / 1e-3));
      ASSERT_NE(ref, history.end()) << "a sample time that is no physics step: " << ts;
      const std::optional<vpColVector> got = out->trueVector();
      ASSERT_TRUE(got) << "t = " << t;
      for (unsigned i = 0; i < 3; ++i)
        EXPECT_EQ((*got)[i], ref->second[i]);
      ++outputs;
    }
    robot.step();
  }
  EXPECT_GT(outputs, 200);
}

// Ties the two libraries: as the arm moves with a constant twist v of F_E (in F_E), the
// simulated readings change as delta_dot = L_S v (eq. (3)-(5), vpThinFieldSensor::interactionAt
// at the origin of F_E) and e_dot = L_e v (eq. (7)/(10), vpProximityArray::interactionMatrix).
TEST(SimProximitySensors, ReadingsFollowTheServoLibraryInteractionMatrix)
{
  vpRobotPandaSim robot(panda());
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  robot.set_flMe(kFlMe);
  const vpColVector eN_T = vec3(0.15, 1.0, -0.1).normalize();
  robot.setTarget(robot.get_fMe() * frameWithZ(eN_T, vec3(0.02, -0.35, 0.01)), 2.0, 2.0);
  const vpProximityArray array = vpProximityArray::paperRedundant();
  vpSimProximitySensorsParams sp;
  sp.noiseAmplitude = 0.0;
  vpSimProximitySensors sensors(array, sp);
  const vpColVector twists[3] = {vpColVector(std::vector<double>{0.02, -0.03, 0.01, 0.05, -0.04, 0.08}),
                                 vpColVector(std::vector<double>{0.0, 0.04, 0.0, 0.0, 0.0, 0.0}),
                                 vpColVector(std::vector<double>{0.0, 0.0, 0.0, 0.1, 0.0, -0.05})};
  const unsigned h = 5;  // steps: 5 ms
  double worst = 0.0;
  // The arm moves in discrete 1 ms steps (joint velocity constant over a step, the Cartesian
  // command re-solved at its start), so the finite difference centred on t0 sees the twist about
  // half a step later than getVelocity() at t0: an O(dt) mismatch of dt/2 |d(L v)/dt|, ~5e-5 of
  // |L v| at these speeds. Bound: 1e-4 |L v|_max (+1e-9). The kinematic test below is exact.
  auto tol = [](const vpColVector &p) { return 1e-4 * p.frobeniusNorm() + 1e-9; };
  const double dt = robot.getParams().dt;
  for (const vpColVector &v : twists) {
    robot.setVelocity(vpRobot::END_EFFECTOR_FRAME, v);
    robot.step(100);  // constant twist established
    const vpColVector dm = *sensors.sampleNow(robot).trueVector();
    robot.step(h);
    const vpColVector d0 = *sensors.sampleNow(robot).trueVector();
    const vpPlane ePlane = robot.getTargetPlaneInE();
    const vpColVector n = ePlane.getNormal();
    // the twist of F_E actually realised at t0 (eJe(q) qdot): within ~1e-4 relative of v, since
    // the Cartesian command is re-solved once per 1 ms step
    vpColVector vm;
    robot.getVelocity(vpRobot::END_EFFECTOR_FRAME, vm);
    for (unsigned j = 0; j < 6; ++j)
      EXPECT_NEAR(vm[j], v[j], 1e-4);
    robot.step(h);
    const vpColVector dp = *sensors.sampleNow(robot).trueVector();
    const vpColVector fd = (dp - dm) / (2 * h * dt);
    vpColVector pred(array.size());
    for (unsigned i = 0; i < array.size(); ++i)
      pred[i] = array.getSensor(i).interactionAt(d0[i], n, vec3(0, 0, 0)) * vm;
    double scale = 0.0;
    for (unsigned i = 0; i < array.size(); ++i) {
      scale = std::max(scale, std::fabs(pred[i]));
      EXPECT_NEAR(fd[i], pred[i], tol(pred)) << "sensor " << i;
      worst = std::max(worst, std::fabs(fd[i] - pred[i]));
    }
    EXPECT_GT(scale, 1e-3);  // the readings do change
    // task level: e = C (delta - delta*), e_dot = L_e v
    const vpColVector efd = array.getC() * fd;
    const vpColVector epred = array.interactionMatrix(d0, n) * vm;
    for (unsigned j = 0; j < 3; ++j)
      EXPECT_NEAR(efd[j], epred[j], tol(epred)) << "task component " << j;
  }
  std::printf("max |finite difference - L_S v| = %.3g m/s\n", worst);
}

TEST(SimProximitySensors, SnapshotDescribesTheScene)
{
  vpRobotPandaSim robot(panda());
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  robot.set_flMe(kFlMe);
  const vpHomogeneousMatrix fMt = robot.get_fMe() * frameWithZ(vec3(0, 1, 0), vec3(0, -0.4, 0));
  robot.setTarget(fMt, 1.0, 0.5);
  const vpProximityArray array = vpProximityArray::paperRedundant();
  vpSimProximitySensors sensors(array);
  const auto &scan = sensors.read(robot);
  vpSceneSnapshot snap;
  robot.fillSnapshot(snap);
  sensors.fillSnapshot(snap);
  EXPECT_EQ(snap.capsules.size(), panda().data().capsules.size() + 2);  // + array mount
  ASSERT_EQ(snap.rays.size(), 4u);
  EXPECT_TRUE(vpsim_test::near(snap.fMe, robot.get_fMe(), 1e-15));
  for (unsigned i = 0; i < 4; ++i) {
    ASSERT_TRUE(snap.rays[i].hit);
    const double d = *scan->readings[i].trueDistance;
    for (unsigned r = 0; r < 3; ++r)
      EXPECT_NEAR((*snap.rays[i].hit)[r], snap.rays[i].origin[r] + d * snap.rays[i].direction[r], 1e-15);
  }
  // corners on the board plane, 1 x 0.5 m
  const vpPlane P = robot.getTargetPlane();
  for (const auto &c : snap.targetCorners)
    EXPECT_NEAR(P.getA() * c[0] + P.getB() * c[1] + P.getC() * c[2] + P.getD(), 0.0, 1e-14);
  const auto &c0 = snap.targetCorners[0], &c1 = snap.targetCorners[1], &c2 = snap.targetCorners[2];
  EXPECT_NEAR(std::hypot(c1[0] - c0[0], c1[1] - c0[1], c1[2] - c0[2]), 1.0, 1e-14);
  EXPECT_NEAR(std::hypot(c2[0] - c1[0], c2[1] - c1[1], c2[2] - c1[2]), 0.5, 1e-14);
  // capsule end points follow the FK: link 1's capsule in F_1
  const vpPandaCapsule &cap = panda().data().capsules[1];
  vpColVector q;
  robot.getPosition(vpRobot::JOINT_STATE, q);
  const vpColVector p0 = panda().getLinkPoses(q)[1] *
                         vpColVector(std::vector<double>{cap.center[0], cap.center[1], cap.center[2] - 0.5 * cap.length, 1.0});
  for (unsigned r = 0; r < 3; ++r)
    EXPECT_NEAR(snap.capsules[1].p0[r], p0[r], 1e-14);
}

// Same tie without the dynamics: F_E moved by the exponential of a twist through the joints
// (teleporting q0 +- eps qdot with eJe qdot = v); error O(eps^2).
TEST(SimProximitySensors, ReadingsFollowTheInteractionMatrixKinematically)
{
  vpRobotPandaSim robot(panda());
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  robot.set_flMe(kFlMe);
  const vpProximityArray array = vpProximityArray::paperRedundant();
  vpSimProximitySensorsParams sp;
  sp.noiseAmplitude = 0.0;
  vpSimProximitySensors sensors(array, sp);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int k = 0; k < 50; ++k) {
    vpColVector q0 = vpPandaModel::getQNeutral();
    for (unsigned i = 0; i < 7; ++i)
      q0[i] += 0.3 * u(rng);
    robot.setPosition(q0);
    const vpColVector eN_T = vec3(0.3 * u(rng), 1.0, 0.3 * u(rng)).normalize();
    robot.setTarget(robot.get_fMe() * frameWithZ(eN_T, vec3(0.05 * u(rng), -0.2 - 0.3 * (u(rng) + 1), 0.05 * u(rng))), 3.0, 3.0);
    vpColVector v(6);
    for (unsigned j = 0; j < 6; ++j)
      v[j] = 0.05 * u(rng);
    const vpMatrix eJe = robot.get_eJe();
    const vpColVector qdot = eJe.pseudoInverse() * v;
    const vpColVector d0 = *sensors.sampleNow(robot).trueVector();
    const vpColVector n = robot.getTargetPlaneInE().getNormal();
    const double eps = 1e-4;
    robot.setPosition(q0 + eps * qdot);
    const vpColVector dp = *sensors.sampleNow(robot).trueVector();
    robot.setPosition(q0 - eps * qdot);
    const vpColVector dm = *sensors.sampleNow(robot).trueVector();
    const vpColVector fd = (dp - dm) / (2 * eps);
    const vpColVector efd = array.getC() * fd;
    const vpColVector epred = array.interactionMatrix(d0, n) * (eJe * qdot);
    for (unsigned i = 0; i < array.size(); ++i) {
      const double pred = array.getSensor(i).interactionAt(d0[i], n, vec3(0, 0, 0)) * (eJe * qdot);
      EXPECT_NEAR(fd[i], pred, 1e-8) << "sample " << k << " sensor " << i;
      worst = std::max(worst, std::fabs(fd[i] - pred));
    }
    for (unsigned j = 0; j < 3; ++j)
      EXPECT_NEAR(efd[j], epred[j], 1e-8) << "sample " << k << " task component " << j;
  }
  std::printf("kinematic: max |finite difference - L_S v| = %.3g m/s\n", worst);
}

// Sensors on any frame of the robot: with mount = Tool the rays leave fMe eMc, with Flange the
// flange, computed here from the robot's poses; their readings are the servo library's ray/plane
// intersection in that frame (analytic geometry), and the paper's scene mounted as the tool gives
// the readings of the scene mounted as F_E, to rounding.
TEST(SimProximitySensors, ArrayMountedOnTheToolOrTheFlange)
{
  vpRobotPandaSim robot(panda());
  robot.set_flMe(kFlMe);
  const vpHomogeneousMatrix eMc(0.02, -0.01, 0.04, 0.2, -0.3, 0.4);
  robot.set_eMc(eMc);
  const vpProximityArray array = vpProximityArray::paperRedundant();
  std::mt19937 rng(7);
  int compared = 0;
  for (const vpSimMountFrame mount : {vpSimMountFrame::Tool, vpSimMountFrame::Flange, vpSimMountFrame::EndEffector}) {
    vpSimProximitySensorsParams sp;
    sp.mount = mount;
    const vpSimProximitySensors sensors(array, sp);
    for (int k = 0; k < 40; ++k) {
      robot.setPosition(randomQ(rng));
      const vpHomogeneousMatrix fMx = mount == vpSimMountFrame::Tool     ? robot.get_fMe() * eMc
                                      : mount == vpSimMountFrame::Flange ? robot.get_fMflange()
                                                                         : robot.get_fMe();
      // a board 30 cm along -y of the mount frame, facing it (+z_T = +y of the mount: the
      // paper's sensors look along -y of their frame)
      const vpHomogeneousMatrix fMt = fMx * vpHomogeneousMatrix(0.0, -0.3, 0.0, -M_PI / 2, 0.0, 0.0);
      robot.setTarget(fMt, 2.0, 2.0);
      const vpSimProximityScan scan = sensors.sampleNow(robot);
      const vpPlane xPlane = [&] {  // the board's plane in the mount frame
        const vpHomogeneousMatrix xMt = fMx.inverse() * fMt;
        const vpColVector n = xMt.getRotationMatrix().getCol(2);
        const vpColVector p(xMt.getTranslationVector());
        return vpPlane(n[0], n[1], n[2], -vpColVector::dotProd(n, p));
      }();
      for (unsigned i = 0; i < array.size(); ++i) {
        const vpThinFieldSensor s = array.getSensor(i);
        const vpColVector O = fMx.getRotationMatrix() * s.getOrigin() + vpColVector(fMx.getTranslationVector());
        const vpColVector u = fMx.getRotationMatrix() * s.getAxis();
        for (unsigned r = 0; r < 3; ++r) {
          EXPECT_NEAR(scan.fOrigins[i][r], O[r], 1e-12);
          EXPECT_NEAR(scan.fDirections[i][r], u[r], 1e-12);
        }
        const std::optional<double> d = s.measure(xPlane);
        ASSERT_TRUE(d.has_value());
        ASSERT_EQ(scan.readings[i].status, vpSimRangeStatus::Hit);
        EXPECT_NEAR(*scan.readings[i].trueDistance, *d, 1e-9);
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 3 * 40 * static_cast<int>(array.size()));
}

// The trap of a program written for vpRobotFranka: the array as the tool (set_eMc) with the
// sensors simulated on F_E used to see nothing; on the tool frame they see what the case study's
// F_E mount sees.
TEST(SimProximitySensors, PaperSceneMountedAsTheToolSeesWhatTheEndEffectorMountSees)
{
  const vpPandaPaperScene scene;
  vpRobotPandaSim asE(panda()), asTool(panda());
  scene.setUp(asE);
  scene.setUp(asTool, vpPandaPaperScene::Mount::Tool);
  EXPECT_TRUE(vpsim_test::near(asTool.get_fMe() * asTool.get_eMc(), asE.get_fMe(), 1e-12));
  const vpProximityArray array = vpProximityArray::paperRedundant();
  vpSimProximitySensorsParams onTool;
  onTool.mount = vpSimMountFrame::Tool;
  const vpSimProximityScan e = vpSimProximitySensors(array).sampleNow(asE);
  const vpSimProximityScan t = vpSimProximitySensors(array, onTool).sampleNow(asTool);
  const vpSimProximityScan trap = vpSimProximitySensors(array).sampleNow(asTool);  // rays from the flange
  ASSERT_TRUE(e.allHit());
  ASSERT_TRUE(t.allHit());
  for (unsigned i = 0; i < array.size(); ++i)
    EXPECT_NEAR(*t.readings[i].trueDistance, *e.readings[i].trueDistance, 1e-9);
  EXPECT_FALSE(trap.allHit());
}
