// CSV helpers shared by the case-study tests.
#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace vpprox_test
{
/*! The comma-separated fields of one CSV line (a trailing comma gives a last empty field). */
inline std::vector<std::string> splitCsvLine(const std::string &line)
{
  std::vector<std::string> f;
  std::string cur;
  std::istringstream ss(line);
  while (std::getline(ss, cur, ',')) f.push_back(cur);
  if (!line.empty() && line.back() == ',') f.push_back("");
  return f;
}
}  // namespace vpprox_test
