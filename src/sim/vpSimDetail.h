/*!
  \file vpSimDetail.h
  \brief Small helpers shared by the sources of the sim library (internal, not installed).
*/
#pragma once

#include <sstream>
#include <string>

#include <Eigen/Core>

#include <visp3/core/vpHomogeneousMatrix.h>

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
}  // namespace vpSimDetail
