// SPDX-License-Identifier: GPL-2.0-or-later
// s = C delta of a proximity array as a ViSP feature (eq. 6-11), usable with vpServo.
#include <visp_proximity/vpFeatureProximityArray.h>

#include <cmath>
#include <iostream>
#include <sstream>

#include <visp_proximity/vpProximityException.h>

vpFeatureProximityArray::vpFeatureProximityArray(const vpProximityArray &array) : m_array(array)
{
  init();
}

void vpFeatureProximityArray::init()
{
  dim_s = 3;
  nbParameters = 2;  // readings, normal
  s.resize(dim_s);
  if (flags == nullptr)
    flags = new bool[nbParameters];
  for (unsigned int i = 0; i < nbParameters; ++i)
    flags[i] = false;
  m_delta.resize(m_array.size());
  m_eN_T.resize(3);
}

void vpFeatureProximityArray::buildFrom(const vpColVector &delta, const vpColVector &eN_T)
{
  if (delta.size() != m_array.size() || eN_T.size() != 3) {
    std::ostringstream os;
    os << "vpFeatureProximityArray::buildFrom: delta has " << delta.size() << " entries (must be N = "
       << m_array.size() << "), n_T has " << eN_T.size() << " (must be 3)";
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
  for (unsigned int i = 0; i < delta.size(); ++i)
    if (!std::isfinite(delta[i])) {
      std::ostringstream os;
      os << "vpFeatureProximityArray::buildFrom: delta[" << i << "] = " << delta[i] << " is not finite";
      throw vpProximityException(vpProximityException::noIntersection, os.str());
    }
  m_delta = delta;
  m_eN_T = eN_T;
  s = m_array.getC() * delta;  // s = C delta, eq. (6)/(9)
  for (unsigned int i = 0; i < nbParameters; ++i)
    flags[i] = true;
}

vpMatrix vpFeatureProximityArray::interaction(unsigned int select)
{
  for (unsigned int i = 0; i < nbParameters; ++i)
    if (!flags[i])
      throw vpProximityException(vpProximityException::badParameter,
                                 "vpFeatureProximityArray::interaction: buildFrom() was not called");
  const vpMatrix L = m_array.interactionMatrix(m_delta, m_eN_T);  // eq. (7)/(10)
  vpMatrix out;
  for (unsigned int i = 0; i < 3; ++i)
    if (select & FEATURE_LINE[i])
      out.stack(L.getRow(i));
  return out;
}

vpColVector vpFeatureProximityArray::error(const vpBasicFeature &s_star, unsigned int select)
{
  if (s_star.getDimension() != 3) {
    std::ostringstream os;
    os << "vpFeatureProximityArray::error: desired feature has dimension " << s_star.getDimension()
       << ", must be 3";
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
  const vpColVector sd = s_star.get_s();
  vpColVector e;
  for (unsigned int i = 0; i < 3; ++i)
    if (select & FEATURE_LINE[i]) {
      vpColVector ei(1);
      ei[0] = s[i] - sd[i];  // C (delta - delta*), eq. (6)/(9)
      e.stack(ei);
    }
  return e;
}

void vpFeatureProximityArray::print(unsigned int select) const
{
  std::cout << "vpFeatureProximityArray (" << m_array.size() << " sensors): s = C delta =";
  for (unsigned int i = 0; i < 3; ++i)
    if (select & FEATURE_LINE[i])
      std::cout << " " << s[i];
  std::cout << "\n  delta =";
  for (unsigned int i = 0; i < m_delta.size(); ++i)
    std::cout << " " << m_delta[i];
  std::cout << "\n  n_T = " << m_eN_T.t() << std::endl;
}

vpFeatureProximityArray *vpFeatureProximityArray::duplicate() const { return new vpFeatureProximityArray(*this); }
