// SPDX-License-Identifier: GPL-2.0-or-later
// The paper's model written out for the case-study tests (Thomas & Chaumette, RA-L 2023, Sections
// II-III), independently of vpProximityStability, vpProximityKernel and vpProximityArray: the
// sensors of an array (Table I, Tables II-III's errors), the readings of a ray on a plane, beta_i
// and m_beta_i (eq. (8), (11)), L_e (eq. (7), (10)), the generalized inverse L^- (eq. (20)), the
// projector of eq. (19)-(20), a numerical pseudo-inverse and the Gershgorin criterion (eq. (16)-(18)).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include <casestudy/vpCaseConfig.h>

#include "vpTestCaseStudy.h"

namespace vpprox_test::paper
{
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Mat36 = Eigen::Matrix<double, 3, 6>;
using Mat63 = Eigen::Matrix<double, 6, 3>;

constexpr double kDeg = M_PI / 180.0;

/* One sensor of Fig. 2 in F_E: origin S = r (cos a, sin a, 0) + d k, axis n_S = (cos a, sin a, 0)
   (eq. (8)). */
struct Sensor {
  Vec3 S, nS;
};

/* The sensors of array \p a of the configuration: the true ones (Table I), or under the model
   errors \p e (Tables II, III): alpha^ = alpha + offset, r^ = r_scale r, d^ = d_scale d. */
inline std::vector<Sensor> sensorsOf(const vpCaseArrayConfig &a, const vpCaseModelError *e = nullptr)
{
  std::vector<Sensor> out;
  for (std::size_t i = 0; i < a.sensors.size(); ++i) {
    double r = a.sensors[i].r, d = a.sensors[i].d, alpha = a.sensors[i].alpha;
    if (e) {
      r *= e->r_scale;
      d *= e->d_scale;
      if (i < e->alpha_offset_deg.size()) alpha += e->alpha_offset_deg[i] * kDeg;
    }
    const Vec3 nS(std::cos(alpha), std::sin(alpha), 0.0);
    out.push_back({r * nS + Vec3(0.0, 0.0, d), nS});
  }
  return out;
}

/* C of array \p a (3xN; I3 when the configuration leaves it out). */
inline Eigen::MatrixXd cOf(const vpCaseArrayConfig &a)
{
  const int n = static_cast<int>(a.sensors.size());
  Eigen::MatrixXd C(3, n);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < n; ++j) C(k, j) = vpprox_test::cEntry(a, k, j);
  return C;
}

/* A plane n . x + D = 0 of F_E, n unit toward the sensors (the origin on its positive side). */
struct Plane {
  Vec3 n;
  double D;
};

/* The readings of \p s on \p p: S_i + delta_i n_Si on the plane, delta_i = -(n . S_i + D) / (n . n_Si). */
inline Eigen::VectorXd readings(const std::vector<Sensor> &s, const Plane &p)
{
  Eigen::VectorXd delta(static_cast<Eigen::Index>(s.size()));
  for (std::size_t i = 0; i < s.size(); ++i) delta(static_cast<Eigen::Index>(i)) = -(p.n.dot(s[i].S) + p.D) / p.n.dot(s[i].nS);
  return delta;
}

/* beta_k and m_beta_k (eq. (8) for C = I, eq. (11)) of sensors \p s with readings \p delta and
   normal \p n: beta_k = sum_j -C(k, j) / (n . n_Sj), m_beta_k = sum_j -C(k, j) / (n . n_Sj) m_Sj,
   m_Sj = S_j + delta_j n_Sj = (delta_j + r_j)(cos a_j, sin a_j, 0) + d_j k. Then
   L_e = [beta_k n^T, (m_beta_k x n)^T] (eq. (7), (10)). */
struct Interaction {
  Vec3 beta;
  Mat3 mBeta;  // columns m_beta_k
  Vec3 n;
  Mat36 L;
};

inline Interaction interaction(const std::vector<Sensor> &s, const Eigen::MatrixXd &C, const Eigen::VectorXd &delta, const Vec3 &n)
{
  Interaction I;
  I.n = n;
  I.beta.setZero();
  I.mBeta.setZero();
  for (int k = 0; k < 3; ++k)
    for (std::size_t j = 0; j < s.size(); ++j) {
      const double w = -C(k, static_cast<Eigen::Index>(j)) / n.dot(s[j].nS);
      const Vec3 m = s[j].S + delta(static_cast<Eigen::Index>(j)) * s[j].nS;
      I.beta(k) += w;
      I.mBeta.col(k) += w * m;
    }
  for (int k = 0; k < 3; ++k) {
    I.L.block<1, 3>(k, 0) = I.beta(k) * n.transpose();
    I.L.block<1, 3>(k, 3) = I.mBeta.col(k).cross(n).transpose();
  }
  return I;
}

/* L^- of eq. (20): column j = (1/l) (m_beta_{j+} x m_beta_{j-} ; beta_{j+} m_beta_{j-} - beta_{j-}
   m_beta_{j+}), l = sum_i n . (beta_{i-} m_beta_i x m_beta_{i+}), indices on the circular stack 1, 2, 3. */
inline Mat63 generalizedInverse(const Interaction &I)
{
  auto plus = [](int i) { return (i + 1) % 3; };
  auto minus = [](int i) { return (i + 2) % 3; };
  double l = 0.0;
  for (int i = 0; i < 3; ++i) l += I.n.dot(I.beta(minus(i)) * I.mBeta.col(i).cross(I.mBeta.col(plus(i))));
  Mat63 Lm;
  for (int j = 0; j < 3; ++j) {
    const Vec3 mp = I.mBeta.col(plus(j)), mm = I.mBeta.col(minus(j));
    Lm.block<3, 1>(0, j) = mp.cross(mm) / l;
    Lm.block<3, 1>(3, j) = (I.beta(plus(j)) * mm - I.beta(minus(j)) * mp) / l;
  }
  return Lm;
}

/* P of eq. (20): diag(n n^T, I - n n^T). */
inline Eigen::Matrix<double, 6, 6> projector(const Vec3 &n)
{
  Eigen::Matrix<double, 6, 6> P = Eigen::Matrix<double, 6, 6>::Zero();
  P.block<3, 3>(0, 0) = n * n.transpose();
  P.block<3, 3>(3, 3) = Mat3::Identity() - n * n.transpose();
  return P;
}

/* The Moore-Penrose pseudo-inverse of a 3x6 matrix of rank 3, numerically. */
inline Mat63 pseudoInverse(const Mat36 &L) { return Eigen::CompleteOrthogonalDecomposition<Mat36>(L).pseudoInverse(); }

struct Gershgorin {
  double criterion;  // min(O_i - rho_i), eq. (17)-(18), of the symmetric part
  double lambdaMin;  // eq. (16)
};

inline Gershgorin gershgorin(const Mat3 &M)
{
  const Mat3 S = 0.5 * (M + M.transpose());
  double c = 1e300;
  for (int i = 0; i < 3; ++i) {
    double rho = 0.0;
    for (int j = 0; j < 3; ++j)
      if (j != i) rho += std::fabs(S(i, j));
    c = std::min(c, S(i, i) - rho);
  }
  return {c, Eigen::SelfAdjointEigenSolver<Mat3>(S).eigenvalues()(0)};
}

inline Mat3 rotX(double a)
{
  Mat3 R;
  R << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return R;
}
inline Mat3 rotZ(double a)
{
  Mat3 R;
  R << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return R;
}
}  // namespace vpprox_test::paper
