// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpSimDetail.h
  \brief Small helpers shared by the sources of the sim library (internal, not installed).
*/
#pragma once

#include <sstream>
#include <string>

#include <Eigen/Core>

#include <visp3/core/vpHomogeneousMatrix.h>

#include <visp_proximity/sim/vpSceneSnapshot.h>

namespace vpSimDetail
{
//! \p v with 17 significant digits: error messages quote a value exactly as it was given.
inline std::string num(double v)
{
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

//! (R, t) into an existing matrix: no allocation.
inline void fillPose(const Eigen::Matrix3d &R, const Eigen::Vector3d &t, vpHomogeneousMatrix &M)
{
  for (unsigned i = 0; i < 3; ++i) {
    for (unsigned j = 0; j < 3; ++j)
      M[i][j] = R(i, j);
    M[i][3] = t(i);
  }
  M[3][0] = M[3][1] = M[3][2] = 0.0;
  M[3][3] = 1.0;
}

//! The proximity array's body as capsules of link 8 (in F_0): the mount from the flange origin to
//! F_E (when they differ) and a body of radius 5 cm along z of F_E, 11 cm long (the two rings at
//! d = +-5.5 cm). Drawn by the renderer and checked against the board by the case-study runner.
inline void appendArrayBody(const Eigen::Vector3d &fPflange, const Eigen::Vector3d &fPe, const Eigen::Matrix3d &fRe,
                            std::vector<vpSnapshotCapsule> &capsules)
{
  auto toArr = [](const Eigen::Vector3d &v) { return std::array<double, 3>{v(0), v(1), v(2)}; };
  if ((fPe - fPflange).norm() > 1e-6)
    capsules.push_back({toArr(fPflange), toArr(fPe), 0.03, 8});
  capsules.push_back({toArr(fPe - 0.055 * fRe.col(2)), toArr(fPe + 0.055 * fRe.col(2)), 0.05, 8});
}

//! The corners of the board |x| <= w/2, |y| <= h/2 of the plane z = 0 of F_T, in F_0, in order.
inline void fillBoardCorners(const vpHomogeneousMatrix &fMt, double width, double height, vpSceneSnapshot &snap)
{
  const double w = 0.5 * width, h = 0.5 * height;
  const double cx[4] = {-w, w, w, -w}, cy[4] = {-h, -h, h, h};
  for (std::size_t k = 0; k < 4; ++k)
    for (unsigned r = 0; r < 3; ++r)
      snap.targetCorners[k][r] = fMt[r][0] * cx[k] + fMt[r][1] * cy[k] + fMt[r][3];
}
}  // namespace vpSimDetail
