// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpCaseRunner.h
  \brief One closed-loop case-study run (Section IV of Thomas & Chaumette, RA-L 2023): the
  simulated Panda, the ray-cast sensors, the servo task, the stability criterion and the CSV log.
*/
#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>

#include <visp_proximity/sim/vpSimProximitySensors.h>

#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCasePlant.h>

/*! What to run: one case, one array, one law. */
struct vpRunSpec {
  int caseId{1};
  std::string array{"minimal"};
  vpCaseLaw law{vpCaseLaw::classical};
  vpCasePlantKind plant{vpCasePlantKind::bullet};  //!< the simulated Panda or the ideal end effector
  std::string csvPath;               //!< per-step CSV (README contract); empty: no CSV
  std::string snapshotPrefix;        //!< "<prefix>-initial.png" / "-final.png"; empty: none
  std::string videoPath;             //!< .avi video; empty: none
  double videoFps{25.0};
  /*! Fault injection for tests only: called at each control step with the time and the measured
      readings (N, m) before the law uses them; may change them (e.g. to NaN). */
  std::function<void(double t, vpColVector &delta)> perturbReadings;
  /*! Observer for benchmarks and tests: called with the robot after every physics step of the run,
      including the initial hold (latency) and the safe stop; must not change the run. */
  std::function<void(const vpRobotPandaSim &robot)> onPhysicsStep;
  /*! When set and true at the start of a control step, the run stops there with status
      Interrupted (the robot brought to rest, the CSV kept): the apps point it at the flag their
      SIGINT / SIGTERM handler sets. */
  const std::atomic<bool> *interrupt{nullptr};
};

/*! Summary of one run (a row of results/summary.csv). */
struct vpRunResult {
  vpRunSpec spec;
  vpRunStatus status{vpRunStatus::NotConverged};
  std::string message;                   //!< why it stopped, for a person
  double tEnd{0.0};                      //!< time of the last logged step (s)
  int steps{0};                          //!< logged control steps
  double initialErrorTrue{0.0};          //!< ||e_true(0)|| (m)
  double finalErrorTrue{0.0};            //!< ||e_true|| at the last step (m)
  std::optional<double> timeToConverge;  //!< first t after which max_i |e_true_i| < threshold
  double minCriterion{0.0};              //!< min over the run of min(O_i - rho_i), eq. (18)
  double minLambdaMin{0.0};              //!< min over the run of lambda_m, eq. (16)
  double minMinReEig{0.0};               //!< min over the run of min Re(eigenvalue of M), eq. (14)
  std::vector<double> initialReadings;   //!< noise-free readings at t = 0 (m)
};

/*! The laws' names in files and on the command line: "classical", "new". */
const char *toString(vpCaseLaw law);
/*! "hit", "out of range", "no hit". */
const char *toString(vpSimRangeStatus s);

/*! Runs \p spec with \p cfg (already validated): vpClosedLoop stepped to its end. Throws vpConfigError when the configuration
    cannot be set up physically (initial pose unreachable, target not seen at start): in that case
    no file is written. */
vpRunResult runCase(const vpCaseConfig &cfg, const vpRunSpec &spec);

class vpCaseSetup;
/*! Runs \p spec over \p setup (built for spec's case, array, law and plant): vpClosedLoop over the
    set-up, its outputs attached, stepped to its end. \throw vpConfigError as vpClosedLoop (the
    initial readings): no file is written then. */
vpRunResult runCase(const vpCaseSetup &setup, const vpRunSpec &spec);

/*! Writes results/summary.csv (one row per run, columns documented in the README). */
void writeSummary(const std::string &path, const std::vector<vpRunResult> &results);
