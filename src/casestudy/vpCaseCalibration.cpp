// SPDX-License-Identifier: GPL-2.0-or-later
// vpprox_calibrate's engine: plan files read through the project's schema machinery
// (src/common/vpYamlSchema.h), D-optimal plans, their execution on the simulated Panda with the
// true array (hit points m_Si = S_i + delta_i n_Si of eq. (8) seen from the kinematics' fMe), CSV
// logs, and the outputs.
#include <casestudy/vpCaseCalibration.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <random>
#include <sstream>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpRxyzVector.h>

#include <visp_proximity/vpProximityException.h>
#include <visp_proximity/vpProximityPlaneEstimator.h>
#include <visp_proximity/sim/vpPandaPaperScene.h>
#include <visp_proximity/sim/vpRobotPandaSim.h>
#include <visp_proximity/sim/vpSimProximitySensors.h>

#include <casestudy/vpCaseScene.h>
#include <casestudy/vpOutputFile.h>

#include "vpYamlRead.h"

using namespace vpYamlRead;

namespace
{
using vpYamlSchema::Kind;
using vpYamlSchema::Value;
using vpYamlSchema::Where;
const double kDeg = M_PI / 180.0;
// The planner keeps the initial model's hit points this far inside the board's edges: the true rays
// differ from a case-III model's by up to 18 deg in alpha, i.e. up to 0.6 m x tan(18 deg) / 2 on
// the board at the planner's distances, about 10 cm.
const double kPlanMargin = 0.10;

struct PlanLoad {
  const vpCaseConfig *cfg{nullptr};
  vpCalibrationPlan plan;
};
using E = vpYamlSchema::Entry<PlanLoad>;
using PlanSchema = vpYamlSchema::Schema<PlanLoad>;

E entry(std::string path, Kind k, std::string doc)
{
  E e = E::make(std::move(path), k);
  e.doc = std::move(doc);
  return e;
}

PlanSchema makeSchema()
{
  PlanSchema s;
  s.fileDoc = "config/calibration/*.yaml";
  s.add(entry("calibration", Kind::map, "a calibration plan: the array, the initial guess and the poses"));
  {
    E e = entry("calibration.name", Kind::name, "the plan's name (output names)");
    e.set = [](PlanLoad &l, const Value &v, const Where &) { l.plan.name = v.s; };
    s.add(e);
  }
  {
    E e = entry("calibration.case", Kind::integer, "the initial guess: the estimated model of this case of -c");
    e.lo = 1;
    e.hi = 1000;
    e.set = [](PlanLoad &l, const Value &v, const Where &w) {
      std::string ids;
      bool found = false;
      for (const auto &c : l.cfg->cases) {
        found = found || c.id == v.i;
        ids += (ids.empty() ? "" : ", ") + std::to_string(c.id);
      }
      if (!found) w.fail("value " + std::to_string(v.i) + " is not a case of " + l.cfg->source_name + "; allowed: one of " + ids);
      l.plan.caseId = static_cast<int>(v.i);
    };
    s.add(e);
  }
  {
    E e = entry("calibration.array", Kind::name, "the array calibrated: an array name of -c");
    e.set = [](PlanLoad &l, const Value &v, const Where &w) {
      std::string names;
      bool found = false;
      for (const auto &a : l.cfg->arrays) {
        found = found || a.name == v.s;
        names += (names.empty() ? "" : ", ") + a.name;
      }
      if (!found) w.fail("value '" + v.s + "' is not an array of " + l.cfg->source_name + "; allowed: one of " + names);
      l.plan.array = v.s;
    };
    s.add(e);
  }
  {
    E e = entry("calibration.model", Kind::choice, "ring: (alpha_i, r_i, d_i) of eq. (8); general: origin and axis in F_E");
    e.values = {"ring", "general"};
    e.optional("ring");
    e.set = [](PlanLoad &l, const Value &v, const Where &) { l.plan.general = v.s == "general"; };
    s.add(e);
  }
  {
    E e = entry("calibration.range_offsets", Kind::boolean, "estimate a range offset b_i per sensor (then fix r_i or the origin along the axis)");
    e.optional("false");
    e.set = [](PlanLoad &l, const Value &v, const Where &) { l.plan.rangeOffsets = v.b; };
    s.add(e);
  }
  {
    E e = entry("calibration.fixed", Kind::custom, "parameters held at the initial guess (e.g. [r_1, r_2])");
    e.required = false;
    e.allowedDoc = "a list of distinct parameter names (vpProximityCalibration::parameterNames), checked when solving";
    e.defaultDoc = "none";
    e.set = [](PlanLoad &l, const Value &v, const Where &w) {
      if (!v.present) return;
      if (!v.node.IsSequence()) w.fail("is not a list; allowed: a list of parameter names");
      for (const YAML::Node &n : v.node) {
        if (!n.IsScalar()) w.fail("an entry is not a name; allowed: parameter names such as r_1");
        const std::string x = n.as<std::string>();
        if (std::find(l.plan.fixed.begin(), l.plan.fixed.end(), x) != l.plan.fixed.end()) w.fail("'" + x + "' is repeated");
        l.plan.fixed.push_back(x);
      }
    };
    s.add(e);
  }
  s.add(entry("calibration.pose_noise", Kind::map, "noise added to the kinematics' fMe (encoder and model errors)").optional());
  {
    E e = entry("calibration.pose_noise.translation_m", Kind::number, "uniform in [-a, a] on each axis of the position");
    e.range = vpYamlSchema::closed(0.0, 0.1);
    e.unit = "m";
    e.optional("0");
    e.set = [](PlanLoad &l, const Value &v, const Where &) { l.plan.poseNoiseTranslation = v.x; };
    s.add(e);
  }
  {
    E e = entry("calibration.pose_noise.rotation_deg", Kind::number, "uniform in [-a, a] on each component of a rotation vector");
    e.range = vpYamlSchema::closed(0.0, 10.0);
    e.unit = "deg";
    e.optional("0");
    e.set = [](PlanLoad &l, const Value &v, const Where &) { l.plan.poseNoiseRotationDeg = v.x; };
    s.add(e);
  }
  {
    E e = entry("calibration.pose_noise.joint_rad", Kind::number,
                "uniform in [-a, a] on each joint angle the kinematics reads (encoder noise): fMe = FK(q + noise)");
    e.range = vpYamlSchema::closed(0.0, 0.1);
    e.unit = "rad";
    e.optional("0");
    e.set = [](PlanLoad &l, const Value &v, const Where &) { l.plan.poseNoiseJoint = v.x; };
    s.add(e);
  }
  {
    E e = entry("calibration.seed", Kind::integer, "seed of the pose noise (the readings' noise is sensors.seed of -c)");
    e.lo = 0;
    e.hi = 4294967295LL;
    e.optional("1");
    e.set = [](PlanLoad &l, const Value &v, const Where &) { l.plan.seed = static_cast<unsigned int>(v.i); };
    s.add(e);
  }
  {
    E e = entry("calibration.poses", Kind::list, "the poses, in order");
    e.lo = 2;
    e.hi = 10000;
    e.set = [](PlanLoad &l, const Value &v, const Where &) { l.plan.q.resize(v.size); };
    s.add(e);
  }
  {
    E e = E::make("calibration.poses[].q_rad", Kind::numbers);
    e.lo = e.hi = 7;
    e.range = vpYamlSchema::closed(-3.8, 3.8);
    e.unit = "rad";
    e.doc = "the joint configuration (within the Panda's joint limits, checked when run)";
    e.set = [](PlanLoad &l, const Value &v, const Where &w) { l.plan.q.at(w.index(0)) = v.v; };
    s.add(e);
  }
  return s;
}

const PlanSchema &planSchema()
{
  static const PlanSchema s = makeSchema();
  return s;
}

std::string num(double x)
{
  std::ostringstream os;
  os << std::setprecision(17) << x;
  return os.str();
}
std::string fix(double x, int digits = 4)
{
  std::ostringstream os;
  os << std::setprecision(digits) << x;
  return os.str();
}

vpColVector vec(const std::vector<double> &v)
{
  vpColVector out(static_cast<unsigned int>(v.size()));
  for (unsigned int i = 0; i < out.size(); ++i) out[i] = v[i];
  return out;
}

// The board's plane in F_0: normal +z_T, through the origin of F_T.
vpProximityCalibrationPlane boardPlane(const vpHomogeneousMatrix &fMt)
{
  vpProximityCalibrationPlane p;
  for (unsigned int i = 0; i < 3; ++i) p.normal[i] = fMt[i][2];
  p.offset = -(p.normal[0] * fMt[0][3] + p.normal[1] * fMt[1][3] + p.normal[2] * fMt[2][3]);
  return p;
}

// Readings of \p array at fMe against the board rectangle (\p margin inside its edges), or false.
bool predictReadings(const vpProximityArray &array, const vpHomogeneousMatrix &fMe, const vpHomogeneousMatrix &fMt, double w,
                     double h, double maxRange, double margin, vpColVector &delta)
{
  const vpHomogeneousMatrix tMe = fMt.inverse() * fMe;
  delta.resize(array.size());
  for (unsigned int i = 0; i < array.size(); ++i) {
    const vpColVector S = tMe.getRotationMatrix() * array.getSensor(i).getOrigin() + vpColVector(tMe.getTranslationVector());
    const vpColVector a = tMe.getRotationMatrix() * array.getSensor(i).getAxis();
    if (!(a[2] < -0.1)) return false;
    const double s = -S[2] / a[2];
    const double x = S[0] + s * a[0], y = S[1] + s * a[1];
    if (!(s > 0.0 && s < maxRange && std::fabs(x) < 0.5 * w - margin && std::fabs(y) < 0.5 * h - margin)) return false;
    delta[i] = s;
  }
  return true;
}

std::vector<vpCaseSensorExtrinsics> ringsToConfig(const std::vector<vpRingExtrinsics> &r, const vpCaseArrayConfig &a)
{
  std::vector<vpCaseSensorExtrinsics> out;
  for (std::size_t i = 0; i < r.size(); ++i) out.push_back({r[i].r, r[i].d, r[i].alpha, a.sensors[i].ring});
  return out;
}

// The ring parameters nearest a general sensor: alpha from the axis' projection on x-y (on the
// 2 pi branch of the configured \p alphaRef), r the origin's component along it, d its z.
vpCaseSensorExtrinsics nearestRing(const vpThinFieldSensor &s, int ring, double alphaRef)
{
  const vpColVector &n = s.getAxis(), &S = s.getOrigin();
  const double alpha = alphaRef + std::remainder(std::atan2(n[1], n[0]) - alphaRef, 2.0 * M_PI);
  return {S[0] * std::cos(alpha) + S[1] * std::sin(alpha), S[2], alpha, ring};
}
}  // namespace

vpCalibrationPlan loadCalibrationPlanFromString(const std::string &text, const std::string &name, const vpCaseConfig &cfg)
{
  try {
    const YAML::Node doc = parseYaml(text, name);
    const Reader R(name, {});
    PlanLoad l;
    l.cfg = &cfg;
    l.plan.source_name = name;
    l.plan.source_text = text;
    try {
      planSchema().load(R, doc, l);
    } catch (const YAML::Exception &e) {
      throw vpConfigError(name + ": YAML error: " + e.msg);
    }
    return l.plan;
  } catch (const vpYamlSchema::Error &e) {
    throw vpConfigError(e.what());
  }
}

vpCalibrationPlan loadCalibrationPlan(const std::string &path, const vpCaseConfig &cfg)
{
  std::string text;
  try {
    text = readTextFile(path);
  } catch (const vpYamlSchema::Error &e) {
    throw vpConfigError(e.what());
  }
  return loadCalibrationPlanFromString(text, path, cfg);
}

std::string vpCalibrationPlanSchemaMarkdown() { return planSchema().markdown(); }

vpProximityCalibration vpCalibrationOf(const vpCaseConfig &cfg, const vpCalibrationPlan &plan,
                                       const vpProximityCalibrationPlane &initialPlane)
{
  const vpProximityArray initial = vpCaseScene::makeArray(cfg, plan.array, plan.caseId);
  vpProximityCalibration::Options opt;
  opt.model = plan.general ? vpProximityCalibration::GENERAL : vpProximityCalibration::RING;
  opt.rangeOffsets = plan.rangeOffsets;
  opt.fixed = plan.fixed;
  try {
    return vpProximityCalibration(plan.general ? vpProximityArray(initial.getSensors(), initial.getC()) : initial, {initialPlane}, opt);
  } catch (const vpProximityException &ex) {
    throw vpConfigError(plan.source_name + ": key 'calibration.fixed': " + ex.getStringMessage());
  }
}

std::string vpMakeCalibrationPlan(const vpCaseConfig &cfg, const std::string &name, int caseId, const std::string &array,
                                  unsigned int K, unsigned int candidates, unsigned int seed, bool general, bool rangeOffsets)
{
  const vpCaseScene scene(cfg, true);
  vpCalibrationPlan plan;
  plan.name = name;
  plan.caseId = caseId;
  plan.array = array;
  plan.general = general;
  plan.rangeOffsets = rangeOffsets;
  const vpProximityArray initial = vpCaseScene::makeArray(cfg, array, caseId);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> Ud(0.25, 0.6), Ut(-32.0, 32.0), Uo(-0.10, 0.10);
  vpColVector q0(7);
  for (unsigned int j = 0; j < 7; ++j) q0[j] = cfg.robot.q0_rad[j];
  std::vector<vpProximityCalibrationSample> cand;
  std::vector<vpColVector> candQ;
  for (unsigned int tries = 0; cand.size() < candidates && tries < 20 * candidates; ++tries) {
    const vpHomogeneousMatrix fMe0 = vpPandaPaperScene::initialPose(scene.fMe_desired(), cfg.desired_distance_m, Ud(rng),
                                                                   Ut(rng) * kDeg, Ut(rng) * kDeg);
    // board offsets along x_E, z_E of the desired pose (in the board's plane)
    const vpHomogeneousMatrix shift(vpTranslationVector(Uo(rng), 0.0, Uo(rng)), vpRotationMatrix());
    const vpHomogeneousMatrix fMe = scene.fMe_desired() * shift * scene.fMe_desired().inverse() * fMe0;
    vpColVector q, delta;
    if (!predictReadings(initial, fMe, scene.fMt(), scene.targetWidth(), scene.targetHeight(), cfg.sensors.max_range_m, kPlanMargin, delta))
      continue;
    if (!scene.model().inverseKinematics(scene.flMe(), fMe, q0, q) || !scene.model().withinLimits(q)) continue;
    vpProximityCalibrationSample s;
    s.fMe = scene.model().get_fMflange(q) * scene.flMe();
    if (!predictReadings(initial, s.fMe, scene.fMt(), scene.targetWidth(), scene.targetHeight(), cfg.sensors.max_range_m, kPlanMargin, s.delta))
      continue;
    cand.push_back(s);
    candQ.push_back(q);
  }
  if (cand.size() < K)
    throw vpConfigError("vpprox_calibrate plan: only " + std::to_string(cand.size()) + " reachable candidate poses with every ray on "
                        "the board, " + std::to_string(K) + " asked (-k)");
  plan.source_name = "plan";
  const std::vector<unsigned int> chosen = vpCalibrationOf(cfg, plan, boardPlane(scene.fMt())).selectDOptimal(cand, K);
  std::ostringstream os;
  os << "# SPDX-License-Identifier: GPL-2.0-or-later\n"
     << "# Calibration plan (docs/calibration.md): " << K << " poses chosen D-optimally (greedy log det J^T J at the initial\n"
     << "# guess) among " << cand.size() << " reachable candidates (seed " << seed << ") in front of the board of " << cfg.source_name
     << ".\n# Generated by: vpprox_calibrate plan -c " << cfg.source_name << " --case " << caseId << " --array " << array << " -k " << K
     << " --candidates " << candidates << " --seed " << seed << (general ? " --general" : "") << (rangeOffsets ? " --range-offsets" : "")
     << "\ncalibration:\n  name: " << name << "\n  case: " << caseId << "\n  array: " << array << "\n  model: "
     << (general ? "general" : "ring") << "\n  range_offsets: " << (rangeOffsets ? "true" : "false") << "\n  seed: 1\n  poses:\n";
  for (unsigned int c : chosen) {
    os << "    - q_rad: [";
    for (unsigned int j = 0; j < 7; ++j) os << (j ? ", " : "") << std::setprecision(10) << candQ[c][j];
    os << "]\n";
  }
  return os.str();
}

namespace
{
vpCalibrationOutcome solveFrom(const vpCaseConfig &cfg, const vpCalibrationPlan &plan,
                               const std::vector<vpProximityCalibrationSample> &samples)
{
  if (samples.empty()) throw vpConfigError(plan.source_name + ": no sample");
  // initial plane: fitted to the first sample's hit points with the initial model, in F_0
  const vpProximityArray initial = vpCaseScene::makeArray(cfg, plan.array, plan.caseId);
  const vpProximityPlaneFit fit = vpProximityPlaneEstimator(initial).estimate(samples[0].delta);
  vpProximityCalibrationPlane p0;
  p0.normal = samples[0].fMe.getRotationMatrix() * fit.normal;
  p0.offset = fit.distance - vpColVector::dotProd(p0.normal, vpColVector(samples[0].fMe.getTranslationVector()));
  const vpProximityCalibration calib = vpCalibrationOf(cfg, plan, p0);
  vpCalibrationOutcome out;
  out.arrayName = plan.array;
  out.samples = samples;
  out.result = calib.solve(samples);
  const vpCaseArrayConfig &a = cfg.array(plan.array);
  out.initial = cfg.caseById(plan.caseId).estimatedExtrinsics(a);
  if (plan.general)
    for (std::size_t i = 0; i < out.result.sensors.size(); ++i) out.calibrated.push_back(nearestRing(out.result.sensors[i], a.sensors[i].ring, a.sensors[i].alpha));
  else
    out.calibrated = ringsToConfig(out.result.rings, a);
  calib.calibratedArray(out.result);  // refuses an estimate that is not a valid array
  return out;
}
}  // namespace

vpCalibrationOutcome vpRunCalibration(const vpCaseConfig &cfg, const vpCalibrationPlan &plan)
{
  const vpCaseScene scene(cfg, true);
  const vpProximityArray truth = vpCaseScene::makeArray(cfg, plan.array, 0);
  vpRobotPandaSim sim(scene.model(), scene.robotParams());
  sim.set_flMe(scene.flMe());
  sim.setTarget(scene.fMt(), scene.targetWidth(), scene.targetHeight());
  const vpSimProximitySensors sensors(truth, scene.sensorParams());
  // One sample per pose, taken at once (the robot is teleported: no simulated time passes), with
  // the sensors' noise U[-a, a] drawn here from sensors.seed, one draw per sensor per pose.
  std::mt19937 noise(cfg.sensors.seed);
  std::uniform_real_distribution<double> Un(-cfg.sensors.noise_amplitude_m, cfg.sensors.noise_amplitude_m);
  std::mt19937 rng(plan.seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<vpProximityCalibrationSample> samples;
  for (std::size_t k = 0; k < plan.q.size(); ++k) {
    const vpColVector q = vec(plan.q[k]);
    if (!scene.model().withinLimits(q))
      throw vpConfigError(plan.source_name + ": key 'calibration.poses[" + std::to_string(k) + "].q_rad': outside the Panda's joint limits");
    sim.setPosition(q);
    const vpSimProximityScan scan = sensors.sampleNow(sim);
    std::optional<vpColVector> m = scan.trueVector();
    if (m && !scan.allHit()) m.reset();
    if (m)
      for (unsigned int i = 0; i < m->size(); ++i) (*m)[i] += Un(noise);
    if (!m)
      throw vpConfigError(plan.source_name + ": key 'calibration.poses[" + std::to_string(k) + "]': a sensor ray misses the board or is out "
                          "of range at this pose (every ray must hit)");
    vpProximityCalibrationSample s;
    sim.get_fMe(s.fMe);
    s.delta = *m;
    if (plan.poseNoiseJoint > 0.0) {  // the kinematics of what the encoders read
      vpColVector qn = q;
      for (unsigned int j = 0; j < 7; ++j) qn[j] += plan.poseNoiseJoint * U(rng);
      s.fMe = scene.model().get_fMflange(qn) * scene.flMe();
    }
    if (plan.poseNoiseTranslation > 0.0 || plan.poseNoiseRotationDeg > 0.0) {
      vpColVector v(6);
      for (unsigned int j = 0; j < 3; ++j) v[j] = plan.poseNoiseTranslation * U(rng);
      for (unsigned int j = 3; j < 6; ++j) v[j] = plan.poseNoiseRotationDeg * kDeg * U(rng);
      s.fMe = s.fMe * vpExponentialMap::direct(v, 1.0);
    }
    samples.push_back(s);
  }
  vpCalibrationOutcome out = solveFrom(cfg, plan, samples);
  out.truth = cfg.array(plan.array).sensors;
  out.truePlane = boardPlane(scene.fMt());
  out.hasTruth = true;
  return out;
}

vpCalibrationOutcome vpSolveCalibration(const vpCaseConfig &cfg, const vpCalibrationPlan &plan,
                                        const std::vector<vpProximityCalibrationSample> &samples)
{
  return solveFrom(cfg, plan, samples);
}

std::vector<vpProximityCalibrationSample> vpReadCalibrationLog(const std::string &path, const vpCaseConfig &cfg, unsigned int n)
{
  std::ifstream in(path);
  if (!in) throw vpConfigError(path + ": cannot be read");
  std::string line;
  if (!std::getline(in, line)) throw vpConfigError(path + ": empty (a header line is expected)");
  std::vector<std::string> head;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) head.push_back(c);
  }
  std::string joints = "t", pose = "t";
  for (int j = 1; j <= 7; ++j) joints += ",q" + std::to_string(j);
  for (const char *c : {"r11", "r12", "r13", "r21", "r22", "r23", "r31", "r32", "r33", "tx", "ty", "tz"}) pose += std::string(",") + c;
  std::string readings;
  for (unsigned int i = 1; i <= n; ++i) readings += ",d" + std::to_string(i);
  const bool byJoints = line == joints + readings, byPose = line == pose + readings;
  if (!byJoints && !byPose)
    throw vpConfigError(path + ": line 1: header '" + line + "'; allowed: '" + joints + readings + "' or '" + pose + readings + "'");
  std::optional<vpCaseScene> scene;
  if (byJoints) scene.emplace(cfg, true);
  std::vector<vpProximityCalibrationSample> out;
  for (int ln = 2; std::getline(in, line); ++ln) {
    if (line.empty()) continue;
    std::vector<double> v;
    std::stringstream ss(line);
    std::string c;
    for (int col = 1; std::getline(ss, c, ','); ++col) {
      char *end = nullptr;
      const double x = std::strtod(c.c_str(), &end);
      if (c.empty() || end != c.c_str() + c.size() || !std::isfinite(x))
        throw vpConfigError(path + ": line " + std::to_string(ln) + ", column " + std::to_string(col) + " (" + head[static_cast<size_t>(col - 1 < static_cast<int>(head.size()) ? col - 1 : 0)] +
                            "): '" + c + "' is not a finite number (a missing reading is refused: every ray must hit)");
      v.push_back(x);
    }
    if (v.size() != head.size())
      throw vpConfigError(path + ": line " + std::to_string(ln) + ": " + std::to_string(v.size()) + " values, " + std::to_string(head.size()) + " expected");
    vpProximityCalibrationSample s;
    std::size_t o = 1;
    if (byJoints) {
      vpColVector q(7);
      for (unsigned int j = 0; j < 7; ++j) q[j] = v[o++];
      if (!scene->model().withinLimits(q)) throw vpConfigError(path + ": line " + std::to_string(ln) + ": q outside the Panda's joint limits");
      s.fMe = scene->model().get_fMflange(q) * scene->flMe();
    } else {
      vpRotationMatrix R;
      for (unsigned int r = 0; r < 3; ++r)
        for (unsigned int cc = 0; cc < 3; ++cc) R[r][cc] = v[o++];
      if (!R.isARotationMatrix(1e-6)) throw vpConfigError(path + ": line " + std::to_string(ln) + ": r11..r33 is not a rotation (tolerance 1e-6)");
      const vpTranslationVector t(v[o], v[o + 1], v[o + 2]);
      o += 3;
      s.fMe = vpHomogeneousMatrix(t, R);
    }
    s.delta.resize(n);
    for (unsigned int i = 0; i < n; ++i) s.delta[i] = v[o++];
    out.push_back(s);
  }
  return out;
}

std::string vpCalibratedArrayYaml(const vpCaseConfig &cfg, const vpCalibrationOutcome &out)
{
  const vpCaseArrayConfig &a = cfg.array(out.arrayName);
  std::ostringstream os;
  os << "# Calibrated array (vpprox_calibrate), in the format of arrays: of " << cfg.source_name << ".\n"
     << "# Residual RMS " << fix(out.result.residualRms * 1e3) << " mm over " << out.samples.size() << " poses.\n"
     << "arrays:\n  " << a.name << ":\n    sensors:\n";
  for (const vpCaseSensorExtrinsics &s : out.calibrated)
    os << "      - {r: " << num(s.r) << ", d: " << num(s.d) << ", alpha_deg: " << num(s.alpha / kDeg) << ", ring: " << s.ring << "}\n";
  if (!a.C.empty()) {
    os << "    C:\n";
    for (const auto &row : a.C) {
      os << "      - [";
      for (std::size_t j = 0; j < row.size(); ++j) os << (j ? ", " : "") << num(row[j]);
      os << "]\n";
    }
  }
  return os.str();
}

void vpWriteCalibrationOutputs(const std::string &dir, const vpCaseConfig &cfg, const vpCalibrationOutcome &out)
{
  const vpProximityCalibration::Result &r = out.result;
  {
    vpAtomicFile f(dir + "/calibrated_array.yaml");
    f.write(vpCalibratedArrayYaml(cfg, out));
    f.commit();
  }
  std::ostringstream os;
  os << "# Calibration of array '" << out.arrayName << "'\n\n"
     << "Poses: " << out.samples.size() << "; residual RMS " << fix(r.residualRms * 1e3) << " mm; sigma " << fix(r.sigma * 1e3)
     << " mm; Levenberg-Marquardt iterations " << r.iterations << " (status " << r.status << ").\n\n"
     << "| parameter | estimate | std dev |\n|---|---|---|\n";
  for (std::size_t k = 0; k < r.names.size(); ++k) {
    const std::string &nm = r.names[k];
    const bool angle = nm.rfind("alpha_", 0) == 0 || nm.find(".u") != std::string::npos || nm.find(".v") != std::string::npos;
    double value = r.parameters[static_cast<unsigned int>(k)];
    if (nm.rfind("alpha_", 0) == 0) value = r.rings[std::stoul(nm.substr(6)) - 1].alpha / kDeg;
    os << "| " << nm << (angle ? " (deg)" : " (m)") << " | " << fix(value, 6) << " | "
       << fix(r.stdDev[static_cast<unsigned int>(k)] / (angle ? kDeg : 1.0), 3) << " |\n";
  }
  os << "\nSingular values of the column-scaled Jacobian at the solution:";
  for (unsigned int k = 0; k < r.singularValues.size(); ++k) os << " " << fix(r.singularValues[k], 3);
  os << "\n\nWeakest combination: " << r.weakest << "\n";
  os << "\n| sensor | initial alpha (deg), r, d (m) | calibrated | ";
  if (out.hasTruth) os << "true | error alpha (deg), r, d (mm) |\n|---|---|---|---|---|\n";
  else os << "\n|---|---|---|\n";
  for (std::size_t i = 0; i < out.calibrated.size(); ++i) {
    const auto &c = out.calibrated[i], &s = out.initial[i];
    os << "| " << i + 1 << " | " << fix(s.alpha / kDeg, 6) << ", " << fix(s.r, 5) << ", " << fix(s.d, 5) << " | " << fix(c.alpha / kDeg, 6)
       << ", " << fix(c.r, 5) << ", " << fix(c.d, 5) << " | ";
    if (out.hasTruth) {
      const auto &t = out.truth[i];
      os << fix(t.alpha / kDeg, 6) << ", " << fix(t.r, 5) << ", " << fix(t.d, 5) << " | " << fix((c.alpha - t.alpha) / kDeg, 3) << ", "
         << fix((c.r - t.r) * 1e3, 3) << ", " << fix((c.d - t.d) * 1e3, 3) << " |\n";
    } else
      os << "\n";
  }
  if (out.hasTruth) {
    const double ang = std::acos(std::min(1.0, vpColVector::dotProd(r.planes[0].normal, out.truePlane.normal))) / kDeg;
    os << "\nPlane: normal error " << fix(ang, 3) << " deg, offset error " << fix((r.planes[0].offset - out.truePlane.offset) * 1e3, 3) << " mm.\n";
  }
  if (out.hasTruth) {
    // One row of numbers against the truth (the study of docs/calibration.md reads it); the GENERAL
    // model's errors are those of its nearest rings, its ring std devs 0 (not parameters of it).
    double ea = 0.0, er = 0.0, ed = 0.0, sa = 0.0, sr = 0.0, sd = 0.0;
    for (std::size_t i = 0; i < out.calibrated.size(); ++i) {
      ea = std::max(ea, std::fabs(std::remainder(out.calibrated[i].alpha - out.truth[i].alpha, 2.0 * M_PI)) / kDeg);
      er = std::max(er, std::fabs(out.calibrated[i].r - out.truth[i].r));
      ed = std::max(ed, std::fabs(out.calibrated[i].d - out.truth[i].d));
    }
    for (std::size_t k = 0; k < r.names.size(); ++k) {
      const double sdev = r.stdDev[static_cast<unsigned int>(k)];
      if (r.names[k].rfind("alpha_", 0) == 0) sa = std::max(sa, sdev / kDeg);
      if (r.names[k].rfind("r_", 0) == 0) sr = std::max(sr, sdev);
      if (r.names[k].rfind("d_", 0) == 0) sd = std::max(sd, sdev);
    }
    const double ang = std::acos(std::min(1.0, vpColVector::dotProd(r.planes[0].normal, out.truePlane.normal))) / kDeg;
    std::ostringstream cs;
    cs << "array,poses,residual_rms_m,sigma_m,max_alpha_error_deg,max_r_error_m,max_d_error_m,max_alpha_std_deg,max_r_std_m,"
          "max_d_std_m,plane_normal_error_deg,plane_offset_error_m\n"
       << out.arrayName << "," << out.samples.size() << "," << num(r.residualRms) << "," << num(r.sigma) << "," << num(ea) << ","
       << num(er) << "," << num(ed) << "," << num(sa) << "," << num(sr) << "," << num(sd) << "," << num(ang) << ","
       << num(std::fabs(r.planes[0].offset - out.truePlane.offset)) << "\n";
    vpAtomicFile f(dir + "/summary.csv");
    f.write(cs.str());
    f.commit();
  }
  {
    vpAtomicFile f(dir + "/report.md");
    f.write(os.str());
    f.commit();
  }
  {
    std::ostringstream cs;
    const unsigned int n = out.samples.empty() ? 0 : out.samples[0].delta.size();
    cs << "t,r11,r12,r13,r21,r22,r23,r31,r32,r33,tx,ty,tz";
    for (unsigned int i = 1; i <= n; ++i) cs << ",d" << i;
    cs << "\n";
    for (std::size_t k = 0; k < out.samples.size(); ++k) {
      const auto &s = out.samples[k];
      cs << k;
      for (unsigned int a = 0; a < 3; ++a)
        for (unsigned int b = 0; b < 3; ++b) cs << "," << num(s.fMe[a][b]);
      for (unsigned int a = 0; a < 3; ++a) cs << "," << num(s.fMe[a][3]);
      for (unsigned int i = 0; i < n; ++i) cs << "," << num(s.delta[i]);
      cs << "\n";
    }
    vpAtomicFile f(dir + "/samples.csv");
    f.write(cs.str());
    f.commit();
  }
}
