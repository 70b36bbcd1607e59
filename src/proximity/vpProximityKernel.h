// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpProximityKernel.h
  \brief Allocation-free fixed-size Eigen kernels behind the public classes: private to the servo
  library (src/proximity: vpServoProximity, vpProximityStability, vpProximityArray,
  vpProximityPlaneEstimator) and its white-box tests; not installed, no public header includes it.

  Every function cites the equation of Thomas & Chaumette (RA-L 2023) it implements. All
  vectors are expressed in F_E. No function allocates on the heap. The types and thresholds are
  those of the public vpProximityTypes.h.
*/
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

#include <visp_proximity/vpProximityTypes.h>

namespace vpProximityKernel
{
using vpProximity::kMaxSensors;
using vpProximity::kMinFacing;
using vpProximity::kMinRelativeL;
using vpProximity::kNormalUnitTolerance;
using vpProximity::Gershgorin;
using vpProximity::Geometry;
using vpProximity::Mat3;
using vpProximity::Mat36;
using vpProximity::Mat3N;
using vpProximity::Mat6;
using vpProximity::Mat63;
using vpProximity::Reduced;
using vpProximity::Spectrum;
using vpProximity::Step;
using vpProximity::Vec3;
using vpProximity::Vec6;
using vpProximity::VecN;

/*! Circular indices on {0, 1, 2} of eq. (20): i+ (the number after i) and i- (the one before). */
constexpr int next(int i) { return i == 2 ? 0 : i + 1; }
constexpr int prev(int i) { return i == 0 ? 2 : i - 1; }

/*! The one singularity test of the library (eq. (21)): L_e (or L^-) is regular when l is finite
    and |l| >= kMinRelativeL * l_scale with l_scale > 0 (see kMinRelativeL). */
inline bool lIsRegular(double l, double l_scale)
{
  return std::isfinite(l) && std::fabs(l) >= kMinRelativeL * l_scale && l_scale > 0.0;
}

enum class Status {
  Ok = 0,
  BadSize,           //!< delta size differs from the array
  InvalidNormal,     //!< n_T zero, not unit or not finite
  SensorNotFacing,   //!< some n_T . n_Si >= -kMinFacing
  Singular,          //!< |l| too small (eq. 21)
  NonFinite          //!< a reading is not finite
};
const char *toString(Status s);

/*! eq. (8)/(11): beta_i = sum_j -C(i,j)/(n_T.n_Sj), m_beta_i = sum_j -C(i,j)/(n_T.n_Sj) m_Sj with
    m_Sj = S_j + delta_j n_Sj. On failure, \p bad_sensor (if given) receives the index at fault. */
Status reduce(const Geometry &g, const VecN &delta, const Vec3 &n_T, Reduced &out, int *bad_sensor = nullptr);
/*! Same as above, reading the g.n readings from \p delta (no copy, e.g. vpColVector::data). */
Status reduce(const Geometry &g, const double *delta, const Vec3 &n_T, Reduced &out, int *bad_sensor = nullptr);

/*! Checks that \p n_T is finite and unit (kNormalUnitTolerance). */
Status checkNormal(const Vec3 &n_T);

/*! eq. (7)/(10)/(13): row i = [beta_i n_T^T, (m_beta_i x n_T)^T]. */
void interaction(const Reduced &r, Mat36 &L);

/*! eq. (20)-(21): column j of L^- = (1/l) [m_{j+} x m_{j-} ; beta_{j+} m_{j-} - beta_{j-} m_{j+}],
    l = sum_i n_T . (beta_{i-} m_i x m_{i+}). Returns Singular when !lIsRegular(l, l_scale). */
Status generalizedInverse(const Reduced &r, Mat63 &Lminus, double *l = nullptr);

/*! L^- (eq. (20)) and L^+ = P L^- (eq. (19)) with the same operations as controlStep() (its top
    block of L^+ is n_T (t_j / l), t_j the term of l): the bits of Step::Lminus and Step::Lplus. */
Status inverses(const Reduced &r, Mat63 &Lminus, Mat63 &Lplus, double *l = nullptr);

/*! l of eq. (20)-(21) and its scale l_scale = sum_i |beta_{i-}| |m_i| |m_{i+}| (see kMinRelativeL). */
double lValue(const Reduced &r, double *l_scale = nullptr);

/*! eq. (20): P = diag(n n^T, I - n n^T). */
void projector(const Vec3 &n_T, Mat6 &P);

/*! eq. (19): L^+ = P L^- computed as P applied block-wise (no 6x6 product). */
void pseudoInverseFromGeneralized(const Vec3 &n_T, const Mat63 &Lminus, Mat63 &Lplus);

/*! e = C (delta - delta*), eq. (6)/(9). */
void taskError(const Geometry &g, const VecN &delta, const VecN &delta_star, Vec3 &e);
/*! Same, reading g.n values from raw arrays (no copy). */
void taskError(const Geometry &g, const double *delta, const double *delta_star, Vec3 &e);

/*! Closed-loop matrices of section III from the true reduced model \p truth (true extrinsics,
    readings, n_T) and the estimated one \p est (estimated extrinsics, measured readings, n^_T):
    Mn = L L^-^ (eq. (29)) and Mp = L P^ L^-^ (eq. (28)). Returns Singular when l^ is too small. */
Status closedLoop(const Reduced &truth, const Reduced &est, Mat3 &Mp, Mat3 &Mn);

/*! One control step in one pass: reduce() at \p at (the readings L_e is taken at), taskError()
    of \p delta, interaction(), generalizedInverse() and L^+ = P L^- (eq. (19)), whose top block
    P_top L^-_j = n_T (n_T . L^-_j) is taken as n_T (t_j / l) with t_j = n_T . (m_{j+} x m_{j-}),
    the term of l it already has. Returns reduce()'s status (and \p bad_sensor) or Singular, as
    the separate kernels would; equal to them up to rounding (test_proximity_kernel). The loops
    over sensors are unrolled at compile time for N = 3 and N = 4 (the paper's arrays). */
Status controlStep(const Geometry &g, const double *at, const double *delta, const double *delta_star, const Vec3 &n_T,
                   Step &out, int *bad_sensor = nullptr);

/*! Fills \p out from M: Msym = (M + M^T)/2, O_i = Msym(i,i), rho_i = sum_{j != i} |Msym(i,j)|,
    criterion = min(O_i - rho_i), lambdaMin by Eigen's closed-form 3x3 symmetric solver
    (SelfAdjointEigenSolver::computeDirect). Fixed size, no allocation. */
void gershgorin(const Mat3 &M, Gershgorin &out);

/*! The eigenvalues of the (non-symmetric) M and their minimal real part, by Eigen's fixed-size
    EigenSolver<Matrix3d> (Hessenberg reduction and shifted real Schur QR: backward stable, so a
    multiple eigenvalue of a normal M, e.g. M = I, keeps full accuracy, which the roots of the
    characteristic polynomial would not). Eigenvalues only, on the stack: no allocation. Returns
    false (and NaN in \p out) when M is not finite or the QR iteration does not converge. */
bool spectrum(const Mat3 &M, Spectrum &out);
}  // namespace vpProximityKernel
