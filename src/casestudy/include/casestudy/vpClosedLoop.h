// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpClosedLoop.h
  \brief The case-study closed loop as one reusable step (Section IV of Thomas & Chaumette,
  RA-L 2023): sensors -> law -> criterion -> stop rules -> log -> plant, one control period per
  call. Shared by vpprox_case (runCase), vpprox_sweep, the benchmarks and the tests.
*/
#pragma once

#include <functional>
#include <memory>

#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCasePlant.h>
#include <casestudy/vpCaseRunner.h>

class vpCaseScene;

/*! Makes the plant of a run from its scene and its true array (what vpCasePlant::make is given):
    a plant outside the library, e.g. another physics engine driving the same arm. */
using vpCasePlantFactory = std::function<std::unique_ptr<vpCasePlant>(const vpCaseScene &, const vpProximityArray &)>;

/*!
  \class vpClosedLoop
  \brief One run of one case, one array, one law, on one plant.

  \code
  vpClosedLoop loop(cfg, spec);    // scene, plant, models, task; checks the initial readings
  while (loop.step()) {}           // one control period per call
  const vpRunResult r = loop.finish();   // safe stop, status, summary
  \endcode

  At control step k (t = k T): the sensors' output (noise, sampling, latency; none yet: the plant
  holds still for the period), the noise-free readings at the same instant, the true normal n_T and
  its estimate n^_T (vpCaseNormalEstimate), the law (eq. 12 or 20) on the estimated model, the
  criterion of M = L_e(true) times the inverse used (eq. 14, 16-18, 28-29), the CSV row, the array
  and arm against the board, the divergence and convergence rules, then the command held over the
  period by the plant (joint limits and singularities stop a Panda run).
*/
class vpClosedLoop
{
public:
  /*! \throw vpConfigError when the run cannot be set up physically (initial pose unreachable, a
      sensor that does not see the target at the start): nothing is written then. */
  vpClosedLoop(const vpCaseConfig &cfg, const vpRunSpec &spec);
  /*! The same on the plant \p makePlant makes (when empty: vpCasePlant::make of spec.plant);
      spec.plant still says how the scene is set up (bullet: the Panda's model and the initial
      joints by inverse kinematics; kinematic: the end effector's pose alone). */
  vpClosedLoop(const vpCaseConfig &cfg, const vpRunSpec &spec, const vpCasePlantFactory &makePlant);
  ~vpClosedLoop();
  vpClosedLoop(const vpClosedLoop &) = delete;
  vpClosedLoop &operator=(const vpClosedLoop &) = delete;

  /*! One control step; false once the run is over (a stop, the end of the duration, or the
      convergence rule met with stop.end_on_convergence). */
  bool step();
  /*! Brings the plant to rest and returns the run's summary. Call once, after step() returned false. */
  vpRunResult finish();

  vpCasePlant &plant();

private:
  struct Impl;
  std::unique_ptr<Impl> m;
};
