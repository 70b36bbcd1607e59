// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpFeatureProximityArray.h
  \brief The 3 task features s = C delta of a proximity array as a ViSP visual feature.
*/
#pragma once

#include <visp3/visual_features/vpBasicFeature.h>

#include <visp_proximity/vpProximityArray.h>

/*!
  \class vpFeatureProximityArray
  \brief The 3 features s = C delta of an array, with the interaction matrix L_e of eq. (7)/(10)
  at the stored readings and normal. Works with ViSP's own vpServo:

  \code
  vpFeatureProximityArray s(array), s_star(array);
  s_star.buildFrom(array.desiredReadings(0.2), n_T);
  vpServo task;  task.setServo(vpServo::EYEINHAND_CAMERA);
  task.setInteractionMatrixType(vpServo::CURRENT, vpServo::PSEUDO_INVERSE);
  task.addFeature(s, s_star);  task.setLambda(0.8);
  s.buildFrom(delta, nhat_T);
  vpColVector v = task.computeControlLaw();   // = -lambda L^+ e, eq. (12)
  \endcode
*/
class vpFeatureProximityArray : public vpBasicFeature
{
public:
  /*! The 3 features of \p array (readings and normal zero until buildFrom()). */
  explicit vpFeatureProximityArray(const vpProximityArray &array);
  /*! A copy (the array's description is shared, the readings and normal copied). */
  vpFeatureProximityArray(const vpFeatureProximityArray &) = default;
  ~vpFeatureProximityArray() override = default;

  /*! Store the readings (N, m) and the unit normal in F_E used by interaction(). */
  void buildFrom(const vpColVector &delta, const vpColVector &eN_T);

  /*! vpBasicFeature's initialisation: 3 features, readings and normal reset. */
  void init() override;
  /*! L_e (3x6), eq. (7)/(10), rows selected by \p select. */
  vpMatrix interaction(unsigned int select = FEATURE_ALL) override;
  /*! s - s* = C (delta - delta*), eq. (6)/(9). */
  vpColVector error(const vpBasicFeature &s_star, unsigned int select = FEATURE_ALL) override;
  /*! Prints the features s = C delta selected by \p select. */
  void print(unsigned int select = FEATURE_ALL) const override;
  /*! A new copy, owned by the caller (vpServo's interface). */
  vpFeatureProximityArray *duplicate() const override;
  /*! Nothing to draw: proximity features have no image (vpBasicFeature's interface). */
  void display(const vpCameraParameters &, const vpImage<unsigned char> &, const vpColor & = vpColor::green,
               unsigned int = 1) const override {}
  /*! Nothing to draw: proximity features have no image (vpBasicFeature's interface). */
  void display(const vpCameraParameters &, const vpImage<vpRGBa> &, const vpColor & = vpColor::green,
               unsigned int = 1) const override {}

  /*! The readings delta (N, m) of the last buildFrom(). */
  const vpColVector &getReadings() const { return m_delta; }
  /*! The unit normal n_T (F_E) of the last buildFrom(). */
  const vpColVector &getNormal() const { return m_eN_T; }

private:
  vpProximityArray m_array;
  vpColVector m_delta;
  vpColVector m_eN_T{3, 0.0};
};
