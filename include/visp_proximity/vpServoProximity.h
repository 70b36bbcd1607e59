/*!
  \file vpServoProximity.h
  \brief Task class modelled on vpServo for plane-to-plane positioning by proximity-based control
  (Thomas & Chaumette, RA-L 2023, eq. (12), (19)-(21)).
*/
#pragma once

#include <iosfwd>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/vs/vpAdaptiveGain.h>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/detail/vpProximityKernel.h>

/*!
  \class vpServoProximity
  \brief v = -lambda L^+ e (classical, eq. (12)) or v = -lambda L^- e (new, eq. (19)-(20)).

  The pseudo-inverse is computed in closed form, L^+ = P L^- (eq. (19)-(21)), not by SVD.
  computeControlLaw() does not allocate on the heap once \p v has size 6.

  \code
  vpServoProximity task(estimatedArray);
  task.setLambda(0.8);
  task.setControlLaw(vpServoProximity::NEW_GENERALIZED_INVERSE);
  task.setDesiredReadings(trueArray.desiredReadings(0.2));
  vpColVector v(6);
  task.computeControlLaw(delta_measured, nhat_T, v);   // v = (v, omega) of F_E in F_E
  \endcode
*/
class vpServoProximity
{
public:
  enum vpControlLaw {
    CLASSICAL_PSEUDO_INVERSE,  //!< v = -lambda L^+ e, eq. (12), L^+ = P L^- (19)
    NEW_GENERALIZED_INVERSE    //!< v = -lambda L^- e, eq. (20)
  };
  enum vpInteractionAt {
    CURRENT,  //!< L_e at the current readings (the paper's choice)
    DESIRED   //!< L_e at delta* (as vpServo::DESIRED)
  };

  explicit vpServoProximity(const vpProximityArray &array);

  void setLambda(double lambda);                //!< constant gain (1/s, default 0.5); \throw badParameter if <= 0 or not finite
  void setLambda(const vpAdaptiveGain &gain);   //!< adaptive gain of ||e||_inf, as vpServo
  void setControlLaw(vpControlLaw law) { m_law = law; }
  void setInteractionMatrixType(vpInteractionAt at) { m_at = at; }
  /*! delta* (N readings, m). \throw badDimension, badParameter (non-finite). */
  void setDesiredReadings(const vpColVector &delta_star);
  /*! delta* = array.desiredReadings(distance) of the task's array. */
  void setDesiredDistance(double distance);

  /*! One control step from the readings \p delta (N, m) and the estimated unit normal \p eN_T
      (F_E, toward the sensors). Writes the 6-vector velocity of F_E in F_E into \p v (resized
      to 6 if needed). With DESIRED, L_e is evaluated at delta* and eN_T.
      \throw vpProximityException: badDimension, invalidNormal, sensorNotFacing, degenerateGeometry
      (l close to 0, eq. (21)), noIntersection for non-finite readings, badParameter when no
      desired readings were set. Never returns NaN or inf; on error \p v is left unchanged. */
  void computeControlLaw(const vpColVector &delta, const vpColVector &eN_T, vpColVector &v);
  vpColVector computeControlLaw(const vpColVector &delta, const vpColVector &eN_T);

  vpColVector getError() const;              //!< e (3) of the last step
  vpMatrix getInteractionMatrix() const;     //!< L_e (3x6) of the last step
  vpMatrix getInverse() const;               //!< the inverse used (6x3): L^+ or L^-
  vpMatrix getGeneralizedInverse() const;    //!< L^- (6x3) of the last step
  vpInteractionAt getInteractionMatrixType() const { return m_at; }
  double getLambda() const { return m_lambdaValue; }  //!< gain used at the last step
  vpControlLaw getControlLaw() const { return m_law; }
  const vpProximityArray &getArray() const { return m_array; }
  const vpColVector &getDesiredReadings() const { return m_deltaStar; }

  /*! Fast-path access to the last step's quantities (no copy). */
  const vpProximityKernel::Mat36 &L() const { return m_step.L; }
  //! L^+ or L^-, the inverse the last step used
  const vpProximityKernel::Mat63 &inverse() const { return m_usedPlus ? m_step.Lplus : m_step.Lminus; }
  const vpProximityKernel::Vec3 &e() const { return m_step.e; }

  void print(std::ostream &os) const;
  void print() const;

private:
  vpProximityArray m_array;
  vpColVector m_deltaStar;
  vpControlLaw m_law{CLASSICAL_PSEUDO_INVERSE};
  vpInteractionAt m_at{CURRENT};
  vpAdaptiveGain m_gain{};
  bool m_constantGain{true};   //!< true: m_lambdaConst, false: m_gain.value(||e||_inf)
  double m_lambdaConst{0.5};   //!< constant gain (default 0.5, 1/s)
  double m_lambdaValue{0.0};
  bool m_hasDesired{false};
  vpProximityKernel::VecN m_deltaStarK;
  vpProximityKernel::Step m_step;  //!< the last step's reduced model, e, L, L^-, L^+ (controlStep)
  bool m_usedPlus{true};           //!< the last step used L^+ (classical law), else L^-
};
