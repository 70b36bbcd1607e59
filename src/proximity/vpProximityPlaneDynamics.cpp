// SPDX-License-Identifier: GPL-2.0-or-later
// The reduced plane dynamics of the proximity servo: see vpProximityPlaneDynamics.h.
#include <visp_proximity/vpProximityPlaneDynamics.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <visp_proximity/vpProximityException.h>
#include "vpProximityKernel.h"

namespace K = vpProximityKernel;
using vpProximity::Mat3;
using vpProximity::Vec3;
using vpProximity::Vec6;
using Settings = vpProximityPlaneDynamicsSettings;

namespace
{
[[noreturn]] void refuse(const std::string &what)
{
  throw vpProximityException(vpProximityException::badParameter, "vpProximityPlaneDynamics: " + what);
}

void requirePositive(double x, const char *name, const char *unit)
{
  if (!std::isfinite(x) || !(x > 0.0)) {
    std::ostringstream os;
    os << name << " = " << x << " " << unit << ", must be finite and > 0";
    refuse(os.str());
  }
}

void requireNonNegative(double x, const char *name, const char *unit)
{
  if (!std::isfinite(x) || !(x >= 0.0)) {
    std::ostringstream os;
    os << name << " = " << x << " " << unit << ", must be finite and >= 0";
    refuse(os.str());
  }
}

Mat3 rotZ(double theta)
{
  const double c = std::cos(theta), s = std::sin(theta);
  Mat3 R;
  R << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return R;
}

inline Mat3 skew(const Vec3 &w)
{
  Mat3 S;
  S << 0.0, -w(2), w(1), w(2), 0.0, -w(0), -w(1), w(0), 0.0;
  return S;
}

inline bool finiteState(const vpProximityPlaneState &x)
{
  return x.n.allFinite() && std::isfinite(x.D) && (!x.posed || (x.tRe.allFinite() && x.tpe.allFinite()));
}
}  // namespace

const char *vpProximityPlaneDynamics::toString(Status s)
{
  switch (s) {
  case RUNNING: return "running";
  case CONVERGED: return "converged";
  case NOT_CONVERGED: return "not converged";
  case DIVERGED: return "diverged";
  case TARGET_LOST: return "target lost";
  case SINGULAR: return "singular";
  case NON_FINITE: return "non-finite";
  }
  return "unknown";
}

vpProximityPlaneDynamics::vpProximityPlaneDynamics(const vpProximityPlaneDynamicsSettings &settings)
  : m_s(settings), m_fit(settings.estArray)
{
  const unsigned int N = m_s.trueArray.size();
  if (m_s.estArray.size() != N) {
    std::ostringstream os;
    os << "the estimated array has " << m_s.estArray.size() << " sensors, the true one " << N << " (must be equal)";
    throw vpProximityException(vpProximityException::badDimension, "vpProximityPlaneDynamics: " + os.str());
  }
  const vpProximity::Geometry &gt = m_s.trueArray.geometry(), &ge = m_s.estArray.geometry();
  if (gt.C != ge.C) refuse("the true and estimated arrays must have the same combination matrix C");
  if (m_s.deltaStar.size() != N) {
    std::ostringstream os;
    os << "deltaStar has " << m_s.deltaStar.size() << " entries, must be N = " << N;
    throw vpProximityException(vpProximityException::badDimension, "vpProximityPlaneDynamics: " + os.str());
  }
  m_deltaStar.resize(static_cast<Eigen::Index>(N));
  for (unsigned int i = 0; i < N; ++i) {
    if (!std::isfinite(m_s.deltaStar[i])) refuse("deltaStar[" + std::to_string(i) + "] is not finite");
    m_deltaStar(static_cast<Eigen::Index>(i)) = m_s.deltaStar[i];
  }
  requirePositive(m_s.lambda, "lambda", "1/s");
  requirePositive(m_s.period, "period", "s");
  requireNonNegative(m_s.duration, "duration", "s");
  requirePositive(m_s.convergenceThreshold, "convergenceThreshold", "m");
  requireNonNegative(m_s.convergenceHold, "convergenceHold", "s");
  requirePositive(m_s.divergenceFactor, "divergenceFactor", "");
  requirePositive(m_s.maxRange, "maxRange", "m");
  if (m_s.board) {
    requirePositive(m_s.board->halfWidth, "board.halfWidth", "m");
    requirePositive(m_s.board->halfHeight, "board.halfHeight", "m");
  }
  if (!std::isfinite(m_s.theta)) refuse("theta is not finite");
  if (K::checkNormal(m_s.nStar) != K::Status::Ok) {
    std::ostringstream os;
    os << "nStar = (" << m_s.nStar(0) << ", " << m_s.nStar(1) << ", " << m_s.nStar(2) << ") must be finite and unit within "
       << vpProximity::kNormalUnitTolerance;
    refuse(os.str());
  }
  m_Rz = rotZ(m_s.theta);
  m_nFixed = m_Rz * m_s.nStar;
  // The case-study loop's number of control steps.
  m_nControl = static_cast<int>(std::floor(m_s.duration / m_s.period + 1e-9)) + 1;
}

vpProximityPlaneDynamics::Workspace vpProximityPlaneDynamics::makeWorkspace() const
{
  Workspace ws;
  ws.delta.resize(m_s.trueArray.size());
  ws.nHat.resize(3);
  ws.nTrue.resize(3);
  ws.fit.normal.resize(3);
  return ws;
}

vpProximityPlaneState vpProximityPlaneDynamics::stateOf(const vpPlane &ePlane)
{
  vpProximityPlaneState x;
  x.n = Vec3(ePlane.getA(), ePlane.getB(), ePlane.getC());
  x.D = ePlane.getD();
  return x;
}

vpProximityPlaneState vpProximityPlaneDynamics::stateOf(const vpHomogeneousMatrix &tMe)
{
  vpProximityPlaneState x;
  x.posed = true;
  for (int r = 0; r < 3; ++r) {
    x.tpe(r) = tMe[r][3];
    for (int c = 0; c < 3; ++c) x.tRe(r, c) = tMe[r][c];
  }
  x.n = x.tRe.row(2).transpose();  // tRe^T z
  x.D = x.tpe(2);
  return x;
}

bool vpProximityPlaneDynamics::readings(const vpProximityPlaneState &x, double *delta, int *badSensor) const
{
  const vpProximity::Geometry &g = m_s.trueArray.geometry();
  const bool edges = x.posed && m_s.board;
  for (int i = 0; i < g.n; ++i) {
    // Ray S_i + t n_Si, t >= 0, on {n . x + D = 0}: t = -(D + n . S_i) / (n . n_Si).
    const double c = x.n.dot(g.axes.col(i));
    const double t = -(x.D + x.n.dot(g.origins.col(i))) / c;
    bool hit = c != 0.0 && std::isfinite(t) && t >= 0.0 && t <= m_s.maxRange;
    if (hit && edges) {
      const Vec3 p = x.tRe * (g.origins.col(i) + t * g.axes.col(i)) + x.tpe;  // the hit point in F_T
      hit = std::fabs(p(0)) <= m_s.board->halfWidth && std::fabs(p(1)) <= m_s.board->halfHeight;
    }
    if (!hit) {
      if (badSensor) *badSensor = i;
      return false;
    }
    delta[i] = t;
  }
  return true;
}

vpProximityPlaneDynamics::Status vpProximityPlaneDynamics::evaluate(const vpProximityPlaneState &x, const Mat3 &tRe0,
                                                                    Workspace &ws, vpProximityPlaneStep &out) const
{
  const vpProximity::Geometry &gt = m_s.trueArray.geometry(), &ge = m_s.estArray.geometry();
  const int N = gt.n;
  // 1. The readings (noise-free: the measured and the true ones are equal).
  out.delta.resize(N);
  if (!readings(x, out.delta.data())) return TARGET_LOST;
  out.n = x.n;
  // 2. n^_T under the reading of theta (vpCaseNormalEstimate's four readings).
  switch (m_s.normalReading) {
  case Settings::ROTATED_TRUE:
    out.nHat = m_Rz * x.n;
    break;
  case Settings::FIXED_DESIRED:
    out.nHat = m_nFixed;
    break;
  case Settings::FIXED_IN_BASE:
    if (!x.posed) return SINGULAR;  // refused by simulate(); a caller of step() gets no normal
    out.nHat = x.tRe.transpose() * (tRe0 * (m_Rz * tRe0.row(2).transpose()));
    break;
  case Settings::FITTED: {
    for (int i = 0; i < N; ++i) ws.delta[static_cast<unsigned int>(i)] = out.delta(i);
    if (m_fit.estimate(ws.delta, ws.fit) != vpProximityPlaneEstimator::OK) return SINGULAR;
    out.nHat = m_Rz * Vec3(ws.fit.normal[0], ws.fit.normal[1], ws.fit.normal[2]);
    break;
  }
  }
  // 3. The law on the estimated model (vpServoProximity::computeControlLaw's operations; L_e at
  //    (delta*, n^_T) for DESIRED, as the case-study loop sets no n*).
  const double *at = m_s.interaction == vpServoProximity::DESIRED ? m_deltaStar.data() : out.delta.data();
  int bad = -1;
  const K::Status kst = K::controlStep(ge, at, out.delta.data(), m_deltaStar.data(), out.nHat, ws.law, &bad);
  if (kst == K::Status::Singular) return SINGULAR;
  if (kst == K::Status::SensorNotFacing) return TARGET_LOST;
  if (kst != K::Status::Ok) return NON_FINITE;
  const vpProximity::Mat63 &inv = m_s.law == vpServoProximity::CLASSICAL_PSEUDO_INVERSE ? ws.law.Lplus : ws.law.Lminus;
  out.v = -m_s.lambda * (inv * ws.law.e);  // eq. (12) / v = -lambda L^- e
  if (!out.v.allFinite()) return NON_FINITE;
  out.e = ws.law.e;  // same C: e_true = e
  // 4. The true model (the case-study loop's criterion step): rank test of eq. (21), and M.
  if (m_s.trackStability) {
    for (int i = 0; i < N; ++i) ws.delta[static_cast<unsigned int>(i)] = out.delta(i);
    for (unsigned int r = 0; r < 3; ++r) ws.nTrue[r] = x.n(r);
    const vpProximityStability::Status st = vpProximityStability::evaluate(m_s.trueArray, ws.delta, ws.nTrue, inv, ws.stab);
    if (st != vpProximityStability::OK)
      return (st == vpProximityStability::NON_FINITE && ws.stab.badSensor < 0) ? NON_FINITE : SINGULAR;
    out.criterion = ws.stab.criterion();
    out.lambdaMin = ws.stab.lambdaMin();
    out.minReEig = ws.stab.minReEig();
  } else {
    if (K::reduce(gt, out.delta.data(), x.n, ws.trueReduced) != K::Status::Ok) return SINGULAR;
    // eq. (21) on the true model: l = sum_i n . (beta_{i-} m_i x m_{i+}) against l_scale, first
    // against its upper bound with |m|_1 >= |m|_2 (no square root; passing it implies passing the
    // exact test), the exact scale only when that does not settle it (as the law's kernel does).
    const vpProximity::Reduced &r = ws.trueReduced;
    double l = 0.0, upper = 0.0, n1[3];
    for (int i = 0; i < 3; ++i) n1[i] = r.m_beta.col(i).cwiseAbs().sum();
    for (int i = 0; i < 3; ++i) {
      const int ip = K::next(i), im = K::prev(i);
      l += r.beta(im) * x.n.dot(r.m_beta.col(i).cross(r.m_beta.col(ip)));
      upper += std::fabs(r.beta(im)) * n1[i] * n1[ip];
    }
    if (!K::lIsRegular(l, upper)) {
      double scale = 0.0;
      l = K::lValue(r, &scale);
      if (!K::lIsRegular(l, scale)) return SINGULAR;
    }
    out.criterion = out.lambdaMin = out.minReEig = 0.0;
  }
  return RUNNING;
}

void vpProximityPlaneDynamics::flow(const vpProximityPlaneState &x, const Vec6 &v, double dt, vpProximityPlaneState &next)
{
  // (R, p) = exp((v, omega) dt): phi = omega dt, theta = |phi|, rho = v dt,
  //   R = I + a [phi]x + b [phi]x^2,  p = (I + b [phi]x + c [phi]x^2) rho,
  //   a = sin(theta)/theta, b = (1 - cos(theta))/theta^2, c = (theta - sin(theta))/theta^3
  // (series below 1e-4 rad: their next terms are below 1e-18).
  const Vec3 phi = v.tail<3>() * dt, rho = v.head<3>() * dt;
  const double th2 = phi.squaredNorm();
  double a, b, c;
  if (th2 < 1e-8) {  // theta < 1e-4
    a = 1.0 - th2 / 6.0 + th2 * th2 / 120.0;
    b = 0.5 - th2 / 24.0 + th2 * th2 / 720.0;
    c = 1.0 / 6.0 - th2 / 120.0 + th2 * th2 / 5040.0;
  } else {
    const double th = std::sqrt(th2);
    const double sh = std::sin(0.5 * th), ch = std::cos(0.5 * th);  // one sincos
    const double s = 2.0 * sh * ch;
    a = s / th;
    b = 2.0 * sh * sh / th2;  // 1 - cos = 2 sin^2(theta/2), without cancellation
    c = (th - s) / (th2 * th);
  }
  // [phi]x^T = -[phi]x: R^T n = n - a phi x n + b phi x (phi x n); p = rho + b phi x rho + c phi x (phi x rho).
  const Vec3 &n = x.n;
  const Vec3 pn = phi.cross(n), pr = phi.cross(rho);
  const Vec3 p = rho + b * pr + c * phi.cross(pr);
  // The plane in the moved frame: x_old = R x_new + p.
  next.D = x.D + n.dot(p);
  next.n = n - a * pn + b * phi.cross(pn);
  next.posed = x.posed;
  if (x.posed) {
    const Mat3 W = skew(phi);
    const Mat3 R = Mat3::Identity() + a * W + b * (W * W);
    next.tpe = x.tpe + x.tRe * p;
    next.tRe = x.tRe * R;
  }
}

void vpProximityPlaneDynamics::vectorField(const vpProximityPlaneState &x, const Vec6 &v, Vec3 &dn, double &dD)
{
  dn = x.n.cross(v.tail<3>());  // dn/dt = n x omega
  dD = x.n.dot(v.head<3>());    // dD/dt = n . v
}

vpProximityPlaneDynamics::Status vpProximityPlaneDynamics::step(const vpProximityPlaneState &x, const Mat3 &tRe0,
                                                                Workspace &ws, vpProximityPlaneStep &out,
                                                                vpProximityPlaneState &next) const
{
  const Status st = evaluate(x, tRe0, ws, out);
  if (st != RUNNING) return st;
  flow(x, out.v, m_s.period, next);
  return finiteState(next) ? RUNNING : NON_FINITE;
}

vpProximityPlaneRun vpProximityPlaneDynamics::simulate(const vpPlane &initial,
                                                       const std::function<void(const vpProximityPlaneStep &)> &onStep) const
{
  return simulate(stateOf(initial), onStep);
}

vpProximityPlaneRun vpProximityPlaneDynamics::simulate(const vpHomogeneousMatrix &tMe0,
                                                       const std::function<void(const vpProximityPlaneStep &)> &onStep) const
{
  return simulate(stateOf(tMe0), onStep);
}

vpProximityPlaneRun vpProximityPlaneDynamics::simulate(const vpProximityPlaneState &x0,
                                                       const std::function<void(const vpProximityPlaneStep &)> &onStep) const
{
  if (!x0.posed && m_s.board)
    refuse("a finite board needs the pose of F_E on it: simulate(tMe0), or no board for an unbounded plane");
  if (!x0.posed && m_s.normalReading == Settings::FIXED_IN_BASE)
    refuse("the reading FIXED_IN_BASE of theta needs the pose of F_E in the world: simulate(tMe0)");
  if (!finiteState(x0)) refuse("the initial state is not finite");
  if (K::checkNormal(x0.n) != K::Status::Ok) refuse("the initial normal must be unit within kNormalUnitTolerance");

  Workspace ws = makeWorkspace();
  vpProximityPlaneStep rec;
  vpProximityPlaneRun run;
  const double T = m_s.period;
  const Mat3 tRe0 = x0.tRe;
  vpProximityPlaneState x = x0, next;
  double lastAbove = 0.0;
  bool stopped = false;
  constexpr double inf = std::numeric_limits<double>::infinity();
  run.minCriterion = run.minLambdaMin = run.minMinReEig = inf;
  // The case-study runner's convergence rule: the last step above the threshold at least hold + T
  // before t.
  auto heldBelow = [&](double t) { return t - lastAbove >= m_s.convergenceHold + T - 1e-9; };
  auto stop = [&](Status st, const char *why) {
    run.status = st;
    run.reason = why;
    stopped = true;
  };
  for (int k = 0; k < m_nControl; ++k) {
    const double t = k * T;
    rec.t = t;
    const Status st = evaluate(x, tRe0, ws, rec);
    if (st != RUNNING) {
      if (st == TARGET_LOST) readings(x, rec.delta.data(), &run.badSensor);
      stop(st, st == TARGET_LOST ? "a sensor does not see the target, or does not face the estimated plane"
               : st == SINGULAR  ? "interaction matrix singular (eq. 21) or fitted plane degenerate"
                                 : "non-finite twist or closed-loop matrix");
      break;
    }
    if (onStep) onStep(rec);
    ++run.steps;
    run.tEnd = t;
    run.finalError = rec.e.norm();
    run.finalState = x;
    if (run.steps == 1) {
      run.initialError = run.finalError;
      lastAbove = t - T;
    }
    run.minCriterion = std::min(run.minCriterion, rec.criterion);
    run.minLambdaMin = std::min(run.minLambdaMin, rec.lambdaMin);
    run.minMinReEig = std::min(run.minMinReEig, rec.minReEig);
    if (rec.e.cwiseAbs().maxCoeff() >= m_s.convergenceThreshold) lastAbove = t;
    if (run.finalError > m_s.divergenceFactor * std::max(run.initialError, 1e-3)) {
      stop(DIVERGED, "noise-free |e| above divergenceFactor max(|e(0)|, 1e-3)");
      break;
    }
    if (m_s.endOnConvergence && heldBelow(t)) break;
    if (k == m_nControl - 1) break;
    flow(x, rec.v, T, next);
    if (!finiteState(next)) {
      stop(NON_FINITE, "state not finite after the motion");
      break;
    }
    x = next;
  }
  if (!stopped) {
    const bool held = run.steps > 0 && heldBelow(run.tEnd);
    run.status = held ? CONVERGED : NOT_CONVERGED;
    run.reason = held ? "noise-free task error below threshold for the last hold time" : "duration elapsed";
  }
  // As the case-study runner: a time to converge only for a converged run.
  if (run.status == CONVERGED && run.steps > 0 && lastAbove < run.tEnd) run.timeToConverge = lastAbove + T;
  if (run.steps == 0) {
    run.minCriterion = run.minLambdaMin = run.minMinReEig = 0.0;
    run.finalState = x0;
  }
  return run;
}
