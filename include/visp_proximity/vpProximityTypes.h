// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpProximityTypes.h
  \brief Fixed-size types and thresholds of the proximity servo library (Thomas & Chaumette,
  RA-L 2023): the array's description (Geometry), the reduced model of eq. (8)/(11), the matrices
  of one control step and the Gershgorin analysis of eq. (16)-(18).

  Model / data split: a Geometry is built once by vpProximityArray and read by every algorithm;
  Reduced, Step and Gershgorin are the data an algorithm fills. All are plain Eigen fixed-size
  (or fixed-maximum-size) values: copying or filling them never allocates on the heap. Every
  vector is expressed in F_E.
*/
#pragma once

#include <array>
#include <complex>

#include <Eigen/Core>

/*! Fixed-size types, thresholds and plain data of the servo library (every vector in F_E). */
namespace vpProximity
{
constexpr int kMaxSensors = 16;  //!< largest N of an array
constexpr int kMaxJoints = 16;   //!< largest number of joints of the robot Jacobian (vpServoProximity::set_eJe)

using VecN = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxSensors, 1>;         //!< N readings (at most kMaxSensors)
using Mat3N = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxSensors>;  //!< 3 x N (origins, axes, C)
using Vec3 = Eigen::Vector3d;                     //!< a point, a direction or the 3 task features
using Vec6 = Eigen::Matrix<double, 6, 1>;         //!< a twist (v, omega)
using Mat3 = Eigen::Matrix3d;                     //!< 3 x 3 (closed-loop matrix M)
using Mat36 = Eigen::Matrix<double, 3, 6>;        //!< 3 x 6 (interaction matrix L_e)
using Mat63 = Eigen::Matrix<double, 6, 3>;        //!< 6 x 3 (its inverses L^+, L^-)
using Mat6 = Eigen::Matrix<double, 6, 6>;         //!< 6 x 6 (twist transformation, projector)
using VecQ = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1>;                   //!< n joint values
using Mat6Q = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxJoints>;                  //!< 6 x n (eJe)
using Mat3Q = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxJoints>;                  //!< 3 x n (L_e eJe)
using MatQ3 = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxJoints, 3>;                  //!< n x 3 (its inverse)
using MatQ6 = Eigen::Matrix<double, Eigen::Dynamic, 6, 0, kMaxJoints, 6>;                  //!< n x 6 (eJe^+)
using MatQQ = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxJoints, kMaxJoints>;  //!< n x n

/*! Thresholds of the degeneracy checks (one source: the kernels, the array's validation and the
    exceptions' messages all read these).
    - n_T must satisfy | |n_T| - 1 | <= kNormalUnitTolerance (a normal that is not unit would
      silently scale beta_i and the projector P of eq. (20)).
    - every sensor must face the plane: n_T . n_Si < -kMinFacing; beyond that 1/(n_T . n_Si) of
      eq. (8)/(11) blows up (kMinFacing = 1e-6 means an axis within ~0.06 mdeg of the plane).
    - |l| of eq. (20)-(21) is compared to the natural scale of its three terms,
      l_scale = sum_i |beta_{i-}| |m_{beta_i}| |m_{beta_{i+}}| (each term n_T . (beta_{i-} m_i x m_{i+})
      is bounded by it since |n_T| = 1): singular when |l| < kMinRelativeL * l_scale, i.e. when the
      three reduced points are within ~1e-10 relative of being coplanar with n_T (L_e of rank < 3).
      The threshold is scale-free: it does not change when the array is scaled (m in mm or in m).
    - a sensor axis n_Si is unit when | |n_Si| - 1 | <= kAxisUnitTolerance. */
constexpr double kNormalUnitTolerance = 1e-6;  //!< | |n_T| - 1 | allowed
constexpr double kMinFacing = 1e-6;            //!< require n_T . n_Si < -kMinFacing
constexpr double kMinRelativeL = 1e-10;        //!< |l| / l_scale below this: singular (eq. 21)
constexpr double kAxisUnitTolerance = 1e-9;    //!< | |n_Si| - 1 | allowed

/*! Constant description of an array: origins S_i, axes n_Si (columns, F_E) and C (3xN). */
struct Geometry {
  int n{0};       //!< number of sensors N (3 <= N <= kMaxSensors)
  Mat3N origins;  //!< S_i (m); on a ring (Fig. 2): (r cos a, r sin a, d)
  Mat3N axes;     //!< n_Si (unit); on a ring: (cos a, sin a, 0)
  Mat3N C;        //!< combination matrix, 3xN
  /*! C is exactly I_3 (the minimal array, s = delta, eq. (6)): the kernels then use eq. (8),
      beta_i = -1/(n_T . n_Si), m_beta_i = beta_i m_Si, instead of the sums of eq. (11) over C. The
      two give the same bits (the sums add exact zeros); vpProximityArray sets it. */
  bool identityC{false};
};

/*! The reduced model (beta_i, m_beta_i, n_T), i = 1..3, of eq. (8) (minimal) or (11) (C):
    L_e has rows [beta_i n_T^T, (m_beta_i x n_T)^T] (eq. (7), (10), (13)). */
struct Reduced {
  Vec3 beta{Vec3::Zero()};    //!< beta_i, i = 1..3
  Mat3 m_beta{Mat3::Zero()};  //!< column i = m_beta_i (m)
  Vec3 n_T{Vec3::Zero()};     //!< the unit normal of the plane the model is taken at
};

/*! The matrices of one control step (vpServoProximity::computeControlLaw). */
struct Step {
  Reduced reduced;                 //!< eq. (8)/(11), at the readings (and normal) L_e is taken at
  Vec3 e{Vec3::Zero()};            //!< eq. (6)/(9): C (delta - delta*)
  Mat36 L{Mat36::Zero()};          //!< eq. (7)/(10)/(13)
  Mat63 Lminus{Mat63::Zero()};     //!< eq. (20): L^-
  Mat63 Lplus{Mat63::Zero()};      //!< eq. (19): L^+ = P L^-
  double l{0.0};                   //!< eq. (20)
};

/*! Gershgorin analysis of the symmetric part of a closed-loop matrix M (eq. (16)-(18)). */
struct Gershgorin {
  Mat3 Msym{Mat3::Zero()};  //!< (M + M^T) / 2
  Vec3 O{Vec3::Zero()};     //!< centres, eq. (17)
  Vec3 rho{Vec3::Zero()};   //!< radii, eq. (17)
  double criterion{0.0};    //!< min(O_i - rho_i), eq. (18)
  double lambdaMin{0.0};    //!< minimal eigenvalue of Msym, eq. (16)
};
/*! The spectrum of a closed-loop matrix M (eq. (14)): e' = -lambda M e is locally exponentially
    stable at a point where M is evaluated iff every eigenvalue of M there has a positive real
    part, and its error then decays at the rate lambda * minRe. */
struct Spectrum {
  /*! The three eigenvalues of M, sorted by increasing real part (a complex pair: negative
      imaginary part first). */
  std::array<std::complex<double>, 3> eigenvalues{};
  double minRe{0.0};  //!< min_i Re(eigenvalue_i)
};
}  // namespace vpProximity
