// SPDX-License-Identifier: GPL-2.0-or-later
#include <visp_proximity/sim/vpPandaModel.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <yaml-cpp/yaml.h>

#include <visp_proximity/sim/vpSimException.h>

#include <visp3/core/vpThetaUVector.h>

#include "vpPandaModelSchema.h"
#include "vpSimDetail.h"

namespace
{
using vpSimDetail::num;
using vpSimDetail::fillPose;

void requireFinite(double v, const std::string &key)
{
  if (!std::isfinite(v))
    throw vpSimException(vpSimException::badParameter, "Panda model: " + key + " = " + num(v) + " is not finite");
}

void requirePositive(double v, const std::string &key)
{
  requireFinite(v, key);
  if (!(v > 0.0))
    throw vpSimException(vpSimException::badParameter, "Panda model: " + key + " = " + num(v) + " must be > 0");
}

void toVp(const Eigen::Matrix<double, 6, 7> &J, vpMatrix &out)
{
  out.resize(6, 7, false);
  for (unsigned i = 0; i < 6; ++i)
    for (unsigned j = 0; j < 7; ++j)
      out[i][j] = J(i, j);
}

Eigen::Vector3d eigenT(const vpHomogeneousMatrix &M) { return Eigen::Vector3d(M[0][3], M[1][3], M[2][3]); }
}  // namespace

vpPandaModel::vpPandaModel(const vpPandaModelData &data) : m_data(data)
{
  for (unsigned i = 0; i < 8; ++i) {
    const vpPandaDH &dh = (i < 7) ? m_data.dh[i] : m_data.flange;
    const std::string key = (i < 7) ? "dh[" + std::to_string(i) + "]" : std::string("flange");
    requireFinite(dh.a, key + ".a");
    requireFinite(dh.d, key + ".d");
    requireFinite(dh.alpha, key + ".alpha");
    m_ca[i] = std::cos(dh.alpha);
    m_sa[i] = std::sin(dh.alpha);
  }
  for (unsigned i = 0; i < 7; ++i) {
    const std::string j = "[" + std::to_string(i) + "]";
    requireFinite(m_data.qMin[i], "limits.q_min" + j);
    requireFinite(m_data.qMax[i], "limits.q_max" + j);
    if (!(m_data.qMin[i] < m_data.qMax[i]))
      throw vpSimException(vpSimException::badParameter, "Panda model: limits.q_min" + j + " = " + num(m_data.qMin[i]) +
                                                             " must be < limits.q_max" + j + " = " + num(m_data.qMax[i]));
    requirePositive(m_data.qdotMax[i], "limits.qdot_max" + j);
    requirePositive(m_data.tauMax[i], "limits.tau_max" + j);
    requirePositive(m_data.qddotMax[i], "limits.qddot_max" + j);
    const vpPandaLinkInertia &L = m_data.links[i];
    const std::string lk = "links" + j;
    requirePositive(L.mass, lk + ".mass");
    for (unsigned k = 0; k < 3; ++k)
      requireFinite(L.com[k], lk + ".com[" + std::to_string(k) + "]");
    for (unsigned k = 0; k < 6; ++k)
      requireFinite(L.inertia[k], lk + ".inertia[" + std::to_string(k) + "]");
    Eigen::Matrix3d I;
    I << L.inertia[0], L.inertia[3], L.inertia[4], L.inertia[3], L.inertia[1], L.inertia[5], L.inertia[4], L.inertia[5],
        L.inertia[2];
    const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I, Eigen::EigenvaluesOnly).eigenvalues();
    if (!(ev(0) > 0.0))
      throw vpSimException(vpSimException::badParameter, "Panda model: " + lk + ".inertia is not positive definite "
                                                             "(smallest principal moment " + num(ev(0)) + " kg m^2)");
    // Physical feasibility: each principal moment <= sum of the two others (1e-12 relative slack).
    if (ev(2) > (ev(0) + ev(1)) * (1.0 + 1e-12))
      throw vpSimException(vpSimException::badParameter, "Panda model: " + lk + ".inertia violates the triangle inequality "
                                                             "(principal moments " + num(ev(0)) + ", " + num(ev(1)) + ", " + num(ev(2)) + ")");
  }
  requirePositive(m_data.vMax, "limits.v_max");
  requirePositive(m_data.wMax, "limits.w_max");
  for (std::size_t c = 0; c < m_data.capsules.size(); ++c) {
    vpPandaCapsule &cap = m_data.capsules[c];
    const std::string ck = "capsules[" + std::to_string(c) + "]";
    if (cap.link < 0 || cap.link > 7)
      throw vpSimException(vpSimException::badParameter, "Panda model: " + ck + ".link = " + std::to_string(cap.link) + " must be in [0, 7]");
    for (unsigned k = 0; k < 3; ++k) {
      requireFinite(cap.center[k], ck + ".center");
      requireFinite(cap.axis[k], ck + ".axis");
    }
    const double n = std::sqrt(cap.axis[0] * cap.axis[0] + cap.axis[1] * cap.axis[1] + cap.axis[2] * cap.axis[2]);
    if (std::fabs(n - 1.0) > 1e-9)
      throw vpSimException(vpSimException::badParameter, "Panda model: " + ck + ".axis has norm " + num(n) + ", must be unit");
    requirePositive(cap.radius, ck + ".radius");
    requireFinite(cap.length, ck + ".length");
    if (cap.length < 0.0)
      throw vpSimException(vpSimException::badParameter, "Panda model: " + ck + ".length = " + num(cap.length) + " must be >= 0");
  }
}

vpPandaModel vpPandaModel::load(const std::string &yamlFile)
{
  // Read with a bound, parsed, then walked with the schema (vpPandaModelSchema.h): unknown and
  // duplicate keys, quoted numbers, values out of range and missing keys are refused with the
  // file, the line and the key.
  vpPandaModelData d;
  try {
    const std::string text = vpYamlSchema::readTextFile(yamlFile);
    const YAML::Node doc = vpYamlSchema::parseYaml(text, yamlFile);
    vpPandaModelSchema::schema().load(vpYamlSchema::Reader(yamlFile, {}), doc, d);
  } catch (const vpYamlSchema::Error &e) {
    throw vpSimException(vpSimException::badModelFile, std::string("Panda model file: ") + e.what());
  } catch (const YAML::Exception &e) {
    throw vpSimException(vpSimException::badModelFile, "Panda model file '" + yamlFile + "': YAML error: " + e.msg);
  }
  try {
    return vpPandaModel(d);
  } catch (const vpSimException &e) {
    throw vpSimException(vpSimException::badModelFile, "Panda model file '" + yamlFile + "': " + e.getStringMessage());
  }
}

vpColVector vpPandaModel::getQMin() const { return vpColVector(std::vector<double>(m_data.qMin.begin(), m_data.qMin.end())); }
vpColVector vpPandaModel::getQMax() const { return vpColVector(std::vector<double>(m_data.qMax.begin(), m_data.qMax.end())); }
vpColVector vpPandaModel::getQdotMax() const
{
  return vpColVector(std::vector<double>(m_data.qdotMax.begin(), m_data.qdotMax.end()));
}
vpColVector vpPandaModel::getTauMax() const { return vpColVector(std::vector<double>(m_data.tauMax.begin(), m_data.tauMax.end())); }

vpColVector vpPandaModel::getQNeutral()
{
  const double pi = M_PI;
  return vpColVector(std::vector<double>{0.0, -pi / 4, 0.0, -3 * pi / 4, 0.0, pi / 2, pi / 4});
}

void vpPandaModel::checkJoints(const vpColVector &q, const char *what)
{
  if (q.size() != kDof)
    throw vpSimException(vpSimException::badDimension,
                         std::string(what) + " has size " + std::to_string(q.size()) + ", expected 7 (joints)");
  for (unsigned i = 0; i < kDof; ++i)
    if (!std::isfinite(q[i]))
      throw vpSimException(vpSimException::badParameter,
                           std::string(what) + "[" + std::to_string(i) + "] = " + num(q[i]) + " is not finite");
}

bool vpPandaModel::withinLimits(const vpColVector &q) const
{
  checkJoints(q);
  for (unsigned i = 0; i < kDof; ++i)
    if (q[i] < m_data.qMin[i] || q[i] > m_data.qMax[i])
      return false;
  return true;
}

void vpPandaModel::computePoses(const double *q, vpPandaPoses &P) const
{
  P.R[0].setIdentity();
  P.t[0].setZero();
  for (unsigned i = 0; i < 8; ++i) {
    const vpPandaDH &dh = (i < 7) ? m_data.dh[i] : m_data.flange;
    const double ca = m_ca[i], sa = m_sa[i];
    const double cq = (i < 7) ? std::cos(q[i]) : 1.0;
    const double sq = (i < 7) ? std::sin(q[i]) : 0.0;
    // Rx(alpha) Tx(a) Rz(q) Tz(d), column by column (no 3x3 product): the columns of R_i Rx(alpha)
    // are x = R_i e_x, y = ca R_i e_y + sa R_i e_z, z = ca R_i e_z - sa R_i e_y; then Rz(q) turns
    // x and y about z, and t_{i+1} = t_i + a x + d z.
    const Eigen::Matrix3d &R = P.R[i];
    const Eigen::Vector3d x = R.col(0);
    const Eigen::Vector3d y = ca * R.col(1) + sa * R.col(2);
    const Eigen::Vector3d z = ca * R.col(2) - sa * R.col(1);
    P.t[i + 1] = P.t[i] + dh.a * x + dh.d * z;
    Eigen::Matrix3d &Rn = P.R[i + 1];
    Rn.col(0) = cq * x + sq * y;
    Rn.col(1) = cq * y - sq * x;
    Rn.col(2) = z;
  }
}

void vpPandaModel::computeJacobian(const vpPandaPoses &P, const Eigen::Vector3d &fP, Eigen::Matrix<double, 6, 7> &fJ)
{
  for (unsigned j = 0; j < kDof; ++j) {
    const Eigen::Vector3d z = P.R[j + 1].col(2);
    fJ.block<3, 1>(0, j) = z.cross(fP - P.t[j + 1]);
    fJ.block<3, 1>(3, j) = z;
  }
}

vpHomogeneousMatrix vpPandaModel::get_fMflange(const vpColVector &q) const
{
  checkJoints(q);
  vpPandaPoses P;
  computePoses(q.data, P);
  vpHomogeneousMatrix M;
  fillPose(P.R[8], P.t[8], M);
  return M;
}

std::vector<vpHomogeneousMatrix> vpPandaModel::getLinkPoses(const vpColVector &q) const
{
  checkJoints(q);
  vpPandaPoses P;
  computePoses(q.data, P);
  std::vector<vpHomogeneousMatrix> out(9);
  for (unsigned i = 0; i < 9; ++i)
    fillPose(P.R[i], P.t[i], out[i]);
  return out;
}

vpMatrix vpPandaModel::get_fJflange(const vpColVector &q) const { return get_fJe(q, vpHomogeneousMatrix()); }

vpMatrix vpPandaModel::get_fJe(const vpColVector &q, const vpHomogeneousMatrix &flMe) const
{
  checkJoints(q);
  vpPandaPoses P;
  computePoses(q.data, P);
  const Eigen::Vector3d fPe = P.t[8] + P.R[8] * eigenT(flMe);
  Eigen::Matrix<double, 6, 7> J;
  computeJacobian(P, fPe, J);
  vpMatrix out;
  toVp(J, out);
  return out;
}

vpMatrix vpPandaModel::get_eJe(const vpColVector &q, const vpHomogeneousMatrix &flMe) const
{
  checkJoints(q);
  vpPandaPoses P;
  computePoses(q.data, P);
  Eigen::Matrix3d flRe;
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 3; ++j)
      flRe(i, j) = flMe[i][j];
  const Eigen::Vector3d fPe = P.t[8] + P.R[8] * eigenT(flMe);
  const Eigen::Matrix3d eR0 = (P.R[8] * flRe).transpose();
  Eigen::Matrix<double, 6, 7> J;
  computeJacobian(P, fPe, J);
  J.topRows<3>() = eR0 * J.topRows<3>();
  J.bottomRows<3>() = eR0 * J.bottomRows<3>();
  vpMatrix out;
  toVp(J, out);
  return out;
}

std::string vpPandaModel::defaultModelFile(const std::string &packageDataDir)
{
  std::vector<std::string> dirs;
  if (const char *env = std::getenv("VISP_PROXIMITY_DATA_DIR"); env && *env)
    dirs.emplace_back(env);
  if (!packageDataDir.empty())
    dirs.push_back(packageDataDir);
  dirs.emplace_back(VPPROX_SIM_INSTALL_DATA_DIR);  // the configured install prefix (compile definition)
  dirs.emplace_back(VPPROX_SIM_SOURCE_DATA_DIR);   // the source tree this library was built from
  std::string tried;
  for (const std::string &d : dirs) {
    const std::string file = d + "/panda.yaml";
    if (std::ifstream(file).good())
      return file;
    tried += (tried.empty() ? "" : ", ") + file;
  }
  throw vpSimException(vpSimException::badModelFile, "vpPandaModel::defaultModelFile: no panda.yaml found (tried " + tried +
                                                         "); set VISP_PROXIMITY_DATA_DIR or use vpPandaModel::load(file)");
}

vpPandaModel vpPandaModel::loadDefault(const std::string &packageDataDir) { return load(defaultModelFile(packageDataDir)); }

bool vpPandaModel::inverseKinematics(const vpHomogeneousMatrix &flMe, const vpHomogeneousMatrix &fMe_target,
                                     const vpColVector &seed, vpColVector &q) const
{
  checkJoints(seed, "vpPandaModel::inverseKinematics seed");
  q = seed;
  const vpColVector qMin = getQMin(), qMax = getQMax();
  for (int it = 0; it < 500; ++it) {
    const vpHomogeneousMatrix fMe = get_fMflange(q) * flMe;
    // Error twist in F_0: position error of the origin of F_E, rotation error theta u of fRe* fRe^T.
    Eigen::Matrix<double, 6, 1> err;
    for (int r = 0; r < 3; ++r) err[r] = fMe_target[r][3] - fMe[r][3];
    const vpThetaUVector tu(fMe_target.getRotationMatrix() * fMe.getRotationMatrix().t());
    for (int r = 0; r < 3; ++r) err[3 + r] = tu[r];
    if (err.norm() < 1e-10) return withinLimits(q);
    const vpMatrix J = get_fJe(q, flMe);
    Eigen::Matrix<double, 6, 7> Je;
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 7; ++c) Je(r, c) = J[r][c];
    // Damped least squares (lambda^2 = 1e-6): well defined near singular configurations.
    const Eigen::Matrix<double, 6, 6> A = Je * Je.transpose() + 1e-6 * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, 7, 1> dq = Je.transpose() * A.ldlt().solve(err);
    for (int j = 0; j < 7; ++j) q[j] = std::min(qMax[j], std::max(qMin[j], q[j] + dq[j]));
  }
  return false;
}
