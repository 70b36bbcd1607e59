// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpSweep.h
  \brief Sweeps of the case study (issue 13): convergence domains and error budgets, by simulation
  and by prediction side by side. A sweep file (YAML, validated as strictly as config/paper.yaml)
  names the case the points start from, the arrays, laws and plant, and one or more axes (any key
  that --set accepts, with values or a range); a grid or a seeded random design gives the points.
  Every (point, array, law) is one closed-loop run (runCase) plus the criterion of eq. (18)
  predicted without simulation at the initial and desired poses (vpPredictCase).

  \code
  const vpCaseConfig cfg = loadCaseConfig("config/paper.yaml");
  const vpSweepSpec spec = loadSweep("config/sweeps/theta.yaml", cfg);   // refused before anything runs
  const vpSweepPlan plan(cfg, spec);                                     // the points, in order
  vpSweepOptions opt;
  opt.outDir = "results/sweeps/theta";
  runSweep(plan, opt);          // points.csv, summary.md (resumable through points.journal.csv)
  \endcode

  Sweep file:
  \verbatim
  sweep:
    case: 4                      # id of the case the points start from (required)
    arrays: [minimal, redundant] # default: every array of the configuration
    laws: [classical, new]       # default: the configuration's control.laws
    plant: kinematic             # bullet | kinematic (required)
    design: grid                 # grid (every combination, row-major, first axis slowest) | random
    points: 100                  # random only: the number of points (required there)
    seed: 1                      # sweep seed (default 1): random draws and every point's noise seed
    axes:                        # 1 to 8 axes
      - key: cases[id=4].normal_error_deg     # any key --set accepts; the points.csv column
        values: [0, 10, 20]                   # scalars, or:
        range: {start: -60, stop: 60, count: 121}   # grid: linspace; random: uniform in [start, stop]
        linked:                               # optional: keys set with the axis, to factor x value
          - {key: cases[id=4].normal_error_deg, factor: 1}
  \endverbatim
*/
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCasePlant.h>

/*! A key set together with an axis: key = factor x the axis value. */
struct vpSweepLinkedKey {
  std::string key;
  double factor{1.0};
};

/*! One axis of a sweep. */
struct vpSweepAxis {
  std::string key;                      //!< the configuration key (and the points.csv column)
  std::vector<vpSweepLinkedKey> linked; //!< keys moved with it (numeric axes only)
  std::vector<std::string> values;      //!< grid values as text (a range: its linspace); random: the choices
  bool isRange{false};                  //!< given as a range (random design: uniform in [start, stop])
  double start{0.0}, stop{0.0};
};

/*! A validated sweep file. */
struct vpSweepSpec {
  enum class Design { grid, random };
  std::string source_name;  //!< the file name (messages)
  std::string source_text;  //!< the YAML text (fingerprint of the journal)
  int caseId{0};
  std::vector<std::string> arrays;
  std::vector<vpCaseLaw> laws;
  vpCasePlantKind plant{vpCasePlantKind::kinematic};
  Design design{Design::grid};
  std::size_t randomPoints{0};  //!< random design: the number of points
  std::uint64_t seed{1};
  std::vector<vpSweepAxis> axes;
};

/*! Loads and validates the sweep file \p path against \p cfg: every key (type, range, unknown keys
    with a suggestion), the case, arrays and laws named, no axis key also given by --set (in
    cfg.overrides), and each axis key applied with each of its values (a random range: its ends)
    to a copy of \p cfg (applyOverride), so that a bad key or value is refused here,
    before anything runs. \throw vpConfigError naming the file (and line), the key, the value and
    what is allowed. */
vpSweepSpec loadSweep(const std::string &path, const vpCaseConfig &cfg);
/*! Same from a text; \p name is used in the messages in place of a file name. */
vpSweepSpec loadSweepFromString(const std::string &text, const std::string &name, const vpCaseConfig &cfg);
/*! The sweep file reference generated from its schema (the table of README.md between the markers
    `<!-- schema:sweep begin -->` and `<!-- schema:sweep end -->`). */
std::string vpSweepSchemaMarkdown();
/*! The key names and value names of the sweep file's schema (fuzz dictionary entries). */
std::vector<std::string> vpSweepFuzzWords();

/*! The noise seed (sensors.seed) of point \p p: a fixed hash of (sweep seed, point index)
    (splitmix64 twice, the high 32 bits), so that results never depend on the order of execution. */
std::uint32_t vpSweepPointSeed(std::uint64_t sweepSeed, std::size_t p);

/*! The points of a sweep, in their fixed order: grid, row-major over the axes in file order (the
    last axis fastest); random, each point's axes drawn in order from one std::mt19937_64 seeded
    by the sweep seed (a range: start + (stop - start) u, u = the draw's 53 high bits / 2^53; a
    list: entry floor(u n)). */
class vpSweepPlan
{
public:
  vpSweepPlan(const vpCaseConfig &cfg, const vpSweepSpec &spec);

  const vpCaseConfig &baseConfig() const { return m_cfg; }
  const vpSweepSpec &spec() const { return m_spec; }
  std::size_t points() const { return m_values.size(); }
  /*! Point-runs: points x arrays x laws, index ((p * arrays) + a) * laws + l. */
  std::size_t runs() const { return points() * m_spec.arrays.size() * m_spec.laws.size(); }
  /*! The axis values (text, as passed to applyOverride) of point \p p. */
  const std::vector<std::string> &values(std::size_t p) const { return m_values[p]; }
  /*! The configuration of point \p p: sensors.seed = vpSweepPointSeed, then the axis values (and
      linked keys), each through applyOverride. \throw vpConfigError when the configuration refuses
      the combination. */
  vpCaseConfig pointConfig(std::size_t p) const;

private:
  vpCaseConfig m_cfg;
  vpSweepSpec m_spec;
  std::vector<std::vector<std::string>> m_values;
};

/*! One row of points.csv: the outcome of one point-run, numbers as text (shortest round-trip,
    empty where nothing was measured). */
struct vpSweepRow {
  std::size_t point{0};
  std::string array, law;
  std::vector<std::string> values;  //!< one per axis
  std::string status;               //!< a run status (README), "refused" or "error"
  std::string timeToConverge, finalErrorTrue, minCriterion, minLambdaMin, predictedInitial, predictedDesired, tEnd;
  /*! The run's minimum of min Re(eig M); the spectrum's min Re at the initial and desired poses
      (vpPredictCase); the reduced plane dynamics' status and time to converge from the initial
      pose (vpCaseDynamics, board edges checked; empty when it does not model the point). */
  std::string minMinReEig, predictedMinReEigInitial, predictedMinReEigDesired, predictedStatus, predictedTimeToConverge;
  std::string message;              //!< commas replaced by ';'
};

/*! The header of points.csv for \p spec. */
std::string vpSweepHeader(const vpSweepSpec &spec);
/*! The CSV line of \p row (with its '\n'). */
std::string vpSweepRowText(const vpSweepRow &row);
/*! Runs point-run \p run of \p plan (its point's configuration \p cfgPoint, or the refusal message
    \p refused when that configuration was refused): runCase on the sweep's plant (no CSV, no
    snapshot) and vpPredictCase. \p interrupt is handed to the run; a run it stops returns nullopt. */
std::optional<vpSweepRow> vpSweepRunOne(const vpSweepPlan &plan, std::size_t run, const vpCaseConfig *cfgPoint,
                                        const std::string &refused, const std::atomic<bool> *interrupt = nullptr);

class vpCaseScene;
class vpPandaModel;
/*! What the point-runs of one sweep point share, built once by the first of them to start: the
    point's configuration (null when it was refused, \p refused then says why) and its scene on the
    sweep's plant (null when it cannot be built: each run then reports why, as it would alone). */
struct vpSweepPoint {
  std::shared_ptr<const vpCaseConfig> cfg;
  std::string refused;
  std::shared_ptr<const vpCaseScene> scene;
  /*! Point \p p of \p plan; for the bullet plant on \p model when it is robot.model_file's
      (null: loaded here). */
  static vpSweepPoint make(const vpSweepPlan &plan, std::size_t p, std::shared_ptr<const vpPandaModel> model = {});
};
/*! Point-run \p run of \p plan on its point \p point: one set-up (vpCaseSetup: arrays, scene)
    shared by the prediction, the reduced dynamics and the run; the same row as the overload above. */
std::optional<vpSweepRow> vpSweepRunOne(const vpSweepPlan &plan, std::size_t run, const vpSweepPoint &point,
                                        const std::atomic<bool> *interrupt = nullptr);

/*! An input file of a sweep: its role (config, sweep, robot), its name relative to the package
    root (the repository, or the installed share folder; a file outside it: its file name) and the
    SHA-256 of its content. */
struct vpSweepInput {
  std::string role, name, sha256;
};

/*! What a sweep's rows are computed from: the tool's version, the content of every input file
    (the configuration, the sweep file, the robot data file of the configuration and of any axis
    setting robot.model_file) and the --set values. Its fingerprint identifies the sweep: a resume,
    a shard and a merge only combine rows of one fingerprint. */
struct vpSweepProvenance {
  std::string tool;                                        //!< "vpprox_sweep <version>"
  std::vector<vpSweepInput> inputs;
  std::vector<std::pair<std::string, std::string>> sets;  //!< the --set values, in order
  std::string fingerprint;                                 //!< SHA-256 of all the above, 64 hex digits
  /*! One line of words "fingerprint=<hex> tool=<version> config=<hash> sweep=<hash> robot=<hash>
      sets=<hash>" (hashes: their first 16 hex digits), to name what changed between two. */
  std::string parts() const;
  /*! provenance.txt: the fingerprint, each input (role, name, SHA-256), the --set values, and the
      SHA-256 and row count of the points.csv \p points. */
  std::string text(const std::string &points) const;
};

/*! The provenance of the sweep \p spec of \p cfg (the files are read again: their content now). */
vpSweepProvenance vpSweepProvenanceOf(const vpSweepSpec &spec, const vpCaseConfig &cfg);
/*! \p path as the summaries name it: relative to the package root when it is inside it, else its
    file name (never an absolute path). */
std::string vpSweepInputName(const std::string &path);

struct vpSweepOptions {
  std::string outDir;                      //!< created if needed
  int jobs{1};                             //!< threads
  bool quiet{false};                       //!< no progress line on stderr
  vpSweepProvenance provenance;            //!< what identifies the command (vpSweepProvenanceOf)
  const std::atomic<bool> *interrupt{nullptr};  //!< set by a signal handler: stop, keep the journal
};

/*! The fingerprint of a sweep command: vpSweepProvenanceOf(spec, cfg).fingerprint. */
std::string vpSweepFingerprint(const vpSweepSpec &spec, const vpCaseConfig &cfg);

/*! Runs every point-run of \p plan not yet in <outDir>/points.journal.csv on opt.jobs threads,
    appending each finished one to the journal (one complete line per write); when all are done,
    writes <outDir>/points.csv (in point order) and <outDir>/summary.md, each through a temporary
    file in the same folder and a rename, then removes the journal. A torn last line of the
    journal is dropped. \return true when the sweep is complete, false when interrupted (the
    journal is kept: rerun to resume).
    \throw vpConfigError when the journal belongs to another sweep (other fingerprint) or is not a
    journal; vpWriteError (casestudy/vpOutputFile.h) when a file cannot be
    written, naming it and the OS error; vpOutputBusyError when another process writes the folder. */
bool runSweep(const vpSweepPlan &plan, const vpSweepOptions &opt);

/*!
  \class vpSweepSession
  \brief The output folder of a sweep (or of one shard of it: the point-runs [begin, end)): its
  lock, its journal, and which point-runs are done. runSweep, the MPI coordinator and the shards
  of vpprox_sweep all write through it, so that every way of running a sweep gives the same bytes.
*/
class vpSweepSession
{
public:
  /*! Checks an existing journal (before anything is written), creates and locks opt.outDir, reads
      the journal (its torn last line dropped) and lists the point-runs of [begin, end) still to do.
      \throw vpConfigError (a journal of another sweep, or not a journal), vpWriteError,
      vpOutputBusyError. */
  vpSweepSession(const vpSweepPlan &plan, const vpSweepOptions &opt, std::size_t begin = 0,
                 std::size_t end = static_cast<std::size_t>(-1));
  ~vpSweepSession();
  vpSweepSession(const vpSweepSession &) = delete;
  vpSweepSession &operator=(const vpSweepSession &) = delete;

  /*! The point-runs still to do, in increasing order. */
  const std::vector<std::size_t> &pending() const;
  std::size_t done() const;
  bool complete() const;
  /*! Appends the finished point-run \p run (its points.csv line, with '\n') to the journal and
      prints the progress line; thread-safe; a run outside the range or already done is ignored.
      \throw vpWriteError. */
  void record(std::size_t run, const std::string &line);
  /*! The same from the line alone (its run is parsed from it); false when it is not a line of
      this sweep. */
  bool recordLine(const std::string &line);
  /*! Every point-run is done: writes points.csv (the range, in order) and, with \p withSummary
      (the whole sweep), summary.md and provenance.txt, each whole or not at all, then removes the
      journal. A shard (\p withSummary false) writes its points.csv with the column check (each
      row's checksum) for vpSweepMergeShards. */
  void finish(bool withSummary);
  /*! Stops without finishing: the journal is kept (rerun to resume). */
  void keep();

private:
  struct Impl;
  std::unique_ptr<Impl> m;
};

/*! Runs, on \p jobs threads, the point-runs that \p next hands out (called under a lock; nullopt:
    no more), giving each finished one's points.csv line to \p done (from any thread). A point's
    configuration and scene are built once for its runs (vpSweepPoint), the robot model once for all. \return false when \p interrupt stopped a run.
    Rethrows the first exception of \p done. */
bool vpSweepRunPool(const vpSweepPlan &plan, int jobs, const std::function<std::optional<std::size_t>()> &next,
                    const std::function<void(std::size_t, const std::string &)> &done,
                    const std::atomic<bool> *interrupt = nullptr);

/*! The point-runs [begin, end) of shard \p k of \p n (1 <= k <= n <= 100000) of a sweep of \p runs
    point-runs: fixed contiguous slices, so that the shards' rows concatenate into the sweep's. */
std::pair<std::size_t, std::size_t> vpSweepShardRange(std::size_t runs, std::size_t k, std::size_t n);

/*! Writes <outDir>/points.csv, summary.md and provenance.txt (creating outDir) from the
    points.csv files of the \p n shards of \p plan, given as (name for messages, text) for
    k = 1..n in order: the same bytes as one run of the whole sweep. A shard's points.csv has one
    more column, check: each row's checksum (of its bytes and of the fingerprint of \p prov).
    \throw vpConfigError when a shard is not its slice of this sweep (header, a row edited,
    corrupted, moved, duplicated or missing: the file and the line), vpWriteError. */
void vpSweepMergeShards(const vpSweepPlan &plan, const std::vector<std::pair<std::string, std::string>> &shards,
                        const std::string &outDir, const vpSweepProvenance &prov);

/*! The text of summary.md for the rows of a finished sweep (in point-run order). */
std::string vpSweepSummary(const vpSweepPlan &plan, const std::vector<vpSweepRow> &rows, std::size_t maxListed = 50);
