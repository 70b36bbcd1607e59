// SPDX-License-Identifier: GPL-2.0-or-later
// Issue 20: the MuJoCo baseline is the same system as the project's before it is timed against it.
//   - forward kinematics of the generated MJCF = vpPandaModel's, to 1e-9 m / 1e-9;
//   - rangefinder readings = the analytic ray/plane intersection (and -1 where the ray misses);
//   - the closed-loop case I with both engines (vpClosedLoop on each plant): joint trajectories compared.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <visp_proximity/sim/vpPandaModel.h>
#include <visp_proximity/sim/vpRobotPandaSim.h>
#include <visp_proximity/sim/vpSimProximitySensors.h>

#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCaseRunner.h>
#include <casestudy/vpCaseScene.h>
#include <casestudy/vpClosedLoop.h>

#include "vpBenchCaseConfig.h"
#include "vpBenchMujoco.h"
#include "vpBenchMujocoPlant.h"

namespace
{
const vpPandaModel &model()
{
  static const vpPandaModel m = vpPandaModel::load(std::string(VPPROX_DATA_DIR) + "/panda.yaml");
  return m;
}
using vpprox_bench::paperConfig;
vpColVector randomJoints(std::mt19937 &rng)
{
  vpColVector q(7);
  for (unsigned i = 0; i < 7; ++i) {
    std::uniform_real_distribution<double> u(model().data().qMin[i], model().data().qMax[i]);
    q[i] = u(rng);
  }
  return q;
}
// Largest |entry| of A - B over the 3x4 upper part (rotation entries and translation, m).
void poseDiff(const vpHomogeneousMatrix &A, const vpHomogeneousMatrix &B, double &dR, double &dt)
{
  for (unsigned r = 0; r < 3; ++r) {
    for (unsigned c = 0; c < 3; ++c) dR = std::max(dR, std::fabs(A[r][c] - B[r][c]));
    dt = std::max(dt, std::fabs(A[r][3] - B[r][3]));
  }
}
// Analytic reading of sensor i of \p array on the board: distance along the ray to the plane z = 0
// of F_T, or -1 when the hit point is off the rectangle or behind the sensor.
double analyticRange(const vpHomogeneousMatrix &fMe, const vpThinFieldSensor &s, const vpHomogeneousMatrix &fMt, double w, double h)
{
  const vpHomogeneousMatrix tMe = fMt.inverse() * fMe;
  const vpColVector o = tMe.getRotationMatrix() * s.getOrigin() + vpColVector(tMe.getTranslationVector());
  const vpColVector u = tMe.getRotationMatrix() * s.getAxis();
  if (u[2] >= 0.0) return -1.0;
  const double d = -o[2] / u[2];
  const double x = o[0] + d * u[0], y = o[1] + d * u[1];
  return (d >= 0.0 && std::fabs(x) <= 0.5 * w && std::fabs(y) <= 0.5 * h) ? d : -1.0;
}
}  // namespace

// Every frame of the MJCF's kinematic tree (links 1-7, flange, array frame F_E) against
// vpPandaModel at 50 random configurations within the limits.
TEST(BenchMujoco, ForwardKinematicsEqualsPandaModel)
{
  const vpCaseScene scene(paperConfig());
  vpBenchMujoco mj(model(), vpBenchMujocoSettings::userDefaults(model()), scene.flMe());
  std::mt19937 rng(20);
  double dR = 0.0, dt = 0.0;
  for (int k = 0; k < 50; ++k) {
    const vpColVector q = randomJoints(rng);
    mj.setPosition(q.data);
    const std::vector<vpHomogeneousMatrix> P = model().getLinkPoses(q);
    for (int i = 1; i <= 8; ++i) poseDiff(mj.framePose(i), P[static_cast<std::size_t>(i)], dR, dt);
    poseDiff(mj.framePose(9), P[8] * scene.flMe(), dR, dt);
  }
  std::printf("FK MuJoCo vs vpPandaModel, 50 configurations, 9 frames: max |dt| = %.3g m, max |dR_ij| = %.3g\n", dt, dR);
  EXPECT_LT(dt, 1e-9);
  EXPECT_LT(dR, 1e-9);
}

// The rangefinders of the paper's scene (board of config/paper.yaml, minimal and redundant arrays)
// against the analytic ray/rectangle intersection, and against Bullet's ray test (vpRobotPandaSim),
// at 200 configurations around the initial one; then on a 2 cm board that most rays miss.
TEST(BenchMujoco, RangefinderEqualsAnalyticIntersection)
{
  const vpCaseScene scene(paperConfig());
  for (const char *name : {"minimal", "redundant"}) {
    const vpProximityArray array = vpCaseScene::makeArray(paperConfig(), name);
    for (const double size : {0.0, 0.02}) {  // 0: the configured board
      const double w = size > 0 ? size : scene.targetWidth(), h = size > 0 ? size : scene.targetHeight();
      const vpBenchMujocoBoard board{scene.fMt(), w, h};
      vpBenchMujoco mj(model(), vpBenchMujocoSettings::userDefaults(model()), scene.flMe(), &array, &board);
      vpRobotPandaSim robot(model());
      robot.set_flMe(scene.flMe());
      robot.setTarget(scene.fMt(), w, h);
      vpSimProximitySensorsParams sp;
      sp.maxRange = 5.0;
      const vpSimProximitySensors sensors(array, sp);
      std::mt19937 rng(7);
      std::uniform_real_distribution<double> dq(-0.15, 0.15);
      double err = 0.0, errBullet = 0.0;
      int hits = 0, misses = 0, statusMismatch = 0;
      for (int k = 0; k < 200; ++k) {
        vpColVector q = scene.initialJoints();
        for (unsigned i = 0; i < 7; ++i) q[i] += dq(rng);
        mj.setPosition(q.data);
        robot.setPosition(q);
        const vpHomogeneousMatrix fMe = model().get_fMflange(q) * scene.flMe();
        const vpSimProximityScan scan = sensors.sampleNow(robot);
        for (unsigned i = 0; i < array.size(); ++i) {
          const double a = analyticRange(fMe, array.getSensor(i), scene.fMt(), w, h), r = mj.range(i);
          if (a < 0.0) {
            ++misses;
            if (r != -1.0) ++statusMismatch;
            continue;
          }
          ++hits;
          if (r < 0.0) {
            ++statusMismatch;
            continue;
          }
          err = std::max(err, std::fabs(r - a));
          if (scan.readings[i].trueDistance) {
            errBullet = std::max(errBullet, std::fabs(*scan.readings[i].trueDistance - a));
          }
        }
      }
      std::printf("rangefinders (%s array, board %.2f m): %d hits, %d misses, %d hit/miss disagreements; max |MuJoCo - analytic| = "
                  "%.3g m, max |Bullet ray test - analytic| = %.3g m\n",
                  name, w, hits, misses, statusMismatch, err, errBullet);
      EXPECT_EQ(statusMismatch, 0);
      EXPECT_GT(hits, 0);
      EXPECT_LT(err, 1e-12);
      if (size > 0) {
        EXPECT_GT(misses, 0);
      }
    }
  }
}

// Case I of config/paper.yaml (minimal array, classical law) with both engines: the real loop
// (vpClosedLoop) on the Bullet Panda and on vpBenchMujocoPlant, same noise draws (the same sensor
// model), the same command resolution (vpPandaCommandResolver). Both must end alike; the joint
// trajectories differ only by how each engine executes the joint velocity targets it is given:
// q(t) = q(0) + int target + int e, e = qdot - target the tracking error, and what the loop does not
// correct (3 of the 6 twist components, the arm's redundancy) keeps the integrated difference. The
// tolerance is that integral: |q_mujoco,i - q_bullet,i| <= int |e_mujoco,i| + |e_bullet,i| dt (max over
// the joints), each engine's tracking error measured in its own run. A wrong model (a link offset,
// a wrong joint axis, a sensor misplaced) moves the arm somewhere else for the same readings; every
// ray MuJoCo casts is checked against the analytic ray/plane intersection, and MuJoCo's F_E against
// vpPandaModel's at the same joints, at every sample.
TEST(BenchMujoco, ClosedLoopCaseIJointTrajectories)
{
  const vpCaseConfig &cfg = paperConfig();
  std::vector<std::array<double, 7>> qBullet;
  double sumSq = 0.0, maxTrack = 0.0;
  std::array<double, 7> l1Bullet{};
  long n = 0;
  vpRunSpec spec;
  spec.caseId = 1;
  spec.array = "minimal";
  spec.law = vpCaseLaw::classical;
  spec.onPhysicsStep = [&](const vpRobotPandaSim &robot) {
    vpColVector q(7), qd(7);
    robot.getPosition(vpRobot::JOINT_STATE, q);
    robot.getVelocity(vpRobot::JOINT_STATE, qd);
    const vpColVector u = robot.getJointVelocityCommand();
    std::array<double, 7> a{};
    for (unsigned i = 0; i < 7; ++i) {
      a[i] = q[i];
      const double e = std::fabs(qd[i] - u[i]);
      maxTrack = std::max(maxTrack, e);
      sumSq += e * e;
      l1Bullet[i] += e * cfg.robot.physics_dt_s;
      ++n;
    }
    qBullet.push_back(a);
  };
  const vpRunResult rb = runCase(cfg, spec);
  const double rmsBullet = std::sqrt(sumSq / static_cast<double>(n));
  vpClosedLoop loop(cfg, spec, vpBenchMujocoPlant::factory(vpBenchMujocoSettings::userDefaults(model()), true, true));
  while (loop.step()) {
  }
  const vpRunResult rm = loop.finish();
  const vpBenchMujocoStats st = dynamic_cast<const vpBenchMujocoPlant &>(loop.plant()).stats();

  ASSERT_EQ(toString(rm.status), std::string(toString(rb.status))) << rm.message;
  ASSERT_EQ(rb.steps, rm.steps);
  ASSERT_EQ(qBullet.size(), st.q.size());
  double dq = 0.0, dqEnd = 0.0;
  std::size_t kMax = 0;
  for (std::size_t k = 0; k < qBullet.size(); ++k)
    for (std::size_t i = 0; i < 7; ++i) {
      const double d = std::fabs(qBullet[k][i] - st.q[k][i]);
      if (d > dq) {
        dq = d;
        kMax = k;
      }
      if (k + 1 == qBullet.size()) dqEnd = std::max(dqEnd, d);
    }
  double bound = 0.0;
  for (std::size_t i = 0; i < 7; ++i) bound = std::max(bound, l1Bullet[i] + st.l1TrackingError[i]);
  std::printf("case I, %zu physics steps: Bullet |e_true| %.3g -> %.3g m (%s), MuJoCo %.3g -> %.3g m (%s); max |q_mujoco - q_bullet| = "
              "%.3g rad (at t = %.3f s), %.3g rad at the end; tolerance max_i int |e_mujoco,i| + |e_bullet,i| dt = %.3g rad\n",
              qBullet.size(), rb.initialErrorTrue, rb.finalErrorTrue, toString(rb.status), rm.initialErrorTrue, rm.finalErrorTrue,
              toString(rm.status), dq, static_cast<double>(kMax + 1) * cfg.robot.physics_dt_s, dqEnd, bound);
  std::printf("velocity tracking |qdot - target| in the run: Bullet max %.3g rms %.3g rad/s, MuJoCo max %.3g rms %.3g rad/s; "
              "MuJoCo's rays vs analytic: max %.3g m, its F_E vs vpPandaModel's: max %.3g\n",
              maxTrack, rmsBullet, st.maxTrackingError, st.rmsTrackingError, st.maxRayError, st.maxFkError);
  EXPECT_EQ(rb.status, vpRunStatus::Converged);
  EXPECT_LT(rb.finalErrorTrue, cfg.stop.convergence_threshold_m);
  EXPECT_LT(rm.finalErrorTrue, cfg.stop.convergence_threshold_m);
  EXPECT_LT(st.maxRayError, 1e-12);
  EXPECT_LT(st.maxFkError, 1e-9);
  EXPECT_LE(dq, bound);
}

// Informational and a guard on the settings: tracking a constant joint velocity from q0 for 300
// steps (as vpproxBenchSimCheck for Bullet), MuJoCo with and without the bias compensation and with
// the Euler integrator (expected to blow up with these gains). The baseline's own settings must
// track within 1e-2 rad/s after 100 steps.
TEST(BenchMujoco, ConstantVelocityTracking)
{
  const double q0[7] = {0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.785};
  const double u[7] = {0.10, -0.08, 0.06, 0.10, -0.12, 0.10, 0.15};
  auto track = [&](vpBenchMujocoSettings s) {
    vpBenchMujoco mj(model(), s, vpHomogeneousMatrix());
    mj.setPosition(q0);
    mj.setVelocityTargets(u);
    double err = 0.0, q[7], qd[7];
    for (int k = 0; k < 300; ++k) {
      mj.step();
      mj.getJoints(q, qd);
      if (k >= 100)
        for (int i = 0; i < 7; ++i) err = std::isfinite(qd[i]) ? std::max(err, std::fabs(qd[i] - u[i])) : INFINITY;
    }
    return err;
  };
  const vpBenchMujocoSettings base = vpBenchMujocoSettings::userDefaults(model());
  vpBenchMujocoSettings noComp = base, euler = base;
  noComp.biasCompensation = false;
  euler.implicitIntegrator = false;
  const double eBase = track(base), eNoComp = track(noComp), eEuler = track(euler);
  std::printf("MuJoCo constant-velocity tracking (steps 100-300), max |qdot - u|: baseline %.3g rad/s, without bias compensation "
              "%.3g rad/s, Euler integrator %.3g rad/s\n",
              eBase, eNoComp, eEuler);
  EXPECT_LT(eBase, 1e-2);
}
