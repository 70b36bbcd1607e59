// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpNumberText.h
  \brief The number formatter of the case study's round-trip outputs (the run CSV, points.csv,
  the domain files, the messages' times): the shortest text that reads back to the same double
  (std::to_chars: exact, locale-free and deterministic, so the same run gives the same bytes).
*/
#pragma once

#include <charconv>
#include <string>

/*! Longest text vpNumberText writes: "-2.2250738585072014e-308" (24 characters). */
constexpr std::size_t kVpNumberTextMax = 24;

/*! Writes \p x into [first, last) (at least kVpNumberTextMax characters) and returns the end of
    what it wrote. */
inline char *vpNumberText(char *first, char *last, double x) { return std::to_chars(first, last, x).ptr; }

/*! \p x as text: "0.1", "1e-05", "-inf", "nan". */
inline std::string vpNumberText(double x)
{
  char buf[32];
  return std::string(buf, vpNumberText(buf, buf + sizeof(buf), x));
}
