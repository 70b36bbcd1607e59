// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpProximityArray.h
  \brief Proximity array of 3 <= N <= 16 thin-field sensors (any origins and unit axes in F_E; the
  paper's rings as one constructor) with a 3xN combination matrix C (Thomas & Chaumette, RA-L 2023,
  Fig. 2, eq. (6)-(11)).
*/
#pragma once

#include <memory>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpPlane.h>

#include <visp_proximity/vpProximityTypes.h>
#include <visp_proximity/vpThinFieldSensor.h>

/*! Extrinsic parameters of one sensor on a ring of the array (Fig. 2): ring radius r (m), ring
    height d along z of F_E (m), angle alpha about z of F_E from its x axis (rad); S = (r cos a,
    r sin a, d), n_S = (cos a, sin a, 0) (eq. (8)). */
struct vpRingExtrinsics {
  double r{0.0};      //!< ring radius (m, >= 0)
  double d{0.0};      //!< ring height along z of F_E (m)
  double alpha{0.0};  //!< angle about z of F_E from its x axis (rad)
};

/*!
  \class vpProximityArray
  \brief Immutable description of the array: the sensors (origin S_i and unit axis n_Si in F_E) and C.

  The task is e = C (delta - delta*) (eq. (6) with C = I, eq. (9) otherwise) and its interaction
  matrix L_e = C [L_Si(E)] = [beta_i n_T^T, (m_beta_i x n_T)^T] (eq. (7), (10), (11)), 3x6, for
  the velocity of F_E expressed in F_E. Eq. (7)-(11) hold for any sensor layout: the ring form of
  m_Si in eq. (8) is the special case S_i = (r cos a, r sin a, d), n_Si = (cos a, sin a, 0) of
  m_Si = S_i + delta_i n_Si. In the paper's notation:
  \f[ \mathbf{e} = \mathbf{C}\,(\boldsymbol{\delta} - \boldsymbol{\delta}^*), \qquad
      \mathbf{L}_e = \mathbf{C} \begin{bmatrix} \mathbf{L}_{S_1}(E) \\ \vdots \\ \mathbf{L}_{S_N}(E) \end{bmatrix}
      = \begin{bmatrix} \beta_i\, \mathbf{n}_T^\top & (\mathbf{m}_{\beta_i} \times \mathbf{n}_T)^\top \end{bmatrix}_{i = 1, 2, 3},
      \qquad \dot{\mathbf{e}} = \mathbf{L}_e\, \mathbf{v}. \f]

  Validation (every constructor; the exception names the sensor, the value and the rule):
  - 3 <= N <= kMaxSensors (badDimension); C 3xN, finite, rank 3 (badCombination);
  - origins finite (badParameter); axes unit within vpProximity::kAxisUnitTolerance (axisNotUnit);
  - the sensors can all face one plane: there is a unit n with n . n_Si < -kMinFacing for every i
    (noFacingPlane). By Gordan's theorem such an n exists iff 0 is not in the convex hull of the
    axes {n_Si} (they lie in an open half-space); the best margin max_{|n|=1} min_i (-n . n_Si)
    equals the distance from 0 to that hull (min-norm-point duality), reached at n* = -p/|p| with
    p the hull's point nearest 0. It is computed by Gilbert's algorithm (closest point of a convex
    hull); getFacingMargin() and getFacingNormal() return it and n*;
  - L_e has rank 3 (degenerateGeometry): tested by the eq. (21) test |l| >= kMinRelativeL l_scale
    at the plane facing n* in front of all sensors, or at one of four planes tilted 15 deg from it.
    It fails for every plane when the rays lie in one plane (the hits are then collinear, e.g.
    sensors on one ring at one height) or when C combines the sensors into fewer than 3
    independent features.

  Copies share the same immutable description (a copy costs a reference count, the description
  outlives every copy that refers to it).

  \code
  vpProximityArray array = vpProximityArray::paperRedundant();     // Table I, eq. (9)
  vpColVector delta_star = array.desiredReadings(0.20);             // parallel, 20 cm along y
  vpMatrix L = array.interactionMatrix(delta, n_T);                 // eq. (10)-(11)

  // any layout: four sensors on a plate, axes tilted 10 deg outward (F_E: y toward the target is -y)
  std::vector<vpThinFieldSensor> s;
  for (double x : {-0.04, 0.04}) for (double z : {-0.04, 0.04}) {
    vpColVector S(3), n(3);  S[0] = x;  S[2] = z;
    n[0] = std::sin(vpMath::rad(10)) * (x > 0 ? 1 : -1);  n[1] = -std::cos(vpMath::rad(10));
    s.emplace_back(S, n.normalize());
  }
  vpProximityArray plate(s, vpProximityArray::redundantC());
  \endcode
*/
class vpProximityArray
{
public:
  static constexpr unsigned int kMaxSensors = vpProximity::kMaxSensors;  //!< largest N

  /*! Sensors on rings (Fig. 2). \param extrinsics N >= 3 sensors (N <= kMaxSensors); \param C 3xN,
      full rank. \throw vpProximityException (see the class description; badParameter for
      non-finite (r, d, alpha) or r < 0). */
  vpProximityArray(const std::vector<vpRingExtrinsics> &extrinsics, const vpMatrix &C);
  /*! Minimal ring array (C = I3, N = 3). */
  explicit vpProximityArray(const std::vector<vpRingExtrinsics> &extrinsics);
  /*! Any layout: N sensors with origin and unit axis in F_E, and C (3xN).
      \throw vpProximityException (see the class description). */
  vpProximityArray(const std::vector<vpThinFieldSensor> &sensors, const vpMatrix &C);
  /*! Any layout, minimal array (C = I3, N = 3). */
  explicit vpProximityArray(const std::vector<vpThinFieldSensor> &sensors);

  /*! C of eq. (9) for 4 sensors numbered 1 = (ring 1, 250 deg), 2 = (ring 1, 290), 3 = (ring 2,
      250), 4 = (ring 2, 290). */
  static vpMatrix redundantC();
  /*! Table I, minimal: 1 = 250 deg, 2 = 290 deg on ring 1 (d = 5.5 cm), 3 = 270 deg on ring 2
      (d = -5.5 cm), r = 7 cm. */
  static vpProximityArray paperMinimal();
  /*! Table I, redundant (4 sensors, C of eq. (9)). */
  static vpProximityArray paperRedundant();

  /*! The number of sensors N. */
  unsigned int size() const { return static_cast<unsigned int>(m_data->sensors.size()); }
  /*! True when the array was built from vpRingExtrinsics (getExtrinsics() is then available). */
  bool isRingArray() const { return m_data->ring; }
  /*! The ring extrinsics. \throw vpProximityException::badParameter for an array not built from rings. */
  const std::vector<vpRingExtrinsics> &getExtrinsics() const;
  /*! The N sensors (origin and unit axis in F_E). */
  const std::vector<vpThinFieldSensor> &getSensors() const { return m_data->sensors; }
  /*! The combination matrix C (3xN). */
  const vpMatrix &getC() const { return m_data->C; }
  /*! Sensor i in [0, N). \throw vpProximityException::badDimension out of range. */
  const vpThinFieldSensor &getSensor(unsigned int i) const;
  /*! max over unit n of min_i (-n . n_Si) (> kMinFacing): how squarely all sensors can face one plane. */
  double getFacingMargin() const { return m_data->facingMargin; }
  /*! The unit normal n* (F_E, toward the sensors) reaching getFacingMargin(). */
  const vpColVector &getFacingNormal() const { return m_data->facingNormal; }

  /*! The same array with other ring extrinsics (an estimated model), same C. */
  vpProximityArray withExtrinsics(const std::vector<vpRingExtrinsics> &extrinsics) const;
  /*! The same array with other sensors (an estimated model of any layout), same C. */
  vpProximityArray withSensors(const std::vector<vpThinFieldSensor> &sensors) const;

  /*! Noise-free readings of all sensors on \p ePlane (plane in F_E, see vpThinFieldSensor).
      \throw vpProximityException::noIntersection naming the sensor. */
  vpColVector measure(const vpPlane &ePlane) const;
  /*! delta* at the desired pose of the paper: F_E parallel to the plane, its origin at
      \p distance (m, > 0) from it along F_E's y axis, i.e. the plane y = -distance, n_T = (0,1,0). */
  vpColVector desiredReadings(double distance) const;

  /*! Task e = C (delta - delta*), eq. (6)/(9). */
  vpColVector error(const vpColVector &delta, const vpColVector &delta_star) const;
  /*! Same, written into \p e without heap allocation (the control loop's form).
      \throw vpProximityException::badDimension. */
  void error(const vpColVector &delta, const vpColVector &delta_star, vpProximity::Vec3 &e) const;
  /*! L_e (3x6) at readings \p delta for the unit normal \p eN_T (F_E, toward the sensors),
      eq. (7)/(10)-(11). \throw vpProximityException (sensorNotFacing, invalidNormal, badDimension). */
  vpMatrix interactionMatrix(const vpColVector &delta, const vpColVector &eN_T) const;

  /*! The fixed-size description read by the allocation-free algorithms (vpProximityTypes.h). */
  const vpProximity::Geometry &geometry() const { return m_data->geometry; }

private:
  struct Data {
    bool ring{false};
    std::vector<vpRingExtrinsics> rings;  //!< when ring
    std::vector<vpThinFieldSensor> sensors;
    vpMatrix C;
    vpProximity::Geometry geometry;
    double facingMargin{0.0};
    vpColVector facingNormal = vpColVector(3, 0.0);
  };
  struct Builder;  // validation and geometry, in the .cpp
  std::shared_ptr<const Data> m_data;
};
