// SPDX-License-Identifier: GPL-2.0-or-later
// The target board as geometry: see vpSimBoard.h.
#include <visp_proximity/sim/vpSimBoard.h>

#include <cmath>

#include <visp3/core/vpRxyzVector.h>

#include <visp_proximity/sim/vpSimException.h>

#include "vpSimDetail.h"

using vpSimDetail::num;

vpSimBoard::vpSimBoard(const vpHomogeneousMatrix &fMt, double width, double height)
{
  if (!(std::isfinite(width) && width > 0.0))
    throw vpSimException(vpSimException::badParameter, "vpSimBoard width = " + num(width) + " m, must be finite and > 0");
  if (!(std::isfinite(height) && height > 0.0))
    throw vpSimException(vpSimException::badParameter, "vpSimBoard height = " + num(height) + " m, must be finite and > 0");
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 4; ++j)
      if (!std::isfinite(fMt[i][j]))
        throw vpSimException(vpSimException::badParameter, "vpSimBoard fMt entry (" + std::to_string(i) + "," +
                                                               std::to_string(j) + ") is not finite");
  if (!fMt.isAnHomogeneousMatrix(1e-9))
    throw vpSimException(vpSimException::badParameter, "vpSimBoard fMt is not a rigid transform");
  m_fMt = fMt;
  m_tMf = fMt.inverse();
  m_width = width;
  m_height = height;
}

vpHomogeneousMatrix vpSimBoard::tiltedPose(const vpTranslationVector &center, double tilt)
{
  if (!std::isfinite(tilt))
    throw vpSimException(vpSimException::badParameter, "vpSimBoard::tiltedPose tilt = " + num(tilt) + " rad, must be finite");
  // The horizontal board turned by -tilt about y_0: +z_T = R_y(-tilt) z_0 = (-sin tilt, 0, cos tilt).
  return vpHomogeneousMatrix(center, vpRotationMatrix(vpRxyzVector(0.0, -tilt, 0.0)));
}

vpPlane vpSimBoard::getPlane() const
{
  const double nx = m_fMt[0][2], ny = m_fMt[1][2], nz = m_fMt[2][2];
  return vpPlane(nx, ny, nz, -(nx * m_fMt[0][3] + ny * m_fMt[1][3] + nz * m_fMt[2][3]));
}

int vpSimBoard::firstCapsuleTouching(const vpSceneSnapshot &snap, const vpHomogeneousMatrix &tMf, double w, double h)
{
  for (std::size_t c = 0; c < snap.capsules.size(); ++c) {
    const vpSnapshotCapsule &cap = snap.capsules[c];
    double a[3], b[3];
    for (int r = 0; r < 3; ++r) {
      a[r] = tMf[r][3];
      b[r] = tMf[r][3];
      for (int k = 0; k < 3; ++k) {
        a[r] += tMf[r][k] * cap.p0[k];
        b[r] += tMf[r][k] * cap.p1[k];
      }
    }
    auto inside = [&](const double *p, double margin) {
      return std::fabs(p[0]) <= 0.5 * w + margin && std::fabs(p[1]) <= 0.5 * h + margin;
    };
    if ((std::fabs(a[2]) < cap.radius && inside(a, cap.radius)) || (std::fabs(b[2]) < cap.radius && inside(b, cap.radius)))
      return static_cast<int>(c);
    if ((a[2] > 0) != (b[2] > 0)) {  // crosses the plane
      const double s = a[2] / (a[2] - b[2]);
      const double p[3] = {a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]), 0.0};
      if (inside(p, cap.radius))
        return static_cast<int>(c);
    }
  }
  return -1;
}
