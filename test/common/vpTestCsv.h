// SPDX-License-Identifier: GPL-2.0-or-later
// CSV helpers shared by the case-study tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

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

/*! A CSV of numbers with a header: rows[r][c], columns by name. */
struct NumericCsv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  /*! Index of column \p name. \throw std::out_of_range when there is none. */
  std::size_t col(const std::string &name) const
  {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw std::out_of_range("no column '" + name + "'");
    return static_cast<std::size_t>(it - header.begin());
  }
  bool has(const std::string &name) const { return std::find(header.begin(), header.end(), name) != header.end(); }
  double at(std::size_t r, const std::string &name) const { return rows.at(r).at(col(name)); }
};

/*! Reads \p path. \throw std::runtime_error naming the file and line when it cannot be opened or a
    field is not a complete number (an empty field reads as NaN). */
inline NumericCsv readNumericCsv(const std::string &path)
{
  NumericCsv c;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::string line;
  if (!std::getline(in, line)) return c;
  c.header = splitCsvLine(line);
  for (int lineNo = 2; std::getline(in, line); ++lineNo) {
    std::vector<double> row;
    for (const std::string &f : splitCsvLine(line)) {
      char *end = nullptr;
      const double x = f.empty() ? std::nan("") : std::strtod(f.c_str(), &end);
      if (!f.empty() && end != f.c_str() + f.size())
        throw std::runtime_error(path + ":" + std::to_string(lineNo) + ": field '" + f + "' is not a number");
      row.push_back(x);
    }
    c.rows.push_back(std::move(row));
  }
  return c;
}

/*! A CSV as header + rows of strings (fields as written). */
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  /*! Field \p col of row \p r; "" (and a test failure) when there is no such column. */
  std::string get(std::size_t r, const std::string &col) const
  {
    const auto it = std::find(header.begin(), header.end(), col);
    EXPECT_NE(it, header.end()) << "no column " << col;
    return it == header.end() ? "" : rows.at(r).at(static_cast<std::size_t>(it - header.begin()));
  }
};

inline Table readTable(const std::string &path)
{
  Table t;
  std::ifstream in(path);
  std::string line;
  if (std::getline(in, line)) t.header = splitCsvLine(line);
  while (std::getline(in, line)) t.rows.push_back(splitCsvLine(line));
  return t;
}
}  // namespace vpprox_test
