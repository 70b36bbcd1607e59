// SPDX-License-Identifier: GPL-2.0-or-later
// The sweep file (config/sweeps/*.yaml): its loader and the helpers the sweep shares with it.
// Read with the project's schema machinery (src/common/vpYamlSchema.h, through vpYamlRead.h):
// bounded reads, unknown and duplicate keys, quoted numbers, ranges, line numbers. Kept apart from
// the runs (vpSweep.cpp) so that the fuzzer links it with the configuration loader only.
#include <casestudy/vpSweep.h>

#include "vpSweepDetail.h"
#include "vpYamlRead.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

using namespace vpYamlRead;

namespace vpSweepDetail
{
// Shortest text that reads back to the same double (as vpCsvLog).
std::string num(double x)
{
  char buf[32];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof(buf), x);
  return std::string(buf, r.ptr);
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

}  // namespace vpSweepDetail

namespace
{
using namespace vpSweepDetail;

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
    s.plant = readEnum(R, m.req("plant", "one of " + joinList(plants)), "sweep.plant", plants) == "bullet"
                  ? vpCasePlantKind::bullet
                  : vpCasePlantKind::kinematic;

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

