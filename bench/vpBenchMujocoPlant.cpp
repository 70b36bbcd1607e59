// SPDX-License-Identifier: GPL-2.0-or-later
// The case-study plant on MuJoCo: see vpBenchMujocoPlant.h.
#include "vpBenchMujocoPlant.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <visp_proximity/sim/vpSimBoard.h>

#include <casestudy/vpCaseScene.h>

struct vpBenchMujocoPlant::Impl {
  // What the sensors sample: MuJoCo's F_E and time, rays cast by MuJoCo against the board alone.
  struct Platform final : public vpSimSensorPlatform {
    Impl &I;
    explicit Platform(Impl &impl) : I(impl) {}
    double getTime() const override { return I.mj.time(); }
    void get_fMe(vpHomogeneousMatrix &fMe) const override { I.mj.get_fMe(fMe); }
    bool hasTarget() const override { return true; }
    std::optional<double> castSensorRay(const double *o, const double *u, double length) const override
    {
      const double s = I.mj.castBoardRay(o, u);
      if (I.check) I.checkRay(o, u, s);
      if (s < 0.0 || s > length) return std::nullopt;
      return s;
    }
  };

  const vpCaseScene &scene;
  const vpBenchMujocoBoard board;
  vpBenchMujoco mj;
  vpPandaCommandResolver command;
  Platform platform;
  const bool record, check;
  const double dt;
  const vpPlane fPlane;  // the board's plane in F_0, n . x + D = 0
  vpBenchMujocoStats st;
  double sumSq{0.0};
  long nSq{0};
  vpPandaCommandResolver::Vec7 targets;

  Impl(const vpCaseScene &s, const vpBenchMujocoSettings &settings, bool rec, bool chk)
    : scene(s), board{s.fMt(), s.targetWidth(), s.targetHeight()}, mj(s.model(), settings, s.flMe(), nullptr, &board),
      command(s.model(), settings.dt, s.robotParams().singularValueThreshold, s.robotParams().maxDamping), platform(*this),
      record(rec), check(chk), dt(settings.dt), fPlane(vpSimBoard(s.fMt(), s.targetWidth(), s.targetHeight()).getPlane())
  {
    command.set_flMe(s.flMe());
    mj.setPosition(s.initialJoints().data);
    mj.beginStep();  // the poses of the state each step starts from are computed ahead (mj_step1)
  }

  // One physics step: the targets resolved at the current joints, actuation and integration
  // (mj_step2), then mj_step1 of the next state, so that poses and time are current for the sensors.
  void physicsStep()
  {
    double q[7], qd[7];
    mj.getJoints(q, nullptr);
    command.resolve(q, targets);
    mj.setVelocityTargets(targets.data());
    mj.endStep();
    mj.beginStep();
    mj.getJoints(q, qd);
    for (std::size_t i = 0; i < 7; ++i) {
      const double e = std::fabs(qd[i] - targets(static_cast<int>(i)));
      st.maxTrackingError = std::max(st.maxTrackingError, e);
      sumSq += e * e;
      ++nSq;
      st.l1TrackingError[i] += e * dt;
    }
    if (record) st.q.push_back({q[0], q[1], q[2], q[3], q[4], q[5], q[6]});
    ++st.physicsSteps;
  }
  void checkRay(const double *o, const double *u, double s)
  {
    const double num = -(fPlane.getA() * o[0] + fPlane.getB() * o[1] + fPlane.getC() * o[2] + fPlane.getD()),
                 den = fPlane.getA() * u[0] + fPlane.getB() * u[1] + fPlane.getC() * u[2];
    if (s >= 0.0) st.maxRayError = std::max(st.maxRayError, std::fabs(s - num / den));
    double q[7];
    mj.getJoints(q, nullptr);
    vpColVector qc(7);
    for (unsigned i = 0; i < 7; ++i) qc[i] = q[i];
    const vpHomogeneousMatrix fMeModel = scene.model().get_fMflange(qc) * scene.flMe();
    vpHomogeneousMatrix fMe;
    mj.get_fMe(fMe);
    for (unsigned r = 0; r < 3; ++r)
      for (unsigned c = 0; c < 4; ++c) st.maxFkError = std::max(st.maxFkError, std::fabs(fMe[r][c] - fMeModel[r][c]));
  }
};

vpBenchMujocoPlant::vpBenchMujocoPlant(const vpCaseScene &scene, const vpProximityArray &trueArray,
                                       const vpBenchMujocoSettings &settings, bool record, bool check)
  : vpCasePlant(trueArray, scene.sensorParams()), m(std::make_unique<Impl>(scene, settings, record, check))
{
}

vpBenchMujocoPlant::~vpBenchMujocoPlant() = default;

vpCasePlantFactory vpBenchMujocoPlant::factory(const vpBenchMujocoSettings &settings, bool record, bool check)
{
  return [settings, record, check](const vpCaseScene &scene, const vpProximityArray &trueArray) {
    return std::make_unique<vpBenchMujocoPlant>(scene, trueArray, settings, record, check);
  };
}

const vpSimSensorPlatform &vpBenchMujocoPlant::platform() const { return m->platform; }

void vpBenchMujocoPlant::getJoints(vpColVector &q) const
{
  q.resize(7, false);
  m->mj.getJoints(q.data, nullptr);
}

std::optional<vpCaseStop> vpBenchMujocoPlant::run(const vpColVector *v, int nSteps, bool checkFaults)
{
  if (v) {
    const vpPandaModelData &d = m->scene.model().data();
    const double s = vpPandaCommandResolver::twistScale(v->data, d.vMax, d.wMax);
    vpPandaCommandResolver::Vec6 twist;
    for (int i = 0; i < 6; ++i) twist(i) = s * (*v)[static_cast<unsigned>(i)];
    m->command.setTwist(vpPandaCommandResolver::Frame::EndEffector, twist, s);
  } else {
    m->command.stop();
  }
  return steps(nSteps, checkFaults);
}

std::optional<vpCaseStop> vpBenchMujocoPlant::runJoints(const vpColVector &qdot, int nSteps, bool checkFaults)
{
  m->command.setJointVelocity(qdot.data);
  return steps(nSteps, checkFaults);
}

// As the Bullet plant: the sensors updated after every step; a joint braked at its limit or a
// damped (near-singular) resolution stops the run.
std::optional<vpCaseStop> vpBenchMujocoPlant::steps(int nSteps, bool checkFaults)
{
  for (int k = 0; k < nSteps; ++k) {
    m->physicsStep();
    m_sensors.update(m->platform);
    if (!checkFaults) continue;
    if (const auto j = m->command.jointLimitReached())
      return vpCaseStop{vpRunStatus::JointLimit,
                        "joint " + std::to_string(*j + 1) + " reached its limit at t = " + std::to_string(m->mj.time()) + " s"};
    if (m->command.isNearSingularity())
      return vpCaseStop{vpRunStatus::Singular, "robot near a singularity (sigma_min(fJe) = " +
                                                   std::to_string(m->command.getSmallestSingularValue().value_or(0.0)) +
                                                   ") at t = " + std::to_string(m->mj.time()) + " s"};
  }
  return std::nullopt;
}

void vpBenchMujocoPlant::get_eJe(vpMatrix &eJe) const
{
  vpColVector q;
  getJoints(q);
  eJe = m->scene.model().get_eJe(q, m->scene.flMe());
}

void vpBenchMujocoPlant::getJointLimits(vpColVector &qMin, vpColVector &qMax) const
{
  qMin = m->scene.model().getQMin();
  qMax = m->scene.model().getQMax();
}

void vpBenchMujocoPlant::fillSnapshot(vpSceneSnapshot &snap) const
{
  m->mj.fillCapsules(snap);
  m->mj.get_fMe(snap.fMe);
  snap.rays.clear();
  const vpHomogeneousMatrix &fMt = m->board.fMt;
  const double hw = 0.5 * m->board.width, hh = 0.5 * m->board.height;
  const double corners[4][2] = {{-hw, -hh}, {hw, -hh}, {hw, hh}, {-hw, hh}};
  for (std::size_t k = 0; k < 4; ++k)
    for (unsigned r = 0; r < 3; ++r)
      snap.targetCorners[k][r] = fMt[r][0] * corners[k][0] + fMt[r][1] * corners[k][1] + fMt[r][3];
}

vpBenchMujocoStats vpBenchMujocoPlant::stats() const
{
  vpBenchMujocoStats s = m->st;
  s.rmsTrackingError = m->nSq > 0 ? std::sqrt(m->sumSq / static_cast<double>(m->nSq)) : 0.0;
  return s;
}
