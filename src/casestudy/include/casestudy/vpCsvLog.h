// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpCsvLog.h
  \brief CSV writer of the case-study runs (the contract of the README, section "CSV output").
  Fixed column set per run, one row per control step. Numbers are printed in the shortest form
  that reads back to the same double (vpNumberText: exact and locale-free, so the same run gives
  the same bytes).

  The file is written through vpAtomicFile: rows go to a temporary in the same folder, each row
  handed to the kernel when it ends (a process that dies keeps every row in the temporary), every
  write checked; close() renames the temporary onto the final name. A log destroyed without
  close() (an exception, a refused run) removes its temporary: nothing appears under the final name.
*/
#pragma once

#include <string>
#include <vector>

#include <casestudy/vpOutputFile.h>
#include <casestudy/vpRunRow.h>

class vpCsvLog
{
public:
  vpCsvLog() = default;
  /*! Without close(): removes the temporary, nothing under the final name. */
  ~vpCsvLog() = default;
  vpCsvLog(const vpCsvLog &) = delete;
  vpCsvLog &operator=(const vpCsvLog &) = delete;

  /*! Starts the file whose final name is \p path (its temporary) and writes the header.
      \throw vpWriteError naming the path (a link or folder at \p path, the folder missing, a write
      failing). */
  void open(const std::string &path, const std::vector<std::string> &columns);
  bool isOpen() const { return m_out.isOpen(); }
  /*! Appends one value to the current row (in column order). */
  void add(double x);
  void add(const double *x, int n);
  /*! Appends the values of \p row in its column order and ends the row (endRow()). */
  void addRow(const vpRunRow &row);
  /*! Ends the row, checks its width and writes it to the temporary.
      \throw std::logic_error on a width mismatch, vpWriteError when the write fails. */
  void endRow();
  /*! Commits the file: fsync, close, rename onto the final name (vpAtomicFile::commit). No-op
      when not open. \throw vpWriteError (then nothing is left under the final name). */
  void close();
  /*! Drops the file: removes the temporary, nothing under the final name. Never throws. */
  void abandon() noexcept { m_out.abandon(); }
  /*! The final name given to open(). */
  const std::string &path() const { return m_path; }
  std::size_t columnCount() const { return m_columns; }

  /*! The column names of a run with \p nSensors sensors (README contract); q_1..q_7 only
      \p withJoints (the kinematic plant has no joints): vpRunRow::columns. */
  static std::vector<std::string> runColumns(int nSensors, bool withJoints = true);

private:
  vpAtomicFile m_out;
  std::string m_path;
  std::size_t m_columns{0};
  std::size_t m_inRow{0};
  std::vector<char> m_line;  //!< the current row: room for every column at its longest
  std::size_t m_length{0};   //!< characters of the current row in m_line
};
