// SPDX-License-Identifier: GPL-2.0-or-later
// Sweeps of the case study: the sweep file, its points, the point-runs, the journal and the
// outputs. See vpSweep.h.
#include <casestudy/vpSweep.h>
#include <casestudy/vpCaseDynamics.h>

#include "vpSweepDetail.h"
#include "vpYamlRead.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <functional>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <casestudy/vpCasePrediction.h>
#include <casestudy/vpOutputFile.h>
#include <casestudy/vpCaseRunner.h>
#include <casestudy/vpCaseScene.h>
#include <casestudy/vpCaseSetup.h>
#include <casestudy/vpPackagePaths.h>
#include <visp_proximity/version.h>

namespace fs = std::filesystem;
using namespace vpYamlRead;
using namespace vpSweepDetail;

namespace
{
const char *const kJournalName = "points.journal.csv";

std::string csvMessage(std::string m)
{
  for (char &c : m) {
    if (c == ',') c = ';';
    else if (c == '"') c = '\'';
    else if (c == '\n' || c == '\r') c = ' ';
  }
  return m;
}

std::string osError(int err) { return std::strerror(err); }

// Writes \p text to \p path whole or not at all (vpAtomicFile: a temporary in the same folder,
// every write, the fsync and the close checked, then a rename; a link at \p path is refused).
void writeFileAtomic(const fs::path &path, const std::string &text)
{
  vpAtomicFile f(path.string());
  f.write(text);
  f.commit();
}

// The journal: finished point-runs appended one complete line per write(2), in any order.
class Journal
{
public:
  ~Journal()
  {
    if (m_fd >= 0) ::close(m_fd);
  }
  void open(const fs::path &path)
  {
    m_path = path;
    m_fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (m_fd < 0) {
      const int err = errno;
      throw vpWriteError("cannot write '" + path.string() + "': " + osError(err), err);
    }
  }
  void append(const std::string &line) { vpWriteAll(m_fd, line.data(), line.size(), m_path.string()); }
  void close()
  {
    if (m_fd >= 0 && ::close(m_fd) != 0) {
      const int err = errno;
      m_fd = -1;
      throw vpWriteError("cannot write '" + m_path.string() + "' (close): " + osError(err), err);
    }
    m_fd = -1;
  }

private:
  fs::path m_path;
  int m_fd{-1};
};

std::string duration(double s)
{
  char buf[32];
  if (!std::isfinite(s)) return "?";
  if (s < 60) std::snprintf(buf, sizeof(buf), "%.0f s", s);
  else if (s < 3600) std::snprintf(buf, sizeof(buf), "%.0f min %02.0f s", std::floor(s / 60), std::fmod(s, 60));
  else std::snprintf(buf, sizeof(buf), "%.0f h %02.0f min", std::floor(s / 3600), std::floor(std::fmod(s, 3600) / 60));
  return buf;
}
}  // namespace

namespace
{
// The row of a point-run whose point was refused.
vpSweepRow refusedRow(vpSweepRow row, const std::string &refused)
{
  row.status = "refused";
  row.message = csvMessage(refused);
  return row;
}

void setPrediction(vpSweepRow &row, const vpCasePrediction &pred, std::string &message)
{
  if (pred.criterionInitial) row.predictedInitial = num(*pred.criterionInitial);
  if (pred.criterionDesired) row.predictedDesired = num(*pred.criterionDesired);
  if (pred.minReEigInitial) row.predictedMinReEigInitial = num(*pred.minReEigInitial);
  if (pred.minReEigDesired) row.predictedMinReEigDesired = num(*pred.minReEigDesired);
  if (!pred.message.empty()) message = "prediction: " + pred.message;
}

void setDynamics(vpSweepRow &row, const vpProximityPlaneRun &pr)
{
  row.predictedStatus = toString(toRunStatus(pr.status));
  if (pr.status == vpProximityPlaneDynamics::CONVERGED && pr.timeToConverge) row.predictedTimeToConverge = num(*pr.timeToConverge);
}

// The simulated run's columns; nullopt when it was interrupted.
template <class Run>
std::optional<vpSweepRow> setRun(vpSweepRow &row, std::string &message, const Run &runIt)
{
  try {
    const vpRunResult r = runIt();
    if (r.status == vpRunStatus::Interrupted) return std::nullopt;
    row.status = toString(r.status);
    if (r.steps > 0) {
      row.finalErrorTrue = num(r.finalErrorTrue);
      row.minCriterion = num(r.minCriterion);
      row.minLambdaMin = num(r.minLambdaMin);
      row.minMinReEig = num(r.minMinReEig);
      row.tEnd = num(r.tEnd);
    }
    if (r.timeToConverge && r.status == vpRunStatus::Converged) row.timeToConverge = num(*r.timeToConverge);
    message = r.message + (message.empty() ? "" : "; " + message);
  } catch (const vpConfigError &e) {
    row.status = "refused";
    message = e.what() + (message.empty() ? "" : "; " + message);
  } catch (const std::exception &e) {
    row.status = "error";
    message = e.what() + (message.empty() ? "" : "; " + message);
  }
  row.message = csvMessage(message);
  return row;
}

vpSweepRow rowHead(const vpSweepPlan &plan, std::size_t run, vpCaseLaw &law)
{
  const vpSweepSpec &s = plan.spec();
  const std::size_t nL = s.laws.size(), nA = s.arrays.size();
  vpSweepRow row;
  row.point = run / (nA * nL);
  row.array = s.arrays[(run / nL) % nA];
  law = s.laws[run % nL];
  row.law = toString(law);
  row.values = plan.values(row.point);
  return row;
}

vpRunSpec runSpecOf(const vpSweepSpec &s, const std::string &array, vpCaseLaw law, const std::atomic<bool> *interrupt)
{
  vpRunSpec spec;
  spec.caseId = s.caseId;
  spec.array = array;
  spec.law = law;
  spec.plant = s.plant;
  spec.interrupt = interrupt;
  return spec;
}
}  // namespace

// Each part (prediction, reduced dynamics, run) builds what it needs from the configuration: the
// path a point-run takes when no set-up can be built for it, so that its messages are each part's own.
std::optional<vpSweepRow> vpSweepRunOne(const vpSweepPlan &plan, std::size_t run, const vpCaseConfig *cfgPoint,
                                        const std::string &refused, const std::atomic<bool> *interrupt)
{
  const vpSweepSpec &s = plan.spec();
  vpCaseLaw law;
  vpSweepRow row = rowHead(plan, run, law);
  if (!cfgPoint) return refusedRow(row, refused);
  std::string message;
  try {
    setPrediction(row, vpPredictCase(*cfgPoint, s.caseId, row.array, law), message);
  } catch (const std::exception &e) {
    message = std::string("prediction: ") + e.what();
  }
  // The reduced plane dynamics from the initial pose (no plant): the predicted outcome.
  try {
    const vpProximityPlaneDynamics dyn(vpCaseDynamicsSettings(*cfgPoint, s.caseId, row.array, law, true));
    setDynamics(row, dyn.simulate(vpCaseDynamicsInitialPose(*cfgPoint)));
  } catch (const std::exception &e) {
    message += std::string(message.empty() ? "" : "; ") + "reduced dynamics: " + e.what();
  }
  const vpRunSpec spec = runSpecOf(s, row.array, law, interrupt);
  return setRun(row, message, [&] { return runCase(*cfgPoint, spec); });
}

vpSweepPoint vpSweepPoint::make(const vpSweepPlan &plan, std::size_t p, std::shared_ptr<const vpPandaModel> model)
{
  vpSweepPoint pt;
  try {
    pt.cfg = std::make_shared<const vpCaseConfig>(plan.pointConfig(p));
  } catch (const vpConfigError &e) {
    pt.refused = e.what();
    return pt;
  }
  try {
    const bool sameModel = model && pt.cfg->robot.model_file == plan.baseConfig().robot.model_file;
    pt.scene = vpCaseSetup::makeScene(*pt.cfg, plan.spec().plant, sameModel ? std::move(model) : nullptr);
  } catch (const vpConfigError &) {
    // Left null: each run builds its own and reports the error as a run alone does.
  }
  return pt;
}

std::optional<vpSweepRow> vpSweepRunOne(const vpSweepPlan &plan, std::size_t run, const vpSweepPoint &point,
                                        const std::atomic<bool> *interrupt)
{
  if (!point.cfg) {
    vpCaseLaw law;
    return refusedRow(rowHead(plan, run, law), point.refused);
  }
  const vpSweepSpec &s = plan.spec();
  vpCaseLaw law;
  vpSweepRow row = rowHead(plan, run, law);
  std::optional<vpCaseSetup> setup;
  if (point.scene) {
    try {
      setup.emplace(point.cfg, s.caseId, row.array, law, s.plant, point.scene);
    } catch (const vpConfigError &) {
    }
  }
  if (!setup) return vpSweepRunOne(plan, run, point.cfg.get(), point.refused, interrupt);
  std::string message;
  try {
    setPrediction(row, vpPredictCase(*setup), message);
  } catch (const std::exception &e) {
    message = std::string("prediction: ") + e.what();
  }
  try {
    const vpProximityPlaneDynamics dyn(vpCaseDynamicsSettings(*setup, true));
    setDynamics(row, dyn.simulate(vpCaseDynamicsInitialPose(*setup)));
  } catch (const std::exception &e) {
    message += std::string(message.empty() ? "" : "; ") + "reduced dynamics: " + e.what();
  }
  const vpRunSpec spec = runSpecOf(s, row.array, law, interrupt);
  return setRun(row, message, [&] { return runCase(*setup, spec); });
}

std::string vpSweepInputName(const std::string &path)
{
  std::error_code ec;
  const fs::path abs = fs::weakly_canonical(fs::absolute(path, ec), ec);
  const fs::path root = fs::weakly_canonical(fs::path(vpPackageRoot()), ec);
  const fs::path rel = abs.lexically_relative(root);
  if (!rel.empty() && rel.native().rfind("..", 0) != 0 && !rel.is_absolute()) return rel.string();
  return fs::path(path).filename().string();
}

vpSweepProvenance vpSweepProvenanceOf(const vpSweepSpec &spec, const vpCaseConfig &cfg)
{
  vpSweepProvenance p;
  p.tool = std::string("vpprox_sweep ") + VPPROX_VERSION_STRING;
  p.inputs.push_back({"config", vpSweepInputName(cfg.source_name), sha256Hex(cfg.source_text)});
  p.inputs.push_back({"sweep", vpSweepInputName(spec.source_name), sha256Hex(spec.source_text)});
  // The files the configuration references, by content: the ones it names (after --set) and every
  // value of an axis that sets such a key. An unreadable file is recorded so: the runs that need it
  // refuse it, naming the file.
  auto addUnique = [](std::vector<std::string> &files, const std::string &f) {
    if (std::find(files.begin(), files.end(), f) == files.end()) files.push_back(f);
  };
  auto withAxisValues = [&](std::vector<std::string> files, const std::function<bool(const std::string &)> &setsIt) {
    for (const vpSweepAxis &a : spec.axes)
      if (setsIt(a.key))
        for (const std::string &v : a.values) addUnique(files, v);
    return files;
  };
  auto contentHash = [](const std::string &path) {
    try {
      return sha256Hex(readTextFile(path));
    } catch (const vpYamlSchema::Error &) {
      return std::string("unreadable");
    }
  };
  // The robot data file (robot.model_file, found as the tools find it).
  for (const std::string &f : withAxisValues({cfg.robot.model_file}, [](const std::string &k) { return k == "robot.model_file"; }))
    p.inputs.push_back({"robot", f, contentHash(vpPackagePath(f))});
  // The cases' estimated-array files (cases[].estimated_array_file, relative to the working directory).
  std::vector<std::string> arrays;
  for (const vpCaseDefinition &c : cfg.cases)
    if (!c.estimated_array_file.empty()) addUnique(arrays, c.estimated_array_file);
  const std::string arrayKey = ".estimated_array_file";
  for (const std::string &f : withAxisValues(arrays, [&](const std::string &k) {
         return k.size() > arrayKey.size() && k.compare(k.size() - arrayKey.size(), arrayKey.size(), arrayKey) == 0;
       }))
    p.inputs.push_back({"array", vpSweepInputName(f), contentHash(f)});
  p.sets = cfg.overrides;
  std::string all = "vpprox_sweep fingerprint 2\n" + p.tool + "\n";
  for (const vpSweepInput &in : p.inputs) all += in.role + " " + in.sha256 + "\n";
  for (const auto &kv : p.sets) all += "set " + kv.first + std::string(1, '\0') + kv.second + "\n";
  p.fingerprint = sha256Hex(all);
  return p;
}

std::string vpSweepProvenance::parts() const
{
  std::string version = tool.substr(tool.find(' ') + 1);
  std::string o = "fingerprint=" + fingerprint + " tool=" + version;
  std::string robots, setText;
  for (const vpSweepInput &in : inputs)
    if (in.role == "robot") robots += in.sha256;
    else o += " " + in.role + "=" + in.sha256.substr(0, 16);
  for (const auto &kv : sets) setText += kv.first + std::string(1, '\0') + kv.second + "\n";
  const auto nRobots = std::count_if(inputs.begin(), inputs.end(), [](const vpSweepInput &in) { return in.role == "robot"; });
  o += " robot=" + (nRobots == 1 ? robots.substr(0, 16) : sha256Hex(robots).substr(0, 16));
  o += " sets=" + sha256Hex(setText).substr(0, 16);
  return o;
}

std::string vpSweepProvenance::text(const std::string &points) const
{
  std::size_t rows = static_cast<std::size_t>(std::count(points.begin(), points.end(), '\n'));
  rows = rows > 0 ? rows - 1 : 0;
  std::string o = "# What points.csv was computed from (vpprox_sweep): its fingerprint covers the tool's version, the "
                  "content of every input and the --set values.\n";
  o += "tool " + tool + "\nfingerprint " + fingerprint + "\n";
  for (const vpSweepInput &in : inputs) o += "input " + in.role + " " + in.name + " sha256 " + in.sha256 + "\n";
  for (const auto &kv : sets) o += "set " + kv.first + "=" + kv.second + "\n";
  o += "output points.csv sha256 " + sha256Hex(points) + " rows " + std::to_string(rows) + "\n";
  return o;
}

std::string vpSweepFingerprint(const vpSweepSpec &spec, const vpCaseConfig &cfg)
{
  return vpSweepProvenanceOf(spec, cfg).fingerprint;
}

// ---- the output folder of a sweep: lock, journal, what is done ----

struct vpSweepSession::Impl {
  const vpSweepPlan &plan;
  vpSweepOptions opt;
  std::size_t begin, end;
  fs::path dir, journalPath;
  std::string header, magic, fingerprint;
  std::unique_ptr<vpOutputLock> lock;
  Journal journal;
  std::vector<std::string> lines;  // by run index (rows without checksum, with '\n'); empty: not done
  std::vector<std::size_t> pending;
  std::size_t nDone{0}, sessionDone{0};
  std::mutex ioMutex;
  std::chrono::steady_clock::time_point t0, lastPrint;
  bool tty{false};

  Impl(const vpSweepPlan &p, const vpSweepOptions &o, std::size_t b, std::size_t e)
    : plan(p), opt(o), begin(b), end(e), dir(o.outDir), journalPath(dir / kJournalName), header(vpSweepHeader(p.spec())),
      magic(std::string(kJournalMagic) + o.provenance.parts() + "\n"), fingerprint(o.provenance.fingerprint)
  {
  }

  // An existing journal: checked before anything is written (a journal of another sweep, or an
  // edited one, is refused and left as it is), then read again under the folder's lock.
  vpSweepJournalRead readJournal() const
  {
    vpSweepJournalRead js;
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(journalPath, ec);
    if (!fs::exists(st)) {
      js.lines.assign(plan.runs(), std::string());
      return js;
    }
    if (!fs::is_regular_file(st))
      throw vpConfigError(journalPath.string() + ": not a regular file; allowed: a journal written by vpprox_sweep");
    std::string text;
    try {
      text = readTextFile(journalPath.string(), maxRowsBytes(plan.runs()));
    } catch (const vpYamlSchema::Error &e) {
      throw vpConfigError(e.what());
    }
    js = readJournalText(plan, text, journalPath.string(), magic.substr(0, magic.size() - 1), fingerprint, begin, end);
    exists = true;
    return js;
  }
  mutable bool exists{false};

  void progress(bool final)
  {
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - lastPrint).count();
    if (opt.quiet || (!final && since < (tty ? 0.25 : 5.0))) return;
    lastPrint = now;
    const std::size_t R = end - begin;
    const double el = std::chrono::duration<double>(now - t0).count();
    const double rate = el > 0 ? static_cast<double>(sessionDone) / el : 0.0;
    const double left = rate > 0 ? static_cast<double>(R - nDone) / rate : NAN;
    std::fprintf(stderr, "%svpprox_sweep: %zu/%zu point-runs (%.0f %%), %.1f runs/s, %s left%s", tty ? "\r" : "", nDone,
                 R, R ? 100.0 * static_cast<double>(nDone) / static_cast<double>(R) : 100.0, rate, duration(left).c_str(),
                 tty ? (final ? "\033[K\n" : "\033[K") : "\n");
    std::fflush(stderr);
  }
};

vpSweepSession::vpSweepSession(const vpSweepPlan &plan, const vpSweepOptions &opt, std::size_t begin, std::size_t end)
  : m(std::make_unique<Impl>(plan, opt, begin, std::min(end, plan.runs())))
{
  Impl &I = *m;
  I.readJournal();  // throws before anything is written
  std::error_code ec;
  fs::create_directories(I.dir, ec);
  if (ec) throw vpWriteError("cannot create the folder '" + I.dir.string() + "': " + ec.message(), ec.value());
  I.lock = std::make_unique<vpOutputLock>(I.dir.string());  // one sweep writes a folder at a time
  I.exists = false;
  vpSweepJournalRead js = I.readJournal();
  I.lines = std::move(js.lines);
  I.nDone = js.done;
  const bool fresh = !js.headerComplete;  // no complete header yet: written again from the start
  if (I.exists && (fresh || js.complete < js.size)) {  // a torn last line is dropped
    fs::resize_file(I.journalPath, fresh ? 0 : js.complete, ec);
    if (ec) throw vpWriteError("cannot write '" + I.journalPath.string() + "' (truncate): " + ec.message(), ec.value());
  }
  I.journal.open(I.journalPath);
  if (fresh) I.journal.append(I.magic + I.header);
  for (std::size_t r = I.begin; r < I.end; ++r)
    if (I.lines[r].empty()) I.pending.push_back(r);
  I.t0 = std::chrono::steady_clock::now();
  I.lastPrint = I.t0 - std::chrono::hours(1);
  I.tty = ::isatty(2) != 0;
}

vpSweepSession::~vpSweepSession() = default;

const std::vector<std::size_t> &vpSweepSession::pending() const { return m->pending; }
std::size_t vpSweepSession::done() const { return m->nDone; }
bool vpSweepSession::complete() const { return m->nDone == m->end - m->begin; }

void vpSweepSession::record(std::size_t run, const std::string &line)
{
  Impl &I = *m;
  std::lock_guard<std::mutex> lock(I.ioMutex);
  if (run < I.begin || run >= I.end || !I.lines[run].empty()) return;  // not ours, or already there
  I.journal.append(checkedLine(I.fingerprint, line));
  I.lines[run] = line;
  ++I.nDone;
  ++I.sessionDone;
  I.progress(false);
}

bool vpSweepSession::recordLine(const std::string &line)
{
  std::size_t run = 0;
  if (line.empty() || line.back() != '\n' || !parseRow(m->plan, line.substr(0, line.size() - 1), run)) return false;
  record(run, line);
  return true;
}

void vpSweepSession::finish(bool withSummary)
{
  Impl &I = *m;
  if (!I.pending.empty()) I.progress(true);
  // The whole sweep: points.csv as users read it. A shard: each row with its checksum, for merge.
  std::string csv = withSummary ? I.header : I.header.substr(0, I.header.size() - 1) + ",check\n";
  std::vector<vpSweepRow> rows;
  rows.reserve(I.end - I.begin);
  for (std::size_t r = I.begin; r < I.end; ++r) {
    csv += withSummary ? I.lines[r] : checkedLine(I.fingerprint, I.lines[r]);
    std::size_t run = 0;
    rows.push_back(*parseRow(I.plan, I.lines[r].substr(0, I.lines[r].size() - 1), run));
  }
  writeFileAtomic(I.dir / "points.csv", csv);
  if (withSummary) {
    writeFileAtomic(I.dir / "summary.md", vpSweepSummary(I.plan, rows));
    writeFileAtomic(I.dir / "provenance.txt", I.opt.provenance.text(csv));
  }
  I.journal.close();
  if (::unlink(I.journalPath.c_str()) != 0) {
    const int err = errno;
    throw vpWriteError("cannot remove '" + I.journalPath.string() + "': " + osError(err), err);
  }
}

void vpSweepSession::keep()
{
  if (!m->pending.empty()) m->progress(true);
  m->journal.close();
}

// ---- point-runs on a pool of threads ----

bool vpSweepRunPool(const vpSweepPlan &plan, int jobs, const std::function<std::optional<std::size_t>()> &next,
                    const std::function<void(std::size_t, const std::string &)> &done, const std::atomic<bool> *interrupt)
{
  // A point's configuration is built once, by the first of its runs to start, and shared by its
  // runs (the runs are handed out in increasing order, so the oldest points are dropped first
  // when the cache is full; a dropped one is rebuilt if needed: same configuration).
  struct Slot {
    std::once_flag once;
    vpSweepPoint point;
  };
  // The robot model of the base configuration, loaded once for every point that uses it (the
  // bullet plant); a point whose robot.model_file differs loads its own.
  std::once_flag modelOnce;
  std::shared_ptr<const vpPandaModel> model;
  const std::size_t perPoint = plan.spec().arrays.size() * plan.spec().laws.size();
  const std::size_t nThreads = static_cast<std::size_t>(std::max(1, jobs));
  std::map<std::size_t, std::shared_ptr<Slot>> slots;
  std::mutex slotMutex, nextMutex;
  std::atomic<bool> stop{false}, interrupted{false};
  std::exception_ptr error;
  auto worker = [&] {
    for (;;) {
      if (stop.load() || (interrupt && interrupt->load())) return;
      std::optional<std::size_t> run;
      {
        std::lock_guard<std::mutex> lock(nextMutex);
        run = next();
      }
      if (!run) return;
      const std::size_t p = *run / perPoint;
      std::shared_ptr<Slot> slot;
      {
        std::lock_guard<std::mutex> lock(slotMutex);
        std::shared_ptr<Slot> &sl = slots[p];
        if (!sl) sl = std::make_shared<Slot>();
        slot = sl;
        while (slots.size() > 4 * nThreads) slots.erase(slots.begin());
      }
      if (plan.spec().plant == vpCasePlantKind::bullet)
        std::call_once(modelOnce, [&] {
          try {
            model = vpCaseScene::loadModel(plan.baseConfig());
          } catch (const vpConfigError &) {
            // Left null: each point loads its own and its runs report the error.
          }
        });
      std::call_once(slot->once, [&] { slot->point = vpSweepPoint::make(plan, p, model); });
      const std::optional<vpSweepRow> row = vpSweepRunOne(plan, *run, slot->point, interrupt);
      if (!row) {
        interrupted = true;
        continue;
      }
      try {
        done(*run, vpSweepRowText(*row));
      } catch (...) {
        std::lock_guard<std::mutex> lock(slotMutex);
        if (!error) error = std::current_exception();
        stop = true;
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t k = 0; k < nThreads; ++k) pool.emplace_back(worker);
  for (std::thread &t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return !interrupted.load() && !(interrupt && interrupt->load());
}

void vpSweepMergeShards(const vpSweepPlan &plan, const std::vector<std::pair<std::string, std::string>> &shards,
                        const std::string &outDir, const vpSweepProvenance &prov)
{
  std::string csv = vpSweepHeader(plan.spec());
  std::vector<vpSweepRow> rows;
  rows.reserve(plan.runs());
  const std::size_t n = shards.size();
  for (std::size_t k = 1; k <= n; ++k)
    csv += shardRowsText(plan, shards[k - 1].second, shards[k - 1].first, prov.fingerprint, k, n, rows);
  const fs::path dir(outDir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw vpWriteError("cannot create the folder '" + dir.string() + "': " + ec.message(), ec.value());
  const vpOutputLock lock(dir.string());
  writeFileAtomic(dir / "points.csv", csv);
  writeFileAtomic(dir / "summary.md", vpSweepSummary(plan, rows));
  writeFileAtomic(dir / "provenance.txt", prov.text(csv));
}

bool runSweep(const vpSweepPlan &plan, const vpSweepOptions &opt)
{
  vpSweepSession session(plan, opt);
  const std::vector<std::size_t> &pending = session.pending();
  std::size_t i = 0;
  const bool ran = vpSweepRunPool(
      plan, static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::max(1, opt.jobs)), std::max<std::size_t>(1, pending.size()))),
      [&]() -> std::optional<std::size_t> { return i < pending.size() ? std::optional<std::size_t>(pending[i++]) : std::nullopt; },
      [&](std::size_t run, const std::string &line) { session.record(run, line); }, opt.interrupt);
  if (!ran || !session.complete()) {
    session.keep();
    return false;
  }
  session.finish(true);
  return true;
}


// ------------------------------------------------------------------------------------------
// summary.md
// ------------------------------------------------------------------------------------------

std::string vpSweepSummary(const vpSweepPlan &plan, const std::vector<vpSweepRow> &rows, std::size_t maxListed)
{
  const vpSweepSpec &s = plan.spec();
  const vpCaseConfig &cfg = plan.baseConfig();
  std::ostringstream o;
  auto pct = [](std::size_t a, std::size_t b) {
    char buf[32];
    if (b == 0) return std::string("-");
    std::snprintf(buf, sizeof(buf), "%.1f %%", 100.0 * static_cast<double>(a) / static_cast<double>(b));
    return std::string(buf);
  };
  auto value = [](const std::string &x) { return x.empty() ? std::optional<double>() : std::optional<double>(std::strtod(x.c_str(), nullptr)); };
  // A number of points.csv as the summary's tables print it: 4 significant digits (points.csv keeps
  // every digit); a text or an empty field as it is.
  auto brief = [](const std::string &x) {
    char *end = nullptr;
    const double v = std::strtod(x.c_str(), &end);
    if (x.empty() || end != x.c_str() + x.size() || !std::isfinite(v)) return x;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return std::string(buf);
  };

  const vpSweepProvenance prov = vpSweepProvenanceOf(s, cfg);
  o << "# Sweep " << vpSweepInputName(s.source_name) << "\n\n";
  o << "Configuration " << vpSweepInputName(cfg.source_name);
  if (!cfg.overrides.empty()) {
    o << " with";
    for (const auto &kv : cfg.overrides) o << " `--set " << kv.first << "=" << kv.second << "`";
  }
  o << "; case " << s.caseId << ", plant " << toString(s.plant) << ", "
    << (s.design == vpSweepSpec::Design::grid ? "grid" : "random") << " design of " << plan.points() << " points x "
    << s.arrays.size() << " arrays x " << s.laws.size() << " laws = " << plan.runs() << " point-runs, sweep seed "
    << s.seed << " (each point's noise seed derived from it and the point index).\n\n"
    << "Inputs (first 16 hex digits of the SHA-256 of their content; provenance.txt has them in full, with "
       "points.csv's):";
  for (const vpSweepInput &in : prov.inputs) o << " " << in.role << " `" << in.name << "` " << in.sha256.substr(0, 16) << ";";
  o << " " << prov.tool << "; fingerprint " << prov.fingerprint.substr(0, 16) << ".\n\nAxes:\n\n";
  for (const auto &a : s.axes) {
    o << "- `" << a.key << "`: ";
    if (a.isRange && s.design == vpSweepSpec::Design::random)
      o << "uniform in [" << num(a.start) << ", " << num(a.stop) << "]";
    else
      o << a.values.size() << " values from " << a.values.front() << " to " << a.values.back();
    for (const auto &k : a.linked) o << "; with `" << k.key << "` = " << num(k.factor) << " x value";
    o << "\n";
  }

  struct Counts {
    std::size_t total{0}, converged{0}, refused{0};
    std::size_t table[3][2]{};  // predicted stable / unstable / none  x  converged / not
    // agreement of each predictor with the simulated outcome (converged or not): agree, compared
    std::size_t agree[4]{}, compared[4]{};
    std::map<std::string, std::size_t> statuses;
  };
  std::vector<Counts> counts(s.arrays.size() * s.laws.size());
  std::vector<const vpSweepRow *> disagree, disagreeDynamics;
  for (const vpSweepRow &r : rows) {
    const std::size_t a = static_cast<std::size_t>(std::find(s.arrays.begin(), s.arrays.end(), r.array) - s.arrays.begin());
    std::size_t l = 0;
    for (std::size_t k = 0; k < s.laws.size(); ++k)
      if (r.law == toString(s.laws[k])) l = k;
    Counts &c = counts[a * s.laws.size() + l];
    ++c.total;
    ++c.statuses[r.status];
    const bool conv = r.status == "converged";
    if (conv) ++c.converged;
    if (r.status == "refused" || r.status == "error") {
      ++c.refused;
      continue;
    }
    const std::optional<double> pi = value(r.predictedInitial), pd = value(r.predictedDesired);
    const int pred = (pi && pd) ? ((*pi > 0 && *pd > 0) ? 0 : 1) : 2;
    ++c.table[pred][conv ? 0 : 1];
    if ((pred == 0 && !conv) || (pred == 1 && conv)) disagree.push_back(&r);
    // The four predictors: Gershgorin at the initial pose, at the desired pose, the spectrum at the
    // desired pose (min Re > 0: locally stable), the reduced dynamics (predicted converged).
    const std::optional<double> re = value(r.predictedMinReEigDesired);
    const std::optional<bool> says[4] = {pi ? std::optional<bool>(*pi > 0) : std::nullopt,
                                         pd ? std::optional<bool>(*pd > 0) : std::nullopt,
                                         re ? std::optional<bool>(*re > 0) : std::nullopt,
                                         r.predictedStatus.empty() ? std::nullopt
                                                                   : std::optional<bool>(r.predictedStatus == "converged")};
    for (int k = 0; k < 4; ++k)
      if (says[k]) {
        ++c.compared[k];
        c.agree[k] += *says[k] == conv;
      }
    if (says[3] && *says[3] != conv) disagreeDynamics.push_back(&r);
  }

  o << "\n## Success rate (converged / total)\n\n"
       "Total: every point-run; refused: the configuration refused the point (e.g. a sensor that does not see the "
       "board at the initial pose), counted in the total.\n\n"
       "| array | law | converged / total | rate | refused | statuses |\n|---|---|---|---|---|---|\n";
  for (std::size_t a = 0; a < s.arrays.size(); ++a)
    for (std::size_t l = 0; l < s.laws.size(); ++l) {
      const Counts &c = counts[a * s.laws.size() + l];
      std::string st;
      for (const auto &kv : c.statuses) st += (st.empty() ? "" : ", ") + kv.first + " " + std::to_string(kv.second);
      o << "| " << s.arrays[a] << " | " << toString(s.laws[l]) << " | " << c.converged << " / " << c.total << " | "
        << pct(c.converged, c.total) << " | " << c.refused << " | " << st << " |\n";
    }

  o << "\n## Prediction vs simulation\n\n"
       "Predicted stable: the criterion of eq. (18), min(O_i - rho_i) of M = L_e(true) times the inverse the law uses "
       "(eq. (28), (29)), computed without simulation with noise-free readings, is > 0 at both the initial and the "
       "desired pose. A positive criterion is sufficient for M > 0 (eq. (16)-(18)), not necessary: a point predicted "
       "unstable may still converge. Refused point-runs are left out.\n";
  for (std::size_t a = 0; a < s.arrays.size(); ++a)
    for (std::size_t l = 0; l < s.laws.size(); ++l) {
      const Counts &c = counts[a * s.laws.size() + l];
      o << "\n### " << s.arrays[a] << ", " << toString(s.laws[l]) << "\n\n"
        << "| | converged | not converged |\n|---|---|---|\n"
        << "| predicted stable | " << c.table[0][0] << " | " << c.table[0][1] << " |\n"
        << "| predicted unstable | " << c.table[1][0] << " | " << c.table[1][1] << " |\n";
      if (c.table[2][0] + c.table[2][1] > 0)
        o << "| no prediction | " << c.table[2][0] << " | " << c.table[2][1] << " |\n";
      const std::size_t agree = c.table[0][0] + c.table[1][1], both = agree + c.table[0][1] + c.table[1][0];
      o << "\nPrediction and simulation agree on " << agree << " of " << both << " point-runs (" << pct(agree, both)
        << ").\n";
    }

  o << "\n## Each predictor against the simulated outcome\n\n"
       "Agreement with the simulated outcome (converged or not) of: the Gershgorin criterion (eq. (18)) > 0 at the "
       "initial pose, at the desired pose; the spectrum of M at the desired pose (every eigenvalue with Re > 0: "
       "locally exponentially stable); the reduced plane dynamics from the initial pose (noise-free, the kinematic "
       "loop without the arm: predicted converged). Point-runs without the predictor's value are left out.\n\n"
       "| array | law | Gershgorin, initial | Gershgorin, desired | spectrum, desired | reduced dynamics |\n"
       "|---|---|---|---|---|---|\n";
  for (std::size_t a = 0; a < s.arrays.size(); ++a)
    for (std::size_t l = 0; l < s.laws.size(); ++l) {
      const Counts &c = counts[a * s.laws.size() + l];
      o << "| " << s.arrays[a] << " | " << toString(s.laws[l]) << " |";
      for (int k = 0; k < 4; ++k)
        o << " " << c.agree[k] << " / " << c.compared[k] << " (" << pct(c.agree[k], c.compared[k]) << ") |";
      o << "\n";
    }
  o << "\n## Points where the reduced dynamics and the simulation disagree\n\n";
  if (disagreeDynamics.empty()) {
    o << "None.\n";
  } else {
    o << std::min(disagreeDynamics.size(), maxListed) << " of " << disagreeDynamics.size()
      << " listed (all are in points.csv).\n\n| point | array | law |";
    for (const auto &ax : s.axes) o << " " << ax.key << " |";
    o << " status | time to converge | predicted status | predicted time | final error (m) |\n|---|---|---|";
    for (std::size_t k = 0; k < s.axes.size(); ++k) o << "---|";
    o << "---|---|---|---|---|\n";
    for (std::size_t i = 0; i < disagreeDynamics.size() && i < maxListed; ++i) {
      const vpSweepRow &r = *disagreeDynamics[i];
      o << "| " << r.point << " | " << r.array << " | " << r.law << " |";
      for (const auto &v : r.values) o << " " << v << " |";
      o << " " << r.status << " | " << brief(r.timeToConverge) << " | " << r.predictedStatus << " | "
        << brief(r.predictedTimeToConverge) << " | " << brief(r.finalErrorTrue) << " |\n";
    }
  }

  o << "\n## Points where prediction and simulation disagree\n\n";
  if (disagree.empty()) {
    o << "None.\n";
  } else {
    if (disagree.size() > maxListed)
      o << "The first " << maxListed << " of " << disagree.size() << " (the list is capped; all are in points.csv).\n\n";
    else
      o << disagree.size() << " point-runs.\n\n";
    o << "| point | array | law |";
    for (const auto &ax : s.axes) o << " " << ax.key << " |";
    o << " status | predicted criterion initial | predicted criterion desired |\n|---|---|---|";
    for (std::size_t k = 0; k < s.axes.size(); ++k) o << "---|";
    o << "---|---|---|\n";
    for (std::size_t i = 0; i < disagree.size() && i < maxListed; ++i) {
      const vpSweepRow &r = *disagree[i];
      o << "| " << r.point << " | " << r.array << " | " << r.law << " |";
      for (const auto &v : r.values) o << " " << v << " |";
      o << " " << r.status << " | " << brief(r.predictedInitial) << " | " << brief(r.predictedDesired) << " |\n";
    }
  }
  return o.str();
}
