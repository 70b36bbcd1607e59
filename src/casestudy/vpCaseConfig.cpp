// Loader and validator of the case-study configuration (config/paper.yaml), see vpCaseConfig.h.
// Every key is read through a schema-driven walker: each map lists the keys it allows, each value
// is checked for its type and range, and the first problem throws a vpConfigError naming the file
// (with the line when known), the key, the value and what is allowed.
#include <casestudy/vpCaseConfig.h>

#include "vpYamlRead.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <Eigen/SVD>
#include <yaml-cpp/yaml.h>

// Panda joint limits [Franka documentation, control_parameters], as listed in
// shared/reference/panda-and-bullet.md (rad).
const double kPandaQMin[7] = {-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973};
const double kPandaQMax[7] = {2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};

std::size_t vpEditDistance(const std::string &a, const std::string &b)
{
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j)
    prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

namespace
{
// The strict readers (Reader, MapView, readNumber, ...) shared with the sweep-file loader.
using namespace vpYamlRead;

constexpr std::size_t kMaxSensors = 16;           // vpProximityKernel::kMaxSensors
constexpr double kPi = 3.14159265358979323846;

// ------------------------------------------------------------------------------------------
// The schema
// ------------------------------------------------------------------------------------------

vpCaseArrayConfig readArray(const Reader &R, const std::string &name, const YAML::Node &n, const std::string &path)
{
  vpCaseArrayConfig a;
  a.name = name;
  MapView m(R, n, path, {"sensors", "C"});
  const auto sensors = readList(R, m.req("sensors", "a list of 3 to 16 sensors {r, d, alpha_deg, ring}"),
                                m.child("sensors"), 3, kMaxSensors, "sensors {r, d, alpha_deg, ring}");
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    const std::string sp = indexPath(m.child("sensors"), i);
    MapView s(R, sensors[i], sp, {"r", "d", "alpha_deg", "ring"});
    vpCaseSensorExtrinsics e;
    e.r = readNumber(R, s.req("r", Range(closed(0.0, 1.0)).text()), s.child("r"), closed(0.0, 1.0));
    e.d = readNumber(R, s.req("d", Range(closed(-1.0, 1.0)).text()), s.child("d"), closed(-1.0, 1.0));
    e.alpha = readNumber(R, s.req("alpha_deg", Range(closed(-360.0, 360.0)).text()), s.child("alpha_deg"),
                         closed(-360.0, 360.0)) *
              kPi / 180.0;
    const YAML::Node ring = s.get("ring");
    e.ring = ring.IsDefined() ? static_cast<int>(readInteger(R, ring, s.child("ring"), 1, kMaxSensors)) : 1;
    a.sensors.push_back(e);
  }
  const std::size_t N = a.sensors.size();
  const YAML::Node C = m.get("C");
  if (!C.IsDefined()) {
    if (N != 3)
      R.fail(n, m.child("C"), "missing required key for an array of " + std::to_string(N) +
                                  " sensors; allowed: 3 rows of " + std::to_string(N) + " numbers (rank 3)");
    a.C = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  } else {
    const auto rows = readList(R, C, m.child("C"), 3, 3, "rows of " + std::to_string(N) + " numbers");
    for (std::size_t i = 0; i < 3; ++i) {
      const std::string rp = indexPath(m.child("C"), i);
      const auto row = readList(R, rows[i], rp, N, N, "numbers (one per sensor)");
      std::vector<double> r;
      for (std::size_t j = 0; j < N; ++j)
        r.push_back(readNumber(R, row[j], indexPath(rp, j), closed(-1e6, 1e6)));
      a.C.push_back(r);
    }
    Eigen::MatrixXd M(3, static_cast<Eigen::Index>(N));
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t j = 0; j < N; ++j)
        M(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = a.C[i][j];
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(M);
    const auto sv = svd.singularValues();
    if (!(sv(0) > 0.0) || !(sv(2) > 1e-9 * sv(0)))
      R.fail(C, m.child("C"), "value is a matrix of rank < 3 (singular values " + fmtNum(sv(0)) + ", " +
                                  fmtNum(sv(1)) + ", " + fmtNum(sv(2)) + "); allowed: a 3x" + std::to_string(N) +
                                  " matrix of rank 3");
  }
  return a;
}

vpCaseModelError readModelError(const Reader &R, const YAML::Node &n, const std::string &path,
                                const vpCaseArrayConfig &array)
{
  vpCaseModelError e;
  const std::size_t N = array.sensors.size();
  MapView m(R, n, path, {"alpha_offset_deg", "ring_alpha_offset_deg", "r_scale", "d_scale"});
  const Range offR = closed(-180.0, 180.0);
  const YAML::Node per = m.get("alpha_offset_deg");
  const YAML::Node ring = m.get("ring_alpha_offset_deg");
  if (per.IsDefined() && ring.IsDefined())
    R.fail(ring, m.child("ring_alpha_offset_deg"),
           "given together with '" + m.child("alpha_offset_deg") + "'; allowed: at most one of the two");
  e.alpha_offset_deg.assign(N, 0.0);
  if (per.IsDefined()) {
    const auto items = readList(R, per, m.child("alpha_offset_deg"), N, N,
                                "offsets (deg), one per sensor of array '" + array.name + "'");
    for (std::size_t i = 0; i < N; ++i)
      e.alpha_offset_deg[i] = readNumber(R, items[i], indexPath(m.child("alpha_offset_deg"), i), offR);
  } else if (ring.IsDefined()) {
    int nRings = 0;
    for (const auto &s : array.sensors)
      nRings = std::max(nRings, s.ring);
    const auto items = readList(R, ring, m.child("ring_alpha_offset_deg"), static_cast<std::size_t>(nRings),
                                static_cast<std::size_t>(nRings),
                                "offsets (deg), one per ring of array '" + array.name + "'");
    for (std::size_t i = 0; i < N; ++i)
      e.alpha_offset_deg[i] = readNumber(R, items[static_cast<std::size_t>(array.sensors[i].ring - 1)],
                                         indexPath(m.child("ring_alpha_offset_deg"),
                                                   static_cast<std::size_t>(array.sensors[i].ring - 1)),
                                         offR);
  }
  const YAML::Node rs = m.get("r_scale");
  if (rs.IsDefined())
    e.r_scale = readNumber(R, rs, m.child("r_scale"), openClosed(0.0, 10.0));
  const YAML::Node ds = m.get("d_scale");
  if (ds.IsDefined())
    e.d_scale = readNumber(R, ds, m.child("d_scale"), openClosed(0.0, 10.0));
  return e;
}

vpCaseDefinition readCase(const Reader &R, const YAML::Node &n, const std::string &path,
                          const std::vector<vpCaseArrayConfig> &arrays)
{
  vpCaseDefinition c;
  MapView m(R, n, path, {"id", "name", "description", "normal_error_deg", "normal_estimate", "model_errors"});
  c.id = static_cast<int>(readInteger(R, m.req("id", "an integer in [1, 1000]"), m.child("id"), 1, 1000));
  const std::string nameAllowed = "1 to 64 characters among a-z 0-9 _ -";
  c.name = readString(R, m.req("name", nameAllowed), m.child("name"), nameAllowed, 64, true);
  const YAML::Node desc = m.get("description");
  if (desc.IsDefined())
    c.description = readString(R, desc, m.child("description"), "a text of 1 to 500 characters", 500, false);
  const YAML::Node th = m.get("normal_error_deg");
  if (th.IsDefined())
    c.normal_error_deg = readNumber(R, th, m.child("normal_error_deg"), open(-90.0, 90.0));
  const YAML::Node ne = m.get("normal_estimate");
  if (ne.IsDefined()) {
    const std::string v = readEnum(R, ne, m.child("normal_estimate"), vpNormalEstimateNames());
    c.normal_estimate = *parseNormalEstimate(v);
  }
  const YAML::Node me = m.get("model_errors");
  if (me.IsDefined() && !me.IsNull()) {
    MapView em(R, me, m.child("model_errors"), {});
    std::vector<std::string> names;
    for (const auto &a : arrays)
      names.push_back(a.name);
    for (const auto &kv : em.entries()) {
      const auto it = std::find_if(arrays.begin(), arrays.end(), [&](const vpCaseArrayConfig &a) { return a.name == kv.first; });
      if (it == arrays.end())
        throw vpConfigError(R.location(em.keyNode(kv.first), em.child(kv.first)) + ": unknown key '" +
                            printable(em.child(kv.first)) + "' (no such array); did you mean '" +
                            em.child(closest(kv.first, names)) + "'? (allowed here: the arrays " + joinList(names) + ")");
      c.model_errors.emplace_back(kv.first, readModelError(R, kv.second, em.child(kv.first), *it));
    }
  }
  return c;
}

void readControl(const Reader &R, MapView &root, vpCaseConfig &cfg)
{
  MapView m(R, root.req("control", "a map {lambda, laws, period_s, duration_s, interaction, command, secondary_task}"),
            "control", {"lambda", "laws", "period_s", "duration_s", "interaction", "command", "secondary_task"});
  cfg.control.lambda = readNumber(R, m.req("lambda", gt(0).text()), "control.lambda", gt(0.0));
  const std::vector<std::string> lawNames = {"classical", "new"};
  const YAML::Node laws = m.get("laws");
  cfg.control.laws.clear();
  if (laws.IsDefined()) {
    const auto items = readList(R, laws, "control.laws", 1, 2, "laws among classical, new");
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string p = indexPath("control.laws", i);
      const vpCaseLaw law = readEnum(R, items[i], p, lawNames) == "classical" ? vpCaseLaw::classical : vpCaseLaw::newLaw;
      if (std::find(cfg.control.laws.begin(), cfg.control.laws.end(), law) != cfg.control.laws.end())
        R.fail(items[i], p, "value '" + items[i].Scalar() + "' is repeated; allowed: each law at most once");
      cfg.control.laws.push_back(law);
    }
  } else {
    cfg.control.laws = {vpCaseLaw::classical, vpCaseLaw::newLaw};
  }
  cfg.control.period_s = readNumber(R, m.req("period_s", openClosed(0, 0.1).text()), "control.period_s", openClosed(0.0, 0.1));
  cfg.control.duration_s =
    readNumber(R, m.req("duration_s", openClosed(0, 3600).text()), "control.duration_s", openClosed(0.0, 3600.0));
  const YAML::Node inter = m.get("interaction");
  if (inter.IsDefined()) {
    // vpServoProximity evaluates L_e at the current or at the desired readings (as vpServo's
    // CURRENT / DESIRED); a mean of both is not offered by the task class, so it is not accepted.
    const std::string s = readEnum(R, inter, "control.interaction", {"current", "desired"});
    cfg.control.interaction = s == "current" ? vpCaseInteraction::current : vpCaseInteraction::desired;
  }
  const YAML::Node command = m.get("command");
  if (command.IsDefined())
    cfg.control.command = readEnum(R, command, "control.command", {"twist", "joint_velocities"}) == "twist"
                            ? vpCaseCommand::twist
                            : vpCaseCommand::joint_velocities;
  const YAML::Node secondary = m.get("secondary_task");
  if (secondary.IsDefined()) {
    cfg.control.secondary_task = readEnum(R, secondary, "control.secondary_task", {"none", "joint_limits"}) == "none"
                                   ? vpCaseSecondaryTask::none
                                   : vpCaseSecondaryTask::joint_limits;
    // A secondary task lives in the joint space left free by the proximity task.
    if (cfg.control.secondary_task != vpCaseSecondaryTask::none && cfg.control.command != vpCaseCommand::joint_velocities)
      R.fail(secondary, "control.secondary_task",
             "value '" + secondary.Scalar() + "' needs control.command: joint_velocities (the secondary task is "
             "projected in the null space of the joint-space task)");
  }
}

void readSensors(const Reader &R, MapView &root, vpCaseConfig &cfg)
{
  MapView m(R, root.req("sensors", "a map {noise_amplitude_m, max_range_m, sampling_period_s, latency_s, seed}"),
            "sensors", {"noise_amplitude_m", "max_range_m", "sampling_period_s", "latency_s", "seed"});
  cfg.sensors.noise_amplitude_m =
    readNumber(R, m.req("noise_amplitude_m", closed(0, 0.1).text()), "sensors.noise_amplitude_m", closed(0.0, 0.1));
  cfg.sensors.max_range_m =
    readNumber(R, m.req("max_range_m", openClosed(0, 10).text()), "sensors.max_range_m", openClosed(0.0, 10.0));
  cfg.sensors.sampling_period_s = readNumber(R, m.req("sampling_period_s", openClosed(0, 1).text()),
                                             "sensors.sampling_period_s", openClosed(0.0, 1.0));
  const YAML::Node lat = m.get("latency_s");
  cfg.sensors.latency_s = lat.IsDefined() ? readNumber(R, lat, "sensors.latency_s", closed(0.0, 1.0)) : 0.0;
  cfg.sensors.seed = static_cast<std::uint32_t>(
    readInteger(R, m.req("seed", "an integer in [0, 4294967295]"), "sensors.seed", 0, 4294967295LL));
}

void readScene(const Reader &R, MapView &root, vpCaseConfig &cfg)
{
  MapView m(R, root.req("scene", "a map {target}"), "scene", {"target"});
  MapView t(R, m.req("target", "a map {position_m, size_m, tilt_deg}"), "scene.target",
            {"position_m", "size_m", "tilt_deg"});
  readVector(R, t.req("position_m", "3 numbers in [-3, 3]"), "scene.target.position_m", cfg.scene.position_m, 3,
             closed(-3.0, 3.0));
  readVector(R, t.req("size_m", "2 numbers in (0, 5]"), "scene.target.size_m", cfg.scene.size_m, 2,
             openClosed(0.0, 5.0));
  cfg.scene.tilt_deg = readNumber(R, t.req("tilt_deg", open(-90, 90).text()), "scene.target.tilt_deg", open(-90.0, 90.0));
}

void readRobot(const Reader &R, MapView &root, vpCaseConfig &cfg)
{
  MapView m(R, root.req("robot", "a map {model_file, q0_rad, mount, physics_dt_s, solver_iterations, ik_seed}"), "robot",
            {"model_file", "q0_rad", "mount", "physics_dt_s", "solver_iterations", "ik_seed"});
  cfg.robot.model_file = readString(R, m.req("model_file", "a path relative to the repository"), "robot.model_file",
                                    "a path of 1 to 4096 characters, relative to the repository", 4096, false);
  const YAML::Node q0 = m.req("q0_rad", "7 joint values (rad) within the Panda limits");
  const auto items = readList(R, q0, "robot.q0_rad", 7, 7, "joint values (rad)");
  for (std::size_t i = 0; i < 7; ++i)
    cfg.robot.q0_rad[i] = readNumber(R, items[i], indexPath("robot.q0_rad", i), closed(kPandaQMin[i], kPandaQMax[i]),
                                     " (Panda joint " + std::to_string(i + 1) + " limits, rad)");
  MapView mount(R, m.req("mount", "a map {translation_m, rxyz_deg}"), "robot.mount",
                {"translation_m", "rxyz_deg"});
  readVector(R, mount.req("translation_m", "3 numbers in [-0.5, 0.5]"), "robot.mount.translation_m",
             cfg.robot.mount_translation_m, 3, closed(-0.5, 0.5));
  readVector(R, mount.req("rxyz_deg", "3 angles in [-360, 360]"), "robot.mount.rxyz_deg", cfg.robot.mount_rxyz_deg, 3,
             closed(-360.0, 360.0));
  cfg.robot.physics_dt_s =
    readNumber(R, m.req("physics_dt_s", openClosed(0, 0.01).text()), "robot.physics_dt_s", openClosed(0.0, 0.01));
  cfg.robot.solver_iterations = static_cast<int>(
    readInteger(R, m.req("solver_iterations", "an integer in [1, 1000]"), "robot.solver_iterations", 1, 1000));
  const YAML::Node ikSeed = m.get("ik_seed");
  if (ikSeed.IsDefined())
    cfg.robot.ik_seed =
      readEnum(R, ikSeed, "robot.ik_seed", {"q0", "max_margin"}) == "q0" ? vpCaseIkSeed::q0 : vpCaseIkSeed::max_margin;
}

void readStop(const Reader &R, MapView &root, vpCaseConfig &cfg)
{
  MapView m(R, root.req("stop", "a map {convergence_threshold_m, convergence_hold_s, divergence_factor, end_on_convergence}"),
            "stop", {"convergence_threshold_m", "convergence_hold_s", "divergence_factor", "end_on_convergence"});
  cfg.stop.convergence_threshold_m = readNumber(R, m.req("convergence_threshold_m", openClosed(0, 1).text()),
                                                "stop.convergence_threshold_m", openClosed(0.0, 1.0));
  cfg.stop.convergence_hold_s =
    readNumber(R, m.req("convergence_hold_s", gt(0).text()), "stop.convergence_hold_s", gt(0.0));
  cfg.stop.divergence_factor =
    readNumber(R, m.req("divergence_factor", open(1, 1e6).text()), "stop.divergence_factor", open(1.0, 1e6));
  const YAML::Node eoc = m.get("end_on_convergence");
  cfg.stop.end_on_convergence = eoc.IsDefined() ? readBool(R, eoc, "stop.end_on_convergence") : false;
}

// Is x a positive integer multiple of the step dt (to 1e-6 of a step)?
bool isMultiple(double x, double dt)
{
  const double k = x / dt;
  return std::fabs(k - std::round(k)) < 1e-6 && std::round(k) >= 1.0;
}

// Checks across keys, after every key has its own type and range.
void crossCheck(const Reader &R, const YAML::Node &doc, vpCaseConfig &cfg)
{
  auto at = [&](const std::string &path) {
    // the node of a dotted path without indices, for the line number
    YAML::Node n(doc);
    std::stringstream ss(path);
    std::string seg;
    while (std::getline(ss, seg, '.')) {
      if (!n.IsMap())
        break;
      YAML::Node next = n[seg];
      if (!next.IsDefined())
        break;
      n.reset(next);
    }
    return n;
  };
  const double dt = cfg.robot.physics_dt_s;
  const std::string dtText = fmtNum(dt) + " s (robot.physics_dt_s)";
  if (!isMultiple(cfg.control.period_s, dt))
    R.fail(at("control.period_s"), "control.period_s",
           "value " + fmtNum(cfg.control.period_s) + " is not a multiple of the physics step; allowed: >= " + dtText +
             " and a multiple of it");
  if (!isMultiple(cfg.sensors.sampling_period_s, dt))
    R.fail(at("sensors.sampling_period_s"), "sensors.sampling_period_s",
           "value " + fmtNum(cfg.sensors.sampling_period_s) + " is not a multiple of the physics step; allowed: >= " +
             dtText + " and a multiple of it");
  if (cfg.sensors.latency_s != 0.0 && !isMultiple(cfg.sensors.latency_s, dt))
    R.fail(at("sensors.latency_s"), "sensors.latency_s",
           "value " + fmtNum(cfg.sensors.latency_s) + " is not a multiple of the physics step; allowed: 0 or a multiple of " +
             dtText);
  if (cfg.control.duration_s < cfg.control.period_s)
    R.fail(at("control.duration_s"), "control.duration_s",
           "value " + fmtNum(cfg.control.duration_s) + " is shorter than one control period; allowed: >= " +
             fmtNum(cfg.control.period_s) + " (control.period_s)");
  if (cfg.sensors.latency_s >= cfg.control.duration_s)
    R.fail(at("sensors.latency_s"), "sensors.latency_s",
           "value " + fmtNum(cfg.sensors.latency_s) + " is out of range; allowed: < " + fmtNum(cfg.control.duration_s) +
             " (control.duration_s)");
  if (cfg.stop.convergence_hold_s > cfg.control.duration_s)
    R.fail(at("stop.convergence_hold_s"), "stop.convergence_hold_s",
           "value " + fmtNum(cfg.stop.convergence_hold_s) + " is out of range; allowed: <= " +
             fmtNum(cfg.control.duration_s) + " (control.duration_s)");
  if (cfg.desired_distance_m >= cfg.sensors.max_range_m)
    R.fail(at("desired.distance_m"), "desired.distance_m",
           "value " + fmtNum(cfg.desired_distance_m) + " is out of range; allowed: < " + fmtNum(cfg.sensors.max_range_m) +
             " (sensors.max_range_m)");

  // At the desired pose (plane y_E = -D, n_T = (0, 1, 0) in F_E) every true sensor must face the
  // plane (n_T . n_S < 0, i.e. sin alpha < 0, eq. (8): beta_i = -1 / (n_T . n_S) finite) and read
  // delta*_i = (D + r_i sin alpha_i) / (-sin alpha_i) in (0, max_range).
  const double D = cfg.desired_distance_m;
  for (const auto &a : cfg.arrays) {
    for (std::size_t i = 0; i < a.sensors.size(); ++i) {
      const auto &s = a.sensors[i];
      const std::string p = "arrays." + a.name + ".sensors[" + std::to_string(i) + "].alpha_deg";
      const double sa = std::sin(s.alpha);
      if (!(sa < -1e-3))
        R.fail(at("arrays." + a.name), p,
               "value " + fmtNum(s.alpha * 180.0 / kPi) +
                 ": the sensor does not face the plane at the desired pose (sin alpha = " + fmtNum(sa) +
                 "); allowed: 180 < alpha_deg < 360 (mod 360)");
      const double delta = (D + s.r * sa) / (-sa);
      if (!(delta > 0.0) || !(delta < cfg.sensors.max_range_m))
        R.fail(at("arrays." + a.name), p,
               "value " + fmtNum(s.alpha * 180.0 / kPi) + ": desired reading " + fmtNum(delta) +
                 " m; allowed: a desired reading in (0, " + fmtNum(cfg.sensors.max_range_m) + ") m (sensors.max_range_m)");
    }
  }
  // Every estimated sensor must face the estimated plane at the desired pose: n^_T . n^_S < 0 with
  // n^_T = R_z(theta) (0, 1, 0), i.e. sin(alpha^ - theta) < 0; else beta^_i (eq. (8)) is infinite
  // or of the wrong sign.
  std::set<int> ids;
  std::set<std::string> names;
  for (std::size_t k = 0; k < cfg.cases.size(); ++k) {
    const auto &c = cfg.cases[k];
    const std::string cp = "cases[" + std::to_string(k) + "]";
    if (!ids.insert(c.id).second)
      R.fail(at("cases"), cp + ".id", "value " + std::to_string(c.id) + " is repeated; allowed: a unique id per case");
    if (!names.insert(c.name).second)
      R.fail(at("cases"), cp + ".name", "value '" + c.name + "' is repeated; allowed: a unique name per case");
    for (const auto &a : cfg.arrays) {
      const auto est = c.estimatedExtrinsics(a);
      for (std::size_t i = 0; i < est.size(); ++i) {
        const double v = std::sin(est[i].alpha - c.normal_error_deg * kPi / 180.0);
        if (!(v < -1e-3))
          R.fail(at("cases"), cp + ".model_errors." + a.name + ".alpha_offset_deg[" + std::to_string(i) + "]",
                 "estimated alpha " + fmtNum(est[i].alpha * 180.0 / kPi) + " deg with normal_error_deg " +
                   fmtNum(c.normal_error_deg) +
                   ": the estimated sensor does not face the estimated plane at the desired pose; allowed: "
                   "180 < alpha^ - theta < 360 (mod 360)");
      }
    }
  }
}

vpCaseConfig buildConfig(const std::string &text, const std::string &name,
                         const std::vector<std::pair<std::string, std::string>> &overrides);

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

vpCaseConfig buildConfig(const std::string &text, const std::string &name,
                         const std::vector<std::pair<std::string, std::string>> &overrides)
{
  YAML::Node doc = parseYaml(text, name);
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
    if (!doc.IsDefined() || doc.IsNull())
      R.failFile("the file is empty; allowed: a map with keys arrays, cases, control, sensors, desired, initial, scene, "
                 "robot, stop, output");
    MapView root(R, doc, "",
                 {"arrays", "cases", "control", "sensors", "desired", "initial", "scene", "robot", "stop", "output"});
    {
      MapView am(R, root.req("arrays", "a map of named arrays"), "arrays", {});
      const auto entries = am.entries();
      if (entries.empty())
        R.fail(am.node(), "arrays", "has no array; allowed: 1 to 16 named arrays");
      if (entries.size() > 16)
        R.fail(am.node(), "arrays", "has " + std::to_string(entries.size()) + " arrays; allowed: 1 to 16");
      for (const auto &kv : entries) {
        const std::string nameAllowed = "an array name of 1 to 64 characters among a-z 0-9 _ -";
        readString(R, am.keyNode(kv.first), am.child(kv.first), nameAllowed, 64, true);
        cfg.arrays.push_back(readArray(R, kv.first, kv.second, am.child(kv.first)));
      }
    }
    {
      const auto items = readList(R, root.req("cases", "a list of 1 to 64 cases"), "cases", 1, 64, "cases");
      for (std::size_t i = 0; i < items.size(); ++i)
        cfg.cases.push_back(readCase(R, items[i], indexPath("cases", i), cfg.arrays));
    }
    readControl(R, root, cfg);
    readSensors(R, root, cfg);
    {
      MapView m(R, root.req("desired", "a map {distance_m}"), "desired", {"distance_m"});
      cfg.desired_distance_m = readNumber(R, m.req("distance_m", gt(0).text()), "desired.distance_m", openClosed(0.0, 10.0));
    }
    {
      MapView m(R, root.req("initial", "a map {distance_m, rx_deg, rz_deg}"), "initial",
                {"distance_m", "rx_deg", "rz_deg"});
      cfg.initial.distance_m =
          readNumber(R, m.req("distance_m", gt(0).text()), "initial.distance_m", openClosed(0.0, 10.0));
      cfg.initial.rx_deg = readNumber(R, m.req("rx_deg", open(-90.0, 90.0).text()), "initial.rx_deg", open(-90.0, 90.0));
      cfg.initial.rz_deg = readNumber(R, m.req("rz_deg", open(-90.0, 90.0).text()), "initial.rz_deg", open(-90.0, 90.0));
    }
    readScene(R, root, cfg);
    readRobot(R, root, cfg);
    readStop(R, root, cfg);
    {
      MapView m(R, root.req("output", "a map {dir}"), "output", {"dir"});
      cfg.output_dir = readString(R, m.req("dir", "a folder"), "output.dir", "a folder path of 1 to 4096 characters", 4096, false);
    }
    crossCheck(R, doc, cfg);
  } catch (const YAML::Exception &e) {
    // yaml-cpp's own errors (BadConversion, InvalidNode...) should not reach here; keep the context.
    throw vpConfigError(name + ": YAML error: " + e.msg);
  }
  return cfg;
}
}  // namespace

vpCaseConfig loadCaseConfigFromString(const std::string &text, const std::string &name)
{
  return buildConfig(text, name, {});
}

vpCaseConfig loadCaseConfig(const std::string &path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw vpConfigError(path + ": cannot open the file; allowed: a readable YAML file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return loadCaseConfigFromString(ss.str(), path);
}

void applyOverride(vpCaseConfig &cfg, const std::string &key, const std::string &value)
{
  auto ov = cfg.overrides;
  ov.emplace_back(key, value);
  cfg = buildConfig(cfg.source_text, cfg.source_name, ov);
}

void applyOverride(vpCaseConfig &cfg, const std::string &assignment)
{
  const std::size_t eq = assignment.find('=');
  // "cases[id=4].x=1": the first '=' outside brackets separates key and value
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
  if (eq == std::string::npos || sep == std::string::npos || sep == 0)
    throw vpConfigError(cfg.source_name + " (--set " + printable(assignment) +
                        "): expected key=value; allowed: e.g. control.lambda=0.5");
  applyOverride(cfg, assignment.substr(0, sep), assignment.substr(sep + 1));
}
