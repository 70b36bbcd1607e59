// SPDX-License-Identifier: GPL-2.0-or-later
// Helpers shared by the case-study value tests: a strict CSV table that keeps each field's text,
// the paper configuration with overrides, run specs, the pose of a logged row, and the analytic
// noise-free readings of an array in front of the board (an independent ray/plane computation).
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include <gtest/gtest.h>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/core/vpTranslationVector.h>

#include <visp_proximity/vpProximityArray.h>

#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCaseRunner.h>

#include "vpTestCsv.h"

namespace vpprox_test
{
/*! A CSV file read strictly: every data field must be a complete number (std::from_chars). Keeps
    each field's text, for the round-trip checks. */
struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> text;
  std::vector<std::vector<double>> rows;

  /*! Index of column \p name; -1 (and a test failure) when absent. */
  int col(const std::string &name) const
  {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) {
      ADD_FAILURE() << path << ": no column '" << name << "'";
      return -1;
    }
    return static_cast<int>(it - header.begin());
  }
  bool has(const std::string &name) const { return std::find(header.begin(), header.end(), name) != header.end(); }
  double at(std::size_t r, const std::string &name) const
  {
    const int c = col(name);
    return c < 0 ? std::nan("") : rows.at(r).at(static_cast<std::size_t>(c));
  }
  double at(std::size_t r, const std::string &prefix, int i) const { return at(r, prefix + std::to_string(i)); }
  std::size_t size() const { return rows.size(); }
};

/*! Reads \p path; a field that is not a complete number, or a row of another width than the header,
    fails the calling test. */
inline CsvTable readCsvTable(const std::string &path)
{
  CsvTable c;
  c.path = path;
  std::ifstream in(path);
  if (!in) {
    ADD_FAILURE() << "cannot open " << path;
    return c;
  }
  std::string line;
  if (!std::getline(in, line)) return c;
  c.header = splitCsvLine(line);
  int lineNo = 1;
  while (std::getline(in, line)) {
    ++lineNo;
    std::vector<std::string> f = splitCsvLine(line);
    if (f.size() != c.header.size())
      ADD_FAILURE() << path << ":" << lineNo << ": " << f.size() << " fields, header has " << c.header.size();
    std::vector<double> row;
    for (const std::string &s : f) {
      double x = std::nan("");
      const std::from_chars_result r = std::from_chars(s.data(), s.data() + s.size(), x);
      if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) {
        ADD_FAILURE() << path << ":" << lineNo << ": field '" << s << "' is not a number";
        x = std::nan("");
      }
      row.push_back(x);
    }
    c.text.push_back(std::move(f));
    c.rows.push_back(std::move(row));
  }
  return c;
}

/*! config/paper.yaml with the --set overrides \p sets applied. */
inline vpCaseConfig paperConfig(const std::vector<std::string> &sets = {})
{
  vpCaseConfig cfg = loadCaseConfig(std::string(VPPROX_CONFIG_DIR) + "/paper.yaml");
  applyOverrides(cfg, sets);
  return cfg;
}

inline vpRunSpec runSpec(int caseId, const std::string &array, vpCaseLaw law, vpCasePlantKind plant, const std::string &csv)
{
  vpRunSpec s;
  s.caseId = caseId;
  s.array = array;
  s.law = law;
  s.plant = plant;
  s.csvPath = csv;
  return s;
}

/*! Pose of F_E in F_0 of row \p r from its p_* and tu_* columns. */
inline vpHomogeneousMatrix poseOfRow(const CsvTable &c, std::size_t r)
{
  return vpHomogeneousMatrix(vpTranslationVector(c.at(r, "p_x"), c.at(r, "p_y"), c.at(r, "p_z")),
                             vpThetaUVector(c.at(r, "tu_x"), c.at(r, "tu_y"), c.at(r, "tu_z")));
}

/*! Noise-free readings of \p array (sensor origins S_i and axes n_Si in F_E) at pose \p fMe in front
    of the board |x| <= w/2, |y| <= h/2 of the plane z = 0 of F_T (\p fMt): the distance along each
    axis to the plane, nullopt when the ray misses the rectangle or points away. Written here from
    the plane equation, independently of the simulator's ray casts. */
inline std::vector<std::optional<double>> analyticReadings(const vpProximityArray &array, const vpHomogeneousMatrix &fMe,
                                                           const vpHomogeneousMatrix &fMt, double w, double h)
{
  std::vector<std::optional<double>> out;
  for (unsigned i = 0; i < array.size(); ++i) {
    const vpThinFieldSensor s = array.getSensor(i);
    double o[3], u[3];
    for (unsigned r = 0; r < 3; ++r) {
      o[r] = fMe[r][3];
      u[r] = 0.0;
      for (unsigned k = 0; k < 3; ++k) {
        o[r] += fMe[r][k] * s.getOrigin()[k];
        u[r] += fMe[r][k] * s.getAxis()[k];
      }
    }
    double zu = 0.0, zd = 0.0;
    for (unsigned r = 0; r < 3; ++r) {
      zu += fMt[r][2] * u[r];
      zd += fMt[r][2] * (fMt[r][3] - o[r]);
    }
    std::optional<double> hit;
    if (zu != 0.0 && zd / zu >= 0.0) {
      const double d = zd / zu;
      double x = 0.0, y = 0.0;
      for (unsigned r = 0; r < 3; ++r) {
        const double p = o[r] + d * u[r] - fMt[r][3];
        x += fMt[r][0] * p;
        y += fMt[r][1] * p;
      }
      if (std::fabs(x) <= 0.5 * w && std::fabs(y) <= 0.5 * h) hit = d;
    }
    out.push_back(hit);
  }
  return out;
}

/*! C of array \p a (I3 when the configuration leaves it out). */
inline double cEntry(const vpCaseArrayConfig &a, int k, int i)
{
  return a.C.empty() ? (k == i ? 1.0 : 0.0) : a.C[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)];
}
}  // namespace vpprox_test
