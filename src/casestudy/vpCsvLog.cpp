// SPDX-License-Identifier: GPL-2.0-or-later
#include <casestudy/vpCsvLog.h>

#include <casestudy/vpNumberText.h>
#include <stdexcept>

namespace
{
// Longest field: a comma and the longest shortest-round-trip double, "-2.2250738585072014e-308" (24).
constexpr std::size_t kMaxField = 32;
}  // namespace

void vpCsvLog::open(const std::string &path, const std::vector<std::string> &columns)
{
  m_out.open(path);  // abandons a file still open
  m_path = path;
  m_columns = columns.size();
  std::string header;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i) header += ',';
    header += columns[i];
  }
  header += '\n';
  m_out.write(header);
  m_out.flush();
  m_line.assign(kMaxField * m_columns + 1, '\0');
  m_length = 0;
  m_inRow = 0;
}

void vpCsvLog::add(double x)
{
  // Shortest representation that reads back to the same double (vpNumberText: exact, locale-free,
  // deterministic, and several times cheaper than printf("%.17g")), written in place.
  if (m_inRow >= m_columns) {  // too many values: counted, not written; endRow() reports it
    ++m_inRow;
    return;
  }
  char *p = m_line.data() + m_length;
  if (m_inRow) *p++ = ',';
  m_length = static_cast<std::size_t>(vpNumberText(p, m_line.data() + m_line.size() - 1, x) - m_line.data());
  ++m_inRow;
}

void vpCsvLog::add(const double *x, int n)
{
  for (int i = 0; i < n; ++i) add(x[i]);
}

void vpCsvLog::endRow()
{
  if (!m_out.isOpen()) throw std::logic_error("vpCsvLog: row written to a closed file");
  if (m_inRow != m_columns)
    throw std::logic_error("vpCsvLog: " + m_path + ": row has " + std::to_string(m_inRow) + " values, header has " +
                           std::to_string(m_columns));
  m_line[m_length++] = '\n';
  // Row by row into the temporary: a run that dies keeps every row it ended.
  m_out.write(m_line.data(), m_length);
  m_out.flush();
  m_length = 0;
  m_inRow = 0;
}

void vpCsvLog::close()
{
  if (m_out.isOpen()) m_out.commit();
}

std::vector<std::string> vpCsvLog::runColumns(int nSensors, bool withJoints)
{
  return vpRunRow::columns(static_cast<unsigned int>(nSensors), withJoints);
}

void vpCsvLog::addRow(const vpRunRow &row)
{
  row.forEachColumn([this](const char *, int, double x) { add(x); });
  endRow();
}
