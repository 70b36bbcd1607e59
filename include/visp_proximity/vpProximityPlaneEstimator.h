// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpProximityPlaneEstimator.h
  \brief Estimate of the target plane (n_T, D) in F_E from the array's own readings, for the
  normal n^_T the servo laws need (Thomas & Chaumette, RA-L 2023, eq. (8), (12), (19)-(20)).
*/
#pragma once

#include <vector>

#include <visp3/core/vpColVector.h>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpThinFieldSensor.h>
#include <visp_proximity/vpProximityTypes.h>

/*!
  \brief A plane fitted to the hit points of the array, in F_E.

  Same convention as vpPlane in the library (see vpThinFieldSensor): the plane is
  {x : normal . x + distance = 0}, normal unit and pointing toward the sensors, distance > 0 when
  the origin of F_E is on the sensors' side.
*/
struct vpProximityPlaneFit {
  //! n^_T (unit, F_E), oriented toward the sensors (see vpProximityPlaneEstimator). Sized 3 here: a braced
  //! {3, 0.0} would pick vpColVector's initializer-list constructor and give the 2-vector (3, 0).
  vpColVector normal = vpColVector(3, 0.0);
  double distance{0.0};        //!< D (m) of normal . x + D = 0 in F_E
  double residual{0.0};        //!< RMS (m) of the hit points' distances to the plane; 0 for N = 3
  unsigned int nPoints{0};     //!< number of hit points used (N)
};

/*!
  \class vpProximityPlaneEstimator
  \brief Plane through the points the sensors hit, m_Si = S_i + delta_i n_Si (eq. (8); for a
  ring sensor m_Si = (delta_i + r_i)(cos a_i, sin a_i, 0) + (0, 0, d_i)).

  The estimator holds the sensor origins S_i and axes n_Si in F_E that the user believes (the
  estimated extrinsics, as given to vpServoProximity): errors in them bias the plane exactly as
  they bias the interaction matrix, and the stability analysis of the paper applies to the pair.

  - N = 3: the exact plane through the three points, normal along (m_2 - m_1) x (m_3 - m_1).
  - N >= 4: total least squares, the plane through the centroid c whose normal is the eigenvector
    of the smallest eigenvalue of the centred scatter S = sum_i (m_i - c)(m_i - c)^T. It is found
    in two fixed-size steps that keep its rounding error of the order of 1e-16 / kappa instead
    of 1e-16 / kappa^2 for nearly collinear points (kappa below): the principal direction u
    (largest eigenvalue, Eigen::SelfAdjointEigenSolver<Matrix3d>), then the smallest eigenvector
    of the 2x2 scatter of the points projected on the plane orthogonal to u (the same vector,
    since the eigenvectors of S are orthogonal).

  Orientation: the normal is the one with sum_i n . n_Si < 0, i.e. facing the sensor axes. For
  readings of a plane that every sensor faces this gives n . n_Si < 0 for every sensor. With
  noisy readings and a sensor nearly parallel to the plane some n . n_Si may be >= 0; the servo
  (vpServoProximity) then rejects the normal with sensorNotFacing.

  Collinear hits (no unique plane): with q_i = m_i - c, the scale-free measure
    kappa = sqrt(sum_{i<j} |q_i x q_j|^2) / sum_i |q_i|^2
  (= sqrt(l0 l1 + l0 l2 + l1 l2) / (l0 + l1 + l2) for the eigenvalues l_k of S, by Cauchy-Binet;
  for N = 3, kappa = |(m_2 - m_1) x (m_3 - m_1)| / (sqrt(3) sum_i |q_i|^2)) lies in [0, 1/sqrt(3)],
  is about the ratio of the second to the first singular value of the centred points, and does
  not change under a rotation, translation or scaling of the points. The hits are collinear
  (COLLINEAR_HITS) when kappa < kCollinearTolerance = 1e-10 (coincident points included). The
  paper's arrays (Table I) cannot give collinear hits from non-negative readings: their sensors
  sit on two rings at different heights and their rays diverge.

  estimate() does not throw and does not allocate on the heap once fit.normal has size 3 (the
  servo loop calls it at the control rate); on any status but OK, \p fit is left unchanged.

  \code
  vpProximityPlaneEstimator estimator(estimatedArray);
  vpProximityPlaneFit fit;                                  // fit.normal has size 3
  if (estimator.estimate(delta, fit) == vpProximityPlaneEstimator::OK)
    task.computeControlLaw(delta, fit.normal, v);           // n^_T in F_E, toward the sensors
  \endcode
*/
class vpProximityPlaneEstimator
{
public:
  /*! Outcome of estimate(). */
  enum Status {
    OK,              //!< fit written
    NOT_A_HIT,       //!< a reading is not finite or is negative (the ray saw nothing, or behind the sensor)
    COLLINEAR_HITS,  //!< kappa < kCollinearTolerance: the hit points do not define a plane
    BAD_DIMENSION    //!< delta does not have N entries
  };

  /*! Threshold on kappa (see the class description) below which the hits are collinear. */
  static constexpr double kCollinearTolerance = 1e-10;

  /*! Copies the origins S_i and axes n_Si (F_E) of the sensors of \p array (eq. (8)). */
  explicit vpProximityPlaneEstimator(const vpProximityArray &array);
  /*! Any N sensors, 3 <= N <= vpProximityArray::kMaxSensors (origins and unit axes in F_E, not
      necessarily on rings). \throw vpProximityException::badDimension when N is out of range. */
  explicit vpProximityPlaneEstimator(const std::vector<vpThinFieldSensor> &sensors);

  /*! Fits the plane to the hit points m_Si = S_i + delta_i n_Si (eq. (8)) of the N readings
      \p delta (m, each finite and >= 0). Non-throwing; no heap allocation once fit.normal has
      size 3 (it is resized otherwise); \p fit is written only when OK is returned. */
  Status estimate(const vpColVector &delta, vpProximityPlaneFit &fit) const;
  /*! Same, throwing. \throw vpProximityException: badDimension (delta does not have N entries),
      noIntersection (a reading not finite or negative, the sensor is named), degenerateGeometry
      (collinear hits, kappa and the threshold are given). */
  vpProximityPlaneFit estimate(const vpColVector &delta) const;

  /*! A short description of \p s. */
  static const char *toString(Status s);

  unsigned int size() const { return static_cast<unsigned int>(m_n); }  //!< N
  const vpProximity::Mat3N &origins() const { return m_origins; }  //!< S_i (columns, F_E, m)
  const vpProximity::Mat3N &axes() const { return m_axes; }        //!< n_Si (columns, F_E, unit)

private:
  Status fit(const vpColVector &delta, vpProximity::Vec3 &n, double &D, double &residual,
             double &kappa, int &bad) const;

  int m_n{0};
  vpProximity::Mat3N m_origins;
  vpProximity::Mat3N m_axes;
};
