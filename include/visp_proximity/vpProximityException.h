// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpProximityException.h
  \brief Exception thrown by the proximity servo library on bad input or degenerate geometry.
*/
#pragma once

#include <string>

#include <visp3/core/vpException.h>

/*!
  \class vpProximityException
  \brief Error of the proximity-based control library. The message always names the quantity,
  its value and what is allowed.
*/
class vpProximityException : public vpException
{
public:
  /*! The error codes (vpException::getCode()), after ViSP's own (1000 and above: no clash). */
  enum errorCodeEnum {
    badDimension = 1000,   //!< a vector or matrix of the wrong size
    invalidNormal,         //!< surface normal zero, not unit or not finite
    sensorNotFacing,       //!< n_T . n_Si >= -eps: a sensor axis parallel to, or facing away from, the plane
    degenerateGeometry,    //!< l (eq. 21) close to 0: the interaction matrix (or the task Jacobian) is singular
    badCombination,        //!< C is not 3xN or not full rank
    badParameter,          //!< a gain, distance or extrinsic parameter out of range or not finite
    noIntersection,        //!< a sensor ray does not hit the plane
    axisNotUnit,           //!< a sensor axis n_S is not a unit vector
    noFacingPlane,         //!< the sensor axes cannot all face one plane (0 in the convex hull of the axes)
    nonFinite,             //!< a computed quantity (l, e, the velocity) is not finite although its inputs are: overflow
    unidentifiable         //!< a calibration plan whose Jacobian is rank deficient: a parameter combination is unobservable
  };
  /*! An error of code \p errorCode (an errorCodeEnum) with the message \p msg. */
  vpProximityException(int errorCode, const std::string &msg) : vpException(errorCode, msg) {}
};
