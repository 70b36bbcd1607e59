// SPDX-License-Identifier: GPL-2.0-or-later
// vpprox_sweep: convergence domains and error budgets of the case study (issues 13, 18). Runs every
// point of a sweep file (a grid or a seeded random design over configuration keys) for its
// arrays and laws, on the Bullet Panda or the kinematic end effector, beside the stability
// criterion predicted without simulation (eq. 18 at the initial and desired poses). Thin: options,
// configuration, sweep file, then the engine of casestudy/vpSweep.h (one machine's threads, one
// shard of a job array, or the ranks of an MPI job: the same points.csv bytes every way).
//
//   vpprox_sweep -c config/paper.yaml -s config/sweeps/theta.yaml -o results/sweeps/theta
//   mpirun -np 4 vpprox_sweep -s config/sweeps/theta.yaml -o out --jobs 2
//   vpprox_sweep -s config/sweeps/theta.yaml -o out --shard 3/8     # writes out/shard-3-of-8/
//   vpprox_sweep merge out                                           # out/points.csv, out/summary.md
#include <algorithm>
#include <charconv>
#include <cstdint>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <thread>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpOutputFile.h>
#include <casestudy/vpPackagePaths.h>
#include <casestudy/vpSweep.h>

#include "../src/casestudy/vpSweepDetail.h"
#include "../src/casestudy/vpYamlRead.h"
#include "vpSweepMpi.h"

namespace fs = std::filesystem;

namespace
{
std::atomic<bool> gInterrupt{false};
char gSignalMessage[1024];
std::size_t gSignalMessageLength = 0;
char gJournal[900], gNoJournal[1024];
std::size_t gNoJournalLength = 0;
extern "C" void onSignal(int)
{
  // access(2) and write(2) are async-signal-safe: the message names the journal only if it exists.
  if (!gInterrupt.exchange(true) && gSignalMessageLength) {
    if (::access(gJournal, F_OK) == 0) (void)!::write(2, gSignalMessage, gSignalMessageLength);
    else (void)!::write(2, gNoJournal, gNoJournalLength);
  }
}

struct Command {
  std::string configPath, sweepPath;
  std::vector<std::string> sets;
};

// Loads the configuration (with the --set values) and the sweep file; vpConfigError on bad input.
std::pair<vpCaseConfig, vpSweepSpec> load(const Command &c)
{
  vpCaseConfig cfg = loadCaseConfig(c.configPath);
  applyOverrides(cfg, c.sets);
  vpSweepSpec spec = loadSweep(c.sweepPath, cfg);
  return {cfg, spec};
}

// shard.txt of a shard folder: what merge needs to rebuild the plan and check the slices.
std::string shardInfo(const Command &c, const vpSweepProvenance &prov, std::size_t k, std::size_t n)
{
  std::ostringstream os;
  // The paths as given, and the folder they were given in: merge loads them from there, so that
  // summary.md names them as one run of the whole sweep would.
  os << "vpprox_sweep shard " << k << "/" << n << "\nfingerprint " << prov.fingerprint << "\nparts " << prov.parts()
     << "\ncwd " << fs::current_path().string() << "\nconfig " << c.configPath << "\nsweep " << c.sweepPath << "\n";
  for (const std::string &s : c.sets) os << "set " << s << "\n";
  return os.str();
}

// A file of a shard folder, bounded (/dev/zero or a huge file is refused, not read whole).
std::string readShardFile(const fs::path &path, std::size_t maxBytes)
{
  try {
    return vpYamlSchema::readTextFile(path.string(), maxBytes);
  } catch (const vpYamlSchema::Error &e) {
    throw vpConfigError(e.what());
  }
}

int merge(const std::vector<std::string> &dirs, std::string output, bool outputGiven)
{
  if (outputGiven && output.empty()) {
    std::cerr << "vpprox_sweep merge: -o '': allowed: a folder name (created if needed)\n";
    return 2;
  }
  // The shard folders: given directly, or found in the given folders.
  std::vector<fs::path> folders;
  const std::regex name("shard-([0-9]+)-of-([0-9]+)");
  for (const std::string &d : dirs) {
    if (fs::exists(fs::path(d) / "shard.txt")) {
      folders.push_back(d);
      continue;
    }
    std::error_code ec;
    bool any = false;
    for (const fs::directory_entry &e : fs::directory_iterator(d, ec))
      if (e.is_directory() && std::regex_match(e.path().filename().string(), name)) {
        folders.push_back(e.path());
        any = true;
      }
    if (ec || !any) {
      std::cerr << "vpprox_sweep merge: " << d << ": no shard folder (shard-<k>-of-<n>/shard.txt) found"
                << (ec ? " (" + ec.message() + ")" : std::string()) << "\n";
      return 2;
    }
  }
  if (output.empty()) output = fs::path(folders.front()).parent_path().string();
  output = fs::absolute(output).string();
  for (fs::path &f : folders) f = fs::absolute(f);
  std::size_t n = 0;
  vpSweepDetail::vpSweepShardInfo first;
  std::vector<std::pair<std::string, std::string>> shards;
  std::vector<std::string> seen;  // by k - 1: the folder that gave it
  try {
    for (const fs::path &f : folders) {
      const std::string infoName = (f / "shard.txt").string();
      const vpSweepDetail::vpSweepShardInfo info =
          vpSweepDetail::parseShardInfo(readShardFile(f / "shard.txt", vpSweepDetail::kMaxShardInfoBytes), infoName);
      if (n == 0) {
        n = info.n;
        first = info;
        shards.assign(n, {});
        seen.assign(n, std::string());
      } else if (info.n != n || info.fingerprint != first.fingerprint) {
        throw vpConfigError(infoName + ": shard " + std::to_string(info.k) + "/" + std::to_string(info.n) +
                            " of another sweep or split (" +
                            (info.n != n ? "expected " + std::to_string(n) + " shards"
                                         : "against the first shard read: " +
                                               vpSweepDetail::describeChange(info.parts, first.parts)) +
                            "); allowed: the shards of one command");
      }
      if (!seen[info.k - 1].empty())
        throw vpConfigError(f.string() + ": shard " + std::to_string(info.k) + "/" + std::to_string(n) +
                            " given twice (also " + seen[info.k - 1] + ")");
      seen[info.k - 1] = f.string();
    }
    for (std::size_t k = 1; k <= n; ++k)
      if (seen[k - 1].empty()) throw vpConfigError("shard " + std::to_string(k) + "/" + std::to_string(n) + " is missing");
    std::error_code ec;
    if (!first.cwd.empty()) fs::current_path(first.cwd, ec);
    if (ec) throw vpConfigError("cannot enter '" + first.cwd + "', where the shards were started: " + ec.message());
    Command cmd;
    cmd.configPath = first.configPath;
    cmd.sweepPath = first.sweepPath;
    cmd.sets = first.sets;
    const auto [cfg, spec] = load(cmd);
    const vpSweepProvenance prov = vpSweepProvenanceOf(spec, cfg);
    if (prov.fingerprint != first.fingerprint)
      throw vpConfigError("the inputs of the shards (" + cmd.sweepPath + ", " + cmd.configPath +
                          ", the robot data file, the --set values, the tool) differ from what the shards ran with: " +
                          vpSweepDetail::describeChange(first.parts, prov.parts()) +
                          "; allowed: merge with the inputs the shards ran with, or rerun the shards");
    const vpSweepPlan plan(cfg, spec);
    // Each shard's points.csv: a regular file, bounded by what its point-runs can write.
    for (std::size_t k = 1; k <= n; ++k) {
      const fs::path csv = fs::path(seen[k - 1]) / "points.csv";
      std::error_code sec;
      const fs::file_status st = fs::status(csv, sec);
      if (!fs::exists(st)) throw vpConfigError(csv.string() + ": missing (the shard has not finished: rerun it)");
      if (!fs::is_regular_file(st))
        throw vpConfigError(csv.string() + ": not a regular file; allowed: the points.csv vpprox_sweep --shard wrote");
      shards[k - 1] = {csv.string(), readShardFile(csv, vpSweepDetail::maxRowsBytes(plan.runs()))};
    }
    vpSweepMergeShards(plan, shards, output, prov);
  } catch (const vpConfigError &ex) {
    std::cerr << "vpprox_sweep merge: " << ex.what() << "\n";
    return 2;
  } catch (const vpWriteError &ex) {
    std::cerr << "vpprox_sweep merge: " << ex.what() << "\n";
    return 3;
  }
  std::fprintf(stderr, "vpprox_sweep merge: %zu shards -> %s/points.csv, %s/summary.md, %s/provenance.txt\n", n,
               output.c_str(), output.c_str(), output.c_str());
  return 0;
}
}  // namespace

int main(int argc, char **argv)
{
  CLI::App app{"Sweeps of the case study of Thomas & Chaumette, RA-L 2023: one closed-loop run per point of the "
               "sweep file, array and law, beside the stability criterion of eq. (18) predicted without "
               "simulation. Writes <dir>/points.csv and <dir>/summary.md; resumable (rerun the same command). "
               "Under mpirun, the point-runs are spread over the ranks."};
  Command cmd;
  cmd.configPath = vpDefaultConfigFile();  // installed or source tree (vpPackagePaths.h)
  std::string output, shard;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool quiet = false;
  app.add_option("--config,-c", cmd.configPath, "configuration file (YAML)")->capture_default_str();
  app.add_option("--sweep,-s", cmd.sweepPath, "sweep file (YAML, e.g. config/sweeps/theta.yaml)");
  app.add_option("--output,-o", output, "output folder (points.csv, summary.md, the journal while running)");
  app.add_option("--jobs,-j", jobs, "parallel point-runs (per MPI rank; the results do not depend on it)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--set", cmd.sets, "override a configuration key for every point: --set control.duration_s=5 (repeatable)");
  app.add_option("--shard", shard, "k/N (1 <= k <= N <= 100000): run only the k-th of N fixed slices of the point-runs, "
                                   "into <dir>/shard-k-of-N/ (job arrays; then: vpprox_sweep merge <dir>)");
  app.add_flag("--quiet,-q", quiet, "no progress line on stderr");
  std::vector<std::string> mergeDirs;
  std::string mergeOutput;
  CLI::App *mergeCmd = app.add_subcommand("merge", "merge the finished shards of a sweep into points.csv and summary.md "
                                                   "(the same bytes as one run), with provenance.txt");
  mergeCmd->add_option("dirs", mergeDirs, "folders holding shard-<k>-of-<N>/ (or the shard folders themselves)")->required();
  mergeCmd->add_option("--output,-o", mergeOutput, "where to write (default: the folder holding the shards)");
  app.footer("Exit codes: 0 done; 2 bad option, configuration, sweep file, or a journal or shard of other inputs "
             "or with an edited, corrupted, duplicated or moved row (named with its file and line; nothing written); 3 a file could not be written (the message names it); 130 interrupted (SIGINT, SIGTERM, or "
             "an MPI rank lost: finished point-runs are kept in <dir>/points.journal.csv, rerun the same command, "
             "with or without mpirun, to resume).");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (*mergeCmd) return merge(mergeDirs, mergeOutput, mergeCmd->count("--output") > 0);
  if (app.count("--output") && output.empty()) {
    std::cerr << "vpprox_sweep: -o '': allowed: a folder name (created if needed)\n";
    return 2;
  }
  if (cmd.sweepPath.empty() || output.empty()) {
    std::cerr << "vpprox_sweep: give --sweep and --output (see --help)\n";
    return 2;
  }
  std::size_t shardK = 0, shardN = 0;
  if (app.count("--shard")) {
    // k/N read as 64-bit numbers and checked in range before anything depends on them.
    std::uint64_t k = 0, n = 0;
    const std::size_t slash = shard.find('/');
    bool ok = slash != std::string::npos && slash > 0 && slash + 1 < shard.size();
    if (ok) {
      const char *b = shard.data(), *m = shard.data() + slash, *e = shard.data() + shard.size();
      const auto rk = std::from_chars(b, m, k);
      const auto rn = std::from_chars(m + 1, e, n);
      ok = rk.ec == std::errc() && rk.ptr == m && rn.ec == std::errc() && rn.ptr == e;
    }
    if (!ok || k < 1 || k > n || n > vpSweepDetail::kMaxShards) {
      std::cerr << "vpprox_sweep: --shard '" << shard << "': allowed: k/N with 1 <= k <= N <= "
                << vpSweepDetail::kMaxShards << "\n";
      return 2;
    }
    shardK = static_cast<std::size_t>(k);
    shardN = static_cast<std::size_t>(n);
  }
  const bool mpi = vpSweepLaunchedByMpi();
  if (mpi && !vpSweepHasMpi()) {
    std::cerr << "vpprox_sweep: started by mpirun, but this build has no MPI mode (MPI was not found when it was "
                 "configured: install libopenmpi-dev and reconfigure); run it without mpirun\n";
    return 2;
  }
  if (mpi && shardN) {
    std::cerr << "vpprox_sweep: --shard and mpirun are two ways of splitting a sweep: use one\n";
    return 2;
  }

  vpCaseConfig cfg;
  vpSweepSpec spec;
  try {
    std::tie(cfg, spec) = load(cmd);
  } catch (const vpConfigError &ex) {
    std::cerr << "vpprox_sweep: " << ex.what() << "\n";
    return 2;
  }
  const vpSweepPlan plan(cfg, spec);
  vpSweepOptions opt;
  opt.outDir = shardN ? (fs::path(output) / ("shard-" + std::to_string(shardK) + "-of-" + std::to_string(shardN))).string()
                      : output;
  opt.jobs = jobs;
  opt.quiet = quiet;
  opt.provenance = vpSweepProvenanceOf(spec, cfg);
  opt.interrupt = &gInterrupt;
  const std::string journal = (fs::path(opt.outDir) / "points.journal.csv").string();
  std::snprintf(gJournal, sizeof(gJournal), "%s", journal.c_str());
  gSignalMessageLength = static_cast<std::size_t>(std::snprintf(
      gSignalMessage, sizeof(gSignalMessage),
      "\nvpprox_sweep: stopping on a signal; the finished point-runs are kept in %s: rerun the same command (with or "
      "without mpirun) to resume\n",
      journal.c_str()));
  gSignalMessageLength = std::min(gSignalMessageLength, sizeof(gSignalMessage) - 1);
  gNoJournalLength = static_cast<std::size_t>(std::snprintf(
      gNoJournal, sizeof(gNoJournal), "\nvpprox_sweep: stopping on a signal before any point-run was kept (no %s)\n",
      journal.c_str()));
  gNoJournalLength = std::min(gNoJournalLength, sizeof(gNoJournal) - 1);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  if (mpi) return vpSweepRunMpi(plan, opt);

  const auto [begin, end] = shardN ? vpSweepShardRange(plan.runs(), shardK, shardN)
                                   : std::pair<std::size_t, std::size_t>(0, plan.runs());
  if (!quiet)
    std::fprintf(stderr, "vpprox_sweep: %zu points x %zu arrays x %zu laws = %zu point-runs on the %s plant, %d jobs%s\n",
                 plan.points(), spec.arrays.size(), spec.laws.size(), plan.runs(), toString(spec.plant), jobs,
                 shardN ? (", shard " + shard + ": point-runs " + std::to_string(begin) + " to " + std::to_string(end)).c_str()
                        : "");
  try {
    if (!shardN) {
      if (!runSweep(plan, opt)) {
        std::cerr << "vpprox_sweep: interrupted; the finished point-runs are in " << journal
                  << ": rerun the same command to resume\n";
        return 130;
      }
    } else {
      vpSweepSession session(plan, opt, begin, end);
      std::size_t i = 0;
      const std::vector<std::size_t> &pending = session.pending();
      const bool ran = vpSweepRunPool(
          plan, jobs, [&]() -> std::optional<std::size_t> { return i < pending.size() ? std::optional<std::size_t>(pending[i++]) : std::nullopt; },
          [&](std::size_t run, const std::string &line) { session.record(run, line); }, opt.interrupt);
      if (!ran || !session.complete()) {
        session.keep();
        std::cerr << "vpprox_sweep: interrupted; rerun the same command to resume\n";
        return 130;
      }
      session.finish(false);
      vpAtomicFile info((fs::path(opt.outDir) / "shard.txt").string());
      info.write(shardInfo(cmd, opt.provenance, shardK, shardN));
      info.commit();
    }
  } catch (const vpConfigError &ex) {
    std::cerr << "vpprox_sweep: " << ex.what() << "\n";
    return 2;
  } catch (const vpWriteError &ex) {
    std::cerr << "vpprox_sweep: " << ex.what() << "\n";
    return 3;
  }
  if (!quiet) std::fprintf(stderr, "vpprox_sweep: wrote %s/points.csv%s\n", opt.outDir.c_str(), shardN ? "" : " and summary.md");
  return 0;
}
