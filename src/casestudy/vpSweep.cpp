// Sweeps of the case study: the sweep file, its points, the point-runs, the journal and the
// outputs. See vpSweep.h.
#include <casestudy/vpSweep.h>

#include "vpYamlRead.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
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

namespace fs = std::filesystem;
using namespace vpYamlRead;

namespace
{
constexpr std::size_t kMaxPoints = 1000000;  // a sweep of a million points is days of Bullet
constexpr std::size_t kMaxValues = 100000;   // per axis
constexpr std::size_t kMaxAxes = 8;
const char *const kJournalName = "points.journal.csv";
const char *const kJournalMagic = "# vpprox_sweep journal fingerprint=";

// Shortest text that reads back to the same double (as vpCsvLog).
std::string num(double x)
{
  char buf[32];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof(buf), x);
  return std::string(buf, r.ptr);
}

std::uint64_t splitmix64(std::uint64_t x)
{
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// A value of an axis: a scalar that fits in a CSV field.
bool csvSafe(const std::string &s)
{
  return !s.empty() && s.find_first_of(",\"\n\r") == std::string::npos;
}

const std::vector<std::string> &lawNames()
{
  static const std::vector<std::string> names{"classical", "new"};
  return names;
}

// The axis keys (its own and the linked ones) set to the value \p v, appended to \p overrides.
void axisOverrides(const vpSweepAxis &axis, const std::string &v, std::vector<std::pair<std::string, std::string>> &ov)
{
  ov.emplace_back(axis.key, v);
  if (axis.linked.empty()) return;
  const double x = std::strtod(v.c_str(), nullptr);
  for (const vpSweepLinkedKey &k : axis.linked) ov.emplace_back(k.key, num(k.factor * x));
}

// \p cfg with the overrides \p ov added and the whole re-validated at once (applyOverride builds
// from the configuration's text and its list of overrides: one parse for all of them).
vpCaseConfig withOverrides(const vpCaseConfig &cfg, const std::vector<std::pair<std::string, std::string>> &ov)
{
  vpCaseConfig c = cfg;
  if (ov.empty()) return c;
  c.overrides.insert(c.overrides.end(), ov.begin(), ov.end() - 1);
  applyOverride(c, ov.back().first, ov.back().second);
  return c;
}

std::vector<std::string> caseIds(const vpCaseConfig &cfg)
{
  std::vector<std::string> ids;
  for (const auto &c : cfg.cases) ids.push_back(std::to_string(c.id));
  return ids;
}

vpSweepAxis readAxis(const Reader &R, const YAML::Node &n, const std::string &path, vpSweepSpec::Design design,
                     const vpCaseConfig &cfg)
{
  vpSweepAxis axis;
  MapView m(R, n, path, {"key", "values", "range", "linked"});
  const std::string keyAllowed = "a configuration key as --set accepts it (e.g. cases[id=4].normal_error_deg)";
  const YAML::Node keyNode = m.req("key", keyAllowed);
  axis.key = readString(R, keyNode, m.child("key"), keyAllowed, 200, false);
  if (!csvSafe(axis.key) || axis.key.find(' ') != std::string::npos)
    R.fail(keyNode, m.child("key"), "value '" + printable(axis.key) + "' has a space, comma or quote; allowed: " + keyAllowed);

  const YAML::Node linked = m.get("linked");
  if (linked.IsDefined()) {
    const auto items = readList(R, linked, m.child("linked"), 1, 16, "keys {key, factor}");
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string lp = indexPath(m.child("linked"), i);
      MapView lm(R, items[i], lp, {"key", "factor"});
      vpSweepLinkedKey k;
      const YAML::Node kn = lm.req("key", keyAllowed);
      k.key = readString(R, kn, lm.child("key"), keyAllowed, 200, false);
      if (!csvSafe(k.key) || k.key.find(' ') != std::string::npos)
        R.fail(kn, lm.child("key"), "value '" + printable(k.key) + "' has a space, comma or quote; allowed: " + keyAllowed);
      const YAML::Node fn = lm.get("factor");
      if (fn.IsDefined()) k.factor = readNumber(R, fn, lm.child("factor"), closed(-1e6, 1e6));
      axis.linked.push_back(k);
    }
  }
  const bool numeric = !axis.linked.empty();

  const YAML::Node values = m.get("values");
  const YAML::Node range = m.get("range");
  if (values.IsDefined() && range.IsDefined())
    R.fail(m.keyNode("range"), m.child("range"), "given together with '" + m.child("values") + "'; allowed: one of the two");
  if (!values.IsDefined() && !range.IsDefined())
    R.fail(n, m.child("values"), "missing required key; allowed: values: [v1, v2, ...] or range: {start, stop, count}");
  // The nodes of the first and last values, for the messages of the check below.
  YAML::Node firstNode, lastNode;
  std::string firstPath, lastPath;
  if (values.IsDefined()) {
    const auto items = readList(R, values, m.child("values"), 1, kMaxValues, "values (numbers or names)");
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string vp = indexPath(m.child("values"), i);
      if (numeric) {
        readNumber(R, items[i], vp, closed(-1e12, 1e12), " (an axis with linked keys is numeric)");
        axis.values.push_back(items[i].Scalar());
      } else {
        if (!items[i].IsScalar() || items[i].Scalar().empty())
          R.fail(items[i], vp, "expected a number or a name, got " + describe(items[i]) + "; allowed: a scalar value");
        if (!csvSafe(items[i].Scalar()))
          R.fail(items[i], vp, "value '" + printable(items[i].Scalar()) +
                                   "' has a comma, quote or line break; allowed: a scalar value without them");
        axis.values.push_back(items[i].Scalar());
      }
    }
    firstNode = items.front();
    lastNode = items.back();
    firstPath = indexPath(m.child("values"), 0);
    lastPath = indexPath(m.child("values"), items.size() - 1);
  } else {
    axis.isRange = true;
    const std::string rp = m.child("range");
    const bool grid = design == vpSweepSpec::Design::grid;
    MapView rm(R, range, rp, {"start", "stop", "count"});  // count: grid only, refused below otherwise
    axis.start = readNumber(R, rm.req("start", "a finite number"), rm.child("start"), closed(-1e12, 1e12));
    axis.stop = readNumber(R, rm.req("stop", "a finite number"), rm.child("stop"), closed(-1e12, 1e12));
    const YAML::Node cn = rm.get("count");
    if (grid) {
      const long long count = readInteger(R, rm.req("count", "an integer in [1, 100000]"), rm.child("count"), 1,
                                          static_cast<long long>(kMaxValues));
      if (count == 1 && axis.start != axis.stop)
        R.fail(cn, rm.child("count"), "value 1 with start " + fmtNum(axis.start) + " != stop " + fmtNum(axis.stop) +
                                          "; allowed: count >= 2, or start = stop");
      // linspace, the end points exact
      for (long long i = 0; i < count; ++i) {
        const double x = i == count - 1 ? axis.stop
                                        : axis.start + (axis.stop - axis.start) * static_cast<double>(i) /
                                                           static_cast<double>(count - 1);
        axis.values.push_back(num(x));
      }
    } else {
      if (cn.IsDefined())
        R.fail(rm.keyNode("count"), rm.child("count"),
               "is used by the grid design only; allowed: range: {start, stop} with design: random (uniform in [start, stop])");
      if (!(axis.start <= axis.stop))
        R.fail(rm.keyNode("stop"), rm.child("stop"), "value " + fmtNum(axis.stop) + " is below start " +
                                                         fmtNum(axis.start) + "; allowed: stop >= start");
      axis.values = {num(axis.start), num(axis.stop)};
    }
    firstNode = rm.get("start");
    lastNode = rm.get("stop");
    firstPath = rm.child("start");
    lastPath = rm.child("stop");
  }

  // The key and its values, checked by the configuration itself: its first and last values
  // applied to a copy (a bad key, or a value out of its range, is refused before anything runs).
  auto check = [&](const std::string &v, const YAML::Node &vn, const std::string &vpath) {
    std::vector<std::pair<std::string, std::string>> ov;
    axisOverrides(axis, v, ov);
    try {
      withOverrides(cfg, ov);
    } catch (const vpConfigError &e) {
      R.fail(vn, path, "axis '" + axis.key + "' with its value " + printable(v) + " (" + vpath +
                           ") is refused by the configuration: " + e.what());
    }
  };
  check(axis.values.front(), firstNode, firstPath);
  if (axis.values.size() > 1) check(axis.values.back(), lastNode, lastPath);
  return axis;
}
}  // namespace

namespace
{
vpSweepSpec loadSweepImpl(const std::string &text, const std::string &name, const vpCaseConfig &cfg)
{
  const YAML::Node doc = parseYaml(text, name);
  const Reader R(name, {});
  vpSweepSpec s;
  s.source_name = name;
  s.source_text = text;
  try {
    if (!doc.IsDefined() || doc.IsNull()) R.failFile("the file is empty; allowed: a map with the key sweep");
    MapView root(R, doc, "", {"sweep"});
    MapView m(R, root.req("sweep", "a map {case, arrays, laws, plant, design, points, seed, axes}"), "sweep",
              {"case", "arrays", "laws", "plant", "design", "points", "seed", "axes"});

    const std::vector<std::string> ids = caseIds(cfg);
    const YAML::Node cn = m.req("case", "the id of a case of " + cfg.source_name + " (" + joinList(ids) + ")");
    s.caseId = static_cast<int>(readInteger(R, cn, "sweep.case", 1, 1000));
    if (std::find(ids.begin(), ids.end(), std::to_string(s.caseId)) == ids.end())
      R.fail(cn, "sweep.case", "value " + std::to_string(s.caseId) + " is not a case of " + cfg.source_name +
                                   "; allowed: one of " + joinList(ids));

    std::vector<std::string> arrayNames;
    for (const auto &a : cfg.arrays) arrayNames.push_back(a.name);
    const YAML::Node an = m.get("arrays");
    if (an.IsDefined()) {
      const auto items = readList(R, an, "sweep.arrays", 1, arrayNames.size(), "arrays of " + cfg.source_name);
      for (std::size_t i = 0; i < items.size(); ++i) {
        const std::string p = indexPath("sweep.arrays", i);
        const std::string v = readEnum(R, items[i], p, arrayNames);
        if (std::find(s.arrays.begin(), s.arrays.end(), v) != s.arrays.end())
          R.fail(items[i], p, "value '" + v + "' is repeated; allowed: each array at most once");
        s.arrays.push_back(v);
      }
    } else {
      s.arrays = arrayNames;
    }

    const YAML::Node ln = m.get("laws");
    if (ln.IsDefined()) {
      const auto items = readList(R, ln, "sweep.laws", 1, 2, "laws among classical, new");
      for (std::size_t i = 0; i < items.size(); ++i) {
        const std::string p = indexPath("sweep.laws", i);
        const vpCaseLaw law = readEnum(R, items[i], p, lawNames()) == "classical" ? vpCaseLaw::classical : vpCaseLaw::newLaw;
        if (std::find(s.laws.begin(), s.laws.end(), law) != s.laws.end())
          R.fail(items[i], p, "value '" + items[i].Scalar() + "' is repeated; allowed: each law at most once");
        s.laws.push_back(law);
      }
    } else {
      s.laws = cfg.control.laws;
    }

    const std::vector<std::string> plants{"bullet", "kinematic"};
    s.plant = *parsePlantKind(readEnum(R, m.req("plant", "one of " + joinList(plants)), "sweep.plant", plants));

    const YAML::Node dn = m.get("design");
    if (dn.IsDefined())
      s.design = readEnum(R, dn, "sweep.design", {"grid", "random"}) == "grid" ? vpSweepSpec::Design::grid
                                                                                : vpSweepSpec::Design::random;
    const YAML::Node pn = m.get("points");
    if (s.design == vpSweepSpec::Design::random) {
      s.randomPoints = static_cast<std::size_t>(readInteger(
          R, m.req("points", "an integer in [1, " + std::to_string(kMaxPoints) + "] (design: random)"), "sweep.points", 1,
          static_cast<long long>(kMaxPoints)));
    } else if (pn.IsDefined()) {
      R.fail(m.keyNode("points"), "sweep.points",
             "is used by the random design only; allowed: design: random with points: N, or no points with design: grid");
    }
    const YAML::Node sn = m.get("seed");
    if (sn.IsDefined())
      s.seed = static_cast<std::uint64_t>(readInteger(R, sn, "sweep.seed", 0, 9223372036854775807LL));

    const auto axes = readList(R, m.req("axes", "a list of 1 to 8 axes {key, values | range, linked}"), "sweep.axes", 1,
                               kMaxAxes, "axes {key, values | range, linked}");
    std::map<std::string, std::string> owner;  // key -> the axis that sets it
    double gridPoints = 1.0;
    for (std::size_t i = 0; i < axes.size(); ++i) {
      const std::string ap = indexPath("sweep.axes", i);
      vpSweepAxis axis = readAxis(R, axes[i], ap, s.design, cfg);
      std::vector<std::string> keys{axis.key};
      for (const auto &k : axis.linked) keys.push_back(k.key);
      for (std::size_t k = 0; k < keys.size(); ++k) {
        const auto [it, fresh] = owner.emplace(keys[k], ap);
        if (!fresh || std::count(keys.begin(), keys.end(), keys[k]) > 1)
          R.fail(axes[i], ap + (k == 0 ? ".key" : ".linked[" + std::to_string(k - 1) + "].key"),
                 "value '" + keys[k] + "' is repeated (also set by " + (fresh ? ap : it->second) +
                     "); allowed: each key in one axis only");
      }
      gridPoints *= static_cast<double>(axis.values.size());
      s.axes.push_back(std::move(axis));
    }
    if (s.design == vpSweepSpec::Design::grid && gridPoints > static_cast<double>(kMaxPoints))
      R.fail(m.get("axes"), "sweep.axes", "the grid has " + fmtNum(gridPoints) + " points; allowed: at most " +
                                              std::to_string(kMaxPoints) + " (fewer values, or design: random)");
  } catch (const YAML::Exception &e) {
    throw vpConfigError(name + ": YAML error: " + e.msg);
  }
  return s;
}

}  // namespace

// The shared readers throw vpYamlSchema::Error: a vpConfigError here.
vpSweepSpec loadSweepFromString(const std::string &text, const std::string &name, const vpCaseConfig &cfg)
{
  try {
    return loadSweepImpl(text, name, cfg);
  } catch (const vpYamlSchema::Error &e) {
    throw vpConfigError(e.what());
  }
}

vpSweepSpec loadSweep(const std::string &path, const vpCaseConfig &cfg)
{
  std::string text;
  try {
    text = readTextFile(path);
  } catch (const vpYamlSchema::Error &e) {
    throw vpConfigError(e.what());
  }
  return loadSweepFromString(text, path, cfg);
}

std::uint32_t vpSweepPointSeed(std::uint64_t sweepSeed, std::size_t p)
{
  return static_cast<std::uint32_t>(splitmix64(splitmix64(sweepSeed) + static_cast<std::uint64_t>(p)) >> 32);
}

vpSweepPlan::vpSweepPlan(const vpCaseConfig &cfg, const vpSweepSpec &spec) : m_cfg(cfg), m_spec(spec)
{
  const std::size_t nAxes = spec.axes.size();
  if (spec.design == vpSweepSpec::Design::grid) {
    std::size_t P = 1;
    for (const auto &a : spec.axes) P *= a.values.size();
    m_values.assign(P, std::vector<std::string>(nAxes));
    for (std::size_t p = 0; p < P; ++p) {
      std::size_t rest = p;  // row-major: the last axis fastest
      for (std::size_t k = nAxes; k-- > 0;) {
        const std::size_t n = spec.axes[k].values.size();
        m_values[p][k] = spec.axes[k].values[rest % n];
        rest /= n;
      }
    }
  } else {
    std::mt19937_64 gen(spec.seed);
    m_values.assign(spec.randomPoints, std::vector<std::string>(nAxes));
    for (std::size_t p = 0; p < spec.randomPoints; ++p)
      for (std::size_t k = 0; k < nAxes; ++k) {
        const vpSweepAxis &a = spec.axes[k];
        const double u = static_cast<double>(gen() >> 11) * 0x1.0p-53;  // [0, 1)
        if (a.isRange) {
          m_values[p][k] = num(a.start + (a.stop - a.start) * u);
        } else {
          const std::size_t i = std::min(a.values.size() - 1, static_cast<std::size_t>(u * static_cast<double>(a.values.size())));
          m_values[p][k] = a.values[i];
        }
      }
  }
}

vpCaseConfig vpSweepPlan::pointConfig(std::size_t p) const
{
  std::vector<std::pair<std::string, std::string>> ov;
  ov.emplace_back("sensors.seed", std::to_string(vpSweepPointSeed(m_spec.seed, p)));
  for (std::size_t k = 0; k < m_spec.axes.size(); ++k) axisOverrides(m_spec.axes[k], m_values[p][k], ov);
  return withOverrides(m_cfg, ov);
}

std::string vpSweepHeader(const vpSweepSpec &spec)
{
  std::string h = "point,array,law";
  for (const auto &a : spec.axes) h += "," + a.key;
  h += ",status,time_to_converge_s,final_error_true_m,min_criterion,min_lambda_min,predicted_criterion_initial,"
       "predicted_criterion_desired,t_end_s,message\n";
  return h;
}

std::string vpSweepRowText(const vpSweepRow &r)
{
  std::string s = std::to_string(r.point) + "," + r.array + "," + r.law;
  for (const auto &v : r.values) s += "," + v;
  for (const std::string *f : {&r.status, &r.timeToConverge, &r.finalErrorTrue, &r.minCriterion, &r.minLambdaMin,
                               &r.predictedInitial, &r.predictedDesired, &r.tEnd, &r.message})
    s += "," + *f;
  s += '\n';
  return s;
}

namespace
{
std::string csvMessage(std::string m)
{
  for (char &c : m) {
    if (c == ',') c = ';';
    else if (c == '"') c = '\'';
    else if (c == '\n' || c == '\r') c = ' ';
  }
  return m;
}

// A line of points.csv (without '\n') back into a row; nullopt if it is not one of \p plan.
std::optional<vpSweepRow> parseRow(const vpSweepPlan &plan, const std::string &line, std::size_t &run)
{
  std::vector<std::string> f;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i)
    if (i == line.size() || line[i] == ',') {
      f.push_back(line.substr(start, i - start));
      start = i + 1;
    }
  const vpSweepSpec &s = plan.spec();
  const std::size_t nAxes = s.axes.size();
  if (f.size() != 12 + nAxes) return std::nullopt;
  vpSweepRow r;
  if (f[0].empty() || f[0].size() > 9 || f[0].find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  r.point = std::stoul(f[0]);
  if (r.point >= plan.points()) return std::nullopt;
  const auto a = std::find(s.arrays.begin(), s.arrays.end(), f[1]);
  std::size_t l = s.laws.size();
  for (std::size_t k = 0; k < s.laws.size(); ++k)
    if (f[2] == toString(s.laws[k])) l = k;
  if (a == s.arrays.end() || l == s.laws.size()) return std::nullopt;
  r.array = f[1];
  r.law = f[2];
  r.values.assign(f.begin() + 3, f.begin() + 3 + static_cast<long>(nAxes));
  if (r.values != plan.values(r.point)) return std::nullopt;
  std::size_t k = 3 + nAxes;
  for (std::string *x : {&r.status, &r.timeToConverge, &r.finalErrorTrue, &r.minCriterion, &r.minLambdaMin,
                         &r.predictedInitial, &r.predictedDesired, &r.tEnd, &r.message})
    *x = f[k++];
  run = (r.point * s.arrays.size() + static_cast<std::size_t>(a - s.arrays.begin())) * s.laws.size() + l;
  return r;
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

// What a journal holds: the complete lines of finished point-runs, by run index.
struct JournalState {
  bool exists{false}, headerComplete{false};
  std::size_t size{0}, complete{0};  // bytes in the file, bytes of its complete lines
  std::vector<std::string> lines;    // by run index; empty: not done
  std::size_t done{0};
};

std::string hex16(std::uint64_t x)
{
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(x));
  return buf;
}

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

std::optional<vpSweepRow> vpSweepRunOne(const vpSweepPlan &plan, std::size_t run, const vpCaseConfig *cfgPoint,
                                        const std::string &refused, const std::atomic<bool> *interrupt)
{
  const vpSweepSpec &s = plan.spec();
  const std::size_t nL = s.laws.size(), nA = s.arrays.size();
  vpSweepRow row;
  row.point = run / (nA * nL);
  row.array = s.arrays[(run / nL) % nA];
  const vpCaseLaw law = s.laws[run % nL];
  row.law = toString(law);
  row.values = plan.values(row.point);
  if (!cfgPoint) {
    row.status = "refused";
    row.message = csvMessage(refused);
    return row;
  }
  std::string message;
  try {
    const vpCasePrediction pred = vpPredictCase(*cfgPoint, s.caseId, row.array, law);
    if (pred.criterionInitial) row.predictedInitial = num(*pred.criterionInitial);
    if (pred.criterionDesired) row.predictedDesired = num(*pred.criterionDesired);
    if (!pred.message.empty()) message = "prediction: " + pred.message;
  } catch (const std::exception &e) {
    message = std::string("prediction: ") + e.what();
  }
  vpRunSpec spec;
  spec.caseId = s.caseId;
  spec.array = row.array;
  spec.law = law;
  spec.plant = s.plant;
  spec.interrupt = interrupt;
  try {
    const vpRunResult r = runCase(*cfgPoint, spec);
    if (r.status == vpRunStatus::Interrupted) return std::nullopt;
    row.status = toString(r.status);
    if (r.steps > 0) {
      row.finalErrorTrue = num(r.finalErrorTrue);
      row.minCriterion = num(r.minCriterion);
      row.minLambdaMin = num(r.minLambdaMin);
      row.tEnd = num(r.tEnd);
    }
    if (r.timeToConverge) row.timeToConverge = num(*r.timeToConverge);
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

std::string vpSweepFingerprint(const vpSweepSpec &spec, const vpCaseConfig &cfg)
{
  // FNV-1a 64 over the parts, each followed by a NUL so that no two splits of the text collide.
  std::uint64_t h = 0xcbf29ce484222325ULL;
  auto add = [&](const std::string &s) {
    for (unsigned char c : s) {
      h ^= c;
      h *= 0x100000001b3ULL;
    }
    h ^= 0;
    h *= 0x100000001b3ULL;
  };
  add("vpprox_sweep 1");
  add(spec.source_text);
  add(cfg.source_text);
  for (const auto &kv : cfg.overrides) {
    add(kv.first);
    add(kv.second);
  }
  return hex16(h);
}

// ---- the output folder of a sweep: lock, journal, what is done ----

struct vpSweepSession::Impl {
  const vpSweepPlan &plan;
  vpSweepOptions opt;
  std::size_t begin, end;
  fs::path dir, journalPath;
  std::string header, magic;
  std::unique_ptr<vpOutputLock> lock;
  Journal journal;
  std::vector<std::string> lines;  // by run index; empty: not done
  std::vector<std::size_t> pending;
  std::size_t nDone{0}, sessionDone{0};
  std::mutex ioMutex;
  std::chrono::steady_clock::time_point t0, lastPrint;
  bool tty{false};

  Impl(const vpSweepPlan &p, const vpSweepOptions &o, std::size_t b, std::size_t e)
    : plan(p), opt(o), begin(b), end(e), dir(o.outDir), journalPath(dir / kJournalName), header(vpSweepHeader(p.spec())),
      magic(std::string(kJournalMagic) + o.fingerprintText + "\n")
  {
  }

  // An existing journal: checked before anything is written (a journal of another sweep is
  // refused and left as it is), then read again under the folder's lock.
  JournalState readJournal() const
  {
    const std::size_t R = plan.runs();
    JournalState js;
    js.lines.assign(R, std::string());
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(journalPath, ec);
    if (!fs::exists(st)) return js;
    js.exists = true;
    if (!fs::is_regular_file(st))
      throw vpConfigError(journalPath.string() + ": not a regular file; allowed: a journal written by vpprox_sweep");
    std::string text;
    try {
      text = readTextFile(journalPath.string(), std::size_t(1) << 34);
    } catch (const vpYamlSchema::Error &e) {
      throw vpConfigError(e.what());
    }
    js.size = text.size();
    std::size_t complete = text.rfind('\n');
    complete = complete == std::string::npos ? 0 : complete + 1;  // bytes of complete lines
    js.complete = complete;
    const std::size_t nm = std::min(text.size(), std::strlen(kJournalMagic));
    if (complete == 0 && text.compare(0, nm, kJournalMagic, 0, nm) != 0)
      throw vpConfigError(journalPath.string() + ": not a vpprox_sweep journal; allowed: remove the file, or another "
                          "output folder (-o)");
    std::size_t pos = 0, lineNo = 0;
    while (pos < complete) {
      const std::size_t eol = text.find('\n', pos);
      const std::string line = text.substr(pos, eol - pos);
      ++lineNo;
      const std::string where = journalPath.string() + ":" + std::to_string(lineNo);
      if (lineNo == 1) {
        if (line.compare(0, std::strlen(kJournalMagic), kJournalMagic) != 0)
          throw vpConfigError(where + ": not a vpprox_sweep journal; allowed: remove the file, or another output folder (-o)");
        if (line + "\n" != magic)
          throw vpConfigError(where + ": journal of another sweep (fingerprint " + line.substr(std::strlen(kJournalMagic)) +
                              ", this command: " + opt.fingerprintText +
                              "); allowed: the same sweep file, configuration and --set values, or another output "
                              "folder (-o), or remove the journal to start again");
      } else if (lineNo == 2) {
        if (line + "\n" != header)
          throw vpConfigError(where + ": journal header differs from this sweep's; allowed: remove the file");
      } else {
        std::size_t run = 0;
        if (!parseRow(plan, line, run) || run < begin || run >= end)
          throw vpConfigError(where + ": not a point-run of this sweep; allowed: remove the journal to start again");
        if (js.lines[run].empty()) {
          js.lines[run] = line + "\n";
          ++js.done;
        }
      }
      pos = eol + 1;
    }
    js.headerComplete = lineNo >= 2;
    return js;
  }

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
  JournalState js = I.readJournal();
  I.lines = std::move(js.lines);
  I.nDone = js.done;
  const bool fresh = !js.headerComplete;  // no complete header yet: written again from the start
  if (js.exists && (fresh || js.complete < js.size)) {  // a torn last line is dropped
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
  I.journal.append(line);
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
  std::string csv = I.header;
  std::vector<vpSweepRow> rows;
  rows.reserve(I.end - I.begin);
  for (std::size_t r = I.begin; r < I.end; ++r) {
    csv += I.lines[r];
    std::size_t run = 0;
    rows.push_back(*parseRow(I.plan, I.lines[r].substr(0, I.lines[r].size() - 1), run));
  }
  writeFileAtomic(I.dir / "points.csv", csv);
  if (withSummary) writeFileAtomic(I.dir / "summary.md", vpSweepSummary(I.plan, rows));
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
    std::optional<vpCaseConfig> cfg;
    std::string refused;
  };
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
      std::call_once(slot->once, [&] {
        try {
          slot->cfg = plan.pointConfig(p);
        } catch (const vpConfigError &e) {
          slot->refused = e.what();
        }
      });
      const std::optional<vpSweepRow> row = vpSweepRunOne(plan, *run, slot->cfg ? &*slot->cfg : nullptr, slot->refused, interrupt);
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

std::pair<std::size_t, std::size_t> vpSweepShardRange(std::size_t runs, int k, int n)
{
  const std::size_t K = static_cast<std::size_t>(k), N = static_cast<std::size_t>(n);
  return {runs * (K - 1) / N, runs * K / N};
}

void vpSweepMergeShards(const vpSweepPlan &plan, const std::vector<std::pair<std::string, std::string>> &shards,
                        const std::string &outDir)
{
  const std::string header = vpSweepHeader(plan.spec());
  const int n = static_cast<int>(shards.size());
  std::string csv = header;
  std::vector<vpSweepRow> rows;
  rows.reserve(plan.runs());
  for (int k = 1; k <= n; ++k) {
    const std::string &name = shards[static_cast<std::size_t>(k - 1)].first;
    const std::string &text = shards[static_cast<std::size_t>(k - 1)].second;
    const auto [begin, end] = vpSweepShardRange(plan.runs(), k, n);
    if (text.compare(0, header.size(), header) != 0)
      throw vpConfigError(name + ": not a points.csv of this sweep (its header differs)");
    std::size_t pos = header.size(), expect = begin;
    while (pos < text.size()) {
      const std::size_t eol = text.find('\n', pos);
      if (eol == std::string::npos) throw vpConfigError(name + ": its last line is incomplete");
      std::size_t run = 0;
      const std::optional<vpSweepRow> row = parseRow(plan, text.substr(pos, eol - pos), run);
      if (!row || run != expect)
        throw vpConfigError(name + ": line " + std::to_string(rows.size() + 2 - begin) + " is not point-run " +
                            std::to_string(expect) + " of shard " + std::to_string(k) + "/" + std::to_string(n));
      rows.push_back(*row);
      ++expect;
      pos = eol + 1;
    }
    if (expect != end)
      throw vpConfigError(name + ": " + std::to_string(expect - begin) + " point-runs, shard " + std::to_string(k) + "/" +
                          std::to_string(n) + " has " + std::to_string(end - begin));
    csv += text.substr(header.size());
  }
  const fs::path dir(outDir);
  const vpOutputLock lock(dir.string());
  writeFileAtomic(dir / "points.csv", csv);
  writeFileAtomic(dir / "summary.md", vpSweepSummary(plan, rows));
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

  o << "# Sweep " << s.source_name << "\n\n";
  o << "Configuration " << cfg.source_name;
  if (!cfg.overrides.empty()) {
    o << " with";
    for (const auto &kv : cfg.overrides) o << " `--set " << kv.first << "=" << kv.second << "`";
  }
  o << "; case " << s.caseId << ", plant " << toString(s.plant) << ", "
    << (s.design == vpSweepSpec::Design::grid ? "grid" : "random") << " design of " << plan.points() << " points x "
    << s.arrays.size() << " arrays x " << s.laws.size() << " laws = " << plan.runs() << " point-runs, sweep seed "
    << s.seed << " (each point's noise seed derived from it and the point index).\n\nAxes:\n\n";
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
    std::map<std::string, std::size_t> statuses;
  };
  std::vector<Counts> counts(s.arrays.size() * s.laws.size());
  std::vector<const vpSweepRow *> disagree;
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
      o << " " << r.status << " | " << r.predictedInitial << " | " << r.predictedDesired << " |\n";
    }
  }
  return o.str();
}
