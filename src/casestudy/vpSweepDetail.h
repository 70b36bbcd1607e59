// SPDX-License-Identifier: GPL-2.0-or-later
// Internal to the sweep (not installed): what the sweep file's loader (vpSweepFile.cpp) and the
// sweep's runs (vpSweep.cpp) share.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <casestudy/vpSweep.h>

namespace vpSweepDetail
{
constexpr std::size_t kMaxPoints = 1000000;  // a sweep of a million points is days of Bullet
constexpr std::size_t kMaxValues = 100000;   // per axis
constexpr std::size_t kMaxAxes = 8;

/*! Shortest text that reads back to the same double (as vpCsvLog). */
std::string num(double x);
/*! A value of an axis: a scalar that fits in a CSV field. */
bool csvSafe(const std::string &s);
/*! The axis keys (its own and the linked ones) set to the value \p v, appended to \p ov. */
void axisOverrides(const vpSweepAxis &axis, const std::string &v, std::vector<std::pair<std::string, std::string>> &ov);
/*! \p cfg with the overrides \p ov added and the whole re-validated at once. */
vpCaseConfig withOverrides(const vpCaseConfig &cfg, const std::vector<std::pair<std::string, std::string>> &ov);
std::vector<std::string> caseIds(const vpCaseConfig &cfg);
}  // namespace vpSweepDetail
