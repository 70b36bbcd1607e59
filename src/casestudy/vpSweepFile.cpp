// SPDX-License-Identifier: GPL-2.0-or-later
// The sweep file (config/sweeps/*.yaml): its loader and the helpers the sweep shares with it.
// Read through its schema table (makeSchema below) with the project's schema machinery
// (src/common/vpYamlSchema.h, through vpYamlRead.h): bounded reads, unknown and duplicate keys,
// quoted numbers, ranges, line numbers; the README's sweep table is generated from the same table. Kept apart from
// the runs (vpSweep.cpp) so that the fuzzer links it with the configuration loader only.
#include <casestudy/vpSweep.h>

#include "vpSweepDetail.h"
#include "vpYamlRead.h"
#include <casestudy/vpNumberText.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

using namespace vpYamlRead;

namespace vpSweepDetail
{
// Shortest text that reads back to the same double (as vpCsvLog).
std::string num(double x) { return vpNumberText(x); }

// A value of an axis: a scalar that fits in a CSV field.
bool csvSafe(const std::string &s)
{
  return !s.empty() && s.find_first_of(",\"\n\r") == std::string::npos;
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

}  // namespace vpSweepDetail

namespace
{
using namespace vpSweepDetail;
using vpYamlSchema::Kind;
using vpYamlSchema::Value;
using vpYamlSchema::Where;

// What the walk of a sweep file fills: the spec, and per axis what its checks need once its keys
// are read (the schema's `done` of sweep.axes).
struct SweepLoad {
  const vpCaseConfig *cfg{nullptr};
  vpSweepSpec spec;
  struct AxisRead {
    bool hasValues{false};  // (a range: vpSweepAxis::isRange)
    YAML::Node first, last;  // the nodes of the first and last values, for the messages
    std::string firstPath, lastPath;
    std::vector<YAML::Node> nodes;  // values: each value's node (its line in the messages)
    std::vector<bool> quoted;       // values: each value quoted or tagged !!str (a text)
    YAML::Node node;                // the axis
    std::string path;               // "sweep.axes[i]"
  };
  std::vector<AxisRead> axes;
};
using E = vpYamlSchema::Entry<SweepLoad>;
using SweepSchema = vpYamlSchema::Schema<SweepLoad>;

vpSweepAxis &axisOf(SweepLoad &l, const Where &w) { return l.spec.axes.at(w.index(0)); }
SweepLoad::AxisRead &axisReadOf(SweepLoad &l, const Where &w) { return l.axes.at(w.index(0)); }

const char *const kKeyAllowed = "a configuration key as --set accepts it (e.g. cases[id=4].normal_error_deg), "
                                "without space, comma or quote";

E entry(std::string path, Kind k, std::string doc)
{
  E e = E::make(std::move(path), k);
  e.doc = std::move(doc);
  return e;
}
E integer(std::string path, long long lo, long long hi, std::string doc)
{
  E e = entry(std::move(path), Kind::integer, std::move(doc));
  e.lo = lo;
  e.hi = hi;
  return e;
}
E choice(std::string path, std::vector<std::string> values, std::string doc)
{
  E e = entry(std::move(path), Kind::choice, std::move(doc));
  e.values = std::move(values);
  return e;
}
// A configuration key (an axis' or a linked one): a text that fits in a CSV header.
E configKey(std::string path, std::string doc, std::function<std::string &(SweepLoad &, const Where &)> ref)
{
  E e = entry(std::move(path), Kind::text, std::move(doc));
  e.maxLen = 200;
  e.allowedDoc = kKeyAllowed;
  e.set = [ref](SweepLoad &l, const Value &v, const Where &w) {
    if (!csvSafe(v.s) || v.s.find(' ') != std::string::npos)
      w.fail("value '" + printable(v.s) + "' has a space, comma or quote; allowed: " + kKeyAllowed);
    ref(l, w) = v.s;
  };
  return e;
}

// The values of an axis given as a list: numbers when the axis has linked keys, else any scalar
// that fits in a CSV field (a number, a name, true).
void readValues(SweepLoad &l, const Value &v, const Where &w)
{
  if (!v.present)
    return;
  vpSweepAxis &axis = axisOf(l, w);
  SweepLoad::AxisRead &ar = axisReadOf(l, w);
  const bool numeric = !axis.linked.empty();
  const auto items = readList(w.R, v.node, w.path, 1, kMaxValues, "values (numbers or names)");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string vp = indexPath(w.path, i);
    if (numeric) {
      readNumber(w.R, items[i], vp, closed(-1e12, 1e12), " (an axis with linked keys is numeric)");
    } else {
      if (!items[i].IsScalar() || items[i].Scalar().empty())
        w.R.fail(items[i], vp, "expected a number or a name, got " + describe(items[i]) + "; allowed: a scalar value");
      if (!csvSafe(items[i].Scalar()))
        w.R.fail(items[i], vp, "value '" + printable(items[i].Scalar()) +
                                   "' has a comma, quote or line break; allowed: a scalar value without them");
    }
    axis.values.push_back(items[i].Scalar());
    ar.nodes.push_back(items[i]);
    ar.quoted.push_back(isQuoted(items[i]));
  }
  ar.hasValues = true;
  ar.first = items.front();
  ar.last = items.back();
  ar.firstPath = indexPath(w.path, 0);
  ar.lastPath = indexPath(w.path, items.size() - 1);
}

// range.count, read after start and stop: the grid's linspace (end points exact); the random
// design draws in [start, stop] and takes no count.
void readCount(SweepLoad &l, const Value &v, const Where &w)
{
  vpSweepAxis &axis = axisOf(l, w);
  SweepLoad::AxisRead &ar = axisReadOf(l, w);
  const std::string rangePath = w.path.substr(0, w.path.rfind('.'));
  axis.isRange = true;
  axis.values.clear();
  if (l.spec.design == vpSweepSpec::Design::grid) {
    const std::string allowed = "an integer in [1, " + std::to_string(kMaxValues) + "]";
    if (!v.present)
      w.R.fail(w.parent, w.path, "missing required key for design: grid; allowed: " + allowed);
    const long long count = readInteger(w.R, v.node, w.path, 1, static_cast<long long>(kMaxValues));
    if (count == 1 && axis.start != axis.stop)
      w.fail("value 1 with start " + fmtNum(axis.start) + " != stop " + fmtNum(axis.stop) +
             "; allowed: count >= 2, or start = stop");
    for (long long i = 0; i < count; ++i) {
      const double x = i == count - 1 ? axis.stop
                                      : axis.start + (axis.stop - axis.start) * static_cast<double>(i) /
                                                         static_cast<double>(count - 1);
      axis.values.push_back(num(x));
    }
  } else {
    if (v.present)
      w.R.fail(keyNodeOf(w.parent, "count"), w.path,
               "is used by the grid design only; allowed: range: {start, stop} with design: random (uniform in [start, stop])");
    if (!(axis.start <= axis.stop))
      w.R.fail(keyNodeOf(w.parent, "stop"), rangePath + ".stop",
               "value " + fmtNum(axis.stop) + " is below start " + fmtNum(axis.start) + "; allowed: stop >= start");
    axis.values = {num(axis.start), num(axis.stop)};
  }
  ar.first = w.parent["start"];
  ar.last = w.parent["stop"];
  ar.firstPath = rangePath + ".start";
  ar.lastPath = rangePath + ".stop";
}

// One axis, once its keys are read: values or range (one of the two), its keys not set by another
// axis nor by --set (its values are checked by checkAxisValues, once the grid's size is known).
void checkAxis(SweepLoad &l, const Where &w)
{
  const vpSweepAxis &axis = axisOf(l, w);
  const SweepLoad::AxisRead &ar = axisReadOf(l, w);
  if (ar.hasValues && axis.isRange)
    w.R.fail(keyNodeOf(w.node, "range"), w.path + ".range", "given together with '" + w.path +
                                                                 ".values'; allowed: one of the two");
  if (!ar.hasValues && !axis.isRange)
    w.R.fail(w.node, w.path + ".values", "missing required key; allowed: values: [v1, v2, ...] or range: {start, stop, count}");

  std::vector<std::string> keys{axis.key};
  for (const auto &k : axis.linked)
    keys.push_back(k.key);
  const std::size_t self = w.index(0);
  for (std::size_t k = 0; k < keys.size(); ++k) {
    std::string owner = std::count(keys.begin(), keys.end(), keys[k]) > 1 ? w.path : "";
    for (std::size_t a = 0; a < self && owner.empty(); ++a) {
      const vpSweepAxis &o = l.spec.axes[a];
      bool sets = o.key == keys[k];
      for (const auto &lk : o.linked)
        sets = sets || lk.key == keys[k];
      if (sets)
        owner = indexPath("sweep.axes", a);
    }
    if (!owner.empty())
      w.R.fail(w.node, w.path + (k == 0 ? ".key" : ".linked[" + std::to_string(k - 1) + "].key"),
               "value '" + keys[k] + "' is repeated (also set by " + owner + "); allowed: each key in one axis only");
  }

  axisReadOf(l, w).node = w.node;
  axisReadOf(l, w).path = w.path;
  // A --set of a key the axis sets would be overridden at every point: refused.
  for (const std::string &k : keys)
    for (const auto &kv : l.cfg->overrides)
      if (kv.first == k)
        w.R.fail(w.node, w.path + ".key", "value '" + k + "' is also given by --set " + kv.first + "=" +
                                              printable(kv.second) + " (the axis would override it at every point); "
                                              "allowed: set a key in one place, the axis or --set");
}

// Every value of every axis (with its linked keys) applied alone to the configuration, as --set
// would be, once the sweep's size is known to be allowed: a list's values (a random design draws
// any of them); a grid range's values (all of them up to kMaxCheckedRange, else both ends and
// kMaxCheckedRange evenly spaced ones); a random range's end points (it draws in between). A
// quoted value is a text, as in --set key="'0'".
constexpr std::size_t kMaxCheckedRange = 2000;
void checkAxisValues(const Reader &R, SweepLoad &l)
{
  for (std::size_t a = 0; a < l.spec.axes.size(); ++a) {
    const vpSweepAxis &axis = l.spec.axes[a];
    const SweepLoad::AxisRead &ar = l.axes[a];
    auto check = [&](const std::string &v, bool quoted, const YAML::Node &vn, const std::string &vpath) {
      std::vector<std::pair<std::string, std::string>> ov;
      std::string text = v;
      if (quoted) {  // a single-quoted YAML scalar: ' doubled
        text = "'";
        for (const char c : v) text += c == '\'' ? std::string("''") : std::string(1, c);
        text += "'";
      }
      axisOverrides(axis, text, ov);
      try {
        withOverrides(*l.cfg, ov);
      } catch (const vpConfigError &e) {
        R.fail(vn, vpath, "axis '" + axis.key + "' with its value " +
                              (quoted ? "\"" + printable(v) + "\" (quoted: a text)" : printable(v)) +
                              " is refused by the configuration: " + e.what());
      }
    };
    if (axis.isRange && l.spec.design == vpSweepSpec::Design::random) {
      check(num(axis.start), false, ar.first, ar.firstPath);
      check(num(axis.stop), false, ar.last, ar.lastPath);
    } else if (axis.isRange) {
      const std::string rangePath = ar.firstPath.substr(0, ar.firstPath.rfind('.'));
      const std::size_t n = axis.values.size();
      const std::size_t step = n <= kMaxCheckedRange ? 1 : (n + kMaxCheckedRange - 1) / kMaxCheckedRange;
      for (std::size_t i = 0; i < n; ++i) {
        if (i % step != 0 && i + 1 != n) continue;
        check(axis.values[i], false, i + 1 == n ? ar.last : ar.first,
              i == 0 ? ar.firstPath : i + 1 == n ? ar.lastPath : rangePath + " (its value " + std::to_string(i) + ")");
      }
    } else {
      for (std::size_t i = 0; i < axis.values.size(); ++i)
        check(axis.values[i], ar.quoted[i], ar.nodes[i], indexPath(ar.path + ".values", i));
    }
  }
}

// The schema of a sweep file (config/sweeps/*.yaml), in the order its keys are read (the design
// before the points and the ranges that depend on it; an axis' linked keys before its values).
SweepSchema makeSchema()
{
  SweepSchema s;
  s.fileDoc = "config/sweeps/*.yaml";
  s.add(entry("sweep", Kind::map, "the sweep: the case it starts from, what runs at each point, the design, the axes"));
  s.add(integer("sweep.case", 1, 1000, "the case every point starts from: the id of a case of the configuration (-c)"))
      .allowing("the id of a case of the configuration")
      .setter([](SweepLoad &l, const Value &v, const Where &w) {
        const std::vector<std::string> ids = caseIds(*l.cfg);
        if (std::find(ids.begin(), ids.end(), std::to_string(v.i)) == ids.end())
          w.fail("value " + std::to_string(v.i) + " is not a case of " + l.cfg->source_name + "; allowed: one of " +
                 joinList(ids));
        l.spec.caseId = static_cast<int>(v.i);
      });
  {
    E e = entry("sweep.arrays", Kind::custom, "the arrays run at each point");
    e.required = false;
    e.defaultDoc = "every array of the configuration";
    e.allowedDoc = "a list of array names of the configuration, each at most once";
    e.set = [](SweepLoad &l, const Value &v, const Where &w) { l.spec.arrays = readArraysOrAll(*l.cfg, v, w); };
    s.add(e);
  }
  {
    E e = entry("sweep.laws", Kind::custom, "the laws run at each point");
    e.required = false;
    e.values = lawNames();
    e.defaultDoc = "`control.laws` of the configuration";
    e.allowedDoc = "1 or 2 of classical, new, no repeats";
    e.set = [](SweepLoad &l, const Value &v, const Where &w) {
      l.spec.laws = v.present ? readLawList(w.R, v.node, w.path) : l.cfg->control.laws;
    };
    s.add(e);
  }
  s.add(choice("sweep.plant", {"bullet", "kinematic"},
               "bullet: the simulated Panda; kinematic: the ideal end effector (the law without the arm)"))
      .setter([](SweepLoad &l, const Value &v, const Where &) {
        l.spec.plant = v.s == "bullet" ? vpCasePlantKind::bullet : vpCasePlantKind::kinematic;
      });
  s.add(choice("sweep.design", {"grid", "random"},
               "grid: every combination of the axes' values, row-major (the last axis fastest); random: points "
               "drawn with the seed"))
      .optional("grid")
      .setter([](SweepLoad &l, const Value &v, const Where &) {
        l.spec.design = v.s == "grid" ? vpSweepSpec::Design::grid : vpSweepSpec::Design::random;
      });
  {
    E e = entry("sweep.points", Kind::custom, "the number of points of the random design");
    e.required = false;
    e.allowedDoc = "an integer in [1, " + std::to_string(kMaxPoints) + "]; required with design: random, refused with grid";
    e.typeName = "integer";
    e.set = [](SweepLoad &l, const Value &v, const Where &w) {
      const std::string allowed = "an integer in [1, " + std::to_string(kMaxPoints) + "] (design: random)";
      if (l.spec.design == vpSweepSpec::Design::random) {
        if (!v.present)
          w.R.fail(w.parent, w.path, "missing required key; allowed: " + allowed);
        l.spec.randomPoints =
            static_cast<std::size_t>(readInteger(w.R, v.node, w.path, 1, static_cast<long long>(kMaxPoints)));
      } else if (v.present) {
        w.R.fail(keyNodeOf(w.parent, "points"), w.path,
                 "is used by the random design only; allowed: design: random with points: N, or no points with design: grid");
      }
    };
    s.add(e);
  }
  s.add(integer("sweep.seed", 0, 9223372036854775807LL,
                "seed of the random design and of every point's noise seed (a hash of the seed and the point index)"))
      .optional("1")
      .setter([](SweepLoad &l, const Value &v, const Where &) { l.spec.seed = static_cast<std::uint64_t>(v.i); });
  {
    E e = entry("sweep.axes", Kind::list,
                "the axes: each sets a configuration key (and its linked keys) to one value per point");
    e.lo = 1;
    e.hi = static_cast<long long>(kMaxAxes);
    e.set = [](SweepLoad &l, const Value &v, const Where &) {
      l.spec.axes.resize(v.size);
      l.axes.resize(v.size);
    };
    e.done = checkAxis;
    e.doneDoc = "each axis has `values` or `range`, not both; each key is set by one axis only (and not by "
                "`--set`)";
    s.add(e);
  }
  s.add(configKey("sweep.axes[].key", "the configuration key the axis sets",
                  [](SweepLoad &l, const Where &w) -> std::string & { return axisOf(l, w).key; }));
  {
    E e = entry("sweep.axes[].linked", Kind::list, "keys set with the axis: key = factor x value (the axis is then numeric)");
    e.lo = 1;
    e.hi = 16;
    e.required = false;
    e.set = [](SweepLoad &l, const Value &v, const Where &w) { axisOf(l, w).linked.resize(v.size); };
    s.add(e);
  }
  s.add(configKey("sweep.axes[].linked[].key", "a key set with the axis",
                  [](SweepLoad &l, const Where &w) -> std::string & { return axisOf(l, w).linked.at(w.index(1)).key; }));
  s.add(vpYamlSchema::numberEntry<SweepLoad>(
            "sweep.axes[].linked[].factor", closed(-1e6, 1e6), "-", "the linked key's value is factor x the axis value",
            [](SweepLoad &l, const Where &w) -> double & { return axisOf(l, w).linked.at(w.index(1)).factor; }))
      .optional("1");
  {
    E e = entry("sweep.axes[].values", Kind::custom, "the axis' values (or range)");
    e.required = false;
    e.allowedDoc = "a list of 1 to " + std::to_string(kMaxValues) +
                   " scalars without comma, quote or line break (numbers in [-1e12, 1e12] with linked keys); not with range";
    e.set = readValues;
    s.add(e);
  }
  {
    E e = entry("sweep.axes[].range", Kind::map, "evenly spaced values (grid) or the interval drawn in (random)");
    e.required = false;
    s.add(e);
  }
  s.add(vpYamlSchema::numberEntry<SweepLoad>("sweep.axes[].range.start", closed(-1e12, 1e12), "-",
                                             "with range (instead of values): the first value",
                                             [](SweepLoad &l, const Where &w) -> double & { return axisOf(l, w).start; }));
  s.add(vpYamlSchema::numberEntry<SweepLoad>("sweep.axes[].range.stop", closed(-1e12, 1e12), "-",
                                             "with range: the last value (>= start for design: random)",
                                             [](SweepLoad &l, const Where &w) -> double & { return axisOf(l, w).stop; }));
  {
    E e = entry("sweep.axes[].range.count", Kind::custom, "with range: the number of values, start and stop included");
    e.required = false;
    e.typeName = "integer";
    e.allowedDoc = "an integer in [1, " + std::to_string(kMaxValues) +
                   "] (1 only with start = stop); required with design: grid, refused with random";
    e.set = readCount;
    s.add(e);
  }
  s.rules.push_back(vpYamlSchema::Rule<SweepLoad>{
      "a grid has at most " + std::to_string(kMaxPoints) + " points (the product of the axes' value counts)",
      [](const Reader &R, const YAML::Node &doc, SweepLoad &l) {
        if (l.spec.design != vpSweepSpec::Design::grid)
          return;
        double points = 1.0;
        for (const auto &a : l.spec.axes)
          points *= static_cast<double>(a.values.size());
        if (points > static_cast<double>(kMaxPoints))
          R.fail(vpYamlSchema::nodeAt(doc, "sweep.axes"), "sweep.axes",
                 "the grid has " + fmtNum(points) + " points; allowed: at most " + std::to_string(kMaxPoints) +
                     " (fewer values, or design: random)");
      }});
  s.rules.push_back(vpYamlSchema::Rule<SweepLoad>{
      "every value of every axis (with its linked keys) is accepted by the configuration, applied alone as `--set` "
      "(a quoted value as a text): each value of a list, each value of a grid's range (at most " +
          std::to_string(kMaxCheckedRange) + " of them evenly spaced, the ends included), the ends of a random range",
      [](const Reader &R, const YAML::Node &, SweepLoad &l) { checkAxisValues(R, l); }});
  return s;
}

const SweepSchema &sweepSchema()
{
  static const SweepSchema s = makeSchema();
  return s;
}

vpSweepSpec loadSweepImpl(const std::string &text, const std::string &name, const vpCaseConfig &cfg)
{
  const YAML::Node doc = parseYaml(text, name);
  const Reader R(name, {});
  SweepLoad l;
  l.cfg = &cfg;
  l.spec.source_name = name;
  l.spec.source_text = text;
  try {
    sweepSchema().load(R, doc, l);
  } catch (const YAML::Exception &e) {
    throw vpConfigError(name + ": YAML error: " + e.msg);
  }
  return l.spec;
}

}  // namespace

std::string vpSweepSchemaMarkdown() { return sweepSchema().markdown(); }
std::vector<std::string> vpSweepFuzzWords() { return sweepSchema().words(); }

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

