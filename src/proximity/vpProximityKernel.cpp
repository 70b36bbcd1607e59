// SPDX-License-Identifier: GPL-2.0-or-later
// Allocation-free kernels of the proximity servo (Thomas & Chaumette, RA-L 2023).
// Every quantity is expressed in F_E. Indices i+ / i- are circular on {0, 1, 2}.
#include "vpProximityKernel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include <Eigen/Eigenvalues>

namespace vpProximityKernel
{
const char *toString(Status s)
{
  switch (s) {
  case Status::Ok:
    return "ok";
  case Status::BadSize:
    return "readings size differs from the number of sensors";
  case Status::InvalidNormal:
    return "surface normal n_T zero, not unit or not finite";
  case Status::SensorNotFacing:
    return "a sensor axis is parallel to or points away from the plane (n_T . n_Si >= -kMinFacing)";
  case Status::Singular:
    return "interaction matrix singular: |l| of eq. (21) below kMinRelativeL * l_scale";
  case Status::NonFinite:
    return "a reading is not finite";
  }
  return "unknown status";
}

namespace
{
/*! Calls f(N, Ident) with the compile-time shape of \p g, as std::integral_constant and
    std::bool_constant: N = 3 with C = I (eq. (8)), N = 3 and N = 4 (the paper's arrays, loops
    unrolled), otherwise N = 0 (a run-time loop over g.n sensors). */
template <typename F> EIGEN_ALWAYS_INLINE auto byShape(const Geometry &g, F &&f)
{
  if (g.identityC && g.n == 3)
    return f(std::integral_constant<int, 3>{}, std::true_type{});
  if (g.n == 3)
    return f(std::integral_constant<int, 3>{}, std::false_type{});
  if (g.n == 4)
    return f(std::integral_constant<int, 4>{}, std::false_type{});
  return f(std::integral_constant<int, 0>{}, std::false_type{});
}

EIGEN_ALWAYS_INLINE Status checkNormalT(const Vec3 &n_T)
{
  if (!n_T.allFinite())
    return Status::InvalidNormal;
  // | |n| - 1 | <= tol  <=>  (1 - tol)^2 <= |n|^2 <= (1 + tol)^2 (no square root on the hot path)
  const double n2 = n_T.squaredNorm();
  constexpr double lo = (1.0 - kNormalUnitTolerance) * (1.0 - kNormalUnitTolerance);
  constexpr double hi = (1.0 + kNormalUnitTolerance) * (1.0 + kNormalUnitTolerance);
  if (!(n2 >= lo && n2 <= hi))
    return Status::InvalidNormal;
  return Status::Ok;
}

/*! eq. (7)/(10)/(13): row i = [beta_i n_T^T, (m_beta_i x n_T)^T]. */
EIGEN_ALWAYS_INLINE void interactionT(const Reduced &r, Mat36 &L)
{
  for (int i = 0; i < 3; ++i) {
    L.block<1, 3>(i, 0) = r.beta(i) * r.n_T.transpose();
    L.block<1, 3>(i, 3) = r.m_beta.col(i).cross(r.n_T).transpose();
  }
}
/*! eq. (8)/(11) with the number of sensors N known at compile time (N = 0: g.n, at most
    kMaxSensors) and, when Ident, C = I (eq. (8): no sum over C). The sums of eq. (11) run over j in
    sensor order, as they always have; for C = I they add exact zeros, which Ident leaves out. */
template <int N, bool Ident>
EIGEN_ALWAYS_INLINE Status reduceT(const Geometry &g, const double *delta, const Vec3 &n_T, Reduced &out, int *bad_sensor)
{
  if (checkNormalT(n_T) != Status::Ok)
    return Status::InvalidNormal;
  const int ns = N > 0 ? N : g.n;
  constexpr int cap = N > 0 ? N : kMaxSensors;
  const double nx = n_T(0), ny = n_T(1), nz = n_T(2);
  const double *S = g.origins.data(), *A = g.axes.data(), *C = g.C.data();  // column j at 3 j
  double inv[cap], m[cap][3];
  for (int j = 0; j < ns; ++j) {
    const double dj = delta[j];
    if (!std::isfinite(dj)) {
      if (bad_sensor)
        *bad_sensor = j;
      return Status::NonFinite;
    }
    const double c = nx * A[3 * j] + ny * A[3 * j + 1] + nz * A[3 * j + 2];  // n_T . n_Sj
    if (!(c < -kMinFacing)) {
      if (bad_sensor)
        *bad_sensor = j;
      return Status::SensorNotFacing;
    }
    inv[j] = -1.0 / c;
    for (int k = 0; k < 3; ++k)
      m[j][k] = S[3 * j + k] + dj * A[3 * j + k];  // eq. (8): m_Sj = S_j + delta_j n_Sj
  }
  if constexpr (Ident) {
    // eq. (8): beta_i = -1 / (n_T . n_Si), m_beta_i = beta_i m_Si
    for (int i = 0; i < 3; ++i) {
      out.beta(i) = inv[i];
      for (int k = 0; k < 3; ++k)
        out.m_beta(k, i) = inv[i] * m[i][k];
    }
  } else {
    // eq. (11): beta_i = sum_j -C(i,j) / (n_T . n_Sj), m_beta_i = sum_j -C(i,j) / (n_T . n_Sj) m_Sj
    for (int i = 0; i < 3; ++i) {
      double b = 0.0, m0 = 0.0, m1 = 0.0, m2 = 0.0;
      for (int j = 0; j < ns; ++j) {
        const double w = C[3 * j + i] * inv[j];
        b += w;
        m0 += w * m[j][0];
        m1 += w * m[j][1];
        m2 += w * m[j][2];
      }
      out.beta(i) = b;
      out.m_beta(0, i) = m0;
      out.m_beta(1, i) = m1;
      out.m_beta(2, i) = m2;
    }
  }
  out.n_T = n_T;
  return Status::Ok;
}

/*! eq. (6)/(9): e = C (delta - delta*), summed over j in sensor order (C = I: e = delta - delta*). */
template <int N, bool Ident> inline void taskErrorT(const Geometry &g, const double *delta, const double *delta_star, Vec3 &e)
{
  if constexpr (Ident) {
    for (int i = 0; i < 3; ++i)
      e(i) = delta[i] - delta_star[i];
  } else {
    const int ns = N > 0 ? N : g.n;
    const double *C = g.C.data();
    double e0 = 0.0, e1 = 0.0, e2 = 0.0;
    for (int j = 0; j < ns; ++j) {
      const double d = delta[j] - delta_star[j];
      e0 += d * C[3 * j];
      e1 += d * C[3 * j + 1];
      e2 += d * C[3 * j + 2];
    }
    e = Vec3(e0, e1, e2);
  }
}

/*! eq. (20)-(21): L^- and l from the reduced model; when \p Lplus is given, also L^+ = P L^-
    (eq. (19)) with its top block n_T (t_j / l), t_j = n_T . c_j the term of l already computed.
    See generalizedInverse() for the singularity test. */
EIGEN_ALWAYS_INLINE Status inverseT(const Reduced &r, Mat63 &Lminus, Mat63 *Lplus, double *l_out)
{
  const double nx = r.n_T(0), ny = r.n_T(1), nz = r.n_T(2);
  double c[3][3], t[3], a1[3];
  for (int j = 0; j < 3; ++j) {
    // c_j = m_{j+} x m_{j-}: the top block of column j of l L^-; t_j = n_T . c_j
    const int p = next(j), q = prev(j);
    c[j][0] = r.m_beta(1, p) * r.m_beta(2, q) - r.m_beta(2, p) * r.m_beta(1, q);
    c[j][1] = r.m_beta(2, p) * r.m_beta(0, q) - r.m_beta(0, p) * r.m_beta(2, q);
    c[j][2] = r.m_beta(0, p) * r.m_beta(1, q) - r.m_beta(1, p) * r.m_beta(0, q);
    t[j] = nx * c[j][0] + ny * c[j][1] + nz * c[j][2];
    a1[j] = std::fabs(r.m_beta(0, j)) + std::fabs(r.m_beta(1, j)) + std::fabs(r.m_beta(2, j));  // |m_j|_1
  }
  // l = sum_i n_T . (beta_{i-} m_i x m_{i+}) = sum_i beta_{i-} t_{i-}; the singularity test
  // |l| >= kMinRelativeL l_scale needs three Euclidean norms: |m|_2 <= |m|_1 gives an upper bound
  // of l_scale without square roots, and passing the test against the bound implies passing it
  // against l_scale; the exact scale is computed only when the cheap test does not settle it.
  double l = 0.0, upper = 0.0;
  for (int i = 0; i < 3; ++i) {
    const int ip = next(i), im = prev(i);
    l += r.beta(im) * t[im];
    upper += std::fabs(r.beta(im)) * a1[i] * a1[ip];
  }
  if (l_out)
    *l_out = l;
  if (!lIsRegular(l, upper)) {
    double scale = 0.0;
    lValue(r, &scale);
    if (!lIsRegular(l, scale)) {
      Lminus.setZero();
      if (Lplus)
        Lplus->setZero();
      return Status::Singular;
    }
  }
  const double inv_l = 1.0 / l;
  for (int j = 0; j < 3; ++j) {
    // eq. (20): column j = (1/l) [m_{j+} x m_{j-} ; beta_{j+} m_{j-} - beta_{j-} m_{j+}]
    const int jp = next(j), jm = prev(j);
    double d[3];
    for (int k = 0; k < 3; ++k) {
      Lminus(k, j) = inv_l * c[j][k];
      d[k] = inv_l * (r.beta(jp) * r.m_beta(k, jm) - r.beta(jm) * r.m_beta(k, jp));
      Lminus(3 + k, j) = d[k];
    }
    if (Lplus) {
      // eq. (19): P L^-_j = [n_T (n_T . top_j) ; bot_j - n_T (n_T . bot_j)], n_T . top_j = t_j / l
      const double nt = inv_l * t[j];
      const double nb = nx * d[0] + ny * d[1] + nz * d[2];
      for (int k = 0; k < 3; ++k) {
        (*Lplus)(k, j) = nt * r.n_T(k);
        (*Lplus)(3 + k, j) = d[k] - nb * r.n_T(k);
      }
    }
  }
  return Status::Ok;
}

template <int N, bool Ident>
Status controlStepT(const Geometry &g, const double *at, const double *delta, const double *delta_star, const Vec3 &n_T,
                    Step &out, int *bad_sensor)
{
  const Status st = reduceT<N, Ident>(g, at, n_T, out.reduced, bad_sensor);
  if (st != Status::Ok)
    return st;
  taskErrorT<N, Ident>(g, delta, delta_star, out.e);
  interactionT(out.reduced, out.L);
  return inverseT(out.reduced, out.Lminus, &out.Lplus, &out.l);
}
}  // namespace

Status checkNormal(const Vec3 &n_T) { return checkNormalT(n_T); }

Status reduce(const Geometry &g, const double *delta, const Vec3 &n_T, Reduced &out, int *bad_sensor)
{
  return byShape(g, [&](auto N, auto Ident) {
    return reduceT<decltype(N)::value, decltype(Ident)::value>(g, delta, n_T, out, bad_sensor);
  });
}

Status controlStep(const Geometry &g, const double *at, const double *delta, const double *delta_star, const Vec3 &n_T,
                   Step &out, int *bad_sensor)
{
  return byShape(g, [&](auto N, auto Ident) {
    return controlStepT<decltype(N)::value, decltype(Ident)::value>(g, at, delta, delta_star, n_T, out, bad_sensor);
  });
}

Status reduce(const Geometry &g, const VecN &delta, const Vec3 &n_T, Reduced &out, int *bad_sensor)
{
  if (delta.size() != g.n)
    return Status::BadSize;
  return reduce(g, delta.data(), n_T, out, bad_sensor);
}

void interaction(const Reduced &r, Mat36 &L) { interactionT(r, L); }

double lValue(const Reduced &r, double *l_scale)
{
  // eq. (20): l = sum_i n_T . (beta_{i-} m_i x m_{i+})
  double l = 0.0, scale = 0.0;
  const Vec3 norms = r.m_beta.colwise().norm().transpose();
  for (int i = 0; i < 3; ++i) {
    const int ip = next(i), im = prev(i);
    l += r.beta(im) * r.n_T.dot(r.m_beta.col(i).cross(r.m_beta.col(ip)));
    scale += std::fabs(r.beta(im)) * norms(i) * norms(ip);
  }
  if (l_scale)
    *l_scale = scale;
  return l;
}

Status generalizedInverse(const Reduced &r, Mat63 &Lminus, double *l_out)
{
  return inverseT(r, Lminus, nullptr, l_out);
}

Status inverses(const Reduced &r, Mat63 &Lminus, Mat63 &Lplus, double *l_out)
{
  return inverseT(r, Lminus, &Lplus, l_out);
}

void projector(const Vec3 &n_T, Mat6 &P)
{
  // eq. (20): P = diag(n n^T, I - n n^T)
  P.setZero();
  const Mat3 nnT = n_T * n_T.transpose();
  P.block<3, 3>(0, 0) = nnT;
  P.block<3, 3>(3, 3) = Mat3::Identity() - nnT;
}

void pseudoInverseFromGeneralized(const Vec3 &n_T, const Mat63 &Lminus, Mat63 &Lplus)
{
  // eq. (19): L^+ = P L^-; top block n (n^T x), bottom block x - n (n^T x). Safe if Lplus aliases Lminus.
  for (int j = 0; j < 3; ++j) {
    const Vec3 top = Lminus.block<3, 1>(0, j);
    const Vec3 bot = Lminus.block<3, 1>(3, j);
    Lplus.block<3, 1>(0, j) = n_T.dot(top) * n_T;
    Lplus.block<3, 1>(3, j) = bot - n_T.dot(bot) * n_T;
  }
}

void taskError(const Geometry &g, const double *delta, const double *delta_star, Vec3 &e)
{
  byShape(g, [&](auto N, auto Ident) { taskErrorT<decltype(N)::value, decltype(Ident)::value>(g, delta, delta_star, e); });
}

void taskError(const Geometry &g, const VecN &delta, const VecN &delta_star, Vec3 &e)
{
  taskError(g, delta.data(), delta_star.data(), e);
}

Status closedLoop(const Reduced &truth, const Reduced &est, Mat3 &Mp, Mat3 &Mn)
{
  Mat63 Lm, Lp;
  const Status st = generalizedInverse(est, Lm);
  if (st != Status::Ok)
    return st;
  Mat36 L;
  interaction(truth, L);
  pseudoInverseFromGeneralized(est.n_T, Lm, Lp);
  Mn.noalias() = L * Lm;  // eq. (29)
  Mp.noalias() = L * Lp;  // eq. (28)
  return Status::Ok;
}

void gershgorin(const Mat3 &M, Gershgorin &out)
{
  // eq. (16)-(18)
  out.Msym = 0.5 * (M + M.transpose());
  out.criterion = 0.0;
  for (int i = 0; i < 3; ++i) {
    out.O(i) = out.Msym(i, i);
    double rho = 0.0;
    for (int j = 0; j < 3; ++j)
      if (j != i)
        rho += std::fabs(out.Msym(i, j));
    out.rho(i) = rho;
    const double c = out.O(i) - rho;
    out.criterion = (i == 0) ? c : std::min(out.criterion, c);
  }
  Eigen::SelfAdjointEigenSolver<Mat3> es;
  es.computeDirect(out.Msym, Eigen::EigenvaluesOnly);
  out.lambdaMin = es.eigenvalues().minCoeff();
}

bool spectrum(const Mat3 &M, Spectrum &out)
{
  if (!M.allFinite()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    out.eigenvalues.fill({nan, nan});
    out.minRe = nan;
    return false;
  }
  Eigen::EigenSolver<Mat3> es;
  es.compute(M, /*computeEigenvectors=*/false);
  if (es.info() != Eigen::Success) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    out.eigenvalues.fill({nan, nan});
    out.minRe = nan;
    return false;
  }
  for (int i = 0; i < 3; ++i)
    out.eigenvalues[static_cast<std::size_t>(i)] = es.eigenvalues()(i);
  std::sort(out.eigenvalues.begin(), out.eigenvalues.end(), [](const std::complex<double> &a, const std::complex<double> &b) {
    return a.real() < b.real() || (a.real() == b.real() && a.imag() < b.imag());
  });
  out.minRe = out.eigenvalues[0].real();
  return true;
}
}  // namespace vpProximityKernel
