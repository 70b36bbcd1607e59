// SPDX-License-Identifier: GPL-2.0-or-later
// Calibration of the array's extrinsics, the planes and range offsets from robot poses and readings
// (point-on-plane residuals of the hit points m_Si = S_i + delta_i n_Si, eq. (8), Thomas & Chaumette
// RA-L 2023), solved by Eigen's Levenberg-Marquardt with an analytic Jacobian.
#include <visp_proximity/vpProximityCalibration.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include <Eigen/Dense>
#include <unsupported/Eigen/LevenbergMarquardt>

#include <visp_proximity/vpProximityException.h>

namespace
{
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using MatX = Eigen::MatrixXd;
using VecX = Eigen::VectorXd;

// Rays at more than 85 deg from a plane's normal at the initial guess are refused: the range
// residual divides by the incidence cosine.
const double kMinIncidence = std::cos(85.0 * M_PI / 180.0);

Vec3 toEigen(const vpColVector &v) { return Vec3(v[0], v[1], v[2]); }
vpColVector toVisp(const Vec3 &v)
{
  vpColVector out(3);
  for (int i = 0; i < 3; ++i)
    out[static_cast<unsigned int>(i)] = v[i];
  return out;
}

[[noreturn]] void fail(int code, const std::string &msg)
{
  throw vpProximityException(code, "vpProximityCalibration: " + msg);
}

// Orthonormal tangents t1, t2 of the unit vector n (the chart n(u, v) = normalize(n + u t1 + v t2)).
void tangents(const Vec3 &n, Vec3 &t1, Vec3 &t2)
{
  Eigen::Index k = 0;
  n.cwiseAbs().minCoeff(&k);
  t1 = n.cross(Vec3::Unit(k)).normalized();
  t2 = n.cross(t1);
}

// A unit vector in its chart about n0: value and derivative (3x2) at (u, v).
void chart(const Vec3 &n0, const Vec3 &t1, const Vec3 &t2, double u, double v, Vec3 &n, Eigen::Matrix<double, 3, 2> &dn)
{
  const Vec3 w = n0 + u * t1 + v * t2;
  const double nw = w.norm();
  n = w / nw;
  const Mat3 P = (Mat3::Identity() - n * n.transpose()) / nw;
  dn.col(0) = P * t1;
  dn.col(1) = P * t2;
}
}  // namespace

// The layout of the full parameter vector, the charts' base points and the model.
struct vpProximityCalibration::Impl {
  vpProximityCalibration::Options opt;
  unsigned int n{0};       // sensors
  unsigned int planes{0};
  unsigned int perSensor{0};
  std::vector<vpRingExtrinsics> rings0;  // RING
  std::vector<Vec3> S0, a0, at1, at2;    // GENERAL: origins, axes and their tangents
  std::vector<double> b0;
  std::vector<Vec3> n0, nt1, nt2;
  std::vector<double> D0;
  std::vector<std::string> fullNames;
  std::vector<int> freeIdx;  // full index of each free parameter
  VecX full0;                // the full vector at the base point

  int sensorBase(unsigned int i) const { return static_cast<int>(i * perSensor); }
  int offsetBase() const { return static_cast<int>(n * perSensor); }
  int planeBase(unsigned int j) const { return offsetBase() + (opt.rangeOffsets ? static_cast<int>(n) : 0) + static_cast<int>(3 * j); }
  int fullSize() const { return planeBase(planes); }

  Impl(const std::vector<vpRingExtrinsics> &rings, const std::vector<vpThinFieldSensor> &sensors,
       const std::vector<double> &b, const std::vector<vpProximityCalibrationPlane> &pl, const Options &o)
    : opt(o), n(static_cast<unsigned int>(sensors.size())), planes(static_cast<unsigned int>(pl.size())),
      perSensor(o.model == RING ? 3 : 5)
  {
    if (pl.empty())
      fail(vpProximityException::badDimension, "at least one plane is needed, got 0");
    full0 = VecX::Zero(fullSize());
    for (unsigned int i = 0; i < n; ++i) {
      const std::string id = std::to_string(i + 1);
      if (opt.model == RING) {
        const vpRingExtrinsics &e = rings[i];
        full0.segment<3>(sensorBase(i)) << e.alpha, e.r, e.d;
        for (const char *p : {"alpha_", "r_", "d_"})
          fullNames.push_back(p + id);
      }
      else {
        Vec3 t1, t2;
        const Vec3 a = toEigen(sensors[i].getAxis()).normalized();
        tangents(a, t1, t2);
        S0.push_back(toEigen(sensors[i].getOrigin()));
        a0.push_back(a);
        at1.push_back(t1);
        at2.push_back(t2);
        full0.segment<3>(sensorBase(i)) = S0.back();
        for (const char *p : {".x", ".y", ".z"})
          fullNames.push_back("S_" + id + p);
        fullNames.push_back("axis_" + id + ".u");
        fullNames.push_back("axis_" + id + ".v");
      }
    }
    rings0 = rings;
    b0 = b.empty() ? std::vector<double>(n, 0.0) : b;
    if (opt.rangeOffsets)
      for (unsigned int i = 0; i < n; ++i) {
        full0[offsetBase() + static_cast<int>(i)] = b0[i];
        fullNames.push_back("b_" + std::to_string(i + 1));
      }
    for (unsigned int j = 0; j < planes; ++j) {
      const std::string id = "plane_" + std::to_string(j + 1);
      if (pl[j].normal.size() != 3)
        fail(vpProximityException::badDimension, id + ": the normal has " + std::to_string(pl[j].normal.size()) +
                                                      " entries, 3 expected");
      const Vec3 nn = toEigen(pl[j].normal);
      if (!nn.allFinite() || !std::isfinite(pl[j].offset))
        fail(vpProximityException::nonFinite, id + ": the initial normal or offset is not finite");
      if (std::fabs(nn.norm() - 1.0) > 1e-6) {
        std::ostringstream os;
        os << id << ": the initial normal has norm " << nn.norm() << ", 1 (+-1e-6) expected";
        fail(vpProximityException::badParameter, os.str());
      }
      Vec3 t1, t2;
      tangents(nn.normalized(), t1, t2);
      n0.push_back(nn.normalized());
      nt1.push_back(t1);
      nt2.push_back(t2);
      D0.push_back(pl[j].offset);
      full0[planeBase(j) + 2] = pl[j].offset;
      fullNames.push_back(id + ".u");
      fullNames.push_back(id + ".v");
      fullNames.push_back(id + ".D");
    }
    if (!full0.allFinite())
      fail(vpProximityException::nonFinite, "an initial extrinsic parameter is not finite");
    std::vector<bool> isFixed(fullNames.size(), false);
    for (const std::string &f : opt.fixed) {
      const auto it = std::find(fullNames.begin(), fullNames.end(), f);
      if (it == fullNames.end()) {
        std::ostringstream os;
        os << "Options::fixed names '" << f << "', not a parameter of this calibration (";
        for (size_t k = 0; k < fullNames.size(); ++k)
          os << (k ? ", " : "") << fullNames[k];
        os << ")";
        fail(vpProximityException::badParameter, os.str());
      }
      isFixed[static_cast<size_t>(it - fullNames.begin())] = true;
    }
    for (size_t k = 0; k < fullNames.size(); ++k)
      if (!isFixed[k])
        freeIdx.push_back(static_cast<int>(k));
  }

  std::vector<std::string> freeNames() const
  {
    std::vector<std::string> out;
    for (int k : freeIdx)
      out.push_back(fullNames[static_cast<size_t>(k)]);
    return out;
  }

  VecX fullOf(const VecX &x) const
  {
    VecX f = full0;
    for (size_t k = 0; k < freeIdx.size(); ++k)
      f[freeIdx[k]] = x[static_cast<Eigen::Index>(k)];
    return f;
  }
  VecX freeOf(const VecX &f) const
  {
    VecX x(static_cast<Eigen::Index>(freeIdx.size()));
    for (size_t k = 0; k < freeIdx.size(); ++k)
      x[static_cast<Eigen::Index>(k)] = f[freeIdx[k]];
    return x;
  }

  // Sensor i at full vector f: origin, axis and their derivatives wrt the sensor's block (3 x perSensor).
  void sensor(const VecX &f, unsigned int i, Vec3 &S, Vec3 &a, MatX &dS, MatX &da) const
  {
    const int o = sensorBase(i);
    dS = MatX::Zero(3, perSensor);
    da = MatX::Zero(3, perSensor);
    if (opt.model == RING) {
      const double al = f[o], r = f[o + 1], d = f[o + 2];
      const double c = std::cos(al), s = std::sin(al);
      // eq. (8): S = (r cos a, r sin a, d), n_S = (cos a, sin a, 0)
      S = Vec3(r * c, r * s, d);
      a = Vec3(c, s, 0.0);
      dS.col(0) = Vec3(-r * s, r * c, 0.0);
      dS.col(1) = a;
      dS.col(2) = Vec3::UnitZ();
      da.col(0) = Vec3(-s, c, 0.0);
    }
    else {
      S = f.segment<3>(o);
      dS.leftCols(3) = Mat3::Identity();
      Eigen::Matrix<double, 3, 2> d2;
      chart(a0[i], at1[i], at2[i], f[o + 3], f[o + 4], a, d2);
      da.rightCols(2) = d2;
    }
  }
  void plane(const VecX &f, unsigned int j, Vec3 &nn, double &D, Eigen::Matrix<double, 3, 2> &dn) const
  {
    const int o = planeBase(j);
    chart(n0[j], nt1[j], nt2[j], f[o], f[o + 1], nn, dn);
    D = f[o + 2];
  }
  double offset(const VecX &f, unsigned int i) const { return opt.rangeOffsets ? f[offsetBase() + static_cast<int>(i)] : 0.0; }

  // Residuals (K N) and, when J is not null, the full Jacobian (K N x fullSize()).
  void evaluate(const VecX &f, const std::vector<vpProximityCalibrationSample> &samples, VecX &res, MatX *J) const
  {
    const Eigen::Index m = static_cast<Eigen::Index>(samples.size() * n);
    res.resize(m);
    if (J)
      J->setZero(m, fullSize());
    std::vector<Vec3> S(n), a(n);
    std::vector<MatX> dS(n), da(n);
    for (unsigned int i = 0; i < n; ++i)
      sensor(f, i, S[i], a[i], dS[i], da[i]);
    for (size_t k = 0; k < samples.size(); ++k) {
      const vpProximityCalibrationSample &s = samples[k];
      Mat3 R;
      Vec3 t;
      for (unsigned int r = 0; r < 3; ++r) {
        for (unsigned int c = 0; c < 3; ++c)
          R(r, c) = s.fMe[r][c];
        t[r] = s.fMe[r][3];
      }
      Vec3 nn;
      double D;
      Eigen::Matrix<double, 3, 2> dn;
      plane(f, s.plane, nn, D, dn);
      const Eigen::RowVector3d nR = nn.transpose() * R;
      for (unsigned int i = 0; i < n; ++i) {
        const Eigen::Index row = static_cast<Eigen::Index>(k * n + i);
        const double range = s.delta[i] + offset(f, i);
        const Vec3 x = R * (S[i] + range * a[i]) + t;  // the hit point in F_F
        const double r = nn.dot(x) + D;                // its distance to the plane
        const Vec3 Ra = R * a[i];
        const double c = -nn.dot(Ra);                  // incidence cosine
        const bool ranged = opt.residual == RANGE;
        res[row] = ranged ? r / c : r;
        if (!J)
          continue;
        // d(r / c) = dr / c - r dc / c^2
        const double wr = ranged ? 1.0 / c : 1.0, wc = ranged ? -r / (c * c) : 0.0;
        const int so = sensorBase(i);
        const Eigen::RowVectorXd drS = nR * (dS[i] + range * da[i]);
        const Eigen::RowVectorXd dcS = -nR * da[i];
        J->block(row, so, 1, perSensor) = wr * drS + wc * dcS;
        if (opt.rangeOffsets)
          (*J)(row, offsetBase() + static_cast<int>(i)) = wr * (-c);
        const int po = planeBase(s.plane);
        const Eigen::RowVector2d drn = x.transpose() * dn, dcn = -Ra.transpose() * dn;
        J->block<1, 2>(row, po) = wr * drn + wc * dcn;
        (*J)(row, po + 2) = wr;
      }
    }
  }

  MatX freeJacobian(const MatX &Jf) const
  {
    MatX J(Jf.rows(), static_cast<Eigen::Index>(freeIdx.size()));
    for (size_t k = 0; k < freeIdx.size(); ++k)
      J.col(static_cast<Eigen::Index>(k)) = Jf.col(freeIdx[k]);
    return J;
  }

  // Incidence at the base point of every ray; refuses grazing rays.
  void checkFacing(const std::vector<vpProximityCalibrationSample> &samples) const
  {
    for (size_t k = 0; k < samples.size(); ++k) {
      Vec3 nn;
      double D;
      Eigen::Matrix<double, 3, 2> dn;
      plane(full0, samples[k].plane, nn, D, dn);
      for (unsigned int i = 0; i < n; ++i) {
        Vec3 S, a;
        MatX dS, da;
        sensor(full0, i, S, a, dS, da);
        Mat3 R;
        for (unsigned int r = 0; r < 3; ++r)
          for (unsigned int c = 0; c < 3; ++c)
            R(r, c) = samples[k].fMe[r][c];
        const double c = -nn.dot(R * a);
        if (!(c > kMinIncidence)) {
          std::ostringstream os;
          os << "sample " << k << ", sensor " << i + 1 << ": its axis makes " << std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / M_PI
             << " deg with plane " << samples[k].plane + 1 << "'s normal at the initial guess, at most 85 deg allowed";
          fail(vpProximityException::sensorNotFacing, os.str());
        }
      }
    }
  }
};

namespace
{
// Column-scaled SVD of J: singular values (decreasing) and the combination of the smallest.
VecX scaledSvd(const MatX &J, const std::vector<std::string> &names, std::string *weakest)
{
  VecX scale = J.colwise().norm().transpose();
  for (Eigen::Index j = 0; j < scale.size(); ++j)
    if (!(scale[j] > 0.0))
      scale[j] = 1.0;
  const MatX Js = J * scale.cwiseInverse().asDiagonal();
  Eigen::JacobiSVD<MatX> svd(Js, Eigen::ComputeThinV);
  const VecX sv = svd.singularValues();
  if (weakest && sv.size() > 0) {
    const VecX v = svd.matrixV().col(sv.size() - 1);
    std::vector<Eigen::Index> idx;
    const double vmax = v.cwiseAbs().maxCoeff();
    for (Eigen::Index j = 0; j < v.size(); ++j)
      if (std::fabs(v[j]) >= 0.1 * vmax)
        idx.push_back(j);
    std::sort(idx.begin(), idx.end(), [&](Eigen::Index x, Eigen::Index y) { return std::fabs(v[x]) > std::fabs(v[y]); });
    const double sign = v[idx.front()] < 0 ? -1.0 : 1.0;
    std::ostringstream os;
    os << std::setprecision(3);
    for (size_t k = 0; k < idx.size(); ++k) {
      const double c = sign * v[idx[k]];
      os << (k == 0 ? (c < 0 ? "-" : "") : (c < 0 ? " - " : " + ")) << std::fabs(c) << " " << names[static_cast<size_t>(idx[k])];
    }
    *weakest = os.str();
  }
  return sv;
}

void checkRank(const VecX &sv, const std::string &weakest, double tol, const char *where)
{
  if (sv.size() == 0)
    return;
  const double ratio = sv[sv.size() - 1] / sv[0];
  if (!(ratio >= tol)) {
    std::ostringstream os;
    os << "the plan is not identifiable " << where << ": the Jacobian (columns scaled) has sigma_min / sigma_max = "
       << ratio << " < " << tol << "; the unobservable combination (scaled parameters) is " << weakest
       << ": fix one of its parameters (Options::fixed), add planes or vary the poses' orientations";
    fail(vpProximityException::unidentifiable, os.str());
  }
}

// Eigen's LevenbergMarquardt functor over the free parameters.
struct Functor : Eigen::DenseFunctor<double> {
  const vpProximityCalibration::Impl &impl;
  const std::vector<vpProximityCalibrationSample> &samples;
  Functor(const vpProximityCalibration::Impl &i, const std::vector<vpProximityCalibrationSample> &s)
    : Eigen::DenseFunctor<double>(static_cast<int>(i.freeIdx.size()), static_cast<int>(s.size() * i.n)), impl(i), samples(s)
  {
  }
  int operator()(const InputType &x, ValueType &fvec) const
  {
    VecX r;
    impl.evaluate(impl.fullOf(x), samples, r, nullptr);
    fvec = r;
    return fvec.allFinite() ? 0 : -1;
  }
  int df(const InputType &x, JacobianType &fjac) const
  {
    VecX r;
    MatX Jf;
    impl.evaluate(impl.fullOf(x), samples, r, &Jf);
    fjac = impl.freeJacobian(Jf);
    return fjac.allFinite() ? 0 : -1;
  }
};

void validateSamples(const std::vector<vpProximityCalibrationSample> &samples, unsigned int n, unsigned int planes)
{
  for (size_t k = 0; k < samples.size(); ++k) {
    const vpProximityCalibrationSample &s = samples[k];
    std::ostringstream where;
    where << "sample " << k;
    if (s.delta.size() != n)
      fail(vpProximityException::badDimension,
           where.str() + ": " + std::to_string(s.delta.size()) + " readings, " + std::to_string(n) + " expected (one per sensor)");
    if (s.plane >= planes)
      fail(vpProximityException::badDimension, where.str() + ": plane index " + std::to_string(s.plane) + ", in [0, " +
                                                   std::to_string(planes) + ") expected");
    for (unsigned int r = 0; r < 4; ++r)
      for (unsigned int c = 0; c < 4; ++c)
        if (!std::isfinite(s.fMe[r][c]))
          fail(vpProximityException::nonFinite, where.str() + ": the pose fMe has a non-finite entry (" + std::to_string(r) +
                                                    ", " + std::to_string(c) + ")");
    const vpRotationMatrix R = s.fMe.getRotationMatrix();
    if (!R.isARotationMatrix(1e-6))
      fail(vpProximityException::badParameter, where.str() + ": fMe's rotation is not orthonormal (tolerance 1e-6)");
    for (unsigned int i = 0; i < n; ++i)
      if (!std::isfinite(s.delta[i]) || s.delta[i] < 0.0) {
        std::ostringstream os;
        os << where.str() << ", sensor " << i + 1 << ": no reading (" << s.delta[i]
           << "; a finite reading >= 0 is needed: the ray must hit the plane at every sample)";
        fail(vpProximityException::noIntersection, os.str());
      }
  }
}
}  // namespace

namespace
{
std::vector<vpRingExtrinsics> ringsOf(const vpProximityArray &a, vpProximityCalibration::Model m)
{
  if (m != vpProximityCalibration::RING)
    return {};
  if (!a.isRingArray())
    fail(vpProximityException::badParameter, "the RING model needs an initial array built from rings (vpRingExtrinsics)");
  return a.getExtrinsics();
}
}  // namespace

vpProximityCalibration::vpProximityCalibration(const vpProximityArray &initial,
                                               const std::vector<vpProximityCalibrationPlane> &initialPlanes,
                                               const Options &options)
  : m_initial(initial), m_planes(initialPlanes), m_options(options)
{
  if (!(options.rankTolerance > 0.0 && options.rankTolerance < 1.0))
    fail(vpProximityException::badParameter, "Options::rankTolerance must be in (0, 1)");
  const Impl impl(ringsOf(initial, options.model), initial.getSensors(), {}, initialPlanes, options);
  m_names = impl.freeNames();
}

vpProximityCalibration::vpProximityCalibration(const vpProximityArray &initial,
                                               const std::vector<vpProximityCalibrationPlane> &initialPlanes)
  : vpProximityCalibration(initial, initialPlanes, Options())
{
}

vpColVector vpProximityCalibration::initialParameters() const
{
  const Impl impl(ringsOf(m_initial, m_options.model), m_initial.getSensors(), {}, m_planes, m_options);
  const VecX x = impl.freeOf(impl.full0);
  vpColVector out(static_cast<unsigned int>(x.size()));
  for (Eigen::Index k = 0; k < x.size(); ++k)
    out[static_cast<unsigned int>(k)] = x[k];
  return out;
}

namespace
{
// The free parameters x (checked: p entries) as an Eigen vector, the samples checked against impl.
VecX checkedFree(const vpProximityCalibration::Impl &impl, const vpColVector &x, unsigned int p,
                 const std::vector<vpProximityCalibrationSample> &samples)
{
  validateSamples(samples, impl.n, impl.planes);
  if (x.size() != p)
    fail(vpProximityException::badDimension, "x has " + std::to_string(x.size()) + " entries, " + std::to_string(p) + " expected");
  VecX xe(x.size());
  for (unsigned int k = 0; k < x.size(); ++k)
    xe[k] = x[k];
  return xe;
}
}  // namespace

vpColVector vpProximityCalibration::residuals(const vpColVector &x, const std::vector<vpProximityCalibrationSample> &samples) const
{
  const Impl impl(ringsOf(m_initial, m_options.model), m_initial.getSensors(), {}, m_planes, m_options);
  const VecX xe = checkedFree(impl, x, parameterCount(), samples);
  VecX r;
  impl.evaluate(impl.fullOf(xe), samples, r, nullptr);
  vpColVector out(static_cast<unsigned int>(r.size()));
  for (Eigen::Index k = 0; k < r.size(); ++k)
    out[static_cast<unsigned int>(k)] = r[k];
  return out;
}

vpMatrix vpProximityCalibration::jacobian(const vpColVector &x, const std::vector<vpProximityCalibrationSample> &samples) const
{
  const Impl impl(ringsOf(m_initial, m_options.model), m_initial.getSensors(), {}, m_planes, m_options);
  const VecX xe = checkedFree(impl, x, parameterCount(), samples);
  VecX r;
  MatX Jf;
  impl.evaluate(impl.fullOf(xe), samples, r, &Jf);
  const MatX J = impl.freeJacobian(Jf);
  vpMatrix out(static_cast<unsigned int>(J.rows()), static_cast<unsigned int>(J.cols()));
  for (Eigen::Index i = 0; i < J.rows(); ++i)
    for (Eigen::Index j = 0; j < J.cols(); ++j)
      out[static_cast<unsigned int>(i)][static_cast<unsigned int>(j)] = J(i, j);
  return out;
}

vpColVector vpProximityCalibration::scaledSingularValues(const vpMatrix &J, std::string *weakest) const
{
  MatX Je(J.getRows(), J.getCols());
  for (unsigned int i = 0; i < J.getRows(); ++i)
    for (unsigned int j = 0; j < J.getCols(); ++j)
      Je(i, j) = J[i][j];
  const VecX sv = scaledSvd(Je, m_names, weakest);
  vpColVector out(static_cast<unsigned int>(sv.size()));
  for (Eigen::Index k = 0; k < sv.size(); ++k)
    out[static_cast<unsigned int>(k)] = sv[k];
  return out;
}

vpProximityCalibration::Result vpProximityCalibration::solve(const std::vector<vpProximityCalibrationSample> &samples) const
{
  const Impl impl(ringsOf(m_initial, m_options.model), m_initial.getSensors(), {}, m_planes, m_options);
  validateSamples(samples, impl.n, impl.planes);
  const size_t m = samples.size() * impl.n, p = impl.freeIdx.size();
  if (m <= p)
    fail(vpProximityException::badDimension, std::to_string(samples.size()) + " samples give " + std::to_string(m) +
                                                 " residuals for " + std::to_string(p) + " parameters: more residuals than parameters are needed");
  impl.checkFacing(samples);
  Result res;
  {
    VecX r;
    MatX Jf;
    impl.evaluate(impl.full0, samples, r, &Jf);
    std::string weakest;
    const VecX sv = scaledSvd(impl.freeJacobian(Jf), m_names, &weakest);
    checkRank(sv, weakest, m_options.rankTolerance, "at the initial guess");
    res.singularValuesInitial.resize(static_cast<unsigned int>(sv.size()));
    for (Eigen::Index k = 0; k < sv.size(); ++k)
      res.singularValuesInitial[static_cast<unsigned int>(k)] = sv[k];
  }

  Functor functor(impl, samples);
  Eigen::LevenbergMarquardt<Functor> lm(functor);
  lm.setXtol(m_options.tolerance);
  lm.setFtol(m_options.tolerance);
  lm.setGtol(0.0);
  lm.setMaxfev(static_cast<Eigen::Index>(m_options.maxEvaluations));
  VecX x = impl.freeOf(impl.full0);
  const Eigen::LevenbergMarquardtSpace::Status status = lm.minimize(x);
  res.status = static_cast<int>(status);
  res.iterations = static_cast<int>(lm.iterations());
  if (!x.allFinite())
    fail(vpProximityException::nonFinite, "Levenberg-Marquardt ended on a non-finite estimate (status " + std::to_string(res.status) + ")");
  const VecX f = impl.fullOf(x);

  // The solution as values, then a problem whose charts are centred on it (covariance in angles).
  std::vector<vpRingExtrinsics> rings;
  std::vector<vpThinFieldSensor> sensors;
  for (unsigned int i = 0; i < impl.n; ++i) {
    Vec3 S, a;
    MatX dS, da;
    impl.sensor(f, i, S, a, dS, da);
    if (m_options.model == RING) {
      const int o = impl.sensorBase(i);
      rings.push_back({f[o + 1], f[o + 2], f[o]});
    }
    sensors.emplace_back(toVisp(S), toVisp(a.normalized()));
  }
  std::vector<vpProximityCalibrationPlane> planes;
  std::vector<double> offsets;
  for (unsigned int j = 0; j < impl.planes; ++j) {
    Vec3 nn;
    double D;
    Eigen::Matrix<double, 3, 2> dn;
    impl.plane(f, j, nn, D, dn);
    planes.push_back({toVisp(nn), D});
  }
  for (unsigned int i = 0; i < impl.n; ++i)
    offsets.push_back(impl.offset(f, i));
  const Impl centred(rings, sensors, offsets, planes, m_options);
  VecX r;
  MatX Jf;
  centred.evaluate(centred.full0, samples, r, &Jf);
  const MatX J = centred.freeJacobian(Jf);
  std::string weakest;
  const VecX sv = scaledSvd(J, m_names, &weakest);
  checkRank(sv, weakest, m_options.rankTolerance, "at the solution");

  const double ssr = r.squaredNorm();
  res.sigma = std::sqrt(ssr / static_cast<double>(m - p));
  res.residualRms = std::sqrt(ssr / static_cast<double>(m));
  // sigma^2 (J^T J)^-1 through the SVD of J (J^T J = V S^2 V^T), full rank by checkRank.
  Eigen::JacobiSVD<MatX> svd(J, Eigen::ComputeThinV);
  const MatX V = svd.matrixV();
  const VecX s = svd.singularValues();
  const MatX cov = res.sigma * res.sigma * V * s.cwiseInverse().cwiseAbs2().asDiagonal() * V.transpose();
  const VecX xc = centred.freeOf(centred.full0);

  res.rings = rings;
  res.sensors = sensors;
  res.planes = planes;
  res.rangeOffsets = offsets;
  res.names = m_names;
  res.weakest = weakest;
  res.parameters.resize(static_cast<unsigned int>(p));
  res.stdDev.resize(static_cast<unsigned int>(p));
  res.covariance.resize(static_cast<unsigned int>(p), static_cast<unsigned int>(p));
  for (size_t a = 0; a < p; ++a) {
    const unsigned int ia = static_cast<unsigned int>(a);
    res.parameters[ia] = xc[static_cast<Eigen::Index>(a)];
    res.stdDev[ia] = std::sqrt(cov(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(a)));
    for (size_t b = 0; b < p; ++b)
      res.covariance[ia][static_cast<unsigned int>(b)] = cov(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
  }
  res.residuals.resize(static_cast<unsigned int>(m));
  for (size_t k = 0; k < m; ++k)
    res.residuals[static_cast<unsigned int>(k)] = r[static_cast<Eigen::Index>(k)];
  res.singularValues.resize(static_cast<unsigned int>(sv.size()));
  for (Eigen::Index k = 0; k < sv.size(); ++k)
    res.singularValues[static_cast<unsigned int>(k)] = sv[k];
  return res;
}

vpProximityArray vpProximityCalibration::calibratedArray(const Result &result) const
{
  if (m_options.model == RING)
    return vpProximityArray(result.rings, m_initial.getC());
  return vpProximityArray(result.sensors, m_initial.getC());
}

std::vector<unsigned int> vpProximityCalibration::selectDOptimal(const std::vector<vpProximityCalibrationSample> &candidates,
                                                                 unsigned int K) const
{
  if (K == 0 || K > candidates.size())
    fail(vpProximityException::badDimension, "selectDOptimal: K = " + std::to_string(K) + ", in [1, " +
                                                 std::to_string(candidates.size()) + "] (the number of candidates) expected");
  const Impl impl(ringsOf(m_initial, m_options.model), m_initial.getSensors(), {}, m_planes, m_options);
  validateSamples(candidates, impl.n, impl.planes);
  VecX r;
  MatX Jf;
  impl.evaluate(impl.full0, candidates, r, &Jf);
  MatX J = impl.freeJacobian(Jf);
  VecX scale = J.colwise().norm().transpose();
  for (Eigen::Index j = 0; j < scale.size(); ++j)
    if (!(scale[j] > 0.0))
      scale[j] = 1.0;
  J = J * scale.cwiseInverse().asDiagonal();
  const Eigen::Index p = J.cols(), n = static_cast<Eigen::Index>(impl.n);
  const double ridge = 1e-8;
  MatX A = ridge * MatX::Identity(p, p);
  std::vector<bool> used(candidates.size(), false);
  std::vector<unsigned int> chosen;
  for (unsigned int step = 0; step < K; ++step) {
    const Eigen::LLT<MatX> llt(A);
    double best = -std::numeric_limits<double>::infinity();
    size_t bestIdx = 0;
    for (size_t c = 0; c < candidates.size(); ++c) {
      if (used[c])
        continue;
      // log det(A + Jc^T Jc) - log det A = log det(I_N + Jc A^-1 Jc^T)
      const MatX Jc = J.middleRows(static_cast<Eigen::Index>(c) * n, n);
      const MatX G = MatX::Identity(n, n) + Jc * llt.solve(Jc.transpose());
      const double gain = 2.0 * Eigen::LLT<MatX>(G).matrixL().toDenseMatrix().diagonal().array().log().sum();
      if (gain > best) {
        best = gain;
        bestIdx = c;
      }
    }
    used[bestIdx] = true;
    chosen.push_back(static_cast<unsigned int>(bestIdx));
    const MatX Jc = J.middleRows(static_cast<Eigen::Index>(bestIdx) * n, n);
    A += Jc.transpose() * Jc;
  }
  std::vector<vpProximityCalibrationSample> plan;
  for (unsigned int c : chosen)
    plan.push_back(candidates[c]);
  impl.evaluate(impl.full0, plan, r, &Jf);
  std::string weakest;
  const VecX sv = scaledSvd(impl.freeJacobian(Jf), m_names, &weakest);
  checkRank(sv, weakest, m_options.rankTolerance, "for the selected poses");
  return chosen;
}
