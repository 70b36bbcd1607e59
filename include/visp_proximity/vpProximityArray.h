/*!
  \file vpProximityArray.h
  \brief Proximity array of N >= 3 thin-field sensors on rings, with a 3xN combination matrix C
  (Thomas & Chaumette, RA-L 2023, Fig. 2, eq. (6)-(11)).
*/
#pragma once

#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpPlane.h>

#include <visp_proximity/vpThinFieldSensor.h>
#include <visp_proximity/detail/vpProximityKernel.h>

/*! Extrinsic parameters of one sensor of the array (Fig. 2): ring radius r (m), ring height d
    along z of F_E (m), angle alpha about z of F_E from its x axis (rad). */
struct vpRingExtrinsics {
  double r{0.0};
  double d{0.0};
  double alpha{0.0};
};

/*!
  \class vpProximityArray
  \brief Immutable description of the array: the sensors' extrinsics and C.

  The task is e = C (delta - delta*) (eq. (6) with C = I, eq. (9) otherwise) and its interaction
  matrix L_e = C [L_Si(E)] = [beta_i n_T^T, (m_beta_i x n_T)^T] (eq. (7), (10), (11)), 3x6, for
  the velocity of F_E expressed in F_E.

  \code
  vpProximityArray array = vpProximityArray::paperRedundant();     // Table I, eq. (9)
  vpColVector delta_star = array.desiredReadings(0.20);             // parallel, 20 cm along y
  vpMatrix L = array.interactionMatrix(delta, n_T);                 // eq. (10)-(11)
  \endcode
*/
class vpProximityArray
{
public:
  static constexpr unsigned int kMaxSensors = vpProximityKernel::kMaxSensors;

  /*! \param extrinsics N >= 3 sensors (N <= kMaxSensors); \param C 3xN, full rank.
      \throw vpProximityException::badDimension, badCombination (rank < 3), badParameter
      (non-finite or r < 0). */
  vpProximityArray(const std::vector<vpRingExtrinsics> &extrinsics, const vpMatrix &C);
  /*! Minimal array (C = I3) */
  explicit vpProximityArray(const std::vector<vpRingExtrinsics> &extrinsics);

  /*! C of eq. (9) for 4 sensors numbered 1 = (ring 1, 250 deg), 2 = (ring 1, 290), 3 = (ring 2,
      250), 4 = (ring 2, 290). */
  static vpMatrix redundantC();
  /*! Table I, minimal: 1 = 250 deg, 2 = 290 deg on ring 1 (d = 5.5 cm), 3 = 270 deg on ring 2
      (d = -5.5 cm), r = 7 cm. */
  static vpProximityArray paperMinimal();
  /*! Table I, redundant (4 sensors, C of eq. (9)). */
  static vpProximityArray paperRedundant();

  unsigned int size() const { return static_cast<unsigned int>(m_extrinsics.size()); }
  const std::vector<vpRingExtrinsics> &getExtrinsics() const { return m_extrinsics; }
  const vpMatrix &getC() const { return m_C; }
  vpThinFieldSensor getSensor(unsigned int i) const; //!< i in [0, N)
  /*! The same array with other extrinsics (an estimated model), same C. */
  vpProximityArray withExtrinsics(const std::vector<vpRingExtrinsics> &extrinsics) const;

  /*! Noise-free readings of all sensors on \p ePlane (plane in F_E, see vpThinFieldSensor).
      \throw vpProximityException::noIntersection naming the sensor. */
  vpColVector measure(const vpPlane &ePlane) const;
  /*! delta* at the desired pose of the paper: F_E parallel to the plane, its origin at
      \p distance (m, > 0) from it along F_E's y axis, i.e. the plane y = -distance, n_T = (0,1,0). */
  vpColVector desiredReadings(double distance) const;

  /*! Task e = C (delta - delta*), eq. (6)/(9). */
  vpColVector error(const vpColVector &delta, const vpColVector &delta_star) const;
  /*! L_e (3x6) at readings \p delta for the unit normal \p eN_T (F_E, toward the sensors),
      eq. (7)/(10)-(11). \throw vpProximityException (sensorNotFacing, invalidNormal, badDimension). */
  vpMatrix interactionMatrix(const vpColVector &delta, const vpColVector &eN_T) const;

  /*! The fixed-size description used by the allocation-free kernels. */
  const vpProximityKernel::Geometry &geometry() const { return m_geometry; }

private:
  std::vector<vpRingExtrinsics> m_extrinsics;
  vpMatrix m_C;
  vpProximityKernel::Geometry m_geometry;
};
