/*!
  \file vpCsvLog.h
  \brief CSV writer of the case-study runs (the contract of the README, section "CSV output").
  Fixed column set per run, one row per control step, each row flushed so that a run that stops
  keeps everything written so far. Numbers are printed in the shortest form that reads back to the
  same double (std::to_chars: exact and locale-free, so the same run gives the same bytes).
*/
#pragma once

#include <cstdio>
#include <string>
#include <vector>

class vpCsvLog
{
public:
  vpCsvLog() = default;
  ~vpCsvLog();
  vpCsvLog(const vpCsvLog &) = delete;
  vpCsvLog &operator=(const vpCsvLog &) = delete;

  /*! Opens \p path (truncates) and writes the header. \throw std::runtime_error naming the path. */
  void open(const std::string &path, const std::vector<std::string> &columns);
  bool isOpen() const { return m_file != nullptr; }
  /*! Appends one value to the current row (in column order). */
  void add(double x);
  void add(const double *x, int n);
  /*! Ends the row, checks its width and flushes. \throw std::logic_error on a width mismatch. */
  void endRow();
  void close();
  std::size_t columnCount() const { return m_columns; }

  /*! The column names of a run with \p nSensors sensors (README contract); q_1..q_7 only
      \p withJoints (the kinematic plant has no joints). */
  static std::vector<std::string> runColumns(int nSensors, bool withJoints = true);

private:
  std::FILE *m_file{nullptr};
  std::string m_path;
  std::size_t m_columns{0};
  std::size_t m_inRow{0};
  std::vector<char> m_line;  //!< the current row: room for every column at its longest
  std::size_t m_length{0};   //!< characters of the current row in m_line
};
