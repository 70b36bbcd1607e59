// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpThinFieldSensor.h
  \brief Thin-field range finder (Thomas & Chaumette, RA-L 2023, section II, eq. (1)-(5)).
*/
#pragma once

#include <optional>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpPlane.h>
#include <visp3/core/vpRowVector.h>

/*!
  \class vpThinFieldSensor
  \brief A proximity sensor that measures the distance delta along its axis.

  The sensor has its origin S and unit axis n_S expressed in the end-effector frame F_E. It sees
  the point T = S + delta n_S of a plane whose unit normal n_T points toward the sensor. Its
  interaction matrix relates the reading to the velocity v_S of the sensor point S (frame axes
  parallel to F_E), \f$\dot{\delta} = \mathbf{L}_S \mathbf{v}_S\f$ (eq. (1)-(4)):
  \f[ \mathbf{L}_S = \begin{bmatrix} \mathbf{u}^\top & \mathbf{H}(S)^\top \end{bmatrix}, \qquad
      \mathbf{u} = -\frac{\mathbf{n}_T}{\mathbf{n}_T \cdot \mathbf{n}_S}, \qquad
      \mathbf{H}(S) = \delta\, \mathbf{n}_S \times \mathbf{u}. \f]

  Conventions used throughout the library:
  - a plane in F_E is a vpPlane (A,B,C,D) with (A,B,C) = n_T, unit, pointing toward the sensors,
    and D = distance from the origin of F_E to the plane (positive when F_E is on the side n_T
    points to): the plane is {x : n_T . x + D = 0};
  - velocities are 6-vectors (v, omega) of F_E expressed in F_E (ViSP's convention for vpServo).

  \code
  vpThinFieldSensor s = vpThinFieldSensor::fromRing(0.07, 0.055, vpMath::rad(250));
  vpPlane ePlane(0, 1, 0, 0.2);                   // plane y = -0.2 m in F_E
  double delta = *s.measure(ePlane);              // ray / plane intersection
  vpRowVector L = s.interaction(delta, ePlane.getNormal());   // eq. (3)-(4), 1x6
  \endcode
*/
class vpThinFieldSensor
{
public:
  vpThinFieldSensor() = default;
  /*! \param eS origin S in F_E (3, m); \param eN_S unit axis in F_E (3).
      \throw vpProximityException::badDimension / badParameter when not 3-vectors or not finite,
      axisNotUnit when | |n_S| - 1 | > vpProximity::kAxisUnitTolerance (1e-9). */
  vpThinFieldSensor(const vpColVector &eS, const vpColVector &eN_S);
  /*! Sensor on a ring of the array (Fig. 2, eq. (8)): S = (r cos a, r sin a, d), n_S = (cos a, sin a, 0).
      \param r ring radius (m), \param d ring height along z of F_E (m), \param alpha angle (rad). */
  static vpThinFieldSensor fromRing(double r, double d, double alpha);

  const vpColVector &getOrigin() const { return m_eS; } //!< S in F_E (m)
  const vpColVector &getAxis() const { return m_eN_S; } //!< n_S in F_E (unit)

  /*! Noise-free reading: intersection of the sensor ray with \p ePlane (a ray, not a line: hits
      behind the sensor and rays parallel to the plane give std::nullopt). */
  std::optional<double> measure(const vpPlane &ePlane) const;

  /*! Interaction matrix L_S = [u^T H(S)^T] of the reading at S, eq. (3)-(4), with u = -n_T/(n_T.n_S),
      H(S) = delta n_S x u. Velocity of the sensor point S, frame axes parallel to F_E.
      \throw vpProximityException::sensorNotFacing when n_T . n_S >= -1e-6, invalidNormal. */
  vpRowVector interaction(double delta, const vpColVector &eN_T) const;

  /*! The same interaction screw evaluated at point \p eP (F_E), eq. (5): H(P) = H(S) + PS x u.
      With eP = 0 this is the row of L_e that relates delta_dot to the velocity of F_E in F_E
      (eq. (7)). */
  vpRowVector interactionAt(double delta, const vpColVector &eN_T, const vpColVector &eP) const;

private:
  vpColVector m_eS = vpColVector(3, 0.0);   // not {3, 0.0}: that is ViSP's initializer-list constructor
  vpColVector m_eN_S = vpColVector(3, 0.0);
};
