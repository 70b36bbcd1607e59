// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpSimException.h
  \brief Exception thrown by the simulator library (visp_proximity::sim).
*/
#pragma once

#include <string>

#include <visp3/core/vpException.h>

/*!
  \class vpSimException
  \brief Error of the simulator. The message always names the quantity (or file and key), its
  value and what is allowed.
*/
class vpSimException : public vpException
{
public:
  /*! The error codes (vpException::getCode()), after those of vpProximityException. */
  enum errorCodeEnum {
    badModelFile = 2000,  //!< the robot data file is missing, unreadable or has a bad key/value
    badDimension,         //!< a vector of the wrong size
    badParameter,         //!< a value out of range or not finite
    badState              //!< call not allowed in the current state (e.g. no target set)
  };
  /*! An error of code \p errorCode (an errorCodeEnum) with the message \p msg. */
  vpSimException(int errorCode, const std::string &msg) : vpException(errorCode, msg) {}
};
