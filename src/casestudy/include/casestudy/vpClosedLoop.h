// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpClosedLoop.h
  \brief The case-study closed loop as one reusable step (Section IV of Thomas & Chaumette,
  RA-L 2023): sensors -> law -> criterion -> stop rules -> log -> plant, one control period per
  call, over a const set-up (vpCaseSetup). Shared by vpprox_case (runCase), vpprox_sweep, the benchmarks and the tests.
*/
#pragma once

#include <functional>
#include <memory>

#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCasePlant.h>
#include <casestudy/vpCaseRunner.h>
#include <casestudy/vpCaseSetup.h>

/*! Makes the plant of a run from its scene and its true array (what vpCasePlant::make is given):
    a plant outside the library, e.g. another physics engine driving the same arm. */
using vpCasePlantFactory = std::function<std::unique_ptr<vpCasePlant>(const vpCaseScene &, const vpProximityArray &)>;

/*!
  \class vpClosedLoop
  \brief One run of one case, one array, one law, on one plant: the per-run state (plant, servo
  task, sensors, log) over a const vpCaseSetup.

  \code
  const vpCaseSetup setup(cfg, spec);   // arrays, scene, IK: once, shared by every run of it
  vpClosedLoop loop(setup, spec);       // plant, task; checks the initial readings (validation)
  loop.attachOutputs();                 // the CSV, video, snapshots of spec (else at the first step)
  while (loop.step()) {}                // one control period per call
  const vpRunResult r = loop.finish();  // safe stop, status, summary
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
  /*! The run \p spec over \p setup, which must outlive the loop and name the same case, array,
      law and plant as \p spec (std::invalid_argument otherwise); the plant is the one \p makePlant
      makes (when empty: vpCasePlant::make of spec.plant). Builds the plant and the task and checks
      the initial readings; nothing is written until attachOutputs() (or the first step()).
      \throw vpConfigError when the run cannot be set up physically (a sensor that does not see
      the target at the start, a joint-space command on a plant without joints). */
  vpClosedLoop(const vpCaseSetup &setup, const vpRunSpec &spec, const vpCasePlantFactory &makePlant = {});
  vpClosedLoop(const vpCaseSetup &&, const vpRunSpec &, const vpCasePlantFactory & = {}) = delete;  // the set-up must outlive the loop
  /*! The run \p spec with its own set-up (vpCaseSetup(cfg, spec)), its outputs attached.
      \throw vpConfigError when the run cannot be set up (as vpCaseSetup and the constructor
      above): nothing is written then; vpWriteError when an output cannot be opened. */
  vpClosedLoop(const vpCaseConfig &cfg, const vpRunSpec &spec);
  /*! The same on the plant \p makePlant makes (when empty: vpCasePlant::make of spec.plant);
      spec.plant still says how the scene is set up (bullet: the Panda's model and the initial
      joints by inverse kinematics; kinematic: the end effector's pose alone). */
  vpClosedLoop(const vpCaseConfig &cfg, const vpRunSpec &spec, const vpCasePlantFactory &makePlant);
  ~vpClosedLoop();
  vpClosedLoop(const vpClosedLoop &) = delete;
  vpClosedLoop &operator=(const vpClosedLoop &) = delete;

  /*! Opens the outputs of the spec: the CSV (header written), the video, the initial snapshot.
      Once, before the first step (a second call does nothing). \throw vpWriteError naming the file. */
  void attachOutputs();
  /*! One control step (the outputs attached first if they are not); false once the run is over (a
      stop, the end of the duration, or the convergence rule met with stop.end_on_convergence). */
  bool step();
  /*! Brings the plant to rest and returns the run's summary. Call once, after step() returned false. */
  vpRunResult finish();

  vpCasePlant &plant();
  const vpCaseSetup &setup() const;

private:
  struct Impl;
  std::unique_ptr<Impl> m;
};
