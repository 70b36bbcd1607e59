// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpRunRow.h
  \brief One row of a run's CSV (the README's CSV contract): the values of one control step by
  name, and the one place that says the columns' names and their order. The closed loop fills it
  and hands it to vpCsvLog; the benchmarks and the tests write and read rows through it.
*/
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <casestudy/vpNumberText.h>

/*!
  \class vpRunRow
  \brief The values of one control step of a run with sensors() sensors (q_1..q_7 only
  withJoints(): the kinematic plant has none), numbers written by vpNumberText.

  Columns, in file order: t; e_1..e_3; e_true_1..e_true_3; v_x, v_y, v_z, w_x, w_y, w_z;
  delta_1..delta_N; delta_true_1..delta_true_N; n_x, n_y, n_z; nhat_x, nhat_y, nhat_z;
  normal_error_deg; criterion; lambda_min; min_re_eig; [q_1..q_7]; p_x, p_y, p_z; tu_x, tu_y, tu_z.
*/
class vpRunRow
{
public:
  vpRunRow(unsigned int nSensors, bool withJoints) : delta(nSensors, 0.0), deltaTrue(nSensors, 0.0), m_joints(withJoints) {}

  double t{0.0};                          //!< time of the step (s)
  double e[3]{};                          //!< task error from the measured readings, e = C (delta - delta*) (m)
  double eTrue[3]{};                      //!< the same from the noise-free readings (m)
  double v[6]{};                          //!< commanded twist of F_E in F_E (m/s, rad/s)
  std::vector<double> delta, deltaTrue;   //!< measured and noise-free readings (m), one per sensor
  double n[3]{};                          //!< true unit normal n_T in F_E
  double nHat[3]{};                       //!< estimated unit normal n^_T in F_E
  double normalErrorDeg{0.0};             //!< angle between n_T and n^_T (deg)
  double criterion{0.0};                  //!< min(O_i - rho_i), eq. (18)
  double lambdaMin{0.0};                  //!< lambda_m, eq. (16)
  double minReEig{0.0};                   //!< min Re(eigenvalue of M), eq. (14)
  double q[7]{};                          //!< joint positions (rad); written only withJoints()
  double p[3]{};                          //!< origin of F_E in F_0 (m)
  double tu[3]{};                         //!< theta u of the rotation of F_E in F_0 (rad)

  unsigned int sensors() const { return static_cast<unsigned int>(delta.size()); }
  bool withJoints() const { return m_joints; }

  /*! Calls f(name, index, value) for every column in file order; the column's name is \p name,
      followed by \p index when it is > 0 ("delta_" 2: delta_2). The one statement of the order. */
  template <class F>
  void forEachColumn(F &&f) const
  {
    f("t", 0, t);
    for (int i = 0; i < 3; ++i) f("e_", i + 1, e[i]);
    for (int i = 0; i < 3; ++i) f("e_true_", i + 1, eTrue[i]);
    static const char *const kV[6] = {"v_x", "v_y", "v_z", "w_x", "w_y", "w_z"};
    for (int i = 0; i < 6; ++i) f(kV[i], 0, v[i]);
    for (std::size_t i = 0; i < delta.size(); ++i) f("delta_", static_cast<int>(i) + 1, delta[i]);
    for (std::size_t i = 0; i < deltaTrue.size(); ++i) f("delta_true_", static_cast<int>(i) + 1, deltaTrue[i]);
    static const char *const kN[3] = {"n_x", "n_y", "n_z"}, *const kNHat[3] = {"nhat_x", "nhat_y", "nhat_z"};
    for (int i = 0; i < 3; ++i) f(kN[i], 0, n[i]);
    for (int i = 0; i < 3; ++i) f(kNHat[i], 0, nHat[i]);
    f("normal_error_deg", 0, normalErrorDeg);
    f("criterion", 0, criterion);
    f("lambda_min", 0, lambdaMin);
    f("min_re_eig", 0, minReEig);
    if (m_joints)
      for (int i = 0; i < 7; ++i) f("q_", i + 1, q[i]);
    static const char *const kP[3] = {"p_x", "p_y", "p_z"}, *const kTu[3] = {"tu_x", "tu_y", "tu_z"};
    for (int i = 0; i < 3; ++i) f(kP[i], 0, p[i]);
    for (int i = 0; i < 3; ++i) f(kTu[i], 0, tu[i]);
  }

  /*! The column names of this row, in file order. */
  std::vector<std::string> columns() const
  {
    std::vector<std::string> c;
    forEachColumn([&](const char *name, int index, double) {
      c.push_back(index > 0 ? std::string(name) + std::to_string(index) : std::string(name));
    });
    return c;
  }
  /*! The column names of a run with \p nSensors sensors, q_1..q_7 only \p withJoints. */
  static std::vector<std::string> columns(unsigned int nSensors, bool withJoints) { return vpRunRow(nSensors, withJoints).columns(); }
  /*! Number of columns. */
  std::size_t size() const
  {
    std::size_t count = 0;
    forEachColumn([&](const char *, int, double) { ++count; });
    return count;
  }
  /*! True when every value that is written is finite. */
  bool allFinite() const
  {
    bool ok = true;
    forEachColumn([&](const char *, int, double x) { ok = ok && std::isfinite(x); });
    return ok;
  }
  /*! The CSV line of this row (with its '\n'), each number by vpNumberText. */
  std::string text() const
  {
    std::string s;
    forEachColumn([&](const char *, int, double x) {
      if (!s.empty()) s += ',';
      s += vpNumberText(x);
    });
    s += '\n';
    return s;
  }

private:
  bool m_joints{true};
};
