// SPDX-License-Identifier: GPL-2.0-or-later
#include <visp_proximity/sim/vpSimProximitySensors.h>

#include <cmath>
#include <sstream>

#include <visp_proximity/sim/vpSimException.h>

#include "vpSimDetail.h"

namespace
{
using vpSimDetail::num;

void requireNonNegative(double v, const char *name)
{
  if (!(std::isfinite(v) && v >= 0.0))
    throw vpSimException(vpSimException::badParameter,
                         std::string("vpSimProximitySensorsParams::") + name + " = " + num(v) + ", must be finite and >= 0");
}
// Slack for comparing simulated times (multiples of dt): far below any dt, far above round-off.
constexpr double kTimeEps = 1e-9;
}  // namespace

bool vpSimProximityScan::allHit() const
{
  for (const vpSimProximityReading &r : readings)
    if (r.status != vpSimRangeStatus::Hit)
      return false;
  return !readings.empty();
}

std::optional<vpColVector> vpSimProximityScan::measuredVector() const
{
  if (!allHit())
    return std::nullopt;
  vpColVector v(static_cast<unsigned>(readings.size()));
  for (unsigned i = 0; i < v.size(); ++i)
    v[i] = *readings[i].measured;
  return v;
}

std::optional<vpColVector> vpSimProximityScan::trueVector() const
{
  if (!allHit())
    return std::nullopt;
  vpColVector v(static_cast<unsigned>(readings.size()));
  for (unsigned i = 0; i < v.size(); ++i)
    v[i] = *readings[i].trueDistance;
  return v;
}

vpSimProximitySensors::vpSimProximitySensors(const vpProximityArray &trueArray, const vpSimProximitySensorsParams &params)
  : m_params(params), m_n(trueArray.size()), m_rng(params.seed)
{
  if (!(std::isfinite(params.maxRange) && params.maxRange > 0.0))
    throw vpSimException(vpSimException::badParameter,
                         "vpSimProximitySensorsParams::maxRange = " + num(params.maxRange) + " m, must be finite and > 0");
  requireNonNegative(params.noiseAmplitude, "noiseAmplitude");
  requireNonNegative(params.samplingPeriod, "samplingPeriod");
  if (params.mount != vpSimMountFrame::EndEffector && params.mount != vpSimMountFrame::Tool &&
      params.mount != vpSimMountFrame::Flange)
    throw vpSimException(vpSimException::badParameter, "vpSimProximitySensorsParams::mount = " +
                                                           std::to_string(static_cast<int>(params.mount)) +
                                                           ", allowed: EndEffector, Tool, Flange");
  requireNonNegative(params.latency, "latency");
  if (!(std::isfinite(params.searchLength) && params.searchLength > params.maxRange))
    throw vpSimException(vpSimException::badParameter, "vpSimProximitySensorsParams::searchLength = " + num(params.searchLength) +
                                                           " m, must be finite and > maxRange = " + num(params.maxRange));
  for (unsigned i = 0; i < m_n; ++i) {
    const vpThinFieldSensor s = trueArray.getSensor(i);
    m_eS.push_back({s.getOrigin()[0], s.getOrigin()[1], s.getOrigin()[2]});
    m_eN.push_back({s.getAxis()[0], s.getAxis()[1], s.getAxis()[2]});
  }
}

void vpSimProximitySensors::sample(const vpSimSensorPlatform &platform, vpSimProximityScan &scan, std::mt19937 *rng) const
{
  vpHomogeneousMatrix fMe;  // the mount frame's pose (F_E by default)
  platform.getMountPose(m_params.mount, fMe);
  scan.sampleTime = platform.getTime();
  scan.readings.resize(m_n);
  scan.fOrigins.resize(m_n);
  scan.fDirections.resize(m_n);
  const double a = m_params.noiseAmplitude;
  std::uniform_real_distribution<double> noise(-a, a);
  for (unsigned i = 0; i < m_n; ++i) {
    std::array<double, 3> &o = scan.fOrigins[i];
    std::array<double, 3> &u = scan.fDirections[i];
    for (unsigned r = 0; r < 3; ++r) {
      o[r] = fMe[r][3];
      u[r] = 0.0;
      for (unsigned c = 0; c < 3; ++c) {
        o[r] += fMe[r][c] * m_eS[i][c];
        u[r] += fMe[r][c] * m_eN[i][c];
      }
    }
    const double draw = (rng && a > 0.0) ? noise(*rng) : 0.0;
    vpSimProximityReading &rd = scan.readings[i];
    rd = vpSimProximityReading();
    const std::optional<double> s = platform.hasTarget() ? platform.castSensorRay(o.data(), u.data(), m_params.searchLength) : std::nullopt;
    if (!s) {
      rd.status = vpSimRangeStatus::NoHit;
    } else if (*s > m_params.maxRange) {
      rd.status = vpSimRangeStatus::OutOfRange;
      rd.trueDistance = *s;
    } else {
      rd.status = vpSimRangeStatus::Hit;
      rd.trueDistance = *s;
      rd.measured = *s + draw;
    }
  }
}

void vpSimProximitySensors::update(const vpSimSensorPlatform &platform)
{
  const double t = platform.getTime();
  bool due;
  if (m_params.samplingPeriod <= 0.0)
    due = !m_lastSample || t > *m_lastSample + kTimeEps;
  else
    due = !m_lastSample || t >= m_nextDue - kTimeEps;
  if (!due)
    return;
  if (m_params.samplingPeriod > 0.0) {
    if (!m_lastSample)
      m_nextDue = t;
    while (m_nextDue <= t + kTimeEps)
      m_nextDue += m_params.samplingPeriod;
  }
  if (m_spare.empty()) {
    m_queue.emplace_back();
  } else {
    m_queue.push_back(std::move(m_spare.back()));
    m_spare.pop_back();
  }
  sample(platform, m_queue.back(), &m_rng);
  m_lastSample = t;
}

const std::optional<vpSimProximityScan> &vpSimProximitySensors::output(double t)
{
  // newest queued sample with sampleTime <= t - latency
  while (!m_queue.empty() && m_queue.front().sampleTime <= t - m_params.latency + kTimeEps) {
    if (m_output)
      m_spare.push_back(std::move(*m_output));
    m_output = std::move(m_queue.front());
    m_queue.pop_front();
  }
  return m_output;
}

const std::optional<vpSimProximityScan> &vpSimProximitySensors::read(const vpSimSensorPlatform &platform)
{
  update(platform);
  return output(platform.getTime());
}

vpSimProximityScan vpSimProximitySensors::sampleNow(const vpSimSensorPlatform &platform) const
{
  vpSimProximityScan scan;
  sample(platform, scan, nullptr);  // noise-free: the generator is not used
  return scan;
}

void vpSimProximitySensors::reset()
{
  m_queue.clear();
  m_output.reset();
  m_lastSample.reset();
  m_nextDue = 0.0;
  m_rng.seed(m_params.seed);
}

void vpSimProximitySensors::fillSnapshot(vpSceneSnapshot &snap) const
{
  if (!m_output)
    return;
  const vpSimProximityScan &s = *m_output;
  for (unsigned i = 0; i < s.readings.size(); ++i) {
    vpSnapshotRay ray;
    ray.origin = s.fOrigins[i];
    ray.direction = s.fDirections[i];
    ray.maxRange = m_params.maxRange;
    if (s.readings[i].status == vpSimRangeStatus::Hit) {
      const double d = *s.readings[i].trueDistance;
      ray.hit = std::array<double, 3>{ray.origin[0] + d * ray.direction[0], ray.origin[1] + d * ray.direction[1],
                                      ray.origin[2] + d * ray.direction[2]};
    }
    snap.rays.push_back(ray);
  }
}
