/*!
  \file vpProximityKernel.h
  \brief Allocation-free fixed-size Eigen kernels behind the public classes (internal API, used
  by vpServoProximity, vpProximityStability, the simulator and the benchmarks).

  Every function cites the equation of Thomas & Chaumette (RA-L 2023) it implements. All
  vectors are expressed in F_E. No function allocates on the heap.
*/
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace vpProximityKernel
{
constexpr int kMaxSensors = 16;

using VecN = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxSensors, 1>;
using Mat3N = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxSensors>;
using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat36 = Eigen::Matrix<double, 3, 6>;
using Mat63 = Eigen::Matrix<double, 6, 3>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/*! Thresholds of the degeneracy checks (documented in the README).
    - n_T must satisfy | |n_T| - 1 | <= kNormalUnitTolerance (a normal that is not unit would
      silently scale beta_i and the projector P of eq. (20)).
    - every sensor must face the plane: n_T . n_Si < -kMinFacing; beyond that 1/(n_T . n_Si) of
      eq. (8)/(11) blows up (kMinFacing = 1e-6 means an axis within ~0.06 mdeg of the plane).
    - |l| of eq. (20)-(21) is compared to the natural scale of its three terms,
      l_scale = sum_i |beta_{i-}| |m_{beta_i}| |m_{beta_{i+}}| (each term n_T . (beta_{i-} m_i x m_{i+})
      is bounded by it since |n_T| = 1): singular when |l| < kMinRelativeL * l_scale, i.e. when the
      three reduced points are within ~1e-10 relative of being coplanar with n_T (L_e of rank < 3).
      The threshold is scale-free: it does not change when the array is scaled (m in mm or in m). */
constexpr double kNormalUnitTolerance = 1e-6;  //!< | |n_T| - 1 | allowed
constexpr double kMinFacing = 1e-6;           //!< require n_T . n_Si < -kMinFacing
constexpr double kMinRelativeL = 1e-10;       //!< |l| / l_scale below this: singular (eq. 21)

/*! Constant description of an array: origins S_i, axes n_Si (columns) and C (3xN). */
struct Geometry {
  int n{0};
  Mat3N origins;  //!< S_i = (r cos a, r sin a, d)
  Mat3N axes;     //!< n_Si = (cos a, sin a, 0)
  Mat3N C;        //!< combination matrix, 3xN
  /*! C is exactly I_3 (the minimal array, s = delta, eq. (6)): reduce() then uses eq. (8),
      beta_i = -1/(n_T . n_Si), m_beta_i = beta_i m_Si, instead of the sums of eq. (11) over C. The
      two give the same bits (the sums add exact zeros); vpProximityArray sets it. */
  bool identityC{false};
};

/*! The reduced model (beta_i, m_beta_i, n_T), i = 1..3, of eq. (8) (minimal) or (11) (C). */
struct Reduced {
  Vec3 beta{Vec3::Zero()};
  Mat3 m_beta{Mat3::Zero()};  //!< column i = m_beta_i
  Vec3 n_T{Vec3::Zero()};
};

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
    l = sum_i n_T . (beta_{i-} m_i x m_{i+}). Returns Singular when |l| is too small. */
Status generalizedInverse(const Reduced &r, Mat63 &Lminus, double *l = nullptr);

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

/*! The matrices of one control step (vpServoProximity::computeControlLaw), see controlStep(). */
struct Step {
  Reduced reduced;                 //!< eq. (8)/(11), at the readings L_e is taken at
  Vec3 e{Vec3::Zero()};            //!< eq. (6)/(9): C (delta - delta*)
  Mat36 L{Mat36::Zero()};          //!< eq. (7)/(10)/(13)
  Mat63 Lminus{Mat63::Zero()};     //!< eq. (20): L^-
  Mat63 Lplus{Mat63::Zero()};      //!< eq. (19): L^+ = P L^-
  double l{0.0};                   //!< eq. (20)
};

/*! One control step in one pass: reduce() at \p at (the readings L_e is taken at), taskError()
    of \p delta, interaction(), generalizedInverse() and L^+ = P L^- (eq. (19)), whose top block
    P_top L^-_j = n_T (n_T . L^-_j) is taken as n_T (t_j / l) with t_j = n_T . (m_{j+} x m_{j-}),
    the term of l it already has. Returns reduce()'s status (and \p bad_sensor) or Singular, as
    the separate kernels would; equal to them up to rounding (test_proximity_kernel). The loops
    over sensors are unrolled at compile time for N = 3 and N = 4 (the paper's arrays). */
Status controlStep(const Geometry &g, const double *at, const double *delta, const double *delta_star, const Vec3 &n_T,
                   Step &out, int *bad_sensor = nullptr);

/*! Gershgorin analysis of the symmetric part of M (eq. (16)-(18)). */
struct Gershgorin {
  Mat3 Msym{Mat3::Zero()};
  Vec3 O{Vec3::Zero()};    //!< centres, eq. (17)
  Vec3 rho{Vec3::Zero()};  //!< radii, eq. (17)
  double criterion{0.0};  //!< min(O_i - rho_i), eq. (18)
  double lambdaMin{0.0};  //!< minimal eigenvalue of Msym, eq. (16)
};
/*! Fills \p out from M: Msym = (M + M^T)/2, O_i = Msym(i,i), rho_i = sum_{j != i} |Msym(i,j)|,
    criterion = min(O_i - rho_i), lambdaMin by Eigen's closed-form 3x3 symmetric solver
    (SelfAdjointEigenSolver::computeDirect). Fixed size, no allocation. */
void gershgorin(const Mat3 &M, Gershgorin &out);
}  // namespace vpProximityKernel
