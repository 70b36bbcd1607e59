// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpProximityPlaneDynamics.h
  \brief The closed loop of the proximity servo on a plane target as a 3-state system (Thomas &
  Chaumette, RA-L 2023, eq. (6)-(12), (19)-(21)): the plane's unit normal n and distance D in F_E.

  With exact (noise-free) readings the task error e (eq. (6)/(9)), the interaction matrix L_e
  (eq. (7)/(10)), the inverse the law uses (eq. (19)-(21)) and the closed-loop matrix M (eq. (14))
  depend only on the target plane seen from F_E, P = {x : n . x + D = 0}, n unit toward the
  sensors and D > 0 the distance of the origin of F_E to the plane (vpPlane(A, B, C, D) of the
  library). The 6-DOF motion of F_E reduces to an ODE on (n, D).

  Kinematics (F_E moves with the twist (v, omega) of F_E expressed in F_E; the plane is fixed in
  the world): a point of the plane seen from F_E obeys dx/dt = -v - omega x x, so that
    dn/dt = -omega x n = n x omega,    dD/dt = n . v.
  (d/dt (n . x + D) = 0 for every x of the plane: n' . x - n . v - n . (omega x x) + D' = 0, and
  n . (omega x x) = (n x omega) . x.) Sign check: moving F_E toward the plane (v = -s n, s > 0)
  decreases D; the simulator's F_E moves by fMe <- fMe exp(v dt).

  Discrete scheme (exactly what the case-study loop does with the kinematic plant): at t = k T the
  readings of the true array are the analytic ray / plane intersections, delta_i = -(D + n . S_i)
  / (n . n_Si) (noise-free), the law computes (v, omega) on the estimated model, and the twist is
  held over one control period (zero-order hold): F_E moves by the SE(3) exponential (R, p) =
  exp((v, omega) T), in closed form (Rodrigues), and the plane in the new frame is
    n' = R^T n,   D' = D + n . p
  (x_old = R x_new + p). There is no time-discretisation error beyond the one of the sampled law
  itself: the map is the exact flow of the held twist.

  When the pose of F_E in the board's frame F_T is known (simulate(tMe0), the state's `posed`),
  the state also carries tMe: the board is the rectangle |x| <= halfWidth, |y| <= halfHeight of
  the plane z = 0 of F_T, its normal +z toward the sensors, so that n = (tRe)^T z and D = z . tpe.
  The lateral position and the rotation about the normal only matter for the board's edges and
  for the reading FIXED_IN_BASE of theta.

  A step allocates nothing on the heap; with trackStability on, it also computes the eigenvalues
  of M (Eigen's EigenSolver), which dominates its cost (timings: docs/benchmarks.md).

  \code
  vpProximityPlaneDynamicsSettings s(trueArray, estArray);
  s.deltaStar = trueArray.desiredReadings(0.2);
  s.theta = vpMath::rad(27.0);
  const vpProximityPlaneDynamics dyn(s);
  const vpProximityPlaneRun run = dyn.simulate(vpPlane(n[0], n[1], n[2], 0.57));
  if (run.status == vpProximityPlaneDynamics::CONVERGED) { ... run.timeToConverge ... }
  \endcode
*/
#pragma once

#include <functional>
#include <optional>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpPlane.h>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpProximityPlaneEstimator.h>
#include <visp_proximity/vpProximityStability.h>
#include <visp_proximity/vpProximityTypes.h>
#include <visp_proximity/vpServoProximity.h>

/*! The state of the reduced dynamics: the plane {x : n . x + D = 0} in F_E and, when \p posed,
    the pose (tRe, tpe) of F_E in the board's frame F_T (then n = tRe^T z and D = tpe_z). */
struct vpProximityPlaneState {
  vpProximity::Vec3 n{0.0, 1.0, 0.0};                  //!< unit normal in F_E, toward the sensors
  double D{0.0};                                       //!< distance of the origin of F_E to the plane (m)
  bool posed{false};                                   //!< tRe, tpe hold the pose of F_E in F_T
  vpProximity::Mat3 tRe{vpProximity::Mat3::Identity()};  //!< rotation of F_E in F_T (posed only)
  vpProximity::Vec3 tpe{vpProximity::Vec3::Zero()};      //!< origin of F_E in F_T (m, posed only)
};

/*! The finite target board: the rectangle |x| <= halfWidth, |y| <= halfHeight of z = 0 in F_T. */
struct vpProximityPlaneBoard {
  double halfWidth{0.0};   //!< m, > 0
  double halfHeight{0.0};  //!< m, > 0
};

/*! What the reduced dynamics simulates: the arrays, the law and the case study's stop rules. */
struct vpProximityPlaneDynamicsSettings {
  /*! How n^_T, the normal the law uses, is obtained from the paper's theta (rotation about z_E). */
  enum vpNormalReading {
    ROTATED_TRUE,   //!< n^ = R_z(theta) n, n the true current normal
    FIXED_DESIRED,  //!< n^ = R_z(theta) n*, constant in F_E
    FIXED_IN_BASE,  //!< n^ = tRe^T tRe0 R_z(theta) tRe0^T z: the initial true normal turned by
                    //!< theta in F_E and then held in the world (needs the pose: simulate(tMe0))
    FITTED          //!< n^ = R_z(theta) n_fit, n_fit the plane fitted (vpProximityPlaneEstimator)
                    //!< to the estimated array's hit points with the readings
  };

  /*! The true and the estimated arrays; every other setting has the case study's default. */
  vpProximityPlaneDynamicsSettings(const vpProximityArray &trueSensors, const vpProximityArray &estimatedSensors)
    : trueArray(trueSensors), estArray(estimatedSensors)
  {
  }

  vpProximityArray trueArray;  //!< the sensors as they are (the readings, L_e true)
  vpProximityArray estArray;   //!< the sensors the law believes (same N and C)
  vpServoProximity::vpControlLaw law{vpServoProximity::CLASSICAL_PSEUDO_INVERSE};  //!< classical (eq. (12)) or new (eq. (20))
  double lambda{0.8};                                               //!< constant gain (1/s), > 0
  vpServoProximity::vpInteractionAt interaction{vpServoProximity::CURRENT};  //!< DESIRED: L_e at (delta*, n^)
  vpColVector deltaStar;                                            //!< delta* (N readings, m)
  vpNormalReading normalReading{ROTATED_TRUE};  //!< how n^_T is obtained
  double theta{0.0};                                                //!< rad, about z_E
  vpProximity::Vec3 nStar{0.0, 1.0, 0.0};                           //!< n* in F_E (FIXED_DESIRED), unit
  double period{0.01};                                              //!< control period T (s), > 0
  double duration{10.0};                                            //!< s, >= 0: floor(duration/T) + 1 steps
  double convergenceThreshold{0.005};                               //!< m: every |e_i| below it ...
  double convergenceHold{1.0};                                      //!< ... for this long (s) = converged
  double divergenceFactor{3.0};                                     //!< diverged when |e| > factor max(|e0|, 1e-3)
  bool endOnConvergence{false};                                     //!< stop as soon as converged
  double maxRange{1.0};                                             //!< m: a longer reading = target lost
  std::optional<vpProximityPlaneBoard> board;                       //!< none: an unbounded plane
  /*! Compute the Gershgorin criterion (eq. (16)-(18)) and the spectrum of M at every step (their
      minima in the run); off: only the true model's rank test (eq. (21)), 3 to 6 times faster. */
  bool trackStability{true};
};

/*! One step of the reduced dynamics, as the case-study loop logs it (noise-free: e_true = e). */
struct vpProximityPlaneStep {
  double t{0.0};                             //!< s
  vpProximity::Vec3 e{vpProximity::Vec3::Zero()};   //!< C (delta - delta*), eq. (6)/(9)
  vpProximity::Vec6 v{vpProximity::Vec6::Zero()};   //!< the law's twist (v, omega) of F_E in F_E
  vpProximity::VecN delta;                   //!< the N readings (m)
  vpProximity::Vec3 n{vpProximity::Vec3::Zero()};   //!< the true normal
  vpProximity::Vec3 nHat{vpProximity::Vec3::Zero()};  //!< the normal the law used
  double criterion{0.0};  //!< min(O_i - rho_i) of M, eq. (18) (trackStability only, else 0)
  double lambdaMin{0.0};  //!< lambda_m of M, eq. (16) (trackStability only, else 0)
  double minReEig{0.0};   //!< min Re(eig M) (trackStability only, else 0)
};

/*! The outcome of simulate(), with the case-study runner's statuses and rules. */
struct vpProximityPlaneRun;

/*!
  \class vpProximityPlaneDynamics
  \brief The reduced closed loop: step(), the continuous vector field and simulate(). Const and
  thread-safe once built (every scratch value lives in a Workspace or on the stack); step() and
  simulate() do not allocate on the heap per step.
*/
class vpProximityPlaneDynamics
{
public:
  /*! A run's status: the case-study runner's (vpRunStatus) that the reduced dynamics can give. */
  enum Status {
    RUNNING,        //!< step() / evaluate(): the step went well, the run goes on
    CONVERGED,      //!< every |e_i| below the threshold for the hold time at the end (or early)
    NOT_CONVERGED,  //!< the duration elapsed
    DIVERGED,       //!< |e| > divergenceFactor max(|e(0)|, 1e-3)
    TARGET_LOST,    //!< a ray misses the plane or the board, or reads beyond maxRange, or a sensor
                    //!< does not face the estimated plane (the law's sensorNotFacing)
    SINGULAR,       //!< L^_e or the true L_e singular (eq. (21)), degenerate true model, or FITTED
                    //!< on collinear hits
    NON_FINITE      //!< a non-finite twist or closed-loop matrix
  };
  static const char *toString(Status s);  //!< "running", "converged", "not converged", ...

  /*! The scratch values of step() (the readings as vpColVector for the plane fit and the
      stability analysis); one per thread. */
  struct Workspace {
    vpColVector delta;                   //!< the readings
    vpColVector nHat;                    //!< the normal the law uses
    vpColVector nTrue;                   //!< the true normal
    vpProximityPlaneFit fit;             //!< the fitted plane (FITTED)
    vpProximityStabilityWorkspace stab;  //!< the stability analysis (trackStability)
    vpProximity::Step law;               //!< the law's step
    vpProximity::Reduced trueReduced;    //!< the true reduced model (eq. (8)/(11))
  };

  /*! Validates \p settings. \throw vpProximityException (badParameter, badDimension) naming the
      setting and its allowed range: arrays of different N or C, delta* not of size N or not
      finite, lambda, T, duration, thresholds, maxRange or board sizes not finite and > 0 (>= 0
      for the duration and the hold), n* or theta not finite (n* not unit). */
  explicit vpProximityPlaneDynamics(const vpProximityPlaneDynamicsSettings &settings);

  const vpProximityPlaneDynamicsSettings &settings() const { return m_s; }  //!< the validated settings
  /*! A Workspace sized for these arrays. */
  Workspace makeWorkspace() const;

  /*! The unposed state of a plane (vpPlane(A, B, C, D), (A, B, C) unit toward the sensors). */
  static vpProximityPlaneState stateOf(const vpPlane &ePlane);
  /*! The posed state of F_E at \p tMe in the board's frame (n = tRe^T z, D = z . tpe). */
  static vpProximityPlaneState stateOf(const vpHomogeneousMatrix &tMe);

  /*! The readings of the true array on the state's plane (analytic, noise-free) into \p delta
      (N values). Returns false, with \p badSensor (0-based), when a ray misses the plane (parallel
      or behind the sensor), reads beyond maxRange, or (posed, with a board) hits outside it. */
  bool readings(const vpProximityPlaneState &x, double *delta, int *badSensor = nullptr) const;

  /*! The law at state \p x: readings, n^_T, the twist of eq. (12) / (20) and the true model's
      check (eq. (21)); with trackStability also M (eq. (14), (28)/(29)), its Gershgorin criterion
      and spectrum. Writes \p out (t unchanged) and returns RUNNING when all went well, else the
      run's stopping status (\p out then partly written). \p tRe0 is the initial
      rotation of F_E in F_T (FIXED_IN_BASE only; on an unposed state that reading has no normal
      and gives SINGULAR: simulate() refuses it before). */
  Status evaluate(const vpProximityPlaneState &x, const vpProximity::Mat3 &tRe0, Workspace &ws,
                  vpProximityPlaneStep &out) const;

  /*! The exact map of the state under the twist \p v held for \p dt: (R, p) = exp(v dt),
      n' = R^T n, D' = D + n . p (posed: tRe' = tRe R, tpe' = tpe + tRe p). */
  static void flow(const vpProximityPlaneState &x, const vpProximity::Vec6 &v, double dt, vpProximityPlaneState &next);

  /*! The continuous vector field under the twist \p v: dn/dt = n x omega, dD/dt = n . v (posed:
      d tRe/dt = tRe [omega]x, d tpe/dt = tRe v). */
  static void vectorField(const vpProximityPlaneState &x, const vpProximity::Vec6 &v, vpProximity::Vec3 &dn, double &dD);

  /*! One control period from \p x: evaluate() then flow() over T with the law's twist (zero-order
      hold), into \p next. Returns evaluate()'s status (\p next unchanged unless RUNNING). */
  Status step(const vpProximityPlaneState &x, const vpProximity::Mat3 &tRe0, Workspace &ws, vpProximityPlaneStep &out,
              vpProximityPlaneState &next) const;

  /*! The run from the plane \p initial (unbounded: throws vpProximityException::badParameter when
      settings().board is set or the reading is FIXED_IN_BASE, which need the pose: the overload
      below). \p onStep, when given, sees every logged step (the case-study CSV's rows). */
  vpProximityPlaneRun simulate(const vpPlane &initial,
                               const std::function<void(const vpProximityPlaneStep &)> &onStep = {}) const;
  /*! The run from F_E at \p tMe0 in the board's frame F_T (board edges checked when set). */
  vpProximityPlaneRun simulate(const vpHomogeneousMatrix &tMe0,
                               const std::function<void(const vpProximityPlaneStep &)> &onStep = {}) const;
  /*! The run from \p x0 (posed or not, see above). */
  vpProximityPlaneRun simulate(const vpProximityPlaneState &x0,
                               const std::function<void(const vpProximityPlaneStep &)> &onStep = {}) const;

private:
  vpProximityPlaneDynamicsSettings m_s;
  vpProximityPlaneEstimator m_fit;
  vpProximity::Mat3 m_Rz;        // R_z(theta)
  vpProximity::Vec3 m_nFixed;    // R_z(theta) n*
  vpProximity::VecN m_deltaStar;
  int m_nControl{0};
};

/*! The outcome of vpProximityPlaneDynamics::simulate(): the case-study runner's summary values. */
struct vpProximityPlaneRun {
  vpProximityPlaneDynamics::Status status{vpProximityPlaneDynamics::NOT_CONVERGED};  //!< how the run ended
  const char *reason{""};          //!< what stopped the run (a static string)
  int badSensor{-1};               //!< the sensor at fault (0-based) for TARGET_LOST, else -1
  int steps{0};                    //!< logged steps (0: the target was lost at t = 0)
  double tEnd{0.0};                //!< time of the last logged step (s)
  double initialError{0.0};        //!< |e(0)| (m)
  double finalError{0.0};          //!< |e| at the last logged step (m)
  std::optional<double> timeToConverge;  //!< last time some |e_i| >= threshold, + T (CONVERGED runs only)
  double minCriterion{0.0};        //!< min over the run of eq. (18) (0 without trackStability or step)
  double minLambdaMin{0.0};        //!< min over the run of lambda_m, eq. (16) (idem)
  double minMinReEig{0.0};         //!< min over the run of min Re(eig M) (idem)
  vpProximityPlaneState finalState;  //!< the state at the last logged step
};
