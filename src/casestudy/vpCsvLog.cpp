// SPDX-License-Identifier: GPL-2.0-or-later
#include <casestudy/vpCsvLog.h>

#include <charconv>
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
  // Shortest representation that reads back to the same double (std::to_chars: exact, locale-free,
  // deterministic, and several times cheaper than printf("%.17g")), written in place.
  if (m_inRow >= m_columns) {  // too many values: counted, not written; endRow() reports it
    ++m_inRow;
    return;
  }
  char *p = m_line.data() + m_length;
  if (m_inRow) *p++ = ',';
  const std::to_chars_result r = std::to_chars(p, m_line.data() + m_line.size() - 1, x);
  m_length = static_cast<std::size_t>(r.ptr - m_line.data());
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
  std::vector<std::string> c{"t"};
  for (int i = 1; i <= 3; ++i) c.push_back("e_" + std::to_string(i));
  for (int i = 1; i <= 3; ++i) c.push_back("e_true_" + std::to_string(i));
  for (const char *k : {"v_x", "v_y", "v_z", "w_x", "w_y", "w_z"}) c.push_back(k);
  for (int i = 1; i <= nSensors; ++i) c.push_back("delta_" + std::to_string(i));
  for (int i = 1; i <= nSensors; ++i) c.push_back("delta_true_" + std::to_string(i));
  for (const char *k : {"n_x", "n_y", "n_z", "nhat_x", "nhat_y", "nhat_z", "normal_error_deg", "criterion", "lambda_min",
                        "min_re_eig"})
    c.push_back(k);
  if (withJoints)
    for (int i = 1; i <= 7; ++i) c.push_back("q_" + std::to_string(i));
  for (const char *k : {"p_x", "p_y", "p_z", "tu_x", "tu_y", "tu_z"}) c.push_back(k);
  return c;
}
