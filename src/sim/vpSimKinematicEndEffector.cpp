// SPDX-License-Identifier: GPL-2.0-or-later
#include <visp_proximity/sim/vpSimKinematicEndEffector.h>

#include <cmath>

#include <visp3/core/vpExponentialMap.h>

#include <visp_proximity/sim/vpSimException.h>

#include "vpSimDetail.h"

using vpSimDetail::num;

vpSimKinematicEndEffector::vpSimKinematicEndEffector(double dt) : m_dt(dt)
{
  if (!(std::isfinite(dt) && dt > 0.0))
    throw vpSimException(vpSimException::badParameter, "vpSimKinematicEndEffector dt = " + num(dt) + " s, must be finite and > 0");
}

void vpSimKinematicEndEffector::setPosition(const vpHomogeneousMatrix &fMe)
{
  m_fMe = fMe;
  m_stepM.eye();
}

void vpSimKinematicEndEffector::set_flMe(const vpHomogeneousMatrix &flMe) { m_eMfl = flMe.inverse(); }

void vpSimKinematicEndEffector::setTarget(const vpHomogeneousMatrix &fMt, double width, double height)
{
  if (!(std::isfinite(width) && width > 0.0 && std::isfinite(height) && height > 0.0))
    throw vpSimException(vpSimException::badParameter, "vpSimKinematicEndEffector::setTarget size " + num(width) + " x " +
                                                           num(height) + " m, must be finite and > 0");
  m_fMt = fMt;
  m_tMf = fMt.inverse();
  m_w = width;
  m_h = height;
  m_hasTarget = true;
}

void vpSimKinematicEndEffector::setVelocity(const vpColVector &v)
{
  if (v.size() != 6)
    throw vpSimException(vpSimException::badDimension,
                         "vpSimKinematicEndEffector::setVelocity: " + std::to_string(v.size()) + " values, expected 6");
  for (unsigned i = 0; i < 6; ++i)
    if (!std::isfinite(v[i]))
      throw vpSimException(vpSimException::badParameter,
                           "vpSimKinematicEndEffector::setVelocity: v[" + std::to_string(i) + "] = " + num(v[i]) + ", must be finite");
  // exp(v dt): the displacement of F_E over one step, expressed in F_E (computed once per command).
  m_stepM = vpExponentialMap::direct(v, m_dt);
}

void vpSimKinematicEndEffector::step()
{
  // fMe <- fMe exp(v dt), in place (a vpHomogeneousMatrix product allocates its result; this
  // runs at every physics step of every sweep point).
  double out[3][4];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) {
      double x = (c == 3) ? m_fMe[r][3] : 0.0;
      for (int k = 0; k < 3; ++k) x += m_fMe[r][k] * m_stepM[k][c];
      out[r][c] = x;
    }
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) m_fMe[r][c] = out[r][c];
  m_time += m_dt;
}

void vpSimKinematicEndEffector::setTarget(const vpSimBoard &board)
{
  if (!board.isValid())
    throw vpSimException(vpSimException::badParameter, "vpSimKinematicEndEffector::setTarget: empty board (size 0)");
  setTarget(board.get_fMt(), board.getWidth(), board.getHeight());
}

std::optional<double> vpSimKinematicEndEffector::castSensorRay(const double *o, const double *u, double length) const
{
  if (!m_hasTarget)
    return std::nullopt;
  // The ray in F_T: origin oz + s uz = 0 on the board's plane.
  double ot[3], ut[3];
  for (int r = 0; r < 3; ++r) {
    ot[r] = m_tMf[r][3];
    ut[r] = 0.0;
    for (int c = 0; c < 3; ++c) {
      ot[r] += m_tMf[r][c] * o[c];
      ut[r] += m_tMf[r][c] * u[c];
    }
  }
  if (ut[2] == 0.0)
    return std::nullopt;  // parallel to the board
  const double s = -ot[2] / ut[2];
  if (!(s >= 0.0 && s <= length))
    return std::nullopt;
  const double x = ot[0] + s * ut[0], y = ot[1] + s * ut[1];
  if (std::fabs(x) > 0.5 * m_w || std::fabs(y) > 0.5 * m_h)
    return std::nullopt;
  return s;
}

void vpSimKinematicEndEffector::fillSnapshot(vpSceneSnapshot &snap) const
{
  snap.time = m_time;
  snap.capsules.clear();
  snap.rays.clear();
  Eigen::Matrix3d fRe;
  Eigen::Vector3d fPe;
  for (int r = 0; r < 3; ++r) {
    fPe(r) = m_fMe[r][3];
    for (int c = 0; c < 3; ++c)
      fRe(r, c) = m_fMe[r][c];
  }
  // The flange's origin: fMe times the origin of F_fl in F_E (eMfl = flMe^-1).
  Eigen::Vector3d fPfl = fPe;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) fPfl(r) += m_fMe[r][k] * m_eMfl[k][3];
  vpSimDetail::appendArrayBody(fPfl, fPe, fRe, snap.capsules);
  snap.fMe = m_fMe;
  if (m_hasTarget)
    vpSimDetail::fillBoardCorners(m_fMt, m_w, m_h, snap);
}
