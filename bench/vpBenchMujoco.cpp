// SPDX-License-Identifier: GPL-2.0-or-later
// The MuJoCo baseline of issue 20: MJCF from vpPandaModel and its stepping (see vpBenchMujoco.h).
#include "vpBenchMujoco.h"

#include <cmath>
#include <cstring>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>

#include <mujoco/mujoco.h>

namespace
{
struct Pose {
  Eigen::Matrix3d R{Eigen::Matrix3d::Identity()};
  Eigen::Vector3d t{Eigen::Vector3d::Zero()};
  Pose operator*(const Pose &o) const { return Pose{R * o.R, R * o.t + t}; }
};

// Rx(alpha) Tx(a) Tz(d): a modified-DH link transform at q = 0 (Rz(q) and Tz(d) commute, so the
// hinge about z of the child frame carries the rest).
Pose dhFixed(const vpPandaDH &dh)
{
  Pose p;
  p.R = Eigen::AngleAxisd(dh.alpha, Eigen::Vector3d::UnitX()).toRotationMatrix();
  p.t = Eigen::Vector3d(dh.a, 0.0, 0.0) + p.R * Eigen::Vector3d(0.0, 0.0, dh.d);
  return p;
}

Pose fromVp(const vpHomogeneousMatrix &M)
{
  Pose p;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p.R(r, c) = M[static_cast<unsigned>(r)][static_cast<unsigned>(c)];
    p.t(r) = M[static_cast<unsigned>(r)][3];
  }
  return p;
}

class Writer
{
public:
  Writer() { m_os << std::setprecision(17); }
  template <class T> Writer &operator<<(const T &x)
  {
    m_os << x;
    return *this;
  }
  Writer &vec(const Eigen::Vector3d &v)
  {
    m_os << v(0) << ' ' << v(1) << ' ' << v(2);
    return *this;
  }
  Writer &quat(const Eigen::Matrix3d &R)
  {
    const Eigen::Quaterniond q(R);
    m_os << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z();
    return *this;
  }
  Writer &capsule(const std::string &name, const Eigen::Vector3d &p0, const Eigen::Vector3d &p1, double r)
  {
    m_os << "<geom name=\"" << name << "\" type=\"capsule\" fromto=\"";
    vec(p0) << ' ';
    vec(p1) << "\" size=\"" << r << "\" contype=\"0\" conaffinity=\"0\"/>\n";
    return *this;
  }
  std::string str() const { return m_os.str(); }

private:
  std::ostringstream m_os;
};

constexpr int kBoardGroup = 1;  // geom group of the board (castBoardRay sees only it)

void linkCapsules(Writer &w, const vpPandaModelData &d, int link)
{
  int k = 0;
  for (const vpPandaCapsule &c : d.capsules) {
    if (c.link != link) continue;
    const Eigen::Vector3d ctr(c.center[0], c.center[1], c.center[2]), a(c.axis[0], c.axis[1], c.axis[2]);
    w.capsule("capsule" + std::to_string(link) + "_" + std::to_string(k++), ctr - 0.5 * c.length * a, ctr + 0.5 * c.length * a,
              c.radius);
  }
}
}  // namespace

vpBenchMujocoSettings vpBenchMujocoSettings::userDefaults(const vpPandaModel &model)
{
  vpBenchMujocoSettings s;
  for (std::size_t i = 0; i < 7; ++i) s.kv[i] = model.data().tauMax[i] / 0.1;
  return s;
}

std::string vpBenchMujocoMjcf(const vpPandaModel &model, const vpBenchMujocoSettings &s, const vpHomogeneousMatrix &flMe,
                              const vpProximityArray *array, const vpBenchMujocoBoard *board)
{
  const vpPandaModelData &d = model.data();
  Writer w;
  w << "<mujoco model=\"" << d.name << "_vpprox_bench\">\n"
    << "<compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << "<option timestep=\"" << s.dt << "\" integrator=\"" << (s.implicitIntegrator ? "implicit" : "Euler")
    << "\" gravity=\"0 0 " << -s.gravity << "\">\n<flag contact=\"disable\"/>\n</option>\n<worldbody>\n";
  linkCapsules(w, d, 0);
  if (board) {
    const double halfThickness = 0.005;  // the face z = 0 of F_T is the box's +z face
    const Pose fMt = fromVp(board->fMt);
    w << "<geom name=\"board\" type=\"box\" pos=\"";
    w.vec(fMt.t - halfThickness * fMt.R.col(2)) << "\" quat=\"";
    w.quat(fMt.R) << "\" size=\"" << 0.5 * board->width << ' ' << 0.5 * board->height << ' ' << halfThickness
                  << "\" contype=\"0\" conaffinity=\"0\" group=\"" << kBoardGroup << "\"/>\n";
  }
  for (std::size_t i = 0; i < 7; ++i) {
    const Pose p = dhFixed(d.dh[i]);
    const vpPandaLinkInertia &L = d.links[i];
    w << "<body name=\"link" << i + 1 << "\" pos=\"";
    w.vec(p.t) << "\" quat=\"";
    w.quat(p.R) << "\">\n<inertial pos=\"" << L.com[0] << ' ' << L.com[1] << ' ' << L.com[2] << "\" mass=\"" << L.mass
                << "\" fullinertia=\"" << L.inertia[0] << ' ' << L.inertia[1] << ' ' << L.inertia[2] << ' ' << L.inertia[3]
                << ' ' << L.inertia[4] << ' ' << L.inertia[5] << "\"/>\n"
                << "<joint name=\"joint" << i + 1 << "\" type=\"hinge\" axis=\"0 0 1\" limited=\"true\" range=\"" << d.qMin[i]
                << ' ' << d.qMax[i] << "\"/>\n";
    linkCapsules(w, d, static_cast<int>(i) + 1);
  }
  // In link 7: the flange, the array frame F_E, the array's body (the runner's capsules of link 8,
  // not colliders either) and one rangefinder site per sensor (z axis = the sensor's axis).
  const Pose sMfl = dhFixed(d.flange), sMe = sMfl * fromVp(flMe);
  w << "<site name=\"flange\" pos=\"";
  w.vec(sMfl.t) << "\" quat=\"";
  w.quat(sMfl.R) << "\"/>\n<site name=\"array\" pos=\"";
  w.vec(sMe.t) << "\" quat=\"";
  w.quat(sMe.R) << "\"/>\n";
  if ((sMe.t - sMfl.t).norm() > 1e-6) w.capsule("array_mount", sMfl.t, sMe.t, 0.03);
  w.capsule("array_body", sMe.t - 0.055 * sMe.R.col(2), sMe.t + 0.055 * sMe.R.col(2), 0.05);
  const unsigned n = array ? array->size() : 0;
  for (unsigned i = 0; i < n; ++i) {
    const vpThinFieldSensor &sensor = array->getSensor(i);
    const Eigen::Vector3d eS(sensor.getOrigin()[0], sensor.getOrigin()[1], sensor.getOrigin()[2]);
    const Eigen::Vector3d eN(sensor.getAxis()[0], sensor.getAxis()[1], sensor.getAxis()[2]);
    w << "<site name=\"sensor" << i + 1 << "\" pos=\"";
    w.vec(sMe.t + sMe.R * eS) << "\" zaxis=\"";
    w.vec(sMe.R * eN) << "\"/>\n";
  }
  for (int i = 0; i < 7; ++i) w << "</body>\n";
  w << "</worldbody>\n<actuator>\n";
  for (std::size_t i = 0; i < 7; ++i)
    w << "<velocity name=\"motor" << i + 1 << "\" joint=\"joint" << i + 1 << "\" kv=\"" << s.kv[i]
      << "\" forcelimited=\"true\" forcerange=\"" << -d.tauMax[i] << ' ' << d.tauMax[i] << "\"/>\n";
  w << "</actuator>\n";
  if (n > 0) {
    w << "<sensor>\n";
    for (unsigned i = 0; i < n; ++i) w << "<rangefinder name=\"range" << i + 1 << "\" site=\"sensor" << i + 1 << "\"/>\n";
    w << "</sensor>\n";
  }
  w << "</mujoco>\n";
  return w.str();
}

struct vpBenchMujoco::Impl {
  std::string xml;
  vpBenchMujocoSettings settings;
  mjModel *m{nullptr};
  mjData *d{nullptr};
  int flangeSite{-1}, arraySite{-1};
  unsigned int nSensors{0};
  std::vector<int> capsuleGeoms, capsuleLinks;  // the capsules and their link (0 base, 1..7, 8 array)
  ~Impl()
  {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

vpBenchMujoco::vpBenchMujoco(const vpPandaModel &model, const vpBenchMujocoSettings &settings, const vpHomogeneousMatrix &flMe,
                             const vpProximityArray *array, const vpBenchMujocoBoard *board)
  : m_impl(std::make_unique<Impl>())
{
  Impl &I = *m_impl;
  I.settings = settings;
  I.xml = vpBenchMujocoMjcf(model, settings, flMe, array, board);
  // Loaded from memory: a one-file virtual file system (mjVFS is large: on the heap).
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char *name = "vpprox_bench_panda.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(I.xml.size())) != 0)
    throw std::runtime_error("vpBenchMujoco: cannot create the in-memory MJCF file");
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name)], I.xml.data(), I.xml.size());
  char err[1000] = "";
  I.m = mj_loadXML(name, vfs.get(), err, sizeof(err));
  mj_deleteVFS(vfs.get());
  if (!I.m) throw std::runtime_error(std::string("vpBenchMujoco: MuJoCo refuses the generated MJCF: ") + err);
  I.d = mj_makeData(I.m);
  I.flangeSite = mj_name2id(I.m, mjOBJ_SITE, "flange");
  I.arraySite = mj_name2id(I.m, mjOBJ_SITE, "array");
  I.nSensors = array ? array->size() : 0;
  if (I.m->nsensordata != static_cast<int>(I.nSensors) || I.m->nu != 7 || I.m->nq != 7)
    throw std::runtime_error("vpBenchMujoco: unexpected model sizes");
  for (int g = 0; g < I.m->ngeom; ++g) {
    if (I.m->geom_type[g] != mjGEOM_CAPSULE) continue;
    const char *gname = mj_id2name(I.m, mjOBJ_GEOM, g);
    I.capsuleGeoms.push_back(g);
    I.capsuleLinks.push_back(gname && std::strncmp(gname, "array", 5) == 0 ? 8 : I.m->geom_bodyid[g]);
  }
}

vpBenchMujoco::~vpBenchMujoco() = default;

const std::string &vpBenchMujoco::mjcf() const { return m_impl->xml; }

void vpBenchMujoco::setPosition(const double *q)
{
  Impl &I = *m_impl;
  mj_resetData(I.m, I.d);
  for (int i = 0; i < 7; ++i) I.d->qpos[i] = q[i];
  mj_forward(I.m, I.d);
}

void vpBenchMujoco::setVelocityTargets(const double *qdot)
{
  for (int i = 0; i < 7; ++i) m_impl->d->ctrl[i] = qdot[i];
}

void vpBenchMujoco::beginStep()
{
  Impl &I = *m_impl;
  mj_step1(I.m, I.d);
  if (I.settings.biasCompensation) mju_copy(I.d->qfrc_applied, I.d->qfrc_bias, I.m->nv);
}

void vpBenchMujoco::endStep() { mj_step2(m_impl->m, m_impl->d); }

void vpBenchMujoco::getJoints(double *q, double *qdot) const
{
  for (int i = 0; i < 7; ++i) {
    q[i] = m_impl->d->qpos[i];
    if (qdot) qdot[i] = m_impl->d->qvel[i];
  }
}

double vpBenchMujoco::time() const { return m_impl->d->time; }

vpHomogeneousMatrix vpBenchMujoco::framePose(int i) const
{
  const Impl &I = *m_impl;
  const mjtNum *p = nullptr, *R = nullptr;
  if (i >= 1 && i <= 7) {
    p = I.d->xpos + 3 * i;
    R = I.d->xmat + 9 * i;
  } else if (i == 8 || i == 9) {
    const int s = i == 8 ? I.flangeSite : I.arraySite;
    p = I.d->site_xpos + 3 * s;
    R = I.d->site_xmat + 9 * s;
  } else {
    throw std::out_of_range("vpBenchMujoco::framePose: frame " + std::to_string(i) + ", allowed 1..9");
  }
  vpHomogeneousMatrix M;
  for (unsigned r = 0; r < 3; ++r) {
    for (unsigned c = 0; c < 3; ++c) M[r][c] = R[3 * r + c];  // xmat: row-major
    M[r][3] = p[r];
  }
  return M;
}

void vpBenchMujoco::get_fMe(vpHomogeneousMatrix &fMe) const
{
  const Impl &I = *m_impl;
  const mjtNum *p = I.d->site_xpos + 3 * I.arraySite, *R = I.d->site_xmat + 9 * I.arraySite;
  for (unsigned r = 0; r < 3; ++r) {
    for (unsigned c = 0; c < 3; ++c) fMe[r][c] = R[3 * r + c];
    fMe[r][3] = p[r];
  }
}

unsigned int vpBenchMujoco::sensorCount() const { return m_impl->nSensors; }

double vpBenchMujoco::range(unsigned int i) const { return m_impl->d->sensordata[i]; }

double vpBenchMujoco::castBoardRay(const double *fOrigin, const double *fDir) const
{
  mjtByte groups[mjNGROUP] = {};
  groups[kBoardGroup] = 1;  // the board alone: the arm's capsules are in group 0
  int geom = -1;  // written by mj_ray (2.2.2 does not accept null)
  return mj_ray(m_impl->m, m_impl->d, fOrigin, fDir, groups, 1, -1, &geom);
}

void vpBenchMujoco::fillCapsules(vpSceneSnapshot &snap) const
{
  const Impl &I = *m_impl;
  snap.time = I.d->time;
  snap.capsules.resize(I.capsuleGeoms.size());
  for (std::size_t k = 0; k < I.capsuleGeoms.size(); ++k) {
    const int g = I.capsuleGeoms[k];
    const mjtNum *c = I.d->geom_xpos + 3 * g, *R = I.d->geom_xmat + 9 * g;
    const double half = I.m->geom_size[3 * g + 1];
    vpSnapshotCapsule &s = snap.capsules[k];
    for (int r = 0; r < 3; ++r) {
      s.p0[static_cast<std::size_t>(r)] = c[r] - half * R[3 * r + 2];
      s.p1[static_cast<std::size_t>(r)] = c[r] + half * R[3 * r + 2];
    }
    s.radius = I.m->geom_size[3 * g];
    s.link = I.capsuleLinks[k];
  }
}
