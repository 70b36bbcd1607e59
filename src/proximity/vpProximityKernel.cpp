// Allocation-free kernels of the proximity servo (Thomas & Chaumette, RA-L 2023).
// Every quantity is expressed in F_E. Indices i+ / i- are circular on {0, 1, 2}.
#include <visp_proximity/detail/vpProximityKernel.h>

#include <cmath>

#include <Eigen/Eigenvalues>

namespace vpProximityKernel
{
namespace
{
inline int next(int i) { return i == 2 ? 0 : i + 1; }
inline int prev(int i) { return i == 0 ? 2 : i - 1; }
}  // namespace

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

Status checkNormal(const Vec3 &n_T)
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

Status reduce(const Geometry &g, const double *delta, const Vec3 &n_T, Reduced &out, int *bad_sensor)
{
  if (checkNormal(n_T) != Status::Ok)
    return Status::InvalidNormal;
  out.beta.setZero();
  out.m_beta.setZero();
  out.n_T = n_T;
  for (int j = 0; j < g.n; ++j) {
    const double dj = delta[j];
    if (!std::isfinite(dj)) {
      if (bad_sensor)
        *bad_sensor = j;
      return Status::NonFinite;
    }
    const double c = n_T.dot(g.axes.col(j));
    if (!(c < -kMinFacing)) {
      if (bad_sensor)
        *bad_sensor = j;
      return Status::SensorNotFacing;
    }
    // eq. (8): m_Sj = S_j + delta_j n_Sj; eq. (11): beta_i = sum_j -C(i,j) / (n_T . n_Sj)
    const Vec3 m_S = g.origins.col(j) + dj * g.axes.col(j);
    const double inv = -1.0 / c;
    for (int i = 0; i < 3; ++i) {
      const double w = g.C(i, j) * inv;
      out.beta(i) += w;
      out.m_beta.col(i) += w * m_S;
    }
  }
  return Status::Ok;
}

Status reduce(const Geometry &g, const VecN &delta, const Vec3 &n_T, Reduced &out, int *bad_sensor)
{
  if (delta.size() != g.n)
    return Status::BadSize;
  return reduce(g, delta.data(), n_T, out, bad_sensor);
}

void interaction(const Reduced &r, Mat36 &L)
{
  // eq. (7)/(10)/(13): row i = [beta_i n_T^T, (m_beta_i x n_T)^T]
  for (int i = 0; i < 3; ++i) {
    L.block<1, 3>(i, 0) = r.beta(i) * r.n_T.transpose();
    L.block<1, 3>(i, 3) = r.m_beta.col(i).cross(r.n_T).transpose();
  }
}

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
  // eq. (20): l = sum_i n_T . (beta_{i-} m_i x m_{i+}). The singularity test |l| >= kMinRelativeL *
  // l_scale needs three Euclidean norms; |m|_2 <= |m|_1 gives an upper bound of l_scale without
  // square roots, and passing the test against the bound implies passing it against l_scale: the
  // exact scale is computed only when the cheap test does not settle it. Same decision as before.
  // The cross products c_j = m_{j+} x m_{j-} are the top blocks of L^- (times l), and the terms
  // of l: with j = i-, m_i x m_{i+} = c_j, so l = sum_i beta_{i-} n_T . c_{i-} (same operations,
  // same order, as lValue()); each is computed once.
  Vec3 c[3];
  for (int j = 0; j < 3; ++j) c[j] = r.m_beta.col(next(j)).cross(r.m_beta.col(prev(j)));
  double l = 0.0, upper = 0.0;
  const Eigen::RowVector3d l1 = r.m_beta.cwiseAbs().colwise().sum();
  for (int i = 0; i < 3; ++i) {
    const int ip = next(i), im = prev(i);
    l += r.beta(im) * r.n_T.dot(c[im]);
    upper += std::fabs(r.beta(im)) * l1(i) * l1(ip);
  }
  if (l_out)
    *l_out = l;
  if (!(std::isfinite(l) && std::fabs(l) >= kMinRelativeL * upper && upper > 0.0)) {
    double scale = 0.0;
    lValue(r, &scale);
    if (!std::isfinite(l) || !(std::fabs(l) >= kMinRelativeL * scale) || !(scale > 0.0)) {
      Lminus.setZero();
      return Status::Singular;
    }
  }
  const double inv_l = 1.0 / l;
  // eq. (20): column j = (1/l) [m_{j+} x m_{j-} ; beta_{j+} m_{j-} - beta_{j-} m_{j+}]
  for (int j = 0; j < 3; ++j) {
    const int jp = next(j), jm = prev(j);
    Lminus.block<3, 1>(0, j) = inv_l * c[j];
    Lminus.block<3, 1>(3, j) = inv_l * (r.beta(jp) * r.m_beta.col(jm) - r.beta(jm) * r.m_beta.col(jp));
  }
  return Status::Ok;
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
  // eq. (6)/(9): e = C (delta - delta*)
  e.setZero();
  for (int j = 0; j < g.n; ++j)
    e += (delta[j] - delta_star[j]) * g.C.col(j);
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
}  // namespace vpProximityKernel
