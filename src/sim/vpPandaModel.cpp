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

// ---- YAML helpers: every error names the file and the key path ----
struct YamlCtx {
  std::string file;
  [[noreturn]] void fail(const std::string &key, const std::string &what) const
  {
    throw vpSimException(vpSimException::badModelFile, "Panda model file '" + file + "', key '" + key + "': " + what);
  }
  YAML::Node child(const YAML::Node &n, const std::string &name, const std::string &key) const
  {
    if (!n.IsMap())
      fail(key, "expected a map");
    YAML::Node c = n[name];
    if (!c)
      fail(key + "." + name, "missing");
    return c;
  }
  double scalar(const YAML::Node &n, const std::string &key) const
  {
    if (!n.IsScalar())
      fail(key, "expected a number");
    try {
      return n.as<double>();
    } catch (const YAML::Exception &) {
      fail(key, "'" + n.Scalar() + "' is not a number");
    }
  }
  double number(const YAML::Node &parent, const std::string &name, const std::string &key) const
  {
    return scalar(child(parent, name, key), key + "." + name);
  }
  template <std::size_t N> std::array<double, N> vec(const YAML::Node &parent, const std::string &name, const std::string &key) const
  {
    const YAML::Node c = child(parent, name, key);
    const std::string k = key + "." + name;
    if (!c.IsSequence() || c.size() != N)
      fail(k, "expected a list of " + std::to_string(N) + " numbers");
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i)
      out[i] = scalar(c[i], k + "[" + std::to_string(i) + "]");
    return out;
  }
};

vpPandaDH parseDH(const YamlCtx &y, const YAML::Node &n, const std::string &key)
{
  vpPandaDH dh;
  dh.a = y.number(n, "a", key);
  dh.d = y.number(n, "d", key);
  dh.alpha = y.number(n, "alpha", key);
  return dh;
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
  YamlCtx y{yamlFile};
  YAML::Node root;
  try {
    root = YAML::LoadFile(yamlFile);
  } catch (const YAML::BadFile &) {
    throw vpSimException(vpSimException::badModelFile, "Panda model file '" + yamlFile + "' cannot be opened");
  } catch (const YAML::Exception &e) {
    throw vpSimException(vpSimException::badModelFile, "Panda model file '" + yamlFile + "': YAML syntax error: " + e.what());
  }
  vpPandaModelData d;
  const YAML::Node nameNode = root["name"];
  d.name = (nameNode && nameNode.IsScalar()) ? nameNode.Scalar() : std::string("panda");

  const YAML::Node dh = y.child(root, "dh", "");
  if (!dh.IsSequence() || dh.size() != 7)
    y.fail("dh", "expected a list of 7 {a, d, alpha} entries");
  for (unsigned i = 0; i < 7; ++i)
    d.dh[i] = parseDH(y, dh[i], "dh[" + std::to_string(i) + "]");
  d.flange = parseDH(y, y.child(root, "flange", ""), "flange");

  const YAML::Node lim = y.child(root, "limits", "");
  d.qMin = y.vec<7>(lim, "q_min", "limits");
  d.qMax = y.vec<7>(lim, "q_max", "limits");
  d.qdotMax = y.vec<7>(lim, "qdot_max", "limits");
  d.tauMax = y.vec<7>(lim, "tau_max", "limits");
  d.qddotMax = y.vec<7>(lim, "qddot_max", "limits");
  d.vMax = y.number(lim, "v_max", "limits");
  d.wMax = y.number(lim, "w_max", "limits");

  const YAML::Node links = y.child(root, "links", "");
  if (!links.IsSequence() || links.size() != 7)
    y.fail("links", "expected a list of 7 {mass, com, inertia} entries");
  for (unsigned i = 0; i < 7; ++i) {
    const std::string k = "links[" + std::to_string(i) + "]";
    d.links[i].mass = y.number(links[i], "mass", k);
    d.links[i].com = y.vec<3>(links[i], "com", k);
    d.links[i].inertia = y.vec<6>(links[i], "inertia", k);
  }

  const YAML::Node caps = y.child(root, "capsules", "");
  if (!caps.IsSequence())
    y.fail("capsules", "expected a list");
  for (std::size_t c = 0; c < caps.size(); ++c) {
    const std::string k = "capsules[" + std::to_string(c) + "]";
    vpPandaCapsule cap;
    const double link = y.number(caps[c], "link", k);
    if (link != std::floor(link) || link < 0 || link > 7)
      y.fail(k + ".link", "'" + num(link) + "' must be an integer in [0, 7]");
    cap.link = static_cast<int>(link);
    const std::array<double, 3> center = y.vec<3>(caps[c], "center", k);
    const YAML::Node ax = y.child(caps[c], "axis", k);
    std::array<double, 3> axis{0, 0, 0};
    if (!ax.IsScalar() || (ax.Scalar() != "x" && ax.Scalar() != "y" && ax.Scalar() != "z"))
      y.fail(k + ".axis", "expected x, y or z");
    axis[static_cast<std::size_t>(ax.Scalar()[0] - 'x')] = 1.0;
    double rz = 0.0;
    if (caps[c]["frame_rz"])
      rz = y.number(caps[c], "frame_rz", k);
    // Centre and axis are given in the link frame turned by rz about its z axis: map to the link frame.
    const double cr = std::cos(rz), sr = std::sin(rz);
    cap.center = {cr * center[0] - sr * center[1], sr * center[0] + cr * center[1], center[2]};
    cap.axis = {cr * axis[0] - sr * axis[1], sr * axis[0] + cr * axis[1], axis[2]};
    cap.radius = y.number(caps[c], "radius", k);
    cap.length = y.number(caps[c], "length", k);
    d.capsules.push_back(cap);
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
