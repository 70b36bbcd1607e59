// SPDX-License-Identifier: GPL-2.0-or-later
// Loader and validator of the case-study configuration (config/paper.yaml), see vpCaseConfig.h.
// Every key is one entry of the schema below (path, type, range, default, unit, doc and the
// setter that stores it); vpYamlSchema::Schema walks the document with it, then checks the
// cross-key rules that follow it. The same table prints the README's configuration reference and
// the fuzz dictionary (vpCaseConfigSchemaMarkdown, vpCaseConfigFuzzWords). Adding a key is adding
// one entry.
#include <casestudy/vpCaseConfig.h>

#include "vpYamlRead.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <Eigen/SVD>
#include <yaml-cpp/yaml.h>

#include <visp_proximity/vpProximityTypes.h>

// Panda joint limits [Franka documentation, control_parameters], as listed in
// shared/reference/panda-and-bullet.md (rad).
const double kPandaQMin[7] = {-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973};
const double kPandaQMax[7] = {2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};

std::size_t vpEditDistance(const std::string &a, const std::string &b) { return vpYamlSchema::editDistance(a, b); }

namespace
{
using namespace vpYamlRead;
using vpYamlSchema::Kind;
using vpYamlSchema::Value;
using vpYamlSchema::Where;
using E = vpYamlSchema::Entry<vpCaseConfig>;
using CaseSchema = vpYamlSchema::Schema<vpCaseConfig>;

constexpr std::size_t kMaxSensors = vpProximity::kMaxSensors;
constexpr double kPi = 3.14159265358979323846;

// ------------------------------------------------------------------------------------------
// Entry builders: a field reference F(c, w) -> T& receives the value read.
// ------------------------------------------------------------------------------------------
template <class F> E number(std::string p, vpYamlSchema::Range r, std::string unit, std::string doc, F ref)
{
  return vpYamlSchema::numberEntry<vpCaseConfig>(std::move(p), r, std::move(unit), std::move(doc), ref);
}
template <class F> E numbers(std::string p, std::size_t n, vpYamlSchema::Range r, std::string unit, std::string doc, F ref)
{
  return vpYamlSchema::numbersEntry<vpCaseConfig>(std::move(p), n, r, std::move(unit), std::move(doc), ref);
}
template <class F> E integer(std::string p, long long lo, long long hi, std::string doc, F ref)
{
  E e = E::make(std::move(p), Kind::integer);
  e.lo = lo;
  e.hi = hi;
  e.doc = std::move(doc);
  e.set = [ref](vpCaseConfig &c, const Value &v, const Where &w) { ref(c, w, v.i); };
  return e;
}
E mapOf(std::string p, std::string doc) { return vpYamlSchema::mapEntry<vpCaseConfig>(std::move(p), std::move(doc)); }
// An optional key naming one value of an enum: names[i] stands for values[i], names[0] is the default.
template <class Enum, class F>
E enumChoice(std::string p, std::vector<std::string> names, std::vector<Enum> values, std::string doc, F ref)
{
  E e = E::make(std::move(p), Kind::choice);
  e.values = names;
  e.doc = std::move(doc);
  e.set = [names, values, ref](vpCaseConfig &c, const Value &v, const Where &w) {
    ref(c, w) = values[static_cast<std::size_t>(std::find(names.begin(), names.end(), v.s) - names.begin())];
  };
  e.optional(names.front());
  return e;
}

#define VP_FIELD(expr) [](vpCaseConfig & c, const Where &) -> auto & { return c.expr; }

vpCaseArrayConfig &arrayOf(vpCaseConfig &c, const Where &w)
{
  for (auto &a : c.arrays)
    if (a.name == w.wild.at(0))
      return a;
  throw std::logic_error("array " + w.wild.at(0) + " not created");
}
vpCaseSensorExtrinsics &sensorOf(vpCaseConfig &c, const Where &w) { return arrayOf(c, w).sensors.at(w.index(1)); }
vpCaseDefinition &caseOf(vpCaseConfig &c, const Where &w) { return c.cases.at(w.index(0)); }
vpCaseModelError &modelErrorOf(vpCaseConfig &c, const Where &w) { return caseOf(c, w).model_errors.back().second; }
const vpCaseArrayConfig &modelErrorArray(const vpCaseConfig &c, const Where &w)
{
  const std::string &name = w.wild.at(1);
  return *std::find_if(c.arrays.begin(), c.arrays.end(), [&](const vpCaseArrayConfig &a) { return a.name == name; });
}

// The combination matrix C of an array: 3 rows of N numbers and rank 3; optional for N = 3 (I3).
void readC(vpCaseConfig &cfg, const Value &v, const Where &w)
{
  vpCaseArrayConfig &a = arrayOf(cfg, w);
  const std::size_t N = a.sensors.size();
  if (!v.present) {
    if (N != 3)
      w.R.fail(w.parent, w.path, "missing required key for an array of " + std::to_string(N) +
                                     " sensors; allowed: 3 rows of " + std::to_string(N) + " numbers (rank 3)");
    a.C = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    return;
  }
  const auto rows = readList(w.R, v.node, w.path, 3, 3, "rows of " + std::to_string(N) + " numbers");
  a.C.clear();
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string rp = indexPath(w.path, i);
    const auto row = readList(w.R, rows[i], rp, N, N, "numbers (one per sensor)");
    std::vector<double> r;
    for (std::size_t j = 0; j < N; ++j)
      r.push_back(readNumber(w.R, row[j], indexPath(rp, j), closed(-1e6, 1e6)));
    a.C.push_back(r);
  }
  Eigen::MatrixXd M(3, static_cast<Eigen::Index>(N));
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < N; ++j)
      M(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = a.C[i][j];
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(M);
  const auto sv = svd.singularValues();
  if (!(sv(0) > 0.0) || !(sv(2) > 1e-9 * sv(0)))
    w.fail("value is a matrix of rank < 3 (singular values " + fmtNum(sv(0)) + ", " + fmtNum(sv(1)) + ", " +
           fmtNum(sv(2)) + "); allowed: a 3x" + std::to_string(N) + " matrix of rank 3");
}

// Per-sensor or per-ring alpha offsets of a model error (at most one of the two).
void readOffsets(vpCaseConfig &cfg, const Value &v, const Where &w, bool perRing)
{
  if (!v.present)
    return;
  const vpCaseArrayConfig &array = modelErrorArray(cfg, w);
  vpCaseModelError &e = modelErrorOf(cfg, w);
  const std::size_t N = array.sensors.size();
  const vpYamlSchema::Range offR = closed(-180.0, 180.0);
  if (!perRing) {
    const auto items = readList(w.R, v.node, w.path, N, N, "offsets (deg), one per sensor of array '" + array.name + "'");
    for (std::size_t i = 0; i < N; ++i)
      e.alpha_offset_deg[i] = readNumber(w.R, items[i], indexPath(w.path, i), offR);
    return;
  }
  if (w.parent.IsMap() && w.parent["alpha_offset_deg"].IsDefined()) {
    const std::string sibling = w.path.substr(0, w.path.rfind('.')) + ".alpha_offset_deg";
    w.fail("given together with '" + sibling + "'; allowed: at most one of the two");
  }
  int nRings = 0;
  for (const auto &s : array.sensors)
    nRings = std::max(nRings, s.ring);
  const auto items = readList(w.R, v.node, w.path, static_cast<std::size_t>(nRings), static_cast<std::size_t>(nRings),
                              "offsets (deg), one per ring of array '" + array.name + "'");
  for (std::size_t i = 0; i < N; ++i) {
    const std::size_t k = static_cast<std::size_t>(array.sensors[i].ring - 1);
    e.alpha_offset_deg[i] = readNumber(w.R, items[k], indexPath(w.path, k), offR);
  }
}

void readLaws(vpCaseConfig &cfg, const Value &v, const Where &w) { cfg.control.laws = readLawList(w.R, v.node, w.path); }

void readQ0(vpCaseConfig &cfg, const Value &v, const Where &)
{
  for (std::size_t i = 0; i < 7; ++i)
    cfg.robot.q0_rad[i] = v.v[i];
}

// Is x a positive integer multiple of the step dt (to 1e-6 of a step)?
bool isMultiple(double x, double dt)
{
  const double k = x / dt;
  return std::fabs(k - std::round(k)) < 1e-6 && std::round(k) >= 1.0;
}

// ------------------------------------------------------------------------------------------
// The schema of config/paper.yaml, in the order keys are read (arrays before the cases that
// name them, sensors before the C that depends on their count).
// ------------------------------------------------------------------------------------------

// ------------------------------------------------------------------------------------------
// Cross-key rules, after every key has its own type and range.
// ------------------------------------------------------------------------------------------
void addRules(CaseSchema &s)
{
  using vpYamlSchema::nodeAt;
  using Rule = vpYamlSchema::Rule<vpCaseConfig>;
  s.rules.push_back(Rule{
      "`control.period_s` and `sensors.sampling_period_s` are multiples of `robot.physics_dt_s`; `sensors.latency_s` is 0 "
      "or a multiple of it",
      [](const Reader &R, const YAML::Node &doc, vpCaseConfig &cfg) {
        const double dt = cfg.robot.physics_dt_s;
        const std::string dtText = fmtNum(dt) + " s (robot.physics_dt_s)";
        if (!isMultiple(cfg.control.period_s, dt))
          R.fail(nodeAt(doc, "control.period_s"), "control.period_s",
                 "value " + fmtNum(cfg.control.period_s) + " is not a multiple of the physics step; allowed: >= " + dtText +
                     " and a multiple of it");
        if (!isMultiple(cfg.sensors.sampling_period_s, dt))
          R.fail(nodeAt(doc, "sensors.sampling_period_s"), "sensors.sampling_period_s",
                 "value " + fmtNum(cfg.sensors.sampling_period_s) +
                     " is not a multiple of the physics step; allowed: >= " + dtText + " and a multiple of it");
        if (cfg.sensors.latency_s != 0.0 && !isMultiple(cfg.sensors.latency_s, dt))
          R.fail(nodeAt(doc, "sensors.latency_s"), "sensors.latency_s",
                 "value " + fmtNum(cfg.sensors.latency_s) +
                     " is not a multiple of the physics step; allowed: 0 or a multiple of " + dtText);
      }});
  s.rules.push_back(Rule{
      "`control.duration_s` >= `control.period_s`; `sensors.latency_s` < `control.duration_s`; "
      "`stop.convergence_hold_s` <= `control.duration_s`",
      [](const Reader &R, const YAML::Node &doc, vpCaseConfig &cfg) {
        if (cfg.control.duration_s < cfg.control.period_s)
          R.fail(nodeAt(doc, "control.duration_s"), "control.duration_s",
                 "value " + fmtNum(cfg.control.duration_s) + " is shorter than one control period; allowed: >= " +
                     fmtNum(cfg.control.period_s) + " (control.period_s)");
        if (cfg.sensors.latency_s >= cfg.control.duration_s)
          R.fail(nodeAt(doc, "sensors.latency_s"), "sensors.latency_s",
                 "value " + fmtNum(cfg.sensors.latency_s) + " is out of range; allowed: < " +
                     fmtNum(cfg.control.duration_s) + " (control.duration_s)");
        if (cfg.stop.convergence_hold_s > cfg.control.duration_s)
          R.fail(nodeAt(doc, "stop.convergence_hold_s"), "stop.convergence_hold_s",
                 "value " + fmtNum(cfg.stop.convergence_hold_s) + " is out of range; allowed: <= " +
                     fmtNum(cfg.control.duration_s) + " (control.duration_s)");
      }});
  // A secondary task lives in the joint space left free by the proximity task.
  s.rules.push_back(Rule{"`control.secondary_task` other than none needs `control.command` = joint_velocities",
                         [](const Reader &R, const YAML::Node &doc, vpCaseConfig &cfg) {
                           if (cfg.control.secondary_task != vpCaseSecondaryTask::none &&
                               cfg.control.command != vpCaseCommand::joint_velocities)
                             R.fail(nodeAt(doc, "control.secondary_task"), "control.secondary_task",
                                    "value 'joint_limits' needs control.command: joint_velocities (the secondary "
                                    "task is projected in the null space of the joint-space task)");
                         }});
  s.rules.push_back(Rule{"`desired.distance_m` < `sensors.max_range_m`",
                         [](const Reader &R, const YAML::Node &doc, vpCaseConfig &cfg) {
                           if (cfg.desired_distance_m >= cfg.sensors.max_range_m)
                             R.fail(nodeAt(doc, "desired.distance_m"), "desired.distance_m",
                                    "value " + fmtNum(cfg.desired_distance_m) + " is out of range; allowed: < " +
                                        fmtNum(cfg.sensors.max_range_m) + " (sensors.max_range_m)");
                         }});
  // At the desired pose (plane y_E = -D, n_T = (0, 1, 0) in F_E) every true sensor must face the
  // plane (n_T . n_S < 0, i.e. sin alpha < 0, eq. (8): beta_i = -1 / (n_T . n_S) finite) and read
  // delta*_i = (D + r_i sin alpha_i) / (-sin alpha_i) in (0, max_range).
  s.rules.push_back(Rule{
      "every true sensor faces the plane at the desired pose (180 < alpha_deg < 360 mod 360) with a desired reading in "
      "(0, `sensors.max_range_m`)",
      [](const Reader &R, const YAML::Node &doc, vpCaseConfig &cfg) {
        const double D = cfg.desired_distance_m;
        for (const auto &a : cfg.arrays) {
          for (std::size_t i = 0; i < a.sensors.size(); ++i) {
            const auto &sn = a.sensors[i];
            const std::string p = "arrays." + a.name + ".sensors[" + std::to_string(i) + "].alpha_deg";
            const double sa = std::sin(sn.alpha);
            if (!(sa < -1e-3))
              R.fail(nodeAt(doc, "arrays." + a.name), p,
                     "value " + fmtNum(sn.alpha * 180.0 / kPi) +
                         ": the sensor does not face the plane at the desired pose (sin alpha = " + fmtNum(sa) +
                         "); allowed: 180 < alpha_deg < 360 (mod 360)");
            const double delta = (D + sn.r * sa) / (-sa);
            if (!(delta > 0.0) || !(delta < cfg.sensors.max_range_m))
              R.fail(nodeAt(doc, "arrays." + a.name), p,
                     "value " + fmtNum(sn.alpha * 180.0 / kPi) + ": desired reading " + fmtNum(delta) +
                         " m; allowed: a desired reading in (0, " + fmtNum(cfg.sensors.max_range_m) +
                         ") m (sensors.max_range_m)");
          }
        }
      }});
  // Every estimated sensor must face the estimated plane at the desired pose: n^_T . n^_S < 0 with
  // n^_T = R_z(theta) (0, 1, 0), i.e. sin(alpha^ - theta) < 0; else beta^_i (eq. (8)) is infinite
  // or of the wrong sign.
  s.rules.push_back(Rule{
      "case ids and names are unique; every estimated sensor faces the estimated plane at the desired pose "
      "(180 < alpha^ - theta < 360 mod 360)",
      [](const Reader &R, const YAML::Node &doc, vpCaseConfig &cfg) {
        std::set<int> ids;
        std::set<std::string> names;
        for (std::size_t k = 0; k < cfg.cases.size(); ++k) {
          const auto &c = cfg.cases[k];
          const std::string cp = "cases[" + std::to_string(k) + "]";
          if (!ids.insert(c.id).second)
            R.fail(nodeAt(doc, "cases"), cp + ".id",
                   "value " + std::to_string(c.id) + " is repeated; allowed: a unique id per case");
          if (!names.insert(c.name).second)
            R.fail(nodeAt(doc, "cases"), cp + ".name", "value '" + c.name + "' is repeated; allowed: a unique name per case");
          for (const auto &a : cfg.arrays) {
            const auto est = c.estimatedExtrinsics(a);
            for (std::size_t i = 0; i < est.size(); ++i) {
              const double v = std::sin(est[i].alpha - c.normal_error_deg * kPi / 180.0);
              if (!(v < -1e-3))
                R.fail(nodeAt(doc, "cases"),
                       cp + ".model_errors." + a.name + ".alpha_offset_deg[" + std::to_string(i) + "]",
                       "estimated alpha " + fmtNum(est[i].alpha * 180.0 / kPi) + " deg with normal_error_deg " +
                           fmtNum(c.normal_error_deg) +
                           ": the estimated sensor does not face the estimated plane at the desired pose; allowed: "
                           "180 < alpha^ - theta < 360 (mod 360)");
            }
          }
        }
      }});
}

CaseSchema makeSchema()
{
  CaseSchema s;
  s.fileDoc = "config/paper.yaml";
  {
    E e = E::make("arrays", Kind::names);
    e.lo = 1;
    e.hi = 16;
    e.doc = "the proximity arrays, by name (Table I: minimal, redundant)";
    s.add(e);
  }
  {
    E e = E::make("arrays.<name>", Kind::map);
    e.doc = "one array";
    e.set = [](vpCaseConfig &c, const Value &, const Where &w) {
      const std::string allowed = "an array name of 1 to 64 characters among a-z 0-9 _ -";
      readString(w.R, keyNodeOf(w.parent, w.wild.back()), w.path, allowed, 64, true);
      vpCaseArrayConfig a;
      a.name = w.wild.back();
      c.arrays.push_back(a);
    };
    s.add(e);
  }
  {
    E e = E::make("arrays.<name>.sensors", Kind::list);
    e.lo = 3;
    e.hi = kMaxSensors;
    e.doc = "sensors {r, d, alpha_deg, ring}; sensor i of the paper = entry i";
    e.set = [](vpCaseConfig &c, const Value &v, const Where &w) { arrayOf(c, w).sensors.resize(v.size); };
    s.add(e);
  }
  s.add(number("arrays.<name>.sensors[].r", closed(0.0, 1.0), "m", "ring radius",
               [](vpCaseConfig &c, const Where &w) -> double & { return sensorOf(c, w).r; }));
  s.add(number("arrays.<name>.sensors[].d", closed(-1.0, 1.0), "m", "ring height along z_E",
               [](vpCaseConfig &c, const Where &w) -> double & { return sensorOf(c, w).d; }));
  s.add(number("arrays.<name>.sensors[].alpha_deg", closed(-360.0, 360.0), "deg",
               "sensor angle about z_E from x_E; axis n_S = (cos a, sin a, 0)",
               [](vpCaseConfig &c, const Where &w) -> double & { return sensorOf(c, w).alpha; }))
      .setter([](vpCaseConfig &c, const Value &v, const Where &w) { sensorOf(c, w).alpha = v.x * kPi / 180.0; });
  s.add(integer("arrays.<name>.sensors[].ring", 1, static_cast<long long>(kMaxSensors),
                "ring index, for per-ring alpha offsets",
                [](vpCaseConfig &c, const Where &w, long long v) { sensorOf(c, w).ring = static_cast<int>(v); }))
      .optional("1");
  {
    E e = E::make("arrays.<name>.C", Kind::custom);
    e.required = false;
    e.allowedDoc = "3 rows of N numbers in [-1e6, 1e6], rank 3 (SVD); optional for N = 3 (then I3)";
    e.doc = "combination matrix: e = C (delta - delta*), eq. (9)";
    e.set = readC;
    s.add(e);
  }
  {
    E e = E::make("cases", Kind::list);
    e.lo = 1;
    e.hi = 64;
    e.doc = "cases";
    e.set = [](vpCaseConfig &c, const Value &v, const Where &) { c.cases.resize(v.size); };
    s.add(e);
  }
  s.add(integer("cases[].id", 1, 1000, "case id, unique (the paper: 1..4); selects the case (--case)",
                [](vpCaseConfig &c, const Where &w, long long v) { caseOf(c, w).id = static_cast<int>(v); }));
  {
    E e = E::make("cases[].name", Kind::name);
    e.doc = "short name, unique, used in output names";
    e.set = [](vpCaseConfig &c, const Value &v, const Where &w) { caseOf(c, w).name = v.s; };
    s.add(e);
  }
  {
    E e = E::make("cases[].description", Kind::text);
    e.maxLen = 500;
    e.required = false;
    e.doc = "one sentence";
    e.set = [](vpCaseConfig &c, const Value &v, const Where &w) { caseOf(c, w).description = v.s; };
    s.add(e);
  }
  {
    E e = E::make("cases[].estimated_array_file", Kind::text);
    e.maxLen = 4096;
    e.required = false;
    e.doc = "an arrays file (the format of arrays:, e.g. vpprox_calibrate's calibrated_array.yaml), relative to the "
            "working directory: its arrays are this case's estimated models, in place of model_errors for them";
    e.allowedDoc = "a readable file whose arrays are arrays of this configuration with the same sensor count and C";
    e.set = [](vpCaseConfig &c, const Value &v, const Where &w) {
      std::vector<vpCaseArrayConfig> arrays;
      try {
        arrays = vpLoadArraysFile(v.s);
      } catch (const vpConfigError &ex) {
        w.fail("'" + printable(v.s) + "': " + ex.what());
      }
      for (const vpCaseArrayConfig &a : arrays) {
        const auto it = std::find_if(c.arrays.begin(), c.arrays.end(), [&](const vpCaseArrayConfig &b) { return b.name == a.name; });
        if (it == c.arrays.end()) w.fail("'" + printable(v.s) + "': array '" + a.name + "' is not an array of this configuration");
        if (it->sensors.size() != a.sensors.size())
          w.fail("'" + printable(v.s) + "': array '" + a.name + "' has " + std::to_string(a.sensors.size()) + " sensors, " +
                 std::to_string(it->sensors.size()) + " expected (arrays." + a.name + ".sensors)");
        if (!a.C.empty() && !it->C.empty() && a.C != it->C)
          w.fail("'" + printable(v.s) + "': array '" + a.name + "' has another C than arrays." + a.name + ".C");
      }
      caseOf(c, w).estimated_array_file = v.s;
      caseOf(c, w).estimated_arrays = arrays;
    };
    s.add(e);
  }
  s.add(number("cases[].normal_error_deg", open(-90.0, 90.0), "deg",
               "theta: the error on n^_T, a rotation R_z(theta) about z_E (Section IV-B)",
               [](vpCaseConfig &c, const Where &w) -> double & { return caseOf(c, w).normal_error_deg; }))
      .optional("0");
  {
    E e = E::make("cases[].normal_estimate", Kind::choice);
    e.values = vpNormalEstimateNames();
    e.doc = "where n^_T comes from (README, the four readings of theta)";
    e.set = [](vpCaseConfig &c, const Value &v, const Where &w) { caseOf(c, w).normal_estimate = *parseNormalEstimate(v.s); };
    e.optional("rotated_true");
    s.add(e);
  }
  {
    E e = E::make("cases[].model_errors", Kind::names);
    e.lo = 0;
    e.hi = 16;
    e.required = false;
    e.doc = "the estimated model's errors, per array name; an array not listed has an exact model";
    s.add(e);
  }
  {
    E e = E::make("cases[].model_errors.<array>", Kind::map);
    e.doc = "errors of one array's estimated model";
    e.set = [](vpCaseConfig &c, const Value &, const Where &w) {
      const std::string &name = w.wild.at(1);
      std::vector<std::string> names;
      for (const auto &a : c.arrays)
        names.push_back(a.name);
      if (std::find(names.begin(), names.end(), name) == names.end()) {
        const std::string parent = w.path.substr(0, w.path.rfind('.'));
        throw vpYamlSchema::Error(w.R.location(w.node, w.path) + ": unknown key '" + printable(w.path) +
                                  "' (no such array); did you mean '" + joinPath(parent, closest(name, names)) +
                                  "'? (allowed here: the arrays " + joinList(names) + ")");
      }
      vpCaseModelError me;
      me.alpha_offset_deg.assign(modelErrorArray(c, w).sensors.size(), 0.0);
      caseOf(c, w).model_errors.emplace_back(name, me);
    };
    s.add(e);
  }
  {
    E e = E::make("cases[].model_errors.<array>.alpha_offset_deg", Kind::custom);
    e.required = false;
    e.unit = "deg";
    e.allowedDoc = "N offsets (one per sensor) in [-180, 180]";
    e.doc = "alpha^_i = alpha_i + offset_i (default 0)";
    e.set = [](vpCaseConfig &c, const Value &v, const Where &w) { readOffsets(c, v, w, false); };
    s.add(e);
  }
  {
    E e = E::make("cases[].model_errors.<array>.ring_alpha_offset_deg", Kind::custom);
    e.required = false;
    e.unit = "deg";
    e.allowedDoc = "one offset per ring in [-180, 180]; not with alpha_offset_deg";
    e.doc = "the same offset for every sensor of a ring";
    e.set = [](vpCaseConfig &c, const Value &v, const Where &w) { readOffsets(c, v, w, true); };
    s.add(e);
  }
  s.add(number("cases[].model_errors.<array>.r_scale", openClosed(0.0, 10.0), "-", "r^_i = r_scale r_i",
               [](vpCaseConfig &c, const Where &w) -> double & { return modelErrorOf(c, w).r_scale; }))
      .optional("1");
  s.add(number("cases[].model_errors.<array>.d_scale", openClosed(0.0, 10.0), "-", "d^_i = d_scale d_i",
               [](vpCaseConfig &c, const Where &w) -> double & { return modelErrorOf(c, w).d_scale; }))
      .optional("1");

  s.add(mapOf("control", "the control law"));
  s.add(number("control.lambda", openClosed(0.0, 1000.0), "1/s",
               "gain (Section IV: 0.8); at most 1000: lambda T stays <= 1 for T = 1 ms, and the twist "
               "-lambda L^+ e and its norm stay finite",
               VP_FIELD(control.lambda)));
  {
    E e = E::make("control.laws", Kind::custom);
    e.values = lawNames();
    e.allowedDoc = "1 or 2 of classical, new, no repeats";
    e.doc = "laws run for every case and array: classical v = -lambda L^+ e, new v = -lambda L^- e";
    e.set = readLaws;
    e.optional("[classical, new]");
    s.add(e);
  }
  s.add(number("control.period_s", openClosed(0.0, 0.1), "s", "control period (100 Hz)", VP_FIELD(control.period_s)))
      .allowing("a multiple of robot.physics_dt_s");
  s.add(number("control.duration_s", openClosed(0.0, 3600.0), "s", "length of one run", VP_FIELD(control.duration_s)))
      .allowing(">= control.period_s");
  s.add(enumChoice<vpCaseInteraction>("control.interaction", {"current", "desired"},
                                      {vpCaseInteraction::current, vpCaseInteraction::desired},
                                      "where L_e is evaluated (as vpServo's CURRENT / DESIRED)", VP_FIELD(control.interaction)));
  s.add(enumChoice<vpCaseCommand>(
      "control.command", {"twist", "joint_velocities"}, {vpCaseCommand::twist, vpCaseCommand::joint_velocities},
      "twist: the robot resolves the twist of F_E at every physics step (the paper's setting); "
      "joint_velocities: the law computes q_dot from eJe (vpServo's EYEINHAND_L_cVe_eJe), held for one "
      "period (bullet plant only)",
      VP_FIELD(control.command)));
  s.add(enumChoice<vpCaseSecondaryTask>(
      "control.secondary_task", {"none", "joint_limits"}, {vpCaseSecondaryTask::none, vpCaseSecondaryTask::joint_limits},
      "joint_limits: ViSP's joint-limit avoidance projected in the null space of J = L_e eJe",
      VP_FIELD(control.secondary_task)));

  s.add(mapOf("sensors", "the simulated readings"));
  s.add(number("sensors.noise_amplitude_m", closed(0.0, 0.1), "m", "uniform noise in [-a, a] on each measured reading",
               VP_FIELD(sensors.noise_amplitude_m)));
  s.add(number("sensors.max_range_m", openClosed(0.0, 10.0), "m", "readings beyond are lost",
               VP_FIELD(sensors.max_range_m)))
      .allowing("> desired.distance_m and every desired reading");
  s.add(number("sensors.sampling_period_s", openClosed(0.0, 1.0), "s", "a new reading every sampling period",
               VP_FIELD(sensors.sampling_period_s)))
      .allowing("a multiple of robot.physics_dt_s");
  s.add(number("sensors.latency_s", closed(0.0, 1.0), "s", "delay between a measurement and its use (the paper: none)",
               VP_FIELD(sensors.latency_s)))
      .optional("0")
      .allowing("0 or a multiple of robot.physics_dt_s, < control.duration_s");
  s.add(integer("sensors.seed", 0, 4294967295LL, "seed of the noise generator (std::mt19937): same seed, same CSV bytes",
                [](vpCaseConfig &c, const Where &, long long v) { c.sensors.seed = static_cast<std::uint32_t>(v); }));

  s.add(mapOf("desired", "the desired pose"));
  s.add(number("desired.distance_m", openClosed(0.0, 10.0), "m",
               "F_E parallel to the plane at this distance along y_E", VP_FIELD(desired_distance_m)))
      .allowing("< sensors.max_range_m");
  s.add(mapOf("initial", "the initial pose, relative to the desired one"));
  s.add(number("initial.distance_m", openClosed(0.0, 10.0), "m",
               "the desired pose moved back to this distance from the plane (readings near 50 cm) ...",
               VP_FIELD(initial.distance_m)));
  s.add(number("initial.rx_deg", open(-90.0, 90.0), "deg", "... turned about x_E ...", VP_FIELD(initial.rx_deg)));
  s.add(number("initial.rz_deg", open(-90.0, 90.0), "deg",
               "... and about z_E; reached by inverse kinematics from robot.q0_rad", VP_FIELD(initial.rz_deg)));

  s.add(mapOf("scene", "the planar target"));
  s.add(mapOf("scene.target", "the target board"));
  s.add(numbers("scene.target.position_m", 3, closed(-3.0, 3.0), "m", "centre of the board's face in the base frame",
                [](vpCaseConfig &c, const Where &) { return c.scene.position_m; }));
  s.add(numbers("scene.target.size_m", 2, openClosed(0.0, 5.0), "m", "board width and height",
                [](vpCaseConfig &c, const Where &) { return c.scene.size_m; }));
  s.add(number("scene.target.tilt_deg", open(-90.0, 90.0), "deg",
               "tilt from the horizontal about the base's lateral axis, face toward the robot: normal (-sin t, 0, cos t)",
               VP_FIELD(scene.tilt_deg)));

  s.add(mapOf("robot", "the Franka Emika Panda"));
  {
    E e = E::make("robot.model_file", Kind::text);
    e.maxLen = 4096;
    e.allowedDoc = "relative to the repository root (or the installed data's root): no leading /, no ..";
    e.doc = "robot data file (kinematics, limits, dynamics, capsules)";
    e.set = [](vpCaseConfig &c, const Value &v, const Where &w) {
      const std::string &f = v.s;
      bool up = false;
      std::stringstream ss(f);
      std::string seg;
      while (std::getline(ss, seg, '/'))
        up = up || seg == "..";
      if (f[0] == '/' || up)
        w.fail("value '" + printable(f) + "' is outside the repository; allowed: a path relative to the repository "
               "root, without a leading / or a .. segment (e.g. data/panda.yaml)");
      c.robot.model_file = f;
    };
    s.add(e);
  }
  {
    E e = E::make("robot.q0_rad", Kind::numbers);
    e.lo = e.hi = 7;
    for (std::size_t i = 0; i < 7; ++i)
      e.elementRanges.push_back(closed(kPandaQMin[i], kPandaQMax[i]));
    e.elementNote = "Panda joint";
    e.unit = "rad";
    e.doc = "seed of the inverse kinematics of the initial pose, within the Panda's joint limits";
    e.set = readQ0;
    s.add(e);
  }
  s.add(mapOf("robot.mount", "the array on the flange"));
  s.add(numbers("robot.mount.translation_m", 3, closed(-0.5, 0.5), "m", "origin of F_E in the flange frame",
                [](vpCaseConfig &c, const Where &) { return c.robot.mount_translation_m; }));
  s.add(numbers("robot.mount.rxyz_deg", 3, closed(-360.0, 360.0), "deg", "rotation flange -> F_E, R = Rx Ry Rz",
                [](vpCaseConfig &c, const Where &) { return c.robot.mount_rxyz_deg; }));
  s.add(number("robot.physics_dt_s", openClosed(0.0, 0.01), "s", "physics step (1 kHz)", VP_FIELD(robot.physics_dt_s)));
  s.add(integer("robot.solver_iterations", 1, 1000,
                "iterations of the PGS solver Bullet falls back to when the direct MLCP solver fails on a step",
                [](vpCaseConfig &c, const Where &, long long v) { c.robot.solver_iterations = static_cast<int>(v); }));
  s.add(enumChoice<vpCaseIkSeed>("robot.ik_seed", {"q0", "max_margin"}, {vpCaseIkSeed::q0, vpCaseIkSeed::max_margin},
                                 "initial joints: the IK solution from robot.q0_rad, or the one with the largest "
                                 "joint-limit margin among those from q0 and 24 fixed seeds",
                                 VP_FIELD(robot.ik_seed)));

  s.add(mapOf("stop", "how a run is classified (on the noise-free task error)"));
  s.add(number("stop.convergence_threshold_m", openClosed(0.0, 1.0), "m", "converged when every |e_true_i| is below ...",
               VP_FIELD(stop.convergence_threshold_m)));
  s.add(number("stop.convergence_hold_s", gt(0.0), "s", "... during the last hold seconds of the run",
               VP_FIELD(stop.convergence_hold_s)))
      .allowing("<= control.duration_s");
  s.add(number("stop.divergence_factor", open(1.0, 1e6), "-", "diverged when ||e_true|| > factor ||e_true(0)||",
               VP_FIELD(stop.divergence_factor)));
  {
    E e = E::make("stop.end_on_convergence", Kind::boolean);
    e.doc = "end a run as soon as it has converged (else run control.duration_s)";
    e.set = [](vpCaseConfig &c, const Value &v, const Where &) { c.stop.end_on_convergence = v.b; };
    e.optional("false");
    s.add(e);
  }
  s.add(mapOf("output", "where results go"));
  {
    E e = E::make("output.dir", Kind::text);
    e.maxLen = 4096;
    e.doc = "folder of the CSV files and plots, relative to the working directory (-o overrides it)";
    e.set = [](vpCaseConfig &c, const Value &v, const Where &) { c.output_dir = v.s; };
    s.add(e);
  }
  addRules(s);
  return s;
}

}  // namespace

const std::vector<std::string> &vpNormalEstimateNames()
{
  static const std::vector<std::string> names{"rotated_true", "fixed_desired", "fixed_in_base", "fitted"};
  return names;
}

const char *toString(vpNormalEstimate e) { return vpNormalEstimateNames()[static_cast<std::size_t>(e)].c_str(); }

std::optional<vpNormalEstimate> parseNormalEstimate(const std::string &name)
{
  const std::vector<std::string> &names = vpNormalEstimateNames();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<vpNormalEstimate>(i);
  return std::nullopt;
}

vpCaseModelError vpCaseDefinition::modelError(const std::string &arrayName, std::size_t nSensors) const
{
  for (const auto &kv : model_errors)
    if (kv.first == arrayName)
      return kv.second;
  vpCaseModelError e;
  e.alpha_offset_deg.assign(nSensors, 0.0);
  return e;
}

std::vector<vpCaseSensorExtrinsics> vpCaseDefinition::estimatedExtrinsics(const vpCaseArrayConfig &array) const
{
  for (const vpCaseArrayConfig &a : estimated_arrays)
    if (a.name == array.name)
      return a.sensors;
  const vpCaseModelError e = modelError(array.name, array.sensors.size());
  std::vector<vpCaseSensorExtrinsics> out = array.sensors;
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].r *= e.r_scale;
    out[i].d *= e.d_scale;
    if (i < e.alpha_offset_deg.size())
      out[i].alpha += e.alpha_offset_deg[i] * kPi / 180.0;
  }
  return out;
}

const vpCaseArrayConfig &vpCaseConfig::array(const std::string &name) const
{
  std::vector<std::string> names;
  for (const auto &a : arrays) {
    if (a.name == name)
      return a;
    names.push_back(a.name);
  }
  throw vpConfigError(source_name + ": no array '" + name + "'; did you mean '" + closest(name, names) +
                      "'? (allowed: " + joinList(names) + ")");
}

const vpCaseDefinition &vpCaseConfig::caseById(int id) const
{
  std::string ids;
  for (const auto &c : cases) {
    if (c.id == id)
      return c;
    ids += (ids.empty() ? "" : ", ") + std::to_string(c.id);
  }
  throw vpConfigError(source_name + ": no case " + std::to_string(id) + "; allowed: " + ids);
}

namespace
{
// Splits "a.b[2].c", "a.b.2.c" or "cases[id=4].x" into segments; an index segment is "[n]",
// an id selector "[id=n]".
std::vector<std::string> splitKey(const std::string &key)
{
  std::vector<std::string> segs;
  std::string cur;
  for (std::size_t i = 0; i < key.size(); ++i) {
    const char c = key[i];
    if (c == '.') {
      if (!cur.empty())
        segs.push_back(cur);
      cur.clear();
    } else if (c == '[') {
      if (!cur.empty())
        segs.push_back(cur);
      cur.clear();
      const std::size_t close = key.find(']', i);
      if (close == std::string::npos)
        throw vpConfigError("override '" + printable(key) + "': missing ']'; allowed: keys like a.b[0].c");
      segs.push_back("[" + key.substr(i + 1, close - i - 1) + "]");
      i = close;
    } else {
      cur += c;
    }
  }
  if (!cur.empty())
    segs.push_back(cur);
  // purely numeric dotted segments are list indices
  for (auto &s : segs)
    if (!s.empty() && s.find_first_not_of("0123456789") == std::string::npos)
      s = "[" + s + "]";
  return segs;
}

bool parseIndex(const std::string &s, std::size_t &out)
{
  if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos)
    return false;
  out = static_cast<std::size_t>(std::stoul(s));
  return true;
}

// Applies one override to the document; returns the canonical path (a.b[0].c) of the key set.
std::string applyToDoc(YAML::Node &doc, const std::string &key, const std::string &value, const std::string &file)
{
  const std::string where = file + " (--set " + printable(key) + "=" + printable(value) + ")";
  const auto segs = splitKey(key);
  if (segs.empty())
    throw vpConfigError(where + ": empty key; allowed: a dotted key such as control.lambda");
  YAML::Node val;
  try {
    checkNesting(value, where);
    val = YAML::Load(value);
  } catch (const YAML::Exception &e) {
    throw vpConfigError(where + ": key '" + printable(key) + "': value '" + printable(value) +
                        "' is not valid YAML (" + e.msg + "); allowed: a YAML value such as 0.5 or [1, 2]");
  }
  YAML::Node cur(doc);
  std::string canon;
  for (std::size_t k = 0; k < segs.size(); ++k) {
    const std::string &s = segs[k];
    const bool last = k + 1 == segs.size();
    if (s.front() == '[') {
      const std::string inner = s.substr(1, s.size() - 2);
      if (!cur.IsSequence())
        throw vpConfigError(where + ": key '" + canon + s + "': '" + canon + "' is not a list; allowed: a key name");
      std::size_t idx = 0;
      if (inner.compare(0, 3, "id=") == 0) {
        bool found = false;
        for (std::size_t i = 0; i < cur.size(); ++i) {
          const YAML::Node e = cur[i];
          if (e.IsMap() && e["id"].IsDefined() && e["id"].IsScalar() && e["id"].Scalar() == inner.substr(3)) {
            idx = i;
            found = true;
            break;
          }
        }
        if (!found)
          throw vpConfigError(where + ": key '" + canon + s + "': no entry with id " + printable(inner.substr(3)) +
                              "; allowed: an id of an entry of '" + canon + "'");
      } else if (!parseIndex(inner, idx) || idx >= cur.size()) {
        throw vpConfigError(where + ": key '" + canon + s + "': no entry " + printable(inner) + "; allowed: an index in [0, " +
                            std::to_string(cur.size()) + ") or [id=N]");
      }
      canon += "[" + std::to_string(idx) + "]";
      if (last) {
        cur[idx] = val;
      } else {
        YAML::Node next = cur[idx];
        cur.reset(next);
      }
    } else {
      canon = canon.empty() ? s : canon + "." + s;
      if (cur.IsNull()) {
        // an empty value becomes a map
        cur = YAML::Node(YAML::NodeType::Map);
      }
      if (!cur.IsMap())
        throw vpConfigError(where + ": key '" + canon + "': its parent is not a map; allowed: keys of the file");
      if (last) {
        cur[s] = val;
      } else {
        YAML::Node next = cur[s];
        if (!next.IsDefined()) {
          cur[s] = YAML::Node(YAML::NodeType::Map);
          next.reset(cur[s]);
        }
        cur.reset(next);
      }
    }
  }
  return canon;
}

const CaseSchema &caseSchema()
{
  static const CaseSchema s = makeSchema();
  return s;
}

vpCaseConfig buildConfig(const std::string &text, const std::string &name,
                         const std::vector<std::pair<std::string, std::string>> &overrides)
{
  try {
    YAML::Node doc = parseYaml(text, name);
    // Every override is applied to the document first; the whole is then validated once, so the
    // order of the --set options does not matter (the last one wins for the same key).
    std::vector<std::pair<std::string, std::string>> canonical;
    try {
      for (const auto &kv : overrides) {
        if (!doc.IsMap())
          break;  // reported below as a document error
        canonical.emplace_back(applyToDoc(doc, kv.first, kv.second, name), kv.second);
      }
    } catch (const YAML::Exception &e) {
      throw vpConfigError(name + ": override failed: " + e.msg);
    }
    const Reader R(name, canonical);
    vpCaseConfig cfg;
    cfg.source_name = name;
    cfg.source_text = text;
    cfg.overrides = overrides;
    try {
      caseSchema().load(R, doc, cfg);
    } catch (const YAML::Exception &e) {
      // yaml-cpp's own errors (BadConversion, InvalidNode...) should not reach here; keep the context.
      throw vpConfigError(name + ": YAML error: " + e.msg);
    }
    return cfg;
  } catch (const vpYamlSchema::Error &e) {
    throw vpConfigError(e.what());
  }
}

// "key=value": the first '=' outside brackets ("cases[id=4].x=1") separates key and value.
std::pair<std::string, std::string> splitAssignment(const std::string &source, const std::string &assignment)
{
  std::size_t sep = std::string::npos;
  int depth = 0;
  for (std::size_t i = 0; i < assignment.size(); ++i) {
    if (assignment[i] == '[')
      ++depth;
    else if (assignment[i] == ']')
      --depth;
    else if (assignment[i] == '=' && depth == 0) {
      sep = i;
      break;
    }
  }
  if (sep == std::string::npos || sep == 0)
    throw vpConfigError(source + " (--set " + printable(assignment) + "): expected key=value; allowed: e.g. control.lambda=0.5");
  return {assignment.substr(0, sep), assignment.substr(sep + 1)};
}
}  // namespace

vpCaseConfig loadCaseConfigFromString(const std::string &text, const std::string &name)
{
  return buildConfig(text, name, {});
}

vpCaseConfig loadCaseConfig(const std::string &path)
{
  std::string text;
  try {
    text = readTextFile(path);
  } catch (const vpYamlSchema::Error &e) {
    throw vpConfigError(e.what());
  }
  return loadCaseConfigFromString(text, path);
}

void applyOverride(vpCaseConfig &cfg, const std::string &key, const std::string &value)
{
  auto ov = cfg.overrides;
  ov.emplace_back(key, value);
  cfg = buildConfig(cfg.source_text, cfg.source_name, ov);
}

void applyOverride(vpCaseConfig &cfg, const std::string &assignment)
{
  const auto kv = splitAssignment(cfg.source_name, assignment);
  applyOverride(cfg, kv.first, kv.second);
}

void applyOverrides(vpCaseConfig &cfg, const std::vector<std::string> &assignments)
{
  auto ov = cfg.overrides;
  for (const std::string &a : assignments)
    ov.push_back(splitAssignment(cfg.source_name, a));
  if (ov.size() == cfg.overrides.size())
    return;
  cfg = buildConfig(cfg.source_text, cfg.source_name, ov);
}

std::vector<vpCaseArrayConfig> vpLoadArraysFile(const std::string &path)
{
  // The arrays keys of the configuration's own schema: one source for the format.
  static const CaseSchema sub = [] {
    CaseSchema s;
    s.fileDoc = "an arrays file";
    for (const E &e : caseSchema().entries)
      if (e.path == "arrays" || e.path.rfind("arrays.", 0) == 0) s.add(e);
    return s;
  }();
  try {
    const std::string text = readTextFile(path);
    const YAML::Node doc = parseYaml(text, path);
    const Reader R(path, {});
    vpCaseConfig tmp;
    tmp.source_name = path;
    try {
      sub.load(R, doc, tmp);
    } catch (const YAML::Exception &e) {
      throw vpConfigError(path + ": YAML error: " + e.msg);
    }
    return tmp.arrays;
  } catch (const vpYamlSchema::Error &e) {
    throw vpConfigError(e.what());
  }
}

std::string vpCaseConfigSchemaMarkdown() { return caseSchema().markdown(); }

std::vector<std::string> vpCaseConfigFuzzWords() { return caseSchema().words(); }

std::string vpCaseConfigUpdateComments(const std::string &text, const std::string &name)
{
  try {
    return caseSchema().updateComments(text, name);
  } catch (const vpYamlSchema::Error &e) {
    throw vpConfigError(e.what());
  }
}

std::pair<long long, long long> vpCaseConfigIntegerRange(const std::string &path)
{
  const auto &e = vpYamlSchema::entryOf(caseSchema(), path);
  return {e.lo, e.hi};
}
