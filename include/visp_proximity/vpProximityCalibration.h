// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpProximityCalibration.h
  \brief Calibration of a proximity array's extrinsics on the robot: sensor origins and axes in F_E
  (the paper's rings (alpha_i, r_i, d_i) or any layout), the planes seen and optional per-sensor
  range offsets, from the robot's own poses and readings against static planes (Thomas & Chaumette,
  RA-L 2023, section II, eq. (8) and Fig. 2), by Levenberg-Marquardt.
*/
#pragma once

#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>

#include <visp_proximity/vpProximityArray.h>

/*! One sample of a calibration: the pose of F_E in the fixed frame F_F (the robot base), from the
    robot's kinematics, and the N readings taken at that pose against plane number \p plane. */
struct vpProximityCalibrationSample {
  vpHomogeneousMatrix fMe;  //!< pose of F_E in F_F (m)
  vpColVector delta;        //!< the N readings (m, finite, >= 0: every ray hits the plane)
  unsigned int plane{0};    //!< index of the plane this sample sees, in [0, number of planes)
};

/*! A static plane in the fixed frame F_F: {x : normal . x + offset = 0}, normal unit, pointing toward
    the sensors (the library's convention, see vpThinFieldSensor). */
struct vpProximityCalibrationPlane {
  vpColVector normal = vpColVector(3, 0.0);  //!< unit normal in F_F (not {3, 0.0}: ViSP's list constructor)
  double offset{0.0};                        //!< D (m)
};

/*!
  \class vpProximityCalibration
  \brief Estimates the array's extrinsics, the planes and optional range offsets from K samples.

  Model (eq. (8) for any layout): sensor i has origin S_i and unit axis n_Si in F_E and reads
  delta_ki at sample k; the point it sees is, in F_F, with (R_k, t_k) = fMe_k and b_i the range
  offset (0 unless estimated),
      x_ki = R_k (S_i + (delta_ki + b_i) n_Si) + t_k   (eq. (8)'s m_Si = S_i + delta_i n_Si, in F_F),
  and it lies on plane p = p(k): n_p . x_ki + D_p = 0. The residual is this point-on-plane distance,
  either as it is (POINT_TO_PLANE, metres normal to the plane) or measured along the ray (RANGE, the
  default): divided by the incidence c_ki = -n_p . R_k n_Si > 0, it equals the predicted minus the
  measured reading, whose noise is the sensor's, so that sigma^2 (J^T J)^-1 is the covariance of the
  estimate for readings of equal noise at any incidence.

  Parameters (names as in parameterNames(), sensors and planes numbered from 1 as in the paper):
  - RING model (the paper's, Fig. 2, eq. (8)): alpha_i (rad), r_i, d_i (m) with
    S_i = (r_i cos alpha_i, r_i sin alpha_i, d_i), n_Si = (cos alpha_i, sin alpha_i, 0);
  - GENERAL model (any layout): S_i.x, S_i.y, S_i.z (m) and axis_i.u, axis_i.v, the two
    coordinates of n_Si in a chart of the sphere about the current estimate
    (n = (n0 + u t1 + v t2) / |n0 + u t1 + v t2|, t1, t2 orthonormal tangents of n0: at the solution
    the chart is centred, and the standard deviations of u and v are angles in rad);
  - b_i (m), when Options::rangeOffsets: the true range is delta + b_i;
  - plane_j.u, plane_j.v (the normal's chart, rad at the solution) and plane_j.D (m).
  Options::fixed holds named parameters at their initial values (e.g. "r_1" when b_1 is estimated).

  Why Eigen's unsupported LevenbergMarquardt (MINPACK's lmder) rather than Ceres: Eigen is already a
  public dependency of this library, so the calibration adds nothing for users to install; the
  problem is small and dense (tens of parameters, hundreds of residuals), where Ceres' sparse
  machinery and automatic differentiation bring nothing, and the Jacobian is analytic (checked
  against central differences by the tests).

  Identifiability: before solving (at the initial guess) and at the solution, the Jacobian's columns
  are scaled to unit norm and its singular values computed; when the smallest one falls below
  Options::rankTolerance times the largest, the plan is refused with vpProximityException::
  unidentifiable and the message names the unobservable combination (the right singular vector's
  largest entries). Combinations that are unobservable whatever the plan:
  - with range offsets, an origin shift along a sensor's own axis against its offset (S_i + e n_Si
    with b_i - e gives the same points): in the RING model r_i against b_i, in the GENERAL model
    the component of S_i along n_Si; fix one of them;
  - with pure translations of F_E (no rotation), a common shift of the origins along R^T n_p against
    D_p: the global gauge of plane against array.

  Bad input is refused with vpProximityException, the message naming the sample, sensor or plane:
  badDimension (sizes: readings not N, plane index out of range, fewer residuals than parameters),
  nonFinite (a NaN or infinite pose, reading or initial value), noIntersection (a missing reading: not
  finite or negative, the sensor did not hit), badParameter (an unknown name in Options::fixed, an
  initial normal not unit, a rotation of fMe not orthonormal to 1e-6), sensorNotFacing (a ray at more than 85 deg from the plane's normal at the
  initial guess), unidentifiable (above).

  \code
  vpProximityCalibration::Options opt;                     // RING model, RANGE residuals
  vpProximityCalibration calib(initialArray, {initialPlane}, opt);
  vpProximityCalibration::Result res = calib.solve(samples);
  vpProximityArray calibrated = calib.calibratedArray(res);   // same C as initialArray
  std::cout << res.residualRms << " " << res.stdDev.t() << std::endl;
  \endcode
*/
class vpProximityCalibration
{
public:
  /*! The parameterisation of the sensors' extrinsics. */
  enum Model {
    RING,    //!< (alpha_i, r_i, d_i) on rings, Fig. 2 and eq. (8)
    GENERAL  //!< origin S_i and unit axis n_Si in F_E
  };
  /*! The residual minimised. */
  enum Residual {
    RANGE,          //!< point-on-plane distance along the ray: predicted minus measured reading (m)
    POINT_TO_PLANE  //!< point-on-plane distance normal to the plane (m)
  };
  /*! Choices of a calibration. */
  struct Options {
    Model model{RING};                //!< the extrinsics' parameterisation
    bool rangeOffsets{false};         //!< estimate a range offset b_i per sensor
    Residual residual{RANGE};         //!< the residual
    std::vector<std::string> fixed;   //!< parameters held at their initial value (parameterNames())
    double rankTolerance{1e-9};       //!< refuse when sigma_min < tol sigma_max (columns scaled)
    unsigned int maxEvaluations{400}; //!< Levenberg-Marquardt's budget of residual evaluations
    double tolerance{1e-15};          //!< its relative tolerances on the step and the cost
  };
  /*! The outcome of solve(). */
  struct Result {
    std::vector<vpRingExtrinsics> rings;            //!< RING model: the estimated (alpha, r, d)
    std::vector<vpThinFieldSensor> sensors;         //!< the estimated origins and axes in F_E (both models)
    std::vector<vpProximityCalibrationPlane> planes;//!< the estimated planes in F_F
    std::vector<double> rangeOffsets;               //!< b_i (m), zeros when not estimated
    std::vector<std::string> names;                 //!< the free parameters' names
    vpColVector parameters;                         //!< their values at the solution (charts centred: 0)
    vpColVector stdDev;                             //!< their standard deviations, sqrt(diag(covariance))
    vpMatrix covariance;                            //!< sigma^2 (J^T J)^-1 at the solution
    double sigma{0.0};                              //!< sqrt(SSR / (m - p)) (m): the residuals' noise estimate
    double residualRms{0.0};                        //!< sqrt(SSR / m) (m)
    vpColVector residuals;                          //!< the m = K N residuals at the solution, sample-major
    vpColVector singularValues;                     //!< of the column-scaled Jacobian at the solution, decreasing
    vpColVector singularValuesInitial;              //!< the same at the initial guess
    std::string weakest;                            //!< the combination of the smallest singular value
    int iterations{0};                              //!< Levenberg-Marquardt iterations
    int status{0};                                  //!< Eigen's LevenbergMarquardtSpace::Status
  };

  /*! \param initial the initial guess of the array (its C is kept; RING needs a ring array);
      \param initialPlanes initial guesses of the planes in F_F (at least one);
      \param options the model, residual and fixed parameters.
      \throw vpProximityException badParameter (RING model of an array not built from rings, an
      unknown fixed name, an initial normal not unit), badDimension (no plane), nonFinite. */
  vpProximityCalibration(const vpProximityArray &initial,
                         const std::vector<vpProximityCalibrationPlane> &initialPlanes, const Options &options);
  /*! The same with the default Options (RING model, RANGE residuals, no range offsets). */
  vpProximityCalibration(const vpProximityArray &initial,
                         const std::vector<vpProximityCalibrationPlane> &initialPlanes);

  /*! Estimates the parameters from \p samples (refusals: see the class description). */
  Result solve(const std::vector<vpProximityCalibrationSample> &samples) const;

  /*! The calibrated array: the estimated rings (RING) or sensors (GENERAL) with the initial array's
      C. Range offsets are not part of an array: they correct the readings.
      \throw vpProximityException when the estimate is not a valid array (see vpProximityArray). */
  vpProximityArray calibratedArray(const Result &result) const;

  /*! The names of the free parameters (the order of the columns of jacobian()). */
  const std::vector<std::string> &parameterNames() const { return m_names; }
  /*! The number of free parameters p. */
  unsigned int parameterCount() const { return static_cast<unsigned int>(m_names.size()); }
  /*! The residuals (K N, sample-major) at \p x, the free parameters' values in the charts about the
      initial guess (x = initialParameters() is the initial guess). \throw as solve() for the samples. */
  vpColVector residuals(const vpColVector &x, const std::vector<vpProximityCalibrationSample> &samples) const;
  /*! The analytic Jacobian (K N x p) of residuals() at \p x. */
  vpMatrix jacobian(const vpColVector &x, const std::vector<vpProximityCalibrationSample> &samples) const;
  /*! The free parameters at the initial guess. */
  vpColVector initialParameters() const;
  /*! The singular values (decreasing) of the column-scaled Jacobian \p J, and in \p weakest the
      combination of the smallest (names and coefficients). */
  vpColVector scaledSingularValues(const vpMatrix &J, std::string *weakest = nullptr) const;

  /*! D-optimal plan: greedily picks \p K of \p candidates (poses with readings, e.g. predicted from
      the initial guess) maximising log det(J^T J + ridge I) of the column-scaled Jacobian at the
      initial guess, each step adding the candidate of largest gain (ties: lowest index). Returns
      the chosen indices in the order chosen. \throw vpProximityException badDimension (K larger
      than the candidates), unidentifiable (the chosen set leaves a combination unobservable). */
  std::vector<unsigned int> selectDOptimal(const std::vector<vpProximityCalibrationSample> &candidates,
                                           unsigned int K) const;

  struct Impl;  //!< the parameter layout and the model (private to the .cpp)

private:
  vpProximityArray m_initial;
  std::vector<vpProximityCalibrationPlane> m_planes;
  Options m_options;
  std::vector<std::string> m_names;
};
