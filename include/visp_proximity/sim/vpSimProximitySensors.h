// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpSimProximitySensors.h
  \brief Ray-cast simulation of the proximity array mounted on the simulated Panda.
*/
#pragma once

#include <array>
#include <deque>
#include <optional>
#include <random>
#include <vector>

#include <visp3/core/vpColVector.h>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/sim/vpSceneSnapshot.h>
#include <visp_proximity/sim/vpSimSensorPlatform.h>

/*! Result of one sensor's ray. */
enum class vpSimRangeStatus {
  Hit,        //!< the target is seen within the maximum range
  OutOfRange, //!< the target is on the ray, beyond the maximum range
  NoHit       //!< the ray does not meet the target (misses the board, or it is behind the sensor)
};

/*! One sensor's reading. Distances are along the sensor axis from its origin (m). */
struct vpSimProximityReading {
  vpSimRangeStatus status{vpSimRangeStatus::NoHit};  //!< hit, out of range, or nothing on the ray
  std::optional<double> trueDistance;  //!< noise-free; set for Hit and OutOfRange (ground truth)
  std::optional<double> measured;      //!< noisy reading; set for Hit only (not clamped at 0)
};

/*! Readings of all sensors sampled at one instant, with the rays in F_0 at that instant. */
struct vpSimProximityScan {
  double sampleTime{0.0};  //!< simulated time of the sample (s)
  std::vector<vpSimProximityReading> readings;     //!< one per sensor, in the array's order
  std::vector<std::array<double, 3>> fOrigins;     //!< sensor origins in F_0 (m)
  std::vector<std::array<double, 3>> fDirections;  //!< unit sensor axes in F_0

  bool allHit() const;                    //!< every reading has status Hit
  /*! Measured (noisy) readings as a vector, or nullopt unless allHit(). */
  std::optional<vpColVector> measuredVector() const;
  /*! Noise-free readings as a vector, or nullopt unless allHit(). */
  std::optional<vpColVector> trueVector() const;
};

/*! Sensor model settings. */
struct vpSimProximitySensorsParams {
  double maxRange{1.0};        //!< m, > 0: beyond it a seen target gives OutOfRange
  double noiseAmplitude{0.005};  //!< a (m), >= 0: measured = true + U[-a, a] (paper: 5 mm)
  unsigned int seed{1};        //!< seed of the noise generator (std::mt19937)
  double samplingPeriod{0.0};  //!< s, >= 0; 0 = a new sample at every update()
  double latency{0.0};         //!< s, >= 0: the output is the newest sample at least this old
  /*! Length (m) of the cast ray used to tell OutOfRange from NoHit; > maxRange. */
  double searchLength{10.0};
  /*! Frame of the platform the array is fixed on: the array's sensor origins and axes are in it.
      EndEffector (F_E) by default; Tool for an array mounted as the tool (set_eMc), so that the
      same program commands TOOL_FRAME on the simulator and on a vpRobotFranka. */
  vpSimMountFrame mount{vpSimMountFrame::EndEffector};
};

/*!
  \class vpSimProximitySensors
  \brief The true array (vpProximityArray: sensor origins S_i and axes n_Si in the mount frame,
  F_E by default, see vpSimProximitySensorsParams::mount) simulated by one closest-hit ray per
  sensor from S_i along n_Si, expressed in F_0 with the platform's current pose of that frame
  (vpSimSensorPlatform::getMountPose; vpSimSensorPlatform::castSensorRay: Bullet's ray test against the board for
  vpRobotPandaSim, the analytic ray/rectangle intersection for vpSimKinematicEndEffector). A
  sensor never sees the robot; only the target is seen.

  Timing: update(platform) takes a sample when one is due (every call if samplingPeriod = 0, else on
  the grid k * samplingPeriod, at the first call at or after the instant) and queues it; output(t)
  is the newest queued sample with sampleTime <= t - latency. With a period or a latency, call
  update() after every robot step. Noise: one draw of U[-a, a] per sensor per sample (also for
  sensors that miss), so the same seed gives the same readings whatever the geometry.
*/
class vpSimProximitySensors
{
public:
  /*! \throw vpSimException::badParameter on a bad parameter (names it, its value and the range). */
  vpSimProximitySensors(const vpProximityArray &trueArray, const vpSimProximitySensorsParams &params = vpSimProximitySensorsParams());

  const vpSimProximitySensorsParams &getParams() const { return m_params; }  //!< range, noise, sampling, latency, seed
  unsigned int size() const { return m_n; }                                  //!< number of sensors

  /*! Takes a sample from the platform's current pose and target if one is due. */
  void update(const vpSimSensorPlatform &platform);
  /*! The output at time \p t (s): the newest sample at least \p latency old, or nullopt when none
      is old enough yet. Samples older than the output are dropped. */
  const std::optional<vpSimProximityScan> &output(double t);
  /*! update(platform) then output(platform.getTime()). */
  const std::optional<vpSimProximityScan> &read(const vpSimSensorPlatform &platform);
  /*! A noise-free, immediate sample of the current scene (does not touch the queue or the noise
      generator). */
  vpSimProximityScan sampleNow(const vpSimSensorPlatform &platform) const;
  /*! Empties the queue and reseeds the noise generator. */
  void reset();

  /*! Appends the rays of the last output scan (or nothing) to \p snap.rays. */
  void fillSnapshot(vpSceneSnapshot &snap) const;

private:
  void sample(const vpSimSensorPlatform &platform, vpSimProximityScan &scan, std::mt19937 *rng) const;

  vpSimProximitySensorsParams m_params;
  unsigned int m_n{0};
  std::vector<std::array<double, 3>> m_eS;  // origins in F_E
  std::vector<std::array<double, 3>> m_eN;  // axes in F_E
  std::mt19937 m_rng;
  std::deque<vpSimProximityScan> m_queue;
  std::optional<vpSimProximityScan> m_output;
  std::vector<vpSimProximityScan> m_spare;  // recycled scans: no allocation per sample in steady state
  std::optional<double> m_lastSample;
  double m_nextDue{0.0};
};
