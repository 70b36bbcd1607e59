// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpCaseNormalEstimate.h
  \brief The estimated normal n^_T that the law uses, under the four readings of the paper's
  theta (vpNormalEstimate): the same computation for the closed loop and for the predictions.
*/
#pragma once

#include <string>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpRotationMatrix.h>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpProximityPlaneEstimator.h>

#include <casestudy/vpCaseConfig.h>

/*!
  \class vpCaseNormalEstimate
  \brief n^_T in F_E at one control step, from what the reading of theta may know.
*/
class vpCaseNormalEstimate
{
public:
  /*! \p mode and \p theta (rad, about z of F_E); \p estArray the extrinsics the law believes
      (fitted); \p nDesired the true unit normal in F_E at the desired pose (fixed_desired);
      \p fMe0 the initial pose and \p fNormal the board's unit normal in F_0 (fixed_in_base). */
  vpCaseNormalEstimate(vpNormalEstimate mode, double theta, const vpProximityArray &estArray, const vpColVector &nDesired,
                       const vpHomogeneousMatrix &fMe0, const vpColVector &fNormal);

  vpNormalEstimate mode() const { return m_mode; }
  /*! Writes n^_T (unit, F_E) into \p nHat (3) from the true current normal \p nT in F_E
      (rotated_true), the current pose \p fMe (fixed_in_base) and the measured readings \p delta
      (fitted). Returns false when the fitted plane cannot be computed; \p why then says why. */
  bool estimate(const vpColVector &nT, const vpHomogeneousMatrix &fMe, const vpColVector &delta, vpColVector &nHat,
                std::string *why = nullptr) const;

  /*! The angle (deg) between two unit vectors, atan2(|a x b|, a . b): accurate near 0. */
  static double angleDeg(const vpColVector &a, const vpColVector &b);

private:
  vpNormalEstimate m_mode;
  vpRotationMatrix m_Rz;           // R_z(theta)
  vpColVector m_nFixedE;           // fixed_desired: R_z(theta) n*_T in F_E
  vpColVector m_nFixedF;           // fixed_in_base: the constant estimate in F_0
  vpProximityPlaneEstimator m_fit; // fitted
  mutable vpProximityPlaneFit m_plane;
};
