// SPDX-License-Identifier: GPL-2.0-or-later
// The estimated normal under the four readings of theta: see vpCaseNormalEstimate.h.
#include <casestudy/vpCaseNormalEstimate.h>

#include <cmath>

#include <visp3/core/vpRxyzVector.h>

vpCaseNormalEstimate::vpCaseNormalEstimate(vpNormalEstimate mode, double theta, const vpProximityArray &estArray,
                                           const vpColVector &nDesired, const vpHomogeneousMatrix &fMe0,
                                           const vpColVector &fNormal)
  : m_mode(mode), m_Rz(vpRxyzVector(0.0, 0.0, theta)), m_nFixedE(3), m_nFixedF(3), m_fit(estArray)
{
  m_nFixedE = m_Rz * nDesired;
  // fixed_in_base: the true normal at the start, in F_E of the initial pose, turned by theta about
  // z_E, then held in F_0: fR0 R_z(theta) fR0^T n_0.
  const vpRotationMatrix fR0 = fMe0.getRotationMatrix();
  m_nFixedF = fR0 * (m_Rz * (fR0.t() * fNormal));
  m_plane.normal.resize(3);
}

bool vpCaseNormalEstimate::estimate(const vpColVector &nT, const vpHomogeneousMatrix &fMe, const vpColVector &delta,
                                    vpColVector &nHat, std::string *why) const
{
  switch (m_mode) {
  case vpNormalEstimate::rotatedTrue:
    for (int r = 0; r < 3; ++r) nHat[r] = m_Rz[r][0] * nT[0] + m_Rz[r][1] * nT[1] + m_Rz[r][2] * nT[2];
    return true;
  case vpNormalEstimate::fixedDesired:
    for (int r = 0; r < 3; ++r) nHat[r] = m_nFixedE[r];
    return true;
  case vpNormalEstimate::fixedInBase:
    for (int r = 0; r < 3; ++r) nHat[r] = fMe[0][r] * m_nFixedF[0] + fMe[1][r] * m_nFixedF[1] + fMe[2][r] * m_nFixedF[2];
    return true;
  case vpNormalEstimate::fitted: {
    const vpProximityPlaneEstimator::Status st = m_fit.estimate(delta, m_plane);
    if (st != vpProximityPlaneEstimator::OK) {
      if (why) *why = vpProximityPlaneEstimator::toString(st);
      return false;
    }
    const vpColVector &n = m_plane.normal;
    for (int r = 0; r < 3; ++r) nHat[r] = m_Rz[r][0] * n[0] + m_Rz[r][1] * n[1] + m_Rz[r][2] * n[2];
    return true;
  }
  }
  return false;
}

double vpCaseNormalEstimate::angleDeg(const vpColVector &a, const vpColVector &b)
{
  const double cx = a[1] * b[2] - a[2] * b[1], cy = a[2] * b[0] - a[0] * b[2], cz = a[0] * b[1] - a[1] * b[0];
  const double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  return std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), dot) * 180.0 / M_PI;
}
