// SPDX-License-Identifier: GPL-2.0-or-later
// Convergence domains of a case (vpprox_domain): see vpCaseDomain.h. The domain file is read
// through the project's schema machinery (src/common/vpYamlSchema.h).
#include <casestudy/vpCaseDomain.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <thread>

#include <visp_proximity/vpProximityException.h>
#include <visp_proximity/version.h>

#include <casestudy/vpCaseDynamics.h>
#include <casestudy/vpCasePrediction.h>
#include <casestudy/vpCaseRunner.h>
#include <casestudy/vpCaseScene.h>
#include <casestudy/vpOutputFile.h>

#include "vpYamlRead.h"
#include <casestudy/vpNumberText.h>

using namespace vpYamlRead;

namespace
{
using vpYamlSchema::Kind;
using vpYamlSchema::Value;
using vpYamlSchema::Where;
using Cert = vpProximityCertificate;

const std::vector<std::string> kBudgetNames{"theta_deg", "alpha_offset_deg", "r_scale", "d_scale"};

struct DomainLoad {
  const vpCaseConfig *cfg{nullptr};
  vpDomainSpec spec;
};
using E = vpYamlSchema::Entry<DomainLoad>;
using DomainSchema = vpYamlSchema::Schema<DomainLoad>;

E entry(std::string path, Kind k, std::string doc)
{
  E e = E::make(std::move(path), k);
  e.doc = std::move(doc);
  return e;
}
// A [lo, hi] pair of numbers in \p r with lo <= hi (lo < hi when \p strict).
E rangeEntry(std::string path, vpYamlSchema::Range r, std::string unit, std::string doc, bool strict,
             std::function<Cert::Range &(DomainLoad &)> ref)
{
  E e = E::make(std::move(path), Kind::numbers);
  e.lo = e.hi = 2;
  e.range = r;
  e.unit = std::move(unit);
  e.doc = std::move(doc);
  e.allowedDoc = strict ? "[lo, hi] with lo < hi" : "[lo, hi] with lo <= hi";
  e.set = [ref, strict](DomainLoad &l, const Value &v, const Where &w) {
    if (strict ? !(v.v[0] < v.v[1]) : !(v.v[0] <= v.v[1]))
      w.fail("[" + fmtNum(v.v[0]) + ", " + fmtNum(v.v[1]) + "]: allowed: [lo, hi] with lo " + (strict ? "<" : "<=") +
             " hi");
    ref(l) = {v.v[0], v.v[1]};
  };
  return e;
}

DomainSchema makeSchema()
{
  DomainSchema s;
  s.fileDoc = "config/domains/*.yaml";
  s.add(entry("domain", Kind::map, "the domain: the case, its arrays and laws, the region of initial planes"));
  {
    E e = entry("domain.case", Kind::integer, "the case (its errors and normal reading): the id of a case of -c");
    e.lo = 1;
    e.hi = 1000;
    e.set = [](DomainLoad &l, const Value &v, const Where &w) {
      bool found = false;
      std::string ids;
      for (const auto &c : l.cfg->cases) {
        found = found || c.id == v.i;
        ids += (ids.empty() ? "" : ", ") + std::to_string(c.id);
      }
      if (!found) w.fail("value " + std::to_string(v.i) + " is not a case of " + l.cfg->source_name + "; allowed: one of " + ids);
      l.spec.caseId = static_cast<int>(v.i);
    };
    s.add(e);
  }
  {
    E e = entry("domain.arrays", Kind::custom, "the arrays");
    e.required = false;
    e.defaultDoc = "every array of the configuration";
    e.allowedDoc = "a list of array names of the configuration, each at most once";
    e.set = [](DomainLoad &l, const Value &v, const Where &w) { l.spec.arrays = readArraysOrAll(*l.cfg, v, w); };
    s.add(e);
  }
  {
    E e = entry("domain.laws", Kind::custom, "the laws");
    e.required = false;
    e.values = lawNames();
    e.defaultDoc = "`control.laws` of the configuration";
    e.allowedDoc = "1 or 2 of classical, new, no repeats";
    e.set = [](DomainLoad &l, const Value &v, const Where &w) {
      l.spec.laws = v.present ? readLawList(w.R, v.node, w.path) : l.cfg->control.laws;
    };
    s.add(e);
  }
  s.add(entry("domain.region", Kind::map,
              "the box of initial planes (the plane n . p + D = 0 in F_E, n = R^T (0,1,0), R = Rxyz(rx, 0, rz), "
              "as the keys initial.*); it must contain the goal (desired.distance_m, 0, 0)"));
  s.add(rangeEntry("domain.region.distance_m", vpYamlSchema::closed(1e-3, 10.0), "m", "the initial distance D", true,
                   [](DomainLoad &l) -> Cert::Range & { return l.spec.region.distance_m; }));
  s.add(rangeEntry("domain.region.rx_deg", vpYamlSchema::closed(-80.0, 80.0), "deg", "the tilt rx", true,
                   [](DomainLoad &l) -> Cert::Range & { return l.spec.region.rx_deg; }));
  s.add(rangeEntry("domain.region.rz_deg", vpYamlSchema::closed(-80.0, 80.0), "deg", "the tilt rz", true,
                   [](DomainLoad &l) -> Cert::Range & { return l.spec.region.rz_deg; }));
  {
    E e = E::make("domain.samples", Kind::numbers);
    e.lo = e.hi = 3;
    e.range = vpYamlSchema::closed(2, 256);
    e.doc = "the sampled domain's grid: values of distance, rx, rz (edges included)";
    e.allowedDoc = "integers";
    e.optional("[16, 16, 16]");
    e.set = [](DomainLoad &l, const Value &v, const Where &w) {
      for (int k = 0; k < 3; ++k) {
        if (v.v[k] != std::floor(v.v[k])) w.fail("value " + fmtNum(v.v[k]) + " is not an integer; allowed: integers in [2, 256]");
        l.spec.samples[k] = static_cast<int>(v.v[k]);
      }
    };
    s.add(e);
  }
  s.add(entry("domain.certificate", Kind::map, "the certificate's search").optional());
  {
    E e = E::make("domain.certificate.elongations", Kind::numbers);
    e.lo = 1;
    e.hi = 8;
    e.range = vpYamlSchema::closed(1.0, 1000.0);
    e.doc = "shapes of V tried (1: the Lyapunov equation's P; k: level sets stretched k times along the "
            "approach direction); the one certifying the initial pose, else the largest reach, is kept";
    e.optional("[1]");
    e.set = [](DomainLoad &l, const Value &v, const Where &) { l.spec.elongations = v.v; };
    s.add(e);
  }
  {
    E e = entry("domain.certificate.max_boxes", Kind::integer, "boxes evaluated at most per certificate");
    e.lo = 1;
    e.hi = 100000000;
    e.optional("200000");
    e.set = [](DomainLoad &l, const Value &v, const Where &) { l.spec.maxBoxes = v.i; };
    s.add(e);
  }
  s.add(entry("domain.errors", Kind::map,
              "a model-error box: the certificate then holds for every model in it (robust); without it, the case's own "
              "errors")
            .optional());
  s.add(rangeEntry("domain.errors.theta_deg", vpYamlSchema::closed(-80.0, 80.0), "deg", "the normal error theta", false,
                   [](DomainLoad &l) -> Cert::Range & {
                     l.spec.robust = true;
                     return l.spec.errors.theta_deg;
                   })
            .optional("[0, 0]"));
  s.add(rangeEntry("domain.errors.alpha_offset_deg", vpYamlSchema::closed(-60.0, 60.0), "deg",
                   "the ring angle offset a: +a on ring 1, -a on ring 2 (Tables II, III)", false,
                   [](DomainLoad &l) -> Cert::Range & {
                     l.spec.robust = true;
                     return l.spec.errors.alpha_offset_deg;
                   })
            .optional("[0, 0]"));
  s.add(rangeEntry("domain.errors.r_scale", vpYamlSchema::closed(0.2, 5.0), "-", "the scale of every r", false,
                   [](DomainLoad &l) -> Cert::Range & {
                     l.spec.robust = true;
                     return l.spec.errors.r_scale;
                   })
            .optional("[1, 1]"));
  s.add(rangeEntry("domain.errors.d_scale", vpYamlSchema::closed(0.2, 5.0), "-", "the scale of every d", false,
                   [](DomainLoad &l) -> Cert::Range & {
                     l.spec.robust = true;
                     return l.spec.errors.d_scale;
                   })
            .optional("[1, 1]"));
  s.add(entry("domain.budget", Kind::map,
              "error budgets: per parameter alone (the others exact), the largest error the certificate and the "
              "sampled domain accept from the initial pose")
            .optional());
  {
    E e = entry("domain.budget.parameters", Kind::custom, "the parameters");
    e.values = kBudgetNames;
    e.allowedDoc = "a list of 1 to 4 of theta_deg, alpha_offset_deg, r_scale, d_scale, no repeats";
    e.set = [](DomainLoad &l, const Value &v, const Where &w) {
      if (!v.present) return;
      l.spec.budget = true;
      l.spec.budgetParameters = readNameList(w.R, v.node, w.path, kBudgetNames, "budget parameters", "parameter");
    };
    s.add(e);
  }
  {
    E e = E::make("domain.budget.max", Kind::numbers);
    e.lo = e.hi = 4;
    e.elementRanges = {vpYamlSchema::closed(0.1, 80.0), vpYamlSchema::closed(0.1, 60.0), vpYamlSchema::closed(0.01, 0.8),
                       vpYamlSchema::closed(0.01, 0.8)};
    e.doc = "the largest deviation searched: theta (deg), alpha offset (deg), |r scale - 1|, |d scale - 1|";
    e.optional("[60, 30, 0.5, 0.5]");
    e.set = [](DomainLoad &l, const Value &v, const Where &) {
      for (int k = 0; k < 4; ++k) l.spec.budgetMax[k] = v.v[k];
    };
    s.add(e);
  }
  {
    E e = entry("domain.budget.steps", Kind::integer, "bisection steps of the certified budget");
    e.lo = 1;
    e.hi = 20;
    e.optional("6");
    e.set = [](DomainLoad &l, const Value &v, const Where &) { l.spec.budgetSteps = static_cast<int>(v.i); };
    s.add(e);
  }
  {
    E e = entry("domain.budget.samples", Kind::integer, "values of the sampled budget, evenly spaced in [0, max]");
    e.lo = 2;
    e.hi = 200;
    e.optional("12");
    e.set = [](DomainLoad &l, const Value &v, const Where &) { l.spec.budgetSamples = static_cast<int>(v.i); };
    s.add(e);
  }
  s.rules.push_back(vpYamlSchema::Rule<DomainLoad>{
      "the region contains the goal (desired.distance_m, 0, 0) strictly inside",
      [](const Reader &R, const YAML::Node &doc, DomainLoad &l) {
        const Cert::Region &g = l.spec.region;
        const double D = l.cfg->desired_distance_m;
        if (!(g.distance_m.lo < D && D < g.distance_m.hi && g.rx_deg.lo < 0 && 0 < g.rx_deg.hi && g.rz_deg.lo < 0 &&
              0 < g.rz_deg.hi))
          R.fail(vpYamlSchema::nodeAt(doc, "domain.region"), "domain.region",
                 "does not contain the goal (distance " + fmtNum(D) + " m from desired.distance_m, rx 0, rz 0) strictly "
                 "inside; allowed: distance_m lo < " + fmtNum(D) + " < hi, rx_deg and rz_deg lo < 0 < hi");
      }});
  return s;
}

const DomainSchema &domainSchema()
{
  static const DomainSchema s = makeSchema();
  return s;
}

std::string num(double x) { return vpNumberText(x); }
// Meaningful digits for summaries (the CSV keeps round-trip digits).
std::string fix(double x, int digits = 4)
{
  if (!std::isfinite(x)) return x > 0 ? "inf" : "-";
  std::ostringstream os;
  os << std::setprecision(digits) << x;
  return os.str();
}

const char *statusName(vpProximityPlaneDynamics::Status s) { return toString(toRunStatus(s)); }

// The initial plane on the segment x* + s (x0 - x*).
void onSegment(const vpCaseConfig &cfg, double s, double &D, double &rx, double &rz)
{
  D = cfg.desired_distance_m + s * (cfg.initial.distance_m - cfg.desired_distance_m);
  rx = s * cfg.initial.rx_deg;
  rz = s * cfg.initial.rz_deg;
}
// The largest s in [0, 1] (to 1e-3) such that the segment point is certified (V < c is checked
// at 1000 points of the segment; V is continuous, the reach is the first exit).
double reachOf(const vpCaseConfig &cfg, const Cert::Problem &pb, const Cert::Result &r)
{
  if (r.outcome != Cert::CERTIFIED) return 0.0;
  double last = 0.0;
  for (int k = 1; k <= 1000; ++k) {
    double D, rx, rz;
    onSegment(cfg, k / 1000.0, D, rx, rz);
    if (!r.contains(pb, D, rx, rz)) break;
    last = k / 1000.0;
  }
  return last;
}

vpPlane planeOf(double D, double rx, double rz)
{
  const Eigen::Vector3d n = Cert::planeNormal(rx, rz);
  return vpPlane(n(0), n(1), n(2), D);
}

// The reduced dynamics (unbounded plane) with the problem's model: the case's settings with the
// estimated array, theta of the model error values given.
vpProximityPlaneDynamicsSettings settingsFor(const vpCaseConfig &cfg, int caseId, const std::string &array, vpCaseLaw law,
                                             const Cert::Problem &pb, double th, double ao, double rs, double ds)
{
  vpProximityPlaneDynamicsSettings s = vpCaseDynamicsSettings(cfg, caseId, array, law, false);
  std::vector<vpRingExtrinsics> ex = pb.trueArray.getExtrinsics();
  for (std::size_t j = 0; j < ex.size(); ++j) {
    const double sign = pb.alphaOffsetSign.empty() ? (ex[j].d >= 0.0 ? 1.0 : -1.0) : pb.alphaOffsetSign[j];
    ex[j].alpha += ao * sign * M_PI / 180.0;
    ex[j].r *= rs;
    ex[j].d *= ds;
  }
  s.estArray = pb.trueArray.withExtrinsics(ex);
  s.theta = th * M_PI / 180.0;
  s.trackStability = false;
  s.endOnConvergence = true;
  return s;
}
}  // namespace

vpDomainSpec loadDomainFromString(const std::string &text, const std::string &name, const vpCaseConfig &cfg)
{
  try {
    const YAML::Node doc = parseYaml(text, name);
    const Reader R(name, {});
    DomainLoad l;
    l.cfg = &cfg;
    l.spec.source_name = name;
    l.spec.source_text = text;
    try {
      domainSchema().load(R, doc, l);
    } catch (const YAML::Exception &e) {
      throw vpConfigError(name + ": YAML error: " + e.msg);
    }
    return l.spec;
  } catch (const vpYamlSchema::Error &e) {
    throw vpConfigError(e.what());
  }
}

vpDomainSpec loadDomain(const std::string &path, const vpCaseConfig &cfg)
{
  std::string text;
  try {
    text = readTextFile(path);
  } catch (const vpYamlSchema::Error &e) {
    throw vpConfigError(e.what());
  }
  return loadDomainFromString(text, path, cfg);
}

std::string vpDomainSchemaMarkdown() { return domainSchema().markdown(); }

vpProximityCertificate::Problem vpCaseCertificateProblem(const vpCaseConfig &cfg, int caseId, const std::string &arrayName,
                                                         vpCaseLaw law)
{
  const vpCaseDefinition &c = cfg.caseById(caseId);
  const vpCaseArrayConfig &a = cfg.array(arrayName);
  const std::string where = cfg.source_name + ": ";
  if (c.normal_estimate != vpNormalEstimate::rotatedTrue && c.normal_estimate != vpNormalEstimate::fixedDesired)
    throw vpConfigError(where + "key 'cases[id=" + std::to_string(caseId) + "].normal_estimate': " +
                        toString(c.normal_estimate) +
                        " is not a function of the plane's coordinates alone; allowed for a certificate: rotated_true, "
                        "fixed_desired");
  if (cfg.control.command != vpCaseCommand::twist)
    throw vpConfigError(where + "key 'control.command': joint_velocities makes the twist depend on the arm; allowed "
                                "for a certificate: twist");
  Cert::Problem pb;
  pb.trueArray = vpCaseScene::makeArray(a, a.sensors);
  pb.law = law == vpCaseLaw::classical ? vpServoProximity::CLASSICAL_PSEUDO_INVERSE
                                       : vpServoProximity::NEW_GENERALIZED_INVERSE;
  pb.interaction = cfg.control.interaction == vpCaseInteraction::desired ? vpServoProximity::DESIRED
                                                                          : vpServoProximity::CURRENT;
  pb.reading = c.normal_estimate == vpNormalEstimate::rotatedTrue ? Cert::ROTATED_TRUE : Cert::FIXED_DESIRED;
  pb.lambda = cfg.control.lambda;
  pb.desiredDistance = cfg.desired_distance_m;
  pb.maxRange = cfg.sensors.max_range_m;
  for (const vpCaseArrayConfig &ea : c.estimated_arrays)
    if (ea.name == arrayName)
      throw vpConfigError(cfg.source_name + ": key 'cases[id=" + std::to_string(caseId) + "].estimated_array_file': the "
                          "certificate takes the model errors as offsets and scales (model_errors), not an estimated "
                          "array file (array '" + arrayName + "')");
  const vpCaseModelError me = c.modelError(arrayName, a.sensors.size());
  double amax = 0.0;
  for (double o : me.alpha_offset_deg) amax = std::max(amax, std::fabs(o));
  if (amax > 0.0) {
    pb.alphaOffsetSign.clear();
    for (double o : me.alpha_offset_deg) pb.alphaOffsetSign.push_back(o / amax);
  }
  pb.errors.theta_deg = {c.normal_error_deg, c.normal_error_deg};
  pb.errors.alpha_offset_deg = {amax, amax};
  pb.errors.r_scale = {me.r_scale, me.r_scale};
  pb.errors.d_scale = {me.d_scale, me.d_scale};
  return pb;
}

vpDomainResult vpRunDomain(const vpCaseConfig &cfg, const vpDomainSpec &spec, const std::string &array, vpCaseLaw law,
                           unsigned int jobs, const std::function<void(long, long)> &progress,
                           const std::atomic<bool> *interrupt)
{
  vpDomainResult out;
  out.array = array;
  out.law = law;
  out.problem = vpCaseCertificateProblem(cfg, spec.caseId, array, law);
  if (spec.robust) out.problem.errors = spec.errors;
  const Cert::Problem &pb = out.problem;
  // The certificates: each shape; the one reaching the initial pose, else the largest reach.
  Cert::Options opt;
  opt.maxBoxes = spec.maxBoxes;
  bool first = true;
  for (double k : spec.elongations) {
    Cert::Problem p = pb;
    p.elongation = k;
    const Cert::Result r = Cert::certify(p, spec.region, opt);
    const double reach = reachOf(cfg, p, r);
    if (first || reach > out.initialReach) {  // c of two shapes is not comparable: the reach is
      out.cert = r;
      out.elongation = k;
      out.initialReach = reach;
      out.problem.elongation = k;
      first = false;
    }
  }
  // The sampled domain: the reduced dynamics from every grid point (the nominal model: the centre
  // of the error box), on jobs threads.
  const Cert::ErrorBox &eb = pb.errors;
  const vpProximityPlaneDynamics dyn(settingsFor(cfg, spec.caseId, array, law, pb, eb.theta_deg.mid(),
                                                 eb.alpha_offset_deg.mid(), eb.r_scale.mid(), eb.d_scale.mid()));
  const int n0 = spec.samples[0], n1 = spec.samples[1], n2 = spec.samples[2];
  const long total = static_cast<long>(n0) * n1 * n2;
  out.points.resize(static_cast<std::size_t>(total));
  std::atomic<long> next{0}, done{0};
  auto coord = [](const Cert::Range &r, int i, int n) { return n == 1 ? r.lo : r.lo + (r.hi - r.lo) * i / (n - 1); };
  auto work = [&]() {
    for (;;) {
      const long idx = next.fetch_add(1);
      if (idx >= total || (interrupt && interrupt->load())) return;
      vpDomainPoint &p = out.points[static_cast<std::size_t>(idx)];
      p.distance_m = coord(spec.region.distance_m, static_cast<int>(idx / (n1 * n2)), n0);
      p.rx_deg = coord(spec.region.rx_deg, static_cast<int>(idx / n2 % n1), n1);
      p.rz_deg = coord(spec.region.rz_deg, static_cast<int>(idx % n2), n2);
      const vpProximityPlaneRun run = dyn.simulate(planeOf(p.distance_m, p.rx_deg, p.rz_deg));
      p.status = run.status;
      if (run.status == vpProximityPlaneDynamics::CONVERGED) p.timeToConverge = run.timeToConverge;
      p.V = out.cert.outcome == Cert::CERTIFIED ? out.cert.value(out.problem, p.distance_m, p.rx_deg, p.rz_deg) : kInf;
      p.certified = out.cert.contains(out.problem, p.distance_m, p.rx_deg, p.rz_deg);
      const long d = done.fetch_add(1) + 1;
      if (progress && (d % 4096 == 0 || d == total)) progress(d, total);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned int t = 1; t < std::max(1u, jobs); ++t) pool.emplace_back(work);
  work();
  for (std::thread &t : pool) t.join();
  if (interrupt && interrupt->load()) throw std::runtime_error("interrupted");
  for (const vpDomainPoint &p : out.points) {
    out.sampledConverged += p.status == vpProximityPlaneDynamics::CONVERGED;
    out.certifiedPoints += p.certified;
    out.certifiedNotConverged += p.certified && p.status != vpProximityPlaneDynamics::CONVERGED;
  }
  // The configuration's initial pose.
  vpDomainPoint &ip = out.initial;
  ip.distance_m = cfg.initial.distance_m;
  ip.rx_deg = cfg.initial.rx_deg;
  ip.rz_deg = cfg.initial.rz_deg;
  const vpProximityPlaneRun run = dyn.simulate(planeOf(ip.distance_m, ip.rx_deg, ip.rz_deg));
  ip.status = run.status;
  if (run.status == vpProximityPlaneDynamics::CONVERGED) ip.timeToConverge = run.timeToConverge;
  ip.V = out.cert.outcome == Cert::CERTIFIED ? out.cert.value(out.problem, ip.distance_m, ip.rx_deg, ip.rz_deg) : kInf;
  ip.certified = out.cert.contains(out.problem, ip.distance_m, ip.rx_deg, ip.rz_deg);
  if (ip.certified) out.timeBound = out.cert.timeBound(ip.V, cfg.stop.convergence_threshold_m) + cfg.stop.convergence_hold_s;
  return out;
}

std::vector<vpBudgetRow> vpRunBudget(const vpCaseConfig &cfg, const vpDomainSpec &spec, const std::string &array,
                                     vpCaseLaw law, const vpDomainResult &domain)
{
  std::vector<vpBudgetRow> rows;
  Cert::Problem exact = vpCaseCertificateProblem(cfg, spec.caseId, array, law);
  exact.errors = Cert::ErrorBox();
  exact.alphaOffsetSign.clear();  // the paper's pattern: +a on ring 1, -a on ring 2
  exact.elongation = domain.elongation;
  Cert::Options opt;
  opt.maxBoxes = spec.maxBoxes;
  // The initial set: the initial pose, or (when no certificate reaches it without error) the
  // half of the part of the segment goal -> initial pose that the exact model's certificate covers.
  const Cert::Result r0 = Cert::certify(exact, spec.region, opt);
  const double s0 = reachOf(cfg, exact, r0);
  const double frac = s0 >= 1.0 ? 1.0 : 0.5 * s0;  // half-way: room for the robust set to shrink
  double D, rx, rz;
  onSegment(cfg, frac, D, rx, rz);
  for (const std::string &param : spec.budgetParameters) {
    const int k = static_cast<int>(std::find(kBudgetNames.begin(), kBudgetNames.end(), param) - kBudgetNames.begin());
    vpBudgetRow row;
    row.array = array;
    row.law = law;
    row.parameter = param;
    row.initialFraction = frac;
    row.searchedMax = spec.budgetMax[k];
    auto box = [&](double a) {
      Cert::Problem p = exact;
      Cert::Range *r[4] = {&p.errors.theta_deg, &p.errors.alpha_offset_deg, &p.errors.r_scale, &p.errors.d_scale};
      const double c = k >= 2 ? 1.0 : 0.0;
      *r[k] = {c - a, c + a};
      return p;
    };
    if (s0 > 0.0) {
      // Certified: bisection on a, the box [-a, a] (scales: [1 - a, 1 + a]) containing the initial set.
      double good = 0.0, bad = spec.budgetMax[k];
      const Cert::Problem pm = box(bad);
      const Cert::Result rm = Cert::certify(pm, spec.region, opt);
      if (rm.contains(pm, D, rx, rz)) {
        good = bad;
      } else {
        for (int it = 0; it < spec.budgetSteps; ++it) {
          const double a = 0.5 * (good + bad);
          const Cert::Problem p = box(a);
          if (Cert::certify(p, spec.region, opt).contains(p, D, rx, rz))
            good = a;
          else
            bad = a;
        }
      }
      row.certified = good;
    }
    // Sampled: the reduced dynamics from the same initial plane, at -a and +a for a on a grid.
    double sampled = 0.0;
    for (int i = 1; i <= spec.budgetSamples; ++i) {
      const double a = spec.budgetMax[k] * i / spec.budgetSamples;
      bool ok = true;
      for (double sgn : {-1.0, 1.0}) {
        double e[4] = {0.0, 0.0, 1.0, 1.0};
        e[k] += sgn * a;
        const vpProximityPlaneDynamics dyn(settingsFor(cfg, spec.caseId, array, law, exact, e[0], e[1], e[2], e[3]));
        try {
          ok = ok && dyn.simulate(planeOf(D, rx, rz)).status == vpProximityPlaneDynamics::CONVERGED;
        } catch (const vpProximityException &) {
          ok = false;  // an estimated model the array refuses (e.g. not facing any plane)
        }
      }
      if (!ok) break;
      sampled = a;
    }
    row.sampled = sampled;
    rows.push_back(row);
  }
  return rows;
}

namespace
{
// ln(|e(0)| / threshold) / (lambda min Re(eig M*)): the time the slowest mode of the linearised loop
// takes from the initial pose's error to the convergence threshold.
std::string linearisedTime(const vpCaseConfig &cfg, const vpDomainResult &r)
{
  const Cert::ErrorBox &e = r.problem.errors;
  Eigen::Vector3d e0;
  Eigen::Matrix3d M;
  if (!(r.cert.minReEigDesired > 0.0) ||
      !Cert::evaluate(r.problem, cfg.initial.distance_m, cfg.initial.rx_deg, cfg.initial.rz_deg, e.theta_deg.mid(),
                      e.alpha_offset_deg.mid(), e.r_scale.mid(), e.d_scale.mid(), e0, M))
    return "-";
  const double rate = cfg.control.lambda * r.cert.minReEigDesired;
  return fix(std::log(e0.norm() / cfg.stop.convergence_threshold_m) / rate, 3) + " s (e(0) " + fix(e0.norm(), 3) +
         " m, rate " + fix(rate, 3) + " /s)";
}
}  // namespace

void vpWriteDomainOutputs(const std::string &dir, const vpCaseConfig &cfg, const vpDomainSpec &spec,
                          const std::vector<vpDomainResult> &results, const std::vector<vpBudgetRow> &budget)
{
  {
    vpAtomicFile f(dir + "/domain.csv");
    f.write("array,law,distance_m,rx_deg,rz_deg,status,time_to_converge_s,V,certified\n");
    for (const vpDomainResult &r : results)
      for (const vpDomainPoint &p : r.points) {
        std::string line = r.array + "," + toString(r.law) + "," + num(p.distance_m) + "," + num(p.rx_deg) + "," +
                           num(p.rz_deg) + "," + statusName(p.status) + "," +
                           (p.timeToConverge ? num(*p.timeToConverge) : std::string()) + "," +
                           (std::isfinite(p.V) ? num(p.V) : std::string()) + "," + (p.certified ? "1" : "0") + "\n";
        f.write(line);
      }
    f.commit();
  }
  {
    std::ostringstream y;
    y << std::setprecision(17);
    y << "# Certified domains of attraction (vpprox_domain): V = e^T P e < c, dV/dt < 0 proven by interval\n"
         "# arithmetic over every plane of the region with V < c (and every model of the error box).\n";
    y << "version: " << VPPROX_VERSION_STRING << "\n";
    y << "configuration: " << cfg.source_name << "\n";
    y << "domain_file: " << spec.source_name << "\n";
    y << "case: " << spec.caseId << "\n";
    y << "region: {distance_m: [" << spec.region.distance_m.lo << ", " << spec.region.distance_m.hi << "], rx_deg: ["
      << spec.region.rx_deg.lo << ", " << spec.region.rx_deg.hi << "], rz_deg: [" << spec.region.rz_deg.lo << ", "
      << spec.region.rz_deg.hi << "]}\n";
    y << "certificates:\n";
    for (const vpDomainResult &r : results) {
      const Cert::Result &c = r.cert;
      const Cert::ErrorBox &e = r.problem.errors;
      y << "  - array: " << r.array << "\n    law: " << toString(r.law) << "\n";
      y << "    outcome: " << Cert::toString(c.outcome) << "\n";
      y << "    message: \"" << c.message << "\"\n";
      y << "    normal_reading: " << (r.problem.reading == Cert::ROTATED_TRUE ? "rotated_true" : "fixed_desired") << "\n";
      y << "    interaction: " << (r.problem.interaction == vpServoProximity::DESIRED ? "desired" : "current") << "\n";
      y << "    errors: {theta_deg: [" << e.theta_deg.lo << ", " << e.theta_deg.hi << "], alpha_offset_deg: ["
        << e.alpha_offset_deg.lo << ", " << e.alpha_offset_deg.hi << "], r_scale: [" << e.r_scale.lo << ", "
        << e.r_scale.hi << "], d_scale: [" << e.d_scale.lo << ", " << e.d_scale.hi << "]}\n";
      y << "    alpha_offset_pattern: [";
      for (std::size_t j = 0; j < r.problem.alphaOffsetSign.size(); ++j) y << (j ? ", " : "") << r.problem.alphaOffsetSign[j];
      y << "]\n    elongation: " << r.elongation << "\n";
      y << "    P: [";
      for (int i = 0; i < 3; ++i) {
        y << (i ? ", " : "") << "[";
        for (int j = 0; j < 3; ++j) y << (j ? ", " : "") << c.P(i, j);
        y << "]";
      }
      y << "]  # dimensionless: V = e^T P e (m^2), e in m\n";
      y << "    c: " << c.c << "  # m^2\n";
      y << "    rate_per_s: " << c.rate << "\n";
      y << "    min_re_eig_desired: " << c.minReEigDesired << "\n";
      y << "    boxes_proven: " << c.boxesProven << "\n    boxes_evaluated: " << c.boxesEvaluated << "\n";
      y << "    budget_exhausted: " << (c.budgetExhausted ? "true" : "false") << "\n";
      y << "    limited_by: \"" << c.limit.reason << "\"\n";
      y << "    initial_pose_certified: " << (r.initial.certified ? "true" : "false") << "\n";
      y << "    initial_reach: " << r.initialReach << "\n";
    }
    vpAtomicFile f(dir + "/certificate.yaml");
    f.write(y.str());
    f.commit();
  }
  {
    std::ostringstream m;
    m << "# Convergence domains, case " << spec.caseId << "\n\n";
    m << "Configuration `" << cfg.source_name << "`, domain file `" << spec.source_name << "`, version "
      << VPPROX_VERSION_STRING << ". Region: distance [" << fix(spec.region.distance_m.lo) << ", "
      << fix(spec.region.distance_m.hi) << "] m, rx [" << fix(spec.region.rx_deg.lo) << ", " << fix(spec.region.rx_deg.hi)
      << "] deg, rz [" << fix(spec.region.rz_deg.lo) << ", " << fix(spec.region.rz_deg.hi) << "] deg; sampled grid "
      << spec.samples[0] << " x " << spec.samples[1] << " x " << spec.samples[2]
      << " (reduced plane dynamics, unbounded plane, noise-free). Initial pose (initial.*): " << fix(cfg.initial.distance_m)
      << " m, " << fix(cfg.initial.rx_deg) << ", " << fix(cfg.initial.rz_deg) << " deg.\n\n";
    m << "| array | law | min Re eig M* | sampled converged | certificate | c (m^2) | shape k | certified points "
         "(all converged) | initial pose: sampled | linearised time to the threshold | certified | reach along the approach |\n";
    m << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const vpDomainResult &r : results) {
      m << "| " << r.array << " | " << toString(r.law) << " | " << fix(r.cert.minReEigDesired, 3) << " | "
        << r.sampledConverged << " / " << r.points.size() << " | " << Cert::toString(r.cert.outcome) << " | "
        << fix(r.cert.c, 3) << " | " << fix(r.elongation, 3) << " | " << r.certifiedPoints << " ("
        << (r.certifiedNotConverged == 0 ? "yes" : std::to_string(r.certifiedNotConverged) + " did not") << ") | "
        << statusName(r.initial.status)
        << (r.initial.timeToConverge ? " in " + fix(*r.initial.timeToConverge, 3) + " s" : std::string()) << " | "
        << linearisedTime(cfg, r) << " | " << (r.initial.certified ? "yes" : "no") << " | " << fix(100.0 * r.initialReach, 3) << " % |\n";
    }
    m << "\nWhat limits each certificate:\n\n";
    for (const vpDomainResult &r : results)
      m << "- " << r.array << " / " << toString(r.law) << ": " << r.cert.message << "\n";
    if (!budget.empty()) {
      m << "\n## Error budgets\n\nEach parameter alone, the others exact: the largest error whose box ([-a, a]; scales [1 - a, "
           "1 + a]) the certificate covers from the initial set (sufficient), and the largest a for which the reduced "
           "dynamics from the same plane converges at -a and +a and every sampled smaller value (necessary, sampled).\n\n";
      m << "| array | law | parameter | initial set | certified (proof) | sampled | searched up to |\n|---|---|---|---|---|---|---|\n";
      for (const vpBudgetRow &b : budget)
        m << "| " << b.array << " | " << toString(b.law) << " | " << b.parameter << " | "
          << (b.initialFraction >= 1.0 ? std::string("the initial pose") : fix(100.0 * b.initialFraction, 3) + " % of the approach")
          << " | " << (b.certified ? fix(*b.certified, 3) : std::string("no certificate")) << " | " << fix(b.sampled, 3)
          << " | " << fix(b.searchedMax, 3) << " |\n";
    }
    vpAtomicFile f(dir + "/summary.md");
    f.write(m.str());
    f.commit();
  }
}
