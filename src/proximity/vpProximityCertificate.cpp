// SPDX-License-Identifier: GPL-2.0-or-later
// Certified domains of attraction by interval arithmetic: see vpProximityCertificate.h.
// This file is compiled with -frounding-math (src/proximity/CMakeLists.txt): Boost.Interval
// switches the rounding mode, which the optimiser must not move operations across.
#include <visp_proximity/vpProximityCertificate.h>

#include <algorithm>
#include <cfenv>
#include <cmath>
#include <limits>
#include <queue>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <boost/numeric/interval.hpp>

#include <visp_proximity/vpProximityException.h>

namespace
{
namespace bi = boost::numeric::interval_lib;
// rounded_arith_opp: every operation rounds upward (downward bounds as -((-a) op b)); the rounding
// mode is set to upward once for a whole proof by UpwardRounding (save_state_nothing: the
// operations do not switch it), which is several times faster than a switch per operation.
using Interval = boost::numeric::interval<
  double, bi::policies<bi::save_state_nothing<bi::rounded_arith_opp<double>>, bi::checking_base<double>>>;

/*! Upward rounding while alive (the mode Interval's operations assume); restores the caller's. */
class UpwardRounding
{
public:
  UpwardRounding() : m_saved(std::fegetround()) { std::fesetround(FE_UPWARD); }
  ~UpwardRounding() { std::fesetround(m_saved); }
  UpwardRounding(const UpwardRounding &) = delete;
  UpwardRounding &operator=(const UpwardRounding &) = delete;

private:
  int m_saved;
};
/*! Round-to-nearest while alive (for the libm calls of the trigonometric enclosures). */
class NearestRounding
{
public:
  NearestRounding() : m_saved(std::fegetround()) { std::fesetround(FE_TONEAREST); }
  ~NearestRounding() { std::fesetround(m_saved); }
  NearestRounding(const NearestRounding &) = delete;
  NearestRounding &operator=(const NearestRounding &) = delete;

private:
  int m_saved;
};

constexpr int kMaxN = vpProximity::kMaxSensors;
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- scalar operations for double and Interval (one template computes both) -----------------
inline double lo(double x) { return x; }
inline double hi(double x) { return x; }
inline double lo(const Interval &x) { return x.lower(); }
inline double hi(const Interval &x) { return x.upper(); }
inline double sqr(double x) { return x * x; }
inline Interval sqr(const Interval &x) { return boost::numeric::square(x); }
inline double mag(double x) { return std::fabs(x); }
inline double mag(const Interval &x) { return std::max(std::fabs(x.lower()), std::fabs(x.upper())); }

double widenDown(double v, int ulps)
{
  for (int i = 0; i < ulps; ++i) v = std::nextafter(v, -kInf);
  return v;
}
double widenUp(double v, int ulps)
{
  for (int i = 0; i < ulps; ++i) v = std::nextafter(v, kInf);
  return v;
}

// Enclosures of sin and cos on an interval: the endpoints' values (glibc, within 1-2 ulps in
// round-to-nearest; widened by 4 ulps) and the extrema +-1 when a critical point lies in the
// interval (a point within 1e-9 rad outside counts as inside: conservative).
constexpr int kTranscUlps = 4;
constexpr double kCriticalTol = 1e-9;
Interval boundedTrig(double a, double b, double fa, double fb, double maxAt, double minAt)
{
  const NearestRounding nearest;
  const double twoPi = 2.0 * M_PI;
  double l = widenDown(std::min(fa, fb), kTranscUlps), h = widenUp(std::max(fa, fb), kTranscUlps);
  if (maxAt + std::ceil((a - kCriticalTol - maxAt) / twoPi) * twoPi <= b + kCriticalTol) h = 1.0;
  if (minAt + std::ceil((a - kCriticalTol - minAt) / twoPi) * twoPi <= b + kCriticalTol) l = -1.0;
  return Interval(std::max(l, -1.0), std::min(h, 1.0));
}
inline double sinT(double x) { return std::sin(x); }
inline double cosT(double x) { return std::cos(x); }
Interval sinT(const Interval &x)
{
  const double a = x.lower(), b = x.upper();
  if (!(b - a < 6.0)) return Interval(-1.0, 1.0);
  double fa, fb;
  {
    const NearestRounding nearest;
    fa = std::sin(a);
    fb = std::sin(b);
  }
  return boundedTrig(a, b, fa, fb, 0.5 * M_PI, -0.5 * M_PI);
}
Interval cosT(const Interval &x)
{
  const double a = x.lower(), b = x.upper();
  if (!(b - a < 6.0)) return Interval(-1.0, 1.0);
  double fa, fb;
  {
    const NearestRounding nearest;
    fa = std::cos(a);
    fb = std::cos(b);
  }
  return boundedTrig(a, b, fa, fb, 0.0, M_PI);
}
inline double degToRad(double deg) { return deg * (M_PI / 180.0); }
inline Interval degToRad(const Interval &deg) { return deg * bi::pi<Interval>() / Interval(180.0); }

/*! First-order forward-mode derivative of an interval function: the value's enclosure and an
    enclosure of its K partial derivatives over the same box (for the mean-value form
    f(B) in f(m) + f'(B) (B - m), which shrinks quadratically with the box where the natural
    enclosure shrinks linearly). */
template <int K> struct Dual {
  Interval v;
  Interval d[K];
  Dual() : v(0.0)
  {
    for (Interval &x : d) x = Interval(0.0);
  }
  Dual(double x) : v(x)  // NOLINT: constants mix with duals as with intervals
  {
    for (Interval &y : d) y = Interval(0.0);
  }
  explicit Dual(const Interval &x) : v(x)
  {
    for (Interval &y : d) y = Interval(0.0);
  }
  Dual &operator+=(const Dual &o)
  {
    v += o.v;
    for (int k = 0; k < K; ++k) d[k] += o.d[k];
    return *this;
  }
};
template <int K> Dual<K> operator+(Dual<K> a, const Dual<K> &b) { return a += b; }
template <int K> Dual<K> operator+(Dual<K> a, double b)
{
  a.v += b;
  return a;
}
template <int K> Dual<K> operator-(const Dual<K> &a)
{
  Dual<K> r;
  r.v = -a.v;
  for (int k = 0; k < K; ++k) r.d[k] = -a.d[k];
  return r;
}
template <int K> Dual<K> operator-(const Dual<K> &a, const Dual<K> &b)
{
  Dual<K> r;
  r.v = a.v - b.v;
  for (int k = 0; k < K; ++k) r.d[k] = a.d[k] - b.d[k];
  return r;
}
template <int K> Dual<K> operator-(const Dual<K> &a, double b)
{
  Dual<K> r = a;
  r.v = a.v - b;
  return r;
}
template <int K> Dual<K> operator*(const Dual<K> &a, const Dual<K> &b)
{
  Dual<K> r;
  r.v = a.v * b.v;
  for (int k = 0; k < K; ++k) r.d[k] = a.d[k] * b.v + a.v * b.d[k];
  return r;
}
template <int K> Dual<K> operator*(const Dual<K> &a, double b)
{
  Dual<K> r;
  r.v = a.v * b;
  for (int k = 0; k < K; ++k) r.d[k] = a.d[k] * b;
  return r;
}
template <int K> Dual<K> operator/(const Dual<K> &a, const Dual<K> &b)
{
  Dual<K> r;
  r.v = a.v / b.v;
  for (int k = 0; k < K; ++k) r.d[k] = (a.d[k] - r.v * b.d[k]) / b.v;
  return r;
}
template <int K> double lo(const Dual<K> &x) { return x.v.lower(); }
template <int K> double hi(const Dual<K> &x) { return x.v.upper(); }
template <int K> double mag(const Dual<K> &x) { return mag(x.v); }
template <int K> Dual<K> sqr(const Dual<K> &a)
{
  Dual<K> r;
  r.v = boost::numeric::square(a.v);
  for (int k = 0; k < K; ++k) r.d[k] = a.v * a.d[k] * 2.0;
  return r;
}
template <int K> Dual<K> sinT(const Dual<K> &a)
{
  Dual<K> r;
  r.v = sinT(a.v);
  const Interval c = cosT(a.v);
  for (int k = 0; k < K; ++k) r.d[k] = c * a.d[k];
  return r;
}
template <int K> Dual<K> cosT(const Dual<K> &a)
{
  Dual<K> r;
  r.v = cosT(a.v);
  const Interval s = sinT(a.v);
  for (int k = 0; k < K; ++k) r.d[k] = -s * a.d[k];
  return r;
}
template <int K> Dual<K> degToRad(const Dual<K> &a) { return a * Dual<K>(bi::pi<Interval>() / Interval(180.0)); }

// ---- the model: e, the readings and M as functions of the plane and the model errors ---------
enum class Fail { None, TrueNotFacing, ReadingOutOfRange, EstNotFacing, Singular };

struct Setup {
  int n{0};
  bool ident{false};
  double C[3][kMaxN]{};
  double S[kMaxN][3]{}, A[kMaxN][3]{};  // true origins and axes
  bool ring{false};
  double r[kMaxN]{}, d[kMaxN]{}, alpha[kMaxN]{}, sign[kMaxN]{};  // true rings (rad), offset signs
  double deltaStar[kMaxN]{};
  bool classical{true}, desired{false}, rotatedTrue{true};
  double maxRange{1.0};
};

Setup makeSetup(const vpProximityCertificate::Problem &pb)
{
  Setup s;
  const vpProximityArray &a = pb.trueArray;
  const vpProximity::Geometry &g = a.geometry();
  s.n = g.n;
  s.ident = g.identityC;
  for (int j = 0; j < g.n; ++j)
    for (int k = 0; k < 3; ++k) {
      s.C[k][j] = g.C(k, j);
      s.S[j][k] = g.origins(k, j);
      s.A[j][k] = g.axes(k, j);
    }
  s.ring = a.isRingArray();
  if (s.ring) {
    const std::vector<vpRingExtrinsics> &ex = a.getExtrinsics();
    for (int j = 0; j < g.n; ++j) {
      s.r[j] = ex[j].r;
      s.d[j] = ex[j].d;
      s.alpha[j] = ex[j].alpha;
      s.sign[j] = pb.alphaOffsetSign.empty() ? (ex[j].d >= 0.0 ? 1.0 : -1.0) : pb.alphaOffsetSign[j];
    }
  }
  const vpColVector ds = a.desiredReadings(pb.desiredDistance);
  for (int j = 0; j < g.n; ++j) s.deltaStar[j] = ds[j];
  s.classical = pb.law == vpServoProximity::CLASSICAL_PSEUDO_INVERSE;
  s.desired = pb.interaction == vpServoProximity::DESIRED;
  s.rotatedTrue = pb.reading == vpProximityCertificate::ROTATED_TRUE;
  s.maxRange = pb.maxRange;
  return s;
}

// The plane's unit normal n = R^T (0,1,0), R = Rxyz(rx, 0, rz): (sin rz cos rx, cos rz cos rx, -sin rx).
template <class T> void normalT(const T &rx, const T &rz, T n[3])
{
  const T crx = cosT(rx);
  n[0] = sinT(rz) * crx;
  n[1] = cosT(rz) * crx;
  n[2] = -sinT(rx);
}

// Readings delta_j = -(n . S_j + D) / (n . n_Sj) (the ray S_j + delta n_Sj on n . p + D = 0) and
// e = C (delta - delta*) (eq. (6)/(9)).
template <class T> Fail errorT(const Setup &s, const T &D, const T n[3], T delta[], T inv[], T e[3], int &bad)
{
  Fail out = Fail::None;
  for (int j = 0; j < s.n; ++j) {
    const T c = n[0] * s.A[j][0] + n[1] * s.A[j][1] + n[2] * s.A[j][2];
    if (!(hi(c) < -vpProximity::kMinFacing)) {
      bad = j;
      return Fail::TrueNotFacing;
    }
    inv[j] = T(-1.0) / c;  // beta_j of eq. (8)
    delta[j] = (n[0] * s.S[j][0] + n[1] * s.S[j][1] + n[2] * s.S[j][2] + D) * inv[j];
    if (out == Fail::None && !(lo(delta[j]) > 0.0 && hi(delta[j]) <= s.maxRange)) {
      bad = j;
      out = Fail::ReadingOutOfRange;
    }
  }
  for (int i = 0; i < 3; ++i) {
    T ei(0.0);
    for (int j = 0; j < s.n; ++j)
      if (s.C[i][j] != 0.0) ei += (delta[j] - s.deltaStar[j]) * s.C[i][j];
    e[i] = ei;
  }
  return out;
}

// beta_i, m_beta_i of eq. (8)/(11) from 1/(n.n_Sj) (inv, with its sign: -1/(n.n_Sj)) and m_Sj.
template <class T> void reduceT(const Setup &s, const T inv[], const T m[][3], T beta[3], T mb[3][3])
{
  for (int i = 0; i < 3; ++i) {
    if (s.ident) {
      beta[i] = inv[i];
      for (int k = 0; k < 3; ++k) mb[i][k] = inv[i] * m[i][k];
      continue;
    }
    T b(0.0), m0(0.0), m1(0.0), m2(0.0);
    for (int j = 0; j < s.n; ++j) {
      if (s.C[i][j] == 0.0) continue;
      const T w = inv[j] * s.C[i][j];
      b += w;
      m0 += w * m[j][0];
      m1 += w * m[j][1];
      m2 += w * m[j][2];
    }
    beta[i] = b;
    mb[i][0] = m0;
    mb[i][1] = m1;
    mb[i][2] = m2;
  }
}

template <class T> void cross(const T a[3], const T b[3], T out[3])
{
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}
template <class T> T dot(const T a[3], const T b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// M = L_e(true) times the inverse the law uses (eq. (14), (28)/(29)); p = (theta, alpha offset (rad),
// r scale, d scale). The estimated model: n^ (ROTATED_TRUE: R_z(theta) n; FIXED_DESIRED: R_z(theta)
// n*), the estimated rings, the readings at which L_e is taken (measured = true, or delta*).
template <class T>
Fail closedLoopT(const Setup &s, const T n[3], const T delta[], const T inv[], const T p[4], T M[3][3], int &bad)
{
  // true reduced model and L_e (eq. (7)/(10))
  T m[kMaxN][3];
  for (int j = 0; j < s.n; ++j)
    for (int k = 0; k < 3; ++k) m[j][k] = delta[j] * s.A[j][k] + s.S[j][k];  // eq. (8): m_Sj
  T beta[3], mb[3][3];
  reduceT(s, inv, m, beta, mb);
  T L[3][6];
  for (int i = 0; i < 3; ++i) {
    T mxn[3];
    cross(mb[i], n, mxn);
    for (int k = 0; k < 3; ++k) {
      L[i][k] = beta[i] * n[k];
      L[i][3 + k] = mxn[k];
    }
  }
  // estimated normal
  const T ct = cosT(p[0]), st = sinT(p[0]);
  T nh[3];
  if (s.rotatedTrue) {
    nh[0] = ct * n[0] - st * n[1];
    nh[1] = st * n[0] + ct * n[1];
    nh[2] = n[2];
  } else {  // n* = (0, 1, 0)
    nh[0] = -st;
    nh[1] = ct;
    nh[2] = T(0.0);
  }
  // estimated sensors and reduced model at 'at' (eq. (8)/(11) with hats)
  T invh[kMaxN], mh[kMaxN][3];
  for (int j = 0; j < s.n; ++j) {
    T Sh[3], Ah[3];
    if (s.ring) {
      const T ang = T(s.alpha[j]) + p[1] * s.sign[j];
      const T ca = cosT(ang), sa = sinT(ang), rh = p[2] * s.r[j];
      Sh[0] = rh * ca;
      Sh[1] = rh * sa;
      Sh[2] = p[3] * s.d[j];
      Ah[0] = ca;
      Ah[1] = sa;
      Ah[2] = T(0.0);
    } else {
      for (int k = 0; k < 3; ++k) {
        Sh[k] = T(s.S[j][k]);
        Ah[k] = T(s.A[j][k]);
      }
    }
    const T c = dot(nh, Ah);
    if (!(hi(c) < -vpProximity::kMinFacing)) {
      bad = j;
      return Fail::EstNotFacing;
    }
    invh[j] = T(-1.0) / c;
    const T at = s.desired ? T(s.deltaStar[j]) : delta[j];
    for (int k = 0; k < 3; ++k) mh[j][k] = at * Ah[k] + Sh[k];
  }
  T bh[3], mbh[3][3];
  reduceT(s, invh, mh, bh, mbh);
  // L^- (eq. (20)-(21)): column j = (1/l) [m_{j+} x m_{j-} ; beta_{j+} m_{j-} - beta_{j-} m_{j+}]
  T cj[3][3], t[3];
  for (int j = 0; j < 3; ++j) {
    const int jp = j == 2 ? 0 : j + 1, jm = j == 0 ? 2 : j - 1;
    cross(mbh[jp], mbh[jm], cj[j]);
    t[j] = dot(nh, cj[j]);
  }
  T l(0.0);
  double scale = 0.0;  // l_scale = sum_i |beta_{i-}| |m_i| |m_{i+}|: an upper bound under upward rounding
  for (int i = 0; i < 3; ++i) {
    const int ip = i == 2 ? 0 : i + 1, im = i == 0 ? 2 : i - 1;
    l += bh[im] * t[im];
    scale += std::sqrt(hi(sqr(mbh[i][0]) + sqr(mbh[i][1]) + sqr(mbh[i][2]))) *
             std::sqrt(hi(sqr(mbh[ip][0]) + sqr(mbh[ip][1]) + sqr(mbh[ip][2]))) * mag(bh[im]);
  }
  // the library's singularity test (kMinRelativeL, eq. (21)) holding over the whole box
  const double lMin = std::min(std::fabs(lo(l)), std::fabs(hi(l)));
  if (!(lo(l) > 0.0 || hi(l) < 0.0) || !(lMin >= vpProximity::kMinRelativeL * scale)) {
    bad = -1;
    return Fail::Singular;
  }
  const T invL = T(1.0) / l;
  T Li[6][3];
  for (int j = 0; j < 3; ++j) {
    const int jp = j == 2 ? 0 : j + 1, jm = j == 0 ? 2 : j - 1;
    T dcol[3];
    for (int k = 0; k < 3; ++k) {
      dcol[k] = (bh[jp] * mbh[jm][k] - bh[jm] * mbh[jp][k]) * invL;
      Li[k][j] = cj[j][k] * invL;
      Li[3 + k][j] = dcol[k];
    }
    if (s.classical) {
      // eq. (19): L^+ = P^ L^-: top n^ (n^ . top) = n^ (t_j / l), bottom d - n^ (n^ . d)
      const T nt = t[j] * invL, nb = dot(nh, dcol);
      for (int k = 0; k < 3; ++k) {
        Li[k][j] = nh[k] * nt;
        Li[3 + k][j] = dcol[k] - nh[k] * nb;
      }
    }
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      T x(0.0);
      for (int k = 0; k < 6; ++k) x += L[i][k] * Li[k][j];
      M[i][j] = x;
    }
  return Fail::None;
}

std::string failText(Fail f, int bad)
{
  const std::string who = bad >= 0 ? "sensor " + std::to_string(bad + 1) : std::string("a sensor");
  switch (f) {
  case Fail::None: return "proven";
  case Fail::TrueNotFacing: return who + " may not face the plane";
  case Fail::ReadingOutOfRange: return who + "'s reading may leave (0, max range]";
  case Fail::EstNotFacing: return who + " of the estimated model may not face the estimated plane";
  case Fail::Singular: return "l of eq. (21) may vanish (estimated model singular)";
  }
  return "?";
}

void checkRange(const vpProximityCertificate::Range &r, const char *name, bool positive = false)
{
  if (!(std::isfinite(r.lo) && std::isfinite(r.hi) && r.lo <= r.hi) || (positive && !(r.lo > 0.0)))
    throw vpProximityException(vpProximityException::badParameter,
                               std::string("vpProximityCertificate: ") + name + " = [" + std::to_string(r.lo) + ", " +
                                 std::to_string(r.hi) + "]: must be finite with lo <= hi" +
                                 (positive ? " and lo > 0" : ""));
}

// ---- the branch and bound -----------------------------------------------------------------------
constexpr int kDims = 7;
constexpr double kErrorSplitLag = 16.0;  // D, rx, rz (state) and theta, alpha offset, r scale, d scale (model errors)
struct Box {
  double lo[kDims], hi[kDims];
  int depth{0};
  double vlo{0.0};
  bool operator>(const Box &o) const { return vlo > o.vlo; }
};

struct Prover {
  const Setup &s;
  const vpProximityCertificate::Problem &pb;
  const vpProximityCertificate::Region &region;
  Interval R[3][3], P[3][3];
  double Rd[3][3];
  // Gershgorin's discs are tested on T^T Q T (congruent to Q: the same sign of its eigenvalues),
  // T = U L^(-1/2) from W = U L U^T, so that T^T Q* T = 2 I at the goal: diagonally dominant
  // however elongated V is.
  Interval T[3][3];

  Prover(const Setup &setup, const vpProximityCertificate::Problem &p, const vpProximityCertificate::Region &reg,
         const Eigen::Matrix3d &Rm, const Eigen::Matrix3d &Tm)
    : s(setup), pb(p), region(reg)
  {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) T[i][j] = Interval(Tm(i, j));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        Rd[i][j] = Rm(i, j);
        R[i][j] = Interval(Rm(i, j));
      }
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        Interval x(0.0);
        for (int k = 0; k < 3; ++k) x += R[k][i] * R[k][j];
        P[i][j] = x;  // P = R^T R exactly (enclosed)
      }
  }
  // Lower bound of V = |R e|^2 over the state part of the box; false when e is not defined there.
  bool valueLower(const double *blo, const double *bhi, double &vlo, Interval e[3], Interval n[3], Interval delta[],
                  Interval inv[], Fail &fail, int &bad) const
  {
    const Interval D(blo[0], bhi[0]);
    normalT(degToRad(Interval(blo[1], bhi[1])), degToRad(Interval(blo[2], bhi[2])), n);
    fail = errorT(s, D, n, delta, inv, e, bad);
    if (fail == Fail::TrueNotFacing) return false;
    Interval v(0.0);
    for (int k = 0; k < 3; ++k) v += sqr(R[k][0] * e[0] + R[k][1] * e[1] + R[k][2] * e[2]);
    vlo = std::max(0.0, v.lower());
    return true;
  }
  double valueLowerOnly(const double *blo, const double *bhi) const
  {
    Interval e[3], n[3], delta[kMaxN], inv[kMaxN];
    double vlo = 0.0;
    Fail f;
    int bad;
    return valueLower(blo, bhi, vlo, e, n, delta, inv, f, bad) ? vlo : 0.0;
  }
  double valueUpper(const double *blo, const double *bhi) const
  {
    Interval e[3], n[3], delta[kMaxN], inv[kMaxN];
    double vlo = 0.0;
    Fail f;
    int bad;
    if (!valueLower(blo, bhi, vlo, e, n, delta, inv, f, bad)) return kInf;
    Interval v(0.0);
    for (int k = 0; k < 3; ++k) v += sqr(R[k][0] * e[0] + R[k][1] * e[1] + R[k][2] * e[2]);
    return v.upper();
  }
  // The closed loop's Q = P M + M^T P at one point (point intervals): the centre of the mean-value form.
  bool pointQ(const double *x, Interval Q[3][3]) const
  {
    Interval n[3], delta[kMaxN], inv[kMaxN], e[3];
    normalT(degToRad(Interval(x[1])), degToRad(Interval(x[2])), n);
    int bad = -1;
    if (errorT(s, Interval(x[0]), n, delta, inv, e, bad) == Fail::TrueNotFacing) return false;
    const Interval p[4] = {degToRad(Interval(x[3])), degToRad(Interval(x[4])), Interval(x[5]), Interval(x[6])};
    Interval M[3][3];
    if (closedLoopT(s, n, delta, inv, p, M, bad) != Fail::None) return false;
    for (int i = 0; i < 3; ++i)
      for (int j = i; j < 3; ++j) {
        Interval v(0.0);
        for (int k = 0; k < 3; ++k) v += P[i][k] * M[k][j] + M[k][i] * P[k][j];
        Q[i][j] = Q[j][i] = v;
      }
    return true;
  }
  // The proof on one box: q = Gershgorin lower bound of lambda_min(P M + M^T P) (> 0: proven), Q
  // enclosed by the intersection of its natural enclosure and its mean-value form in the K
  // coordinates of the box that vary (dims).
  template <int K> Fail proveT(const Box &b, const int *dims, double &q, int &bad) const
  {
    Dual<K> x[kDims];
    for (int d = 0; d < kDims; ++d) x[d] = Dual<K>(Interval(b.lo[d], b.hi[d]));
    for (int k = 0; k < K; ++k) x[dims[k]].d[k] = Interval(1.0);
    Dual<K> n[3], delta[kMaxN], inv[kMaxN], e[3];
    normalT(degToRad(x[1]), degToRad(x[2]), n);
    Fail f = errorT(s, x[0], n, delta, inv, e, bad);
    if (f != Fail::None) return f;
    const Dual<K> p[4] = {degToRad(x[3]), degToRad(x[4]), x[5], x[6]};
    Dual<K> M[3][3];
    f = closedLoopT(s, n, delta, inv, p, M, bad);
    if (f != Fail::None) return f;
    double mid[kDims];
    for (int d = 0; d < kDims; ++d) mid[d] = std::min(b.hi[d], std::max(b.lo[d], 0.5 * (b.lo[d] + b.hi[d])));
    Interval Qm[3][3];
    const bool centred = pointQ(mid, Qm);
    Interval Q[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = i; j < 3; ++j) {
        Dual<K> v(0.0);
        for (int k = 0; k < 3; ++k) v += Dual<K>(P[i][k]) * M[k][j] + M[k][i] * Dual<K>(P[k][j]);
        Interval qij = v.v;
        if (centred) {
          Interval mv = Qm[i][j];
          for (int k = 0; k < K; ++k) mv += v.d[k] * (Interval(b.lo[dims[k]], b.hi[dims[k]]) - Interval(mid[dims[k]]));
          if (!boost::numeric::overlap(mv, qij)) mv = qij;  // cannot happen with sound enclosures
          qij = boost::numeric::intersect(qij, mv);
        }
        Q[i][j] = Q[j][i] = qij;
      }
    Interval Qt[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = i; j < 3; ++j) {
        Interval v(0.0);
        for (int k = 0; k < 3; ++k)
          for (int l = 0; l < 3; ++l) v += T[k][i] * Q[k][l] * T[l][j];
        Qt[i][j] = Qt[j][i] = v;
      }
    q = kInf;
    for (int i = 0; i < 3; ++i) {
      Interval radius(0.0);
      for (int j = 0; j < 3; ++j)
        if (j != i) radius += Interval(mag(Qt[i][j]));
      q = std::min(q, (Qt[i][i] - radius).lower());  // eq. (17)-(18) on the interval matrix T^T Q T
    }
    return Fail::None;
  }
  Fail prove(const Box &b, double &q, int &bad) const
  {
    int dims[kDims], k = 0;
    for (int d = 0; d < kDims; ++d)
      if (b.hi[d] > b.lo[d]) dims[k++] = d;
    if (k <= 3) {
      while (k < 3) dims[k++] = 0;  // a repeated coordinate adds a zero-width term
      return proveT<3>(b, dims, q, bad);
    }
    while (k < kDims) dims[k++] = 0;
    return proveT<kDims>(b, dims, q, bad);
  }
  // Lower bound of V over the faces of the box lying on the region's boundary (kInf: none).
  double faceLower(const Box &b) const
  {
    const double rlo[3] = {region.distance_m.lo, region.rx_deg.lo, region.rz_deg.lo};
    const double rhi[3] = {region.distance_m.hi, region.rx_deg.hi, region.rz_deg.hi};
    double best = kInf;
    for (int d = 0; d < 3; ++d)
      for (int side = 0; side < 2; ++side) {
        const double at = side == 0 ? rlo[d] : rhi[d];
        if ((side == 0 ? b.lo[d] : b.hi[d]) != at) continue;
        double flo[kDims], fhi[kDims];
        std::copy(b.lo, b.lo + kDims, flo);
        std::copy(b.hi, b.hi + kDims, fhi);
        flo[d] = fhi[d] = at;
        best = std::min(best, valueLowerOnly(flo, fhi));
      }
    return best;
  }
};

vpProximityCertificate::Region stateOf(const Box &b)
{
  return {{b.lo[0], b.hi[0]}, {b.lo[1], b.hi[1]}, {b.lo[2], b.hi[2]}};
}
}  // namespace

const char *vpProximityCertificate::toString(Outcome o)
{
  switch (o) {
  case CERTIFIED: return "certified";
  case NOT_LOCALLY_STABLE: return "not_locally_stable";
  case GOAL_NOT_PROVEN: return "goal_not_proven";
  case INVALID_PROBLEM: return "invalid_problem";
  }
  return "?";
}

Eigen::Vector3d vpProximityCertificate::planeNormal(double rx_deg, double rz_deg)
{
  double n[3];
  normalT(degToRad(rx_deg), degToRad(rz_deg), n);
  return Eigen::Vector3d(n[0], n[1], n[2]);
}

bool vpProximityCertificate::evaluate(const Problem &pb, double distance_m, double rx_deg, double rz_deg,
                                      double theta_deg, double alpha_offset_deg, double r_scale, double d_scale,
                                      Eigen::Vector3d &e, Eigen::Matrix3d &M, std::string *why)
{
  const Setup s = makeSetup(pb);
  double n[3], delta[kMaxN], inv[kMaxN], ee[3], MM[3][3];
  normalT(degToRad(rx_deg), degToRad(rz_deg), n);
  int bad = -1;
  Fail f = errorT(s, distance_m, n, delta, inv, ee, bad);
  if (f == Fail::TrueNotFacing) {
    if (why) *why = failText(f, bad);
    return false;
  }
  const double p[4] = {degToRad(theta_deg), degToRad(alpha_offset_deg), r_scale, d_scale};
  f = closedLoopT(s, n, delta, inv, p, MM, bad);
  if (f != Fail::None) {
    if (why) *why = failText(f, bad);
    return false;
  }
  for (int i = 0; i < 3; ++i) {
    e(i) = ee[i];
    for (int j = 0; j < 3; ++j) M(i, j) = MM[i][j];
  }
  return true;
}

bool vpProximityCertificate::lyapunov(const Eigen::Matrix3d &M, Eigen::Matrix3d &P, const Eigen::Matrix3d &W)
{
  // vec(M^T P + P M) = (I (x) M^T + M^T (x) I) vec(P) = vec(2 I)
  Eigen::Matrix<double, 9, 9> K;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity(), Mt = M.transpose();
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) K.block<3, 3>(3 * a, 3 * b) = I(a, b) * Mt + Mt(a, b) * I;
  Eigen::Matrix<double, 9, 1> rhs;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) rhs(3 * c + r) = 2.0 * W(r, c);
  const Eigen::FullPivLU<Eigen::Matrix<double, 9, 9>> lu(K);
  if (!lu.isInvertible()) return false;
  const Eigen::Matrix<double, 9, 1> x = lu.solve(rhs);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) P(r, c) = x(3 * c + r);
  P = 0.5 * (P + P.transpose()).eval();
  if (!P.allFinite()) return false;
  const Eigen::ComplexEigenSolver<Eigen::Matrix3d> es(M, false);
  for (int i = 0; i < 3; ++i)
    if (!(es.eigenvalues()(i).real() > 0.0)) return false;
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(P, Eigen::EigenvaluesOnly).eigenvalues().minCoeff() > 0.0;
}

vpProximityCertificate::Result vpProximityCertificate::certify(const Problem &pb, const Region &region,
                                                               const Options &opt)
{
  checkRange(region.distance_m, "region distance_m", true);
  checkRange(region.rx_deg, "region rx_deg");
  checkRange(region.rz_deg, "region rz_deg");
  checkRange(pb.errors.theta_deg, "theta_deg");
  checkRange(pb.errors.alpha_offset_deg, "alpha_offset_deg");
  checkRange(pb.errors.r_scale, "r_scale", true);
  checkRange(pb.errors.d_scale, "d_scale", true);
  if (!(pb.desiredDistance > 0.0 && std::isfinite(pb.desiredDistance) && pb.maxRange > 0.0 && pb.lambda > 0.0))
    throw vpProximityException(vpProximityException::badParameter,
                               "vpProximityCertificate: desiredDistance, maxRange and lambda must be > 0");
  if (!pb.alphaOffsetSign.empty() && pb.alphaOffsetSign.size() != pb.trueArray.size())
    throw vpProximityException(vpProximityException::badDimension,
                               "vpProximityCertificate: alphaOffsetSign has " + std::to_string(pb.alphaOffsetSign.size()) +
                                 " entries, the array " + std::to_string(pb.trueArray.size()) + " sensors");

  Result res;
  res.desiredDistance = pb.desiredDistance;
  const Setup s = makeSetup(pb);
  const ErrorBox &eb = pb.errors;
  if (!s.ring && (eb.alpha_offset_deg.lo != 0.0 || eb.alpha_offset_deg.hi != 0.0 || eb.r_scale.lo != 1.0 ||
                  eb.r_scale.hi != 1.0 || eb.d_scale.lo != 1.0 || eb.d_scale.hi != 1.0)) {
    res.message = "the array is not on rings: only theta may vary (alpha offset 0, scales 1)";
    return res;
  }
  const double D0 = pb.desiredDistance;
  if (!(region.distance_m.lo < D0 && D0 < region.distance_m.hi && region.rx_deg.lo < 0.0 && 0.0 < region.rx_deg.hi &&
        region.rz_deg.lo < 0.0 && 0.0 < region.rz_deg.hi)) {
    res.message = "the goal (D* = " + std::to_string(D0) + " m, 0, 0) is not inside the region";
    return res;
  }
  // 1. The spectrum of M* at the nominal model, 2. P.
  Eigen::Vector3d e0;
  Eigen::Matrix3d Mstar;
  std::string why;
  if (!evaluate(pb, D0, 0.0, 0.0, eb.theta_deg.mid(), eb.alpha_offset_deg.mid(), eb.r_scale.mid(), eb.d_scale.mid(),
                e0, Mstar, &why)) {
    res.message = "the nominal model is degenerate at the goal: " + why;
    return res;
  }
  const Eigen::ComplexEigenSolver<Eigen::Matrix3d> es(Mstar, false);
  res.minReEigDesired = kInf;
  for (int i = 0; i < 3; ++i) {
    res.eigDesired[i] = es.eigenvalues()(i);
    res.minReEigDesired = std::min(res.minReEigDesired, res.eigDesired[i].real());
  }
  if (!(pb.elongation >= 1.0 && std::isfinite(pb.elongation) && pb.shapeAxis.allFinite()))
    throw vpProximityException(vpProximityException::badParameter,
                               "vpProximityCertificate: elongation must be >= 1 and finite, shapeAxis finite");
  if (pb.elongation > 1.0) {
    Eigen::Vector3d u = pb.shapeAxis;
    if (u.norm() == 0.0) {  // e for a small translation away from the goal
      Eigen::Vector3d eT;
      Eigen::Matrix3d unused;
      evaluate(pb, D0 * 1.01, 0.0, 0.0, eb.theta_deg.mid(), eb.alpha_offset_deg.mid(), eb.r_scale.mid(),
               eb.d_scale.mid(), eT, unused);
      u = eT;
    }
    u.normalize();
    res.W = Eigen::Matrix3d::Identity() + (1.0 / (pb.elongation * pb.elongation) - 1.0) * u * u.transpose();
  }
  if (!lyapunov(Mstar, res.P, res.W)) {
    res.outcome = NOT_LOCALLY_STABLE;
    std::ostringstream os;
    os << "M at the goal has an eigenvalue with Re <= 0 (min Re = " << res.minReEigDesired
       << "): the linearised loop is not stable, no Lyapunov certificate exists";
    res.message = os.str();
    return res;
  }
  const Eigen::LLT<Eigen::Matrix3d> llt(res.P);
  res.R = llt.matrixU();
  res.P = res.R.transpose() * res.R;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> wes(res.W);
  const Eigen::Matrix3d Tm = wes.eigenvectors() * wes.eigenvalues().cwiseSqrt().cwiseInverse().asDiagonal();
  // y^T (T^T Q T) y >= q |y|^2 with e = T y gives e^T Q e >= q |e|^2 / |T|^2 (|T|_2^2 = 1 / min eig W)
  const double tNorm2 = 1.0 / wes.eigenvalues().minCoeff() * (1.0 + 1e-9);

  // 3-4. Best-first branch and bound, every interval operation rounding outward.
  double cBest = kInf;
  struct Proven {
    double vlo, q;
  };
  std::vector<Proven> proven;
  {
    const UpwardRounding upward;
    const Prover pr(s, pb, region, res.R, Tm);
    const double scale[kDims] = {region.distance_m.width(), region.rx_deg.width(), region.rz_deg.width(),
                                 eb.theta_deg.width(),      eb.alpha_offset_deg.width(), eb.r_scale.width(),
                                 eb.d_scale.width()};
    std::priority_queue<Box, std::vector<Box>, std::greater<Box>> heap;
    const int k0 = std::max(1, opt.initialSplits);
    const double rlo[3] = {region.distance_m.lo, region.rx_deg.lo, region.rz_deg.lo};
    const double rhi[3] = {region.distance_m.hi, region.rx_deg.hi, region.rz_deg.hi};
    for (int a = 0; a < k0; ++a)
      for (int b = 0; b < k0; ++b)
        for (int c = 0; c < k0; ++c) {
          Box bx;
          const int idx[3] = {a, b, c};
          for (int d = 0; d < 3; ++d) {
            bx.lo[d] = idx[d] == 0 ? rlo[d] : rlo[d] + (rhi[d] - rlo[d]) * idx[d] / k0;
            bx.hi[d] = idx[d] == k0 - 1 ? rhi[d] : rlo[d] + (rhi[d] - rlo[d]) * (idx[d] + 1) / k0;
          }
          const Range er[4] = {eb.theta_deg, eb.alpha_offset_deg, eb.r_scale, eb.d_scale};
          for (int d = 0; d < 4; ++d) {
            bx.lo[3 + d] = er[d].lo;
            bx.hi[3 + d] = er[d].hi;
          }
          bx.vlo = pr.valueLowerOnly(bx.lo, bx.hi);
          heap.push(bx);
        }
    while (!heap.empty()) {
      Box b = heap.top();
      if (b.vlo >= cBest) break;
      heap.pop();
      if (res.boxesEvaluated >= opt.maxBoxes) {
        res.budgetExhausted = true;
        cBest = b.vlo;
        res.limit = {stateOf(b), "box budget exhausted (Options::maxBoxes)"};
        break;
      }
      ++res.boxesEvaluated;
      res.maxDepthReached = std::max(res.maxDepthReached, b.depth);
      double q = -kInf;
      int bad = -1;
      const Fail f = pr.prove(b, q, bad);
      const bool ok = f == Fail::None && q > 0.0;
      const double face = pr.faceLower(b);
      if (ok && face >= cBest) {
        proven.push_back({b.vlo, q});
        continue;
      }
      if (b.depth < opt.maxDepth) {
        int best = -1;
        double w = 0.0;
        for (int d = 0; d < kDims; ++d) {
          if (!(scale[d] > 0.0)) continue;
          // A model-error coordinate is split only once the state's are kErrorSplitLag times finer
          // (relative to their ranges): the error box is a parameter of the proof, the state the
          // domain, and splitting both alike multiplies the boxes without tightening V's bound.
          const double rel = (b.hi[d] - b.lo[d]) / scale[d] / (d >= 3 ? kErrorSplitLag : 1.0);
          if (rel > w) {
            w = rel;
            best = d;
          }
        }
        if (best >= 0) {
          const double mid = 0.5 * (b.lo[best] + b.hi[best]);
          if (mid > b.lo[best] && mid < b.hi[best]) {
            Box c1 = b, c2 = b;
            c1.hi[best] = c2.lo[best] = mid;
            c1.depth = c2.depth = b.depth + 1;
            c1.vlo = std::max(b.vlo, pr.valueLowerOnly(c1.lo, c1.hi));
            c2.vlo = std::max(b.vlo, pr.valueLowerOnly(c2.lo, c2.hi));
            heap.push(c1);
            heap.push(c2);
            continue;
          }
        }
      }
      // Cannot refine: this box limits c.
      const double cap = ok ? face : b.vlo;
      if (cap < cBest) {
        cBest = cap;
        const NearestRounding nearest;  // decimal output as usual
        std::ostringstream os;
        if (ok)
          os << "region boundary";
        else if (f == Fail::None)
          os << "dV/dt < 0 not proven (Gershgorin lower bound of eig(P M + M^T P) = " << q << ")";
        else
          os << failText(f, bad);
        res.limit = {stateOf(b), os.str()};
      }
    }
  }
  if (!std::isfinite(cBest)) {
    // Everything proven and no face reached: cannot happen (the region's faces bound c).
    cBest = 0.0;
    res.limit.reason = "no boundary face evaluated";
  }
  res.c = cBest;
  res.qMin = kInf;
  for (const Proven &p : proven)
    if (p.vlo < cBest) {
      ++res.boxesProven;
      res.qMin = std::min(res.qMin, p.q);
    }
  if (!(res.c > 0.0) || !std::isfinite(res.qMin)) {
    res.outcome = GOAL_NOT_PROVEN;
    res.c = 0.0;
    res.message = "the proof does not close around the goal: " + res.limit.reason;
    return res;
  }
  const double pMax = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(res.P, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  res.qMin /= tNorm2;
  res.rate = pb.lambda * res.qMin / (pMax * (1.0 + 1e-9));
  res.outcome = CERTIFIED;
  std::ostringstream os;
  os << "V = e^T P e < " << res.c << " certified (" << res.boxesProven << " boxes proven of " << res.boxesEvaluated
     << " evaluated); c limited by: " << res.limit.reason;
  res.message = os.str();
  return res;
}

vpProximityCertificate::Result vpProximityCertificate::certify(const Problem &pb, const Region &region)
{
  return certify(pb, region, Options());
}

double vpProximityCertificate::Result::value(const Problem &pb, double distance_m, double rx_deg, double rz_deg) const
{
  const Setup s = makeSetup(pb);
  double n[3], delta[kMaxN], inv[kMaxN], e[3];
  normalT(degToRad(rx_deg), degToRad(rz_deg), n);
  int bad = -1;
  if (errorT(s, distance_m, n, delta, inv, e, bad) == Fail::TrueNotFacing) return kInf;
  double v = 0.0;
  for (int k = 0; k < 3; ++k) v += sqr(R(k, 0) * e[0] + R(k, 1) * e[1] + R(k, 2) * e[2]);
  return v;
}

bool vpProximityCertificate::Result::contains(const Problem &pb, double distance_m, double rx_deg, double rz_deg) const
{
  return outcome == CERTIFIED && value(pb, distance_m, rx_deg, rz_deg) < c * (1.0 - 1e-9);
}

double vpProximityCertificate::Result::upperValue(const Problem &pb, const Region &box) const
{
  const Setup s = makeSetup(pb);
  const Region whole = box;
  const UpwardRounding upward;
  const Prover pr(s, pb, whole, R, Eigen::Matrix3d::Identity());
  const double blo[kDims] = {box.distance_m.lo, box.rx_deg.lo, box.rz_deg.lo, 0, 0, 1, 1};
  const double bhi[kDims] = {box.distance_m.hi, box.rx_deg.hi, box.rz_deg.hi, 0, 0, 1, 1};
  return pr.valueUpper(blo, bhi);
}

double vpProximityCertificate::Result::timeBound(double v0, double threshold) const
{
  // |e|_inf <= |e|_2 <= sqrt(V / lambda_min(P)), V(t) <= v0 exp(-rate t)
  const double pMin = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(P, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
  const double vEnd = pMin * threshold * threshold;
  if (!(rate > 0.0)) return kInf;
  return v0 <= vEnd ? 0.0 : std::log(v0 / vEnd) / rate;
}
