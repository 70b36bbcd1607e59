// SPDX-License-Identifier: GPL-2.0-or-later
// Field-by-field comparison of two case-study configurations, and the invariants every validated
// configuration holds (those of the fuzz target test/fuzz/fuzz_config.cpp, and the README's
// ranges and cross-key rules). Both name the first field that differs or breaks a rule.
#pragma once

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <casestudy/vpCaseConfig.h>

namespace vpprox_test
{
namespace detail
{
class ConfigDiff
{
public:
  template <typename T> void eq(const std::string &name, const T &a, const T &b)
  {
    if (!first.empty() || a == b) return;
    std::ostringstream os;
    os.precision(17);
    os << name << ": " << a << " vs " << b;
    first = os.str();
  }
  void eq(const std::string &name, double a, double b)
  {
    // Bit-equal numbers (a NaN equals nothing: a validated configuration holds none).
    if (!first.empty() || a == b) return;
    std::ostringstream os;
    os.precision(17);
    os << name << ": " << a << " vs " << b;
    first = os.str();
  }
  void size(const std::string &name, std::size_t a, std::size_t b) { eq(name + ".size()", a, b); }
  std::string first;
};
}  // namespace detail

/*! The first field (path and both values) where \p a and \p b differ, or "" when every field of the
    configuration is equal. The provenance (source_name, source_text, overrides) is not compared. */
inline std::string configDifference(const vpCaseConfig &a, const vpCaseConfig &b)
{
  detail::ConfigDiff d;
  d.size("arrays", a.arrays.size(), b.arrays.size());
  for (std::size_t k = 0; k < a.arrays.size() && d.first.empty(); ++k) {
    const vpCaseArrayConfig &x = a.arrays[k], &y = b.arrays[k];
    const std::string p = "arrays[" + std::to_string(k) + "]";
    d.eq(p + ".name", x.name, y.name);
    d.size(p + ".sensors", x.sensors.size(), y.sensors.size());
    for (std::size_t i = 0; i < x.sensors.size() && d.first.empty(); ++i) {
      const std::string q = p + ".sensors[" + std::to_string(i) + "]";
      d.eq(q + ".r", x.sensors[i].r, y.sensors[i].r);
      d.eq(q + ".d", x.sensors[i].d, y.sensors[i].d);
      d.eq(q + ".alpha", x.sensors[i].alpha, y.sensors[i].alpha);
      d.eq(q + ".ring", x.sensors[i].ring, y.sensors[i].ring);
    }
    d.size(p + ".C", x.C.size(), y.C.size());
    for (std::size_t r = 0; r < x.C.size() && d.first.empty(); ++r) {
      d.size(p + ".C[" + std::to_string(r) + "]", x.C[r].size(), y.C[r].size());
      for (std::size_t c = 0; c < x.C[r].size() && d.first.empty(); ++c)
        d.eq(p + ".C[" + std::to_string(r) + "][" + std::to_string(c) + "]", x.C[r][c], y.C[r][c]);
    }
  }
  d.size("cases", a.cases.size(), b.cases.size());
  for (std::size_t k = 0; k < a.cases.size() && d.first.empty(); ++k) {
    const vpCaseDefinition &x = a.cases[k], &y = b.cases[k];
    const std::string p = "cases[" + std::to_string(k) + "]";
    d.eq(p + ".id", x.id, y.id);
    d.eq(p + ".name", x.name, y.name);
    d.eq(p + ".description", x.description, y.description);
    d.eq(p + ".normal_error_deg", x.normal_error_deg, y.normal_error_deg);
    d.eq(p + ".normal_estimate", std::string(toString(x.normal_estimate)), std::string(toString(y.normal_estimate)));
    d.size(p + ".model_errors", x.model_errors.size(), y.model_errors.size());
    for (std::size_t m = 0; m < x.model_errors.size() && d.first.empty(); ++m) {
      const std::string q = p + ".model_errors[" + std::to_string(m) + "]";
      d.eq(q + ".array", x.model_errors[m].first, y.model_errors[m].first);
      const vpCaseModelError &u = x.model_errors[m].second, &v = y.model_errors[m].second;
      d.eq(q + ".r_scale", u.r_scale, v.r_scale);
      d.eq(q + ".d_scale", u.d_scale, v.d_scale);
      d.size(q + ".alpha_offset_deg", u.alpha_offset_deg.size(), v.alpha_offset_deg.size());
      for (std::size_t i = 0; i < u.alpha_offset_deg.size() && d.first.empty(); ++i)
        d.eq(q + ".alpha_offset_deg[" + std::to_string(i) + "]", u.alpha_offset_deg[i], v.alpha_offset_deg[i]);
    }
  }
  d.eq("control.lambda", a.control.lambda, b.control.lambda);
  d.size("control.laws", a.control.laws.size(), b.control.laws.size());
  for (std::size_t i = 0; i < a.control.laws.size() && d.first.empty(); ++i)
    d.eq("control.laws[" + std::to_string(i) + "]", static_cast<int>(a.control.laws[i]), static_cast<int>(b.control.laws[i]));
  d.eq("control.period_s", a.control.period_s, b.control.period_s);
  d.eq("control.duration_s", a.control.duration_s, b.control.duration_s);
  d.eq("control.interaction", static_cast<int>(a.control.interaction), static_cast<int>(b.control.interaction));
  d.eq("control.command", static_cast<int>(a.control.command), static_cast<int>(b.control.command));
  d.eq("control.secondary_task", static_cast<int>(a.control.secondary_task), static_cast<int>(b.control.secondary_task));
  d.eq("sensors.noise_amplitude_m", a.sensors.noise_amplitude_m, b.sensors.noise_amplitude_m);
  d.eq("sensors.max_range_m", a.sensors.max_range_m, b.sensors.max_range_m);
  d.eq("sensors.sampling_period_s", a.sensors.sampling_period_s, b.sensors.sampling_period_s);
  d.eq("sensors.latency_s", a.sensors.latency_s, b.sensors.latency_s);
  d.eq("sensors.seed", a.sensors.seed, b.sensors.seed);
  d.eq("desired.distance_m", a.desired_distance_m, b.desired_distance_m);
  d.eq("initial.distance_m", a.initial.distance_m, b.initial.distance_m);
  d.eq("initial.rx_deg", a.initial.rx_deg, b.initial.rx_deg);
  d.eq("initial.rz_deg", a.initial.rz_deg, b.initial.rz_deg);
  for (int i = 0; i < 3; ++i)
    d.eq("scene.target.position_m[" + std::to_string(i) + "]", a.scene.position_m[i], b.scene.position_m[i]);
  for (int i = 0; i < 2; ++i) d.eq("scene.target.size_m[" + std::to_string(i) + "]", a.scene.size_m[i], b.scene.size_m[i]);
  d.eq("scene.target.tilt_deg", a.scene.tilt_deg, b.scene.tilt_deg);
  d.eq("robot.model_file", a.robot.model_file, b.robot.model_file);
  for (int i = 0; i < 7; ++i) d.eq("robot.q0_rad[" + std::to_string(i) + "]", a.robot.q0_rad[i], b.robot.q0_rad[i]);
  for (int i = 0; i < 3; ++i) {
    d.eq("robot.mount.translation_m[" + std::to_string(i) + "]", a.robot.mount_translation_m[i], b.robot.mount_translation_m[i]);
    d.eq("robot.mount.rxyz_deg[" + std::to_string(i) + "]", a.robot.mount_rxyz_deg[i], b.robot.mount_rxyz_deg[i]);
  }
  d.eq("robot.physics_dt_s", a.robot.physics_dt_s, b.robot.physics_dt_s);
  d.eq("robot.solver_iterations", a.robot.solver_iterations, b.robot.solver_iterations);
  d.eq("robot.ik_seed", static_cast<int>(a.robot.ik_seed), static_cast<int>(b.robot.ik_seed));
  d.eq("stop.convergence_threshold_m", a.stop.convergence_threshold_m, b.stop.convergence_threshold_m);
  d.eq("stop.convergence_hold_s", a.stop.convergence_hold_s, b.stop.convergence_hold_s);
  d.eq("stop.divergence_factor", a.stop.divergence_factor, b.stop.divergence_factor);
  d.eq("stop.end_on_convergence", a.stop.end_on_convergence, b.stop.end_on_convergence);
  d.eq("output.dir", a.output_dir, b.output_dir);
  return d.first;
}

/*! The first invariant of a validated configuration that \p c breaks, or "": the fuzz target's
    (finite gain > 0, period > 0, duration >= period, noise >= 0, finite desired distance, arrays
    and cases present, 3..16 finite sensors, C of 3 rows of N, q0 within the Panda's limits) and
    the README's ranges and cross-key rules (every number finite, period in (0, 0.1], noise in
    [0, 0.1], max range in (0, 10] and beyond the desired distance, sampling period > 0, latency in
    [0, duration), hold in (0, duration], divergence factor > 1, physics step in (0, 0.01]). */
inline std::string configInvariantViolation(const vpCaseConfig &c)
{
  auto fin = [](double x) { return std::isfinite(x); };
  std::ostringstream os;
  os.precision(17);
  auto bad = [&](const std::string &what, double v) {
    os << what << " (value " << v << ")";
    return os.str();
  };
  if (!(fin(c.control.lambda) && c.control.lambda > 0)) return bad("control.lambda finite and > 0", c.control.lambda);
  if (!(c.control.period_s > 0 && c.control.period_s <= 0.1)) return bad("control.period_s in (0, 0.1]", c.control.period_s);
  if (!(fin(c.control.duration_s) && c.control.duration_s >= c.control.period_s))
    return bad("control.duration_s finite and >= period", c.control.duration_s);
  if (!(c.sensors.noise_amplitude_m >= 0 && c.sensors.noise_amplitude_m <= 0.1))
    return bad("sensors.noise_amplitude_m in [0, 0.1]", c.sensors.noise_amplitude_m);
  if (!(fin(c.desired_distance_m) && c.desired_distance_m > 0)) return bad("desired.distance_m finite and > 0", c.desired_distance_m);
  if (!(c.sensors.max_range_m > 0 && c.sensors.max_range_m <= 10 && c.sensors.max_range_m > c.desired_distance_m))
    return bad("sensors.max_range_m in (0, 10] and > desired.distance_m", c.sensors.max_range_m);
  if (!(fin(c.sensors.sampling_period_s) && c.sensors.sampling_period_s > 0))
    return bad("sensors.sampling_period_s finite and > 0", c.sensors.sampling_period_s);
  if (!(c.sensors.latency_s >= 0 && c.sensors.latency_s < c.control.duration_s))
    return bad("sensors.latency_s in [0, duration)", c.sensors.latency_s);
  if (!(c.stop.convergence_hold_s > 0 && c.stop.convergence_hold_s <= c.control.duration_s))
    return bad("stop.convergence_hold_s in (0, duration]", c.stop.convergence_hold_s);
  if (!(fin(c.stop.convergence_threshold_m) && c.stop.convergence_threshold_m > 0))
    return bad("stop.convergence_threshold_m finite and > 0", c.stop.convergence_threshold_m);
  if (!(fin(c.stop.divergence_factor) && c.stop.divergence_factor > 1))
    return bad("stop.divergence_factor finite and > 1", c.stop.divergence_factor);
  if (!(c.robot.physics_dt_s > 0 && c.robot.physics_dt_s <= 0.01)) return bad("robot.physics_dt_s in (0, 0.01]", c.robot.physics_dt_s);
  if (c.control.secondary_task != vpCaseSecondaryTask::none && c.control.command != vpCaseCommand::joint_velocities)
    return "control.secondary_task needs control.command joint_velocities";
  if (c.arrays.empty()) return "arrays not empty";
  if (c.cases.empty()) return "cases not empty";
  for (const vpCaseArrayConfig &a : c.arrays) {
    if (a.sensors.size() < 3 || a.sensors.size() > 16) return bad("arrays." + a.name + ": 3 to 16 sensors", static_cast<double>(a.sensors.size()));
    if (a.C.size() != 3) return bad("arrays." + a.name + ".C: 3 rows", static_cast<double>(a.C.size()));
    for (const std::vector<double> &row : a.C) {
      if (row.size() != a.sensors.size()) return bad("arrays." + a.name + ".C: rows of N", static_cast<double>(row.size()));
      for (double x : row)
        if (!fin(x)) return bad("arrays." + a.name + ".C finite", x);
    }
    for (const vpCaseSensorExtrinsics &s : a.sensors)
      if (!(fin(s.r) && fin(s.d) && fin(s.alpha))) return bad("arrays." + a.name + ": finite extrinsics", s.r + s.d + s.alpha);
  }
  for (const vpCaseDefinition &k : c.cases) {
    if (!(fin(k.normal_error_deg) && std::fabs(k.normal_error_deg) < 90)) return bad("cases.normal_error_deg in (-90, 90)", k.normal_error_deg);
    for (const auto &m : k.model_errors) {
      if (!(m.second.r_scale > 0 && m.second.r_scale <= 10 && m.second.d_scale > 0 && m.second.d_scale <= 10))
        return bad("cases.model_errors scales in (0, 10]", m.second.r_scale);
      for (double x : m.second.alpha_offset_deg)
        if (!(fin(x) && std::fabs(x) <= 180)) return bad("cases.model_errors offsets in [-180, 180]", x);
    }
  }
  for (int j = 0; j < 7; ++j)
    if (!(c.robot.q0_rad[j] >= kPandaQMin[j] && c.robot.q0_rad[j] <= kPandaQMax[j]))
      return bad("robot.q0_rad[" + std::to_string(j) + "] within the joint limits", c.robot.q0_rad[j]);
  for (int i = 0; i < 3; ++i)
    if (!(fin(c.scene.position_m[i]) && fin(c.robot.mount_translation_m[i]) && fin(c.robot.mount_rxyz_deg[i])))
      return "scene.target.position_m, robot.mount finite";
  if (!(c.scene.size_m[0] > 0 && c.scene.size_m[1] > 0 && fin(c.scene.size_m[0]) && fin(c.scene.size_m[1])))
    return bad("scene.target.size_m > 0", c.scene.size_m[0]);
  if (!(fin(c.initial.distance_m) && c.initial.distance_m > 0 && fin(c.initial.rx_deg) && fin(c.initial.rz_deg)))
    return bad("initial.* finite, distance > 0", c.initial.distance_m);
  return "";
}
}  // namespace vpprox_test
