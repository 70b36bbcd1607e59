// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpProximityCertificate.h
  \brief Certified (and robust) domains of attraction of plane-to-plane positioning: a Lyapunov
  function V = e^T P e and a proof by interval arithmetic that dV/dt < 0 on a sublevel set, for one
  model or for every model error in a box. Answers the open question of Thomas & Chaumette (RA-L
  2023, Section V): convergence domains for given modelling errors.

  The closed loop of a plane target is a 3-state system: with noise-free readings, e (eq. (6)/(9)),
  L_e (eq. (7)/(10)), the inverse the law uses (eq. (19)-(21)) and so M (eq. (14), (28)/(29)) are
  functions of the plane's coordinates in F_E only, written here x = (D, rx, rz): the plane
  n . p + D = 0 at distance D with n = R^T (0, 1, 0), R = Rxyz(rx, 0, rz) (the convention of the
  case study's initial pose; (D*, 0, 0) is the desired pose). Then de/dt = -lambda M(x) e.

  The proof (certify()):
  1. M* = M(x*) at the nominal model (the centre of the error box). The loop is locally
     exponentially stable iff every eigenvalue of M* has a positive real part (rate lambda min Re);
     otherwise there is no certificate (NOT_LOCALLY_STABLE).
  2. P solves the Lyapunov equation M*^T P + P M* = 2 I (P = I for a perfect model), R its Cholesky
     factor: V = |R e|^2, and P is taken as exactly R^T R from here on.
  3. Over a cover of boxes of x (and of the model errors), Q = P M + M^T P is enclosed by interval
     arithmetic with outward rounding (Boost.Interval); Gershgorin's theorem on the symmetric
     interval matrix Q (the paper's own tool, eq. (17)-(18)) gives a lower bound q of its smallest
     eigenvalue on the box. q > 0 proves dV/dt = -lambda e^T Q e < 0 there (e != 0). Every sensor
     must face the plane (true and estimated models), every reading lie in (0, max range] and l of
     eq. (21) stay away from 0 on the box, or the box is not proven.
  4. Best-first branch and bound on the lower bound of V over a box: c is the smallest lower bound
     of V over the boxes that could not be proven (at the finest subdivision) and over the faces of
     the region. Then S = {x in the region : V(x) < c} (its connected component containing x*) is
     positively invariant and every trajectory from S converges: V(t) <= V(0) exp(-rate t), rate =
     lambda q_min / lambda_max(P).
  The proof is for the continuous-time loop on an unbounded plane (the board's edges and the
  sampling period are not in it); tests check it against sampled trajectories of the discrete
  loop. Transcendental functions (sin, cos of intervals) are enclosed by glibc's results widened by
  4 ulps (glibc documents at most 1-2 ulps for sin and cos); everything else is Boost.Interval's
  outward-rounded arithmetic.

  \code
  vpProximityCertificate::Problem pb;
  pb.trueArray = vpProximityArray::paperMinimal();
  pb.law = vpServoProximity::NEW_GENERALIZED_INVERSE;
  pb.errors.theta_deg = {27, 27};                      // case IV
  vpProximityCertificate::Region region{{0.10, 0.70}, {-30, 30}, {-30, 30}};
  const vpProximityCertificate::Result r = vpProximityCertificate::certify(pb, region);
  if (r.outcome == vpProximityCertificate::CERTIFIED && r.contains(0.57, 10, 10)) { ... }
  \endcode
*/
#pragma once

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpServoProximity.h>

/*!
  \class vpProximityCertificate
  \brief Lyapunov certificates of convergence over a region of initial planes, for a nominal
  model or every model error in a box (robust). All angles in degrees, distances in metres.
*/
class vpProximityCertificate
{
public:
  /*! A closed interval [lo, hi] (lo == hi: one value). */
  struct Range {
    double lo{0.0};                                   //!< lower end
    double hi{0.0};                                   //!< upper end
    double mid() const { return 0.5 * (lo + hi); }    //!< the centre
    double width() const { return hi - lo; }          //!< hi - lo
  };
  /*! The estimated normal the law uses (the readings of the paper's theta that depend on the plane's
      coordinates only; the fitted plane and the estimate fixed in the base frame are not covered). */
  enum NormalReading {
    ROTATED_TRUE,  //!< n^_T = R_z(theta) n_T (the paper's reading, Section IV-B)
    FIXED_DESIRED  //!< n^_T = R_z(theta) n*_T, constant
  };
  /*! Model errors, each a range: theta (the normal error about z of F_E), the ring angle offset
      (+a on ring 1, -a on ring 2, the pattern of Tables II and III), the scales of r and d. */
  struct ErrorBox {
    Range theta_deg{0.0, 0.0};         //!< theta (deg)
    Range alpha_offset_deg{0.0, 0.0};  //!< the ring angle offset a (deg)
    Range r_scale{1.0, 1.0};           //!< r^_i / r_i
    Range d_scale{1.0, 1.0};           //!< d^_i / d_i
  };
  /*! A box of plane coordinates x = (D, rx, rz). */
  struct Region {
    Range distance_m;  //!< D (m)
    Range rx_deg;      //!< rx (deg)
    Range rz_deg;      //!< rz (deg)
  };
  /*! What is certified: the true array (ring form: the error box is applied to its rings), the
      law and where it takes L_e, delta* (from the desired distance), the normal reading, the range. */
  struct Problem {
    vpProximityArray trueArray{vpProximityArray::paperMinimal()};  //!< the sensors as they are
    /*! Sign of the alpha offset per sensor (size N; empty: +1 on ring 1 (d > 0), -1 on ring 2). */
    std::vector<double> alphaOffsetSign;
    vpServoProximity::vpControlLaw law{vpServoProximity::CLASSICAL_PSEUDO_INVERSE};  //!< the law
    vpServoProximity::vpInteractionAt interaction{vpServoProximity::CURRENT};     //!< where L^_e is taken
    NormalReading reading{ROTATED_TRUE};                                          //!< how n^_T is obtained
    double lambda{0.8};            //!< the gain (only scales the rate)
    double desiredDistance{0.20};  //!< D* (m): delta* = trueArray.desiredReadings(D*)
    double maxRange{1.0};          //!< every reading must be in (0, maxRange]
    ErrorBox errors;  //!< the model errors (one point: lo == hi)
    /*! The shape of V: P solves M*^T P + P M* = 2 W with W = I + (1/k^2 - 1) u u^T, k = elongation
        (>= 1) and u = shapeAxis (unit; zero: the direction of e for a pure translation away from
        the goal). k = 1 is the plain Lyapunov equation; k > 1 stretches the level sets k times along
        u, the direction in which the distance error is large while the tilts' errors are small (a
        7 cm array turns a 35 deg tilt into a few cm of e, a 37 cm approach into 37 cm). */
    double elongation{1.0};
    Eigen::Vector3d shapeAxis{Eigen::Vector3d::Zero()};  //!< u (zero: the approach direction)
  };
  /*! Limits of the branch and bound. */
  struct Options {
    int initialSplits{8};       //!< initial grid per state dimension
    int maxDepth{33};           //!< bisections of one box at most
    long maxBoxes{200000};      //!< boxes evaluated at most (the proof then stops at the queue's bound)
  };
  /*! What certify() concluded. */
  enum Outcome {
    CERTIFIED,           //!< c > 0: S = {V < c} is a certified domain of attraction
    NOT_LOCALLY_STABLE,  //!< an eigenvalue of M* has Re <= 0 (or P is not positive definite): no certificate
    GOAL_NOT_PROVEN,     //!< dV/dt < 0 could not be proven around x* (c = 0): the proof does not close
    INVALID_PROBLEM      //!< the goal is outside the region, a sensor sees nothing at x*, a bad range
  };
  static const char *toString(Outcome o);  //!< "certified", "not_locally_stable", ...

  /*! One box and why it limits c. */
  struct Limit {
    Region box;             //!< the box (or face) whose lower bound of V is c
    std::string reason;     //!< why it limits c     //!< "region boundary", "dV/dt < 0 not proven (q >= ...)", "sensor 2 ..."
  };
  /*! A certificate (or why there is none). */
  struct Result {
    Outcome outcome{INVALID_PROBLEM};  //!< the conclusion
    std::string message;               //!< it in words, with what limits c
    Eigen::Matrix3d P{Eigen::Matrix3d::Zero()};  //!< V = e^T P e (P = R^T R exactly)
    Eigen::Matrix3d R{Eigen::Matrix3d::Zero()};  //!< upper-triangular Cholesky factor, V = |R e|^2
    double c{0.0};                               //!< the certified level: S = {V < c}
    double rate{0.0};                            //!< V(t) <= V(0) exp(-rate t) on S (1/s)
    double qMin{0.0};                            //!< lower bound of lambda_min(Q) over S
    Eigen::Matrix3d W{Eigen::Matrix3d::Identity()};  //!< the right-hand side's shape (see Problem::elongation)
    std::complex<double> eigDesired[3];          //!< the spectrum of M* (nominal model)
    double minReEigDesired{0.0};                 //!< min Re(eig M*)
    long boxesEvaluated{0};  //!< boxes whose proof was attempted
    long boxesProven{0};     //!< proven boxes that meet {V < c}
    int maxDepthReached{0};  //!< deepest bisection
    bool budgetExhausted{false};  //!< maxBoxes reached: c is the queue's bound (still rigorous)
    Limit limit;                  //!< what limits c
    double desiredDistance{0.0};  //!< D* of the problem (m)

    /*! V at the plane (D, rx, rz) (noise-free readings of the true array). */
    double value(const Problem &pb, double distance_m, double rx_deg, double rz_deg) const;
    /*! V < c at the plane (checked in floating point with a relative margin of 1e-9 on c). */
    bool contains(const Problem &pb, double distance_m, double rx_deg, double rz_deg) const;
    /*! An upper bound of V over a box of planes (interval arithmetic): sup V < c proves the box inside S. */
    double upperValue(const Problem &pb, const Region &box) const;
    /*! The time after which |e|_inf < threshold is guaranteed from V(0) = v0 (continuous loop). */
    double timeBound(double v0, double threshold) const;
  };

  /*! Certifies \p pb over \p region (which must contain x* = (D*, 0, 0)).
      \throw vpProximityException::badParameter for an empty or non-finite range. */
  static Result certify(const Problem &pb, const Region &region, const Options &opt);
  /*! Same with the default Options. */
  static Result certify(const Problem &pb, const Region &region);

  /*! M, e and the readings at one plane and one model (floating point, the same formulas as the
      proof); \return false with \p why when a sensor does not face the plane or l ~ 0. */
  static bool evaluate(const Problem &pb, double distance_m, double rx_deg, double rz_deg, double theta_deg,
                       double alpha_offset_deg, double r_scale, double d_scale, Eigen::Vector3d &e,
                       Eigen::Matrix3d &M, std::string *why = nullptr);

  /*! The symmetric P with M^T P + P M = 2 W (W = I by default, symmetric positive definite);
      \return false when M has an eigenvalue with Re <= 0 (P then is not positive definite, or
      does not exist). */
  static bool lyapunov(const Eigen::Matrix3d &M, Eigen::Matrix3d &P,
                       const Eigen::Matrix3d &W = Eigen::Matrix3d::Identity());

  /*! The unit normal n = R^T (0, 1, 0), R = Rxyz(rx, 0, rz), of the plane (D, rx, rz) in F_E. */
  static Eigen::Vector3d planeNormal(double rx_deg, double rz_deg);
};
