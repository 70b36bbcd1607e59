// SPDX-License-Identifier: GPL-2.0-or-later
// vpProximityCalibration: the analytic Jacobian against central differences (both models, both
// residuals, range offsets, two planes), noise-free samples recovering the truth to 1e-9 from case
// III's wrong model, the reported covariance against the errors over seeds (chi-square), the
// refusals (unobservable combinations named, missing readings, sizes, NaN), and the D-optimal plan.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <visp3/core/vpMath.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpRxyzVector.h>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpProximityCalibration.h>
#include <visp_proximity/vpProximityException.h>

#include "vpProxTestUtils.h"

using namespace vpprox_test;
using Calib = vpProximityCalibration;
using Sample = vpProximityCalibrationSample;
using Plane = vpProximityCalibrationPlane;

namespace
{

// The paper's board (config/paper.yaml): face centre (0.6, 0, 0.25) in F_B, tilted 30 deg,
// normal (-sin 30, 0, cos 30): {n . x + D = 0} with D = -n . centre.
Plane paperBoard()
{
  Plane p;
  const double t = vpMath::rad(30.0);
  p.normal = vec3(-std::sin(t), 0.0, std::cos(t));
  p.offset = -vpColVector::dotProd(p.normal, vec3(0.6, 0.0, 0.25));
  return p;
}

// A plane turned by (rx, rz) deg from p about its centre point c, for a second plane.
Plane otherPlane(const Plane &p, const vpColVector &c, double rxDeg, double ryDeg)
{
  Plane q;
  const vpRotationMatrix R(vpRxyzVector(vpMath::rad(rxDeg), vpMath::rad(ryDeg), 0.0));
  q.normal = R * p.normal;
  q.offset = -vpColVector::dotProd(q.normal, c);
  return q;
}

// A pose of F_E facing plane p: y_E along its normal (the array looks along -y_E), the origin at
// distance dist from the plane above the point c + lateral offsets, then turned by up to tiltDeg
// about x_E and z_E and by any angle about y_E.
vpHomogeneousMatrix facingPose(const Plane &p, const vpColVector &c, std::mt19937 &rng, double tiltDeg = 20.0)
{
  std::uniform_real_distribution<double> U(-1.0, 1.0), Ud(0.15, 0.6);
  const vpColVector y = p.normal;
  vpColVector x = vpColVector::crossProd(y, vec3(0, 1, 0));
  if (x.frobeniusNorm() < 0.1)
    x = vpColVector::crossProd(y, vec3(1, 0, 0));
  x.normalize();
  const vpColVector z = vpColVector::crossProd(x, y);
  vpRotationMatrix R0;
  for (unsigned int i = 0; i < 3; ++i) {
    R0[i][0] = x[i];
    R0[i][1] = y[i];
    R0[i][2] = z[i];
  }
  const vpRotationMatrix Rt(vpRxyzVector(vpMath::rad(tiltDeg) * U(rng), M_PI * U(rng), vpMath::rad(tiltDeg) * U(rng)));
  const vpColVector o = c + x * (0.15 * U(rng)) + z * (0.15 * U(rng)) + y * Ud(rng);
  return vpHomogeneousMatrix(vpTranslationVector(o[0], o[1], o[2]), R0 * Rt);
}

// Exact readings of \p sensors at fMe against plane p, minus the range offsets b (true = read + b).
vpColVector readings(const std::vector<vpThinFieldSensor> &sensors, const vpHomogeneousMatrix &fMe, const Plane &p,
                     const std::vector<double> &b = {})
{
  vpColVector d(static_cast<unsigned int>(sensors.size()));
  const vpRotationMatrix R = fMe.getRotationMatrix();
  const vpColVector t = vec3(fMe[0][3], fMe[1][3], fMe[2][3]);
  for (unsigned int i = 0; i < sensors.size(); ++i) {
    const vpColVector S = R * sensors[i].getOrigin() + t, a = R * sensors[i].getAxis();
    d[i] = -(vpColVector::dotProd(p.normal, S) + p.offset) / vpColVector::dotProd(p.normal, a) - (b.empty() ? 0.0 : b[i]);
  }
  return d;
}

std::vector<Sample> makeSamples(const std::vector<vpThinFieldSensor> &sensors, const std::vector<Plane> &planes,
                                unsigned int K, std::mt19937 &rng, const std::vector<double> &b = {}, double noise = 0.0)
{
  std::uniform_real_distribution<double> Un(-noise, noise);
  const vpColVector c = vec3(0.6, 0.0, 0.25);
  std::vector<Sample> out;
  for (unsigned int k = 0; k < K; ++k) {
    Sample s;
    s.plane = k % static_cast<unsigned int>(planes.size());
    s.fMe = facingPose(planes[s.plane], c, rng);
    s.delta = readings(sensors, s.fMe, planes[s.plane], b);
    for (unsigned int i = 0; i < s.delta.size(); ++i)
      s.delta[i] += noise > 0.0 ? Un(rng) : 0.0;
    out.push_back(s);
  }
  return out;
}

// Case III's model (Table III): alpha +18 deg on ring 1, -18 on ring 2, r and d scaled by 1.2.
std::vector<vpRingExtrinsics> caseThree(const std::vector<vpRingExtrinsics> &x)
{
  std::vector<vpRingExtrinsics> out = x;
  for (auto &e : out) {
    e.alpha += vpMath::rad(e.d > 0 ? 18.0 : -18.0);
    e.r *= 1.2;
    e.d *= 1.2;
  }
  return out;
}

// The initial guess of a plane: its normal turned by 3 deg, its offset 3 cm off.
Plane guess(const Plane &p)
{
  Plane q;
  q.normal = tiltedFrom(p.normal, 3.0, 0.7);
  q.offset = p.offset + 0.03;
  return q;
}

// Central differences of the residuals against the analytic Jacobian at x.
void checkJacobian(const Calib &calib, const vpColVector &x, const std::vector<Sample> &samples)
{
  const vpMatrix J = calib.jacobian(x, samples);
  const double h = 1e-6;
  vpMatrix Jn(J.getRows(), J.getCols());
  for (unsigned int j = 0; j < x.size(); ++j) {
    vpColVector xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    const vpColVector d = (calib.residuals(xp, samples) - calib.residuals(xm, samples)) / (2.0 * h);
    for (unsigned int i = 0; i < d.size(); ++i)
      Jn[i][j] = d[i];
  }
  EXPECT_TRUE(nearVp(J, Jn, J.getRows(), J.getCols(), 1e-6, 1e-8));
}
}  // namespace

TEST(ProximityCalibration, JacobianMatchesCentralDifferences)
{
  std::mt19937 rng(11);
  const vpProximityArray truth = vpProximityArray::paperRedundant();
  const Plane board = paperBoard();
  const std::vector<Plane> two = {board, otherPlane(board, vec3(0.6, 0, 0.25), 25.0, -15.0)};
  const std::vector<Sample> samples = makeSamples(truth.getSensors(), two, 8, rng, {}, 0.005);
  const vpProximityArray initial(caseThree(truth.getExtrinsics()), truth.getC());
  for (int model = 0; model < 2; ++model)
    for (int residual = 0; residual < 2; ++residual)
      for (int offsets = 0; offsets < 2; ++offsets) {
        Calib::Options opt;
        opt.model = model == 0 ? Calib::RING : Calib::GENERAL;
        opt.residual = residual == 0 ? Calib::RANGE : Calib::POINT_TO_PLANE;
        opt.rangeOffsets = offsets == 1;
        const Calib calib(initial, {guess(two[0]), guess(two[1])}, opt);
        // away from the initial guess: the charts' derivatives off their centre are checked too
        vpColVector x = calib.initialParameters();
        std::uniform_real_distribution<double> U(-0.05, 0.05);
        for (unsigned int j = 0; j < x.size(); ++j)
          x[j] += U(rng);
        SCOPED_TRACE("model " + std::to_string(model) + " residual " + std::to_string(residual) + " offsets " +
                     std::to_string(offsets));
        checkJacobian(calib, x, samples);
      }
}

TEST(ProximityCalibration, NoiseFreeSamplesRecoverTheTruthFromCaseThree)
{
  std::mt19937 rng(3);
  for (const vpProximityArray &truth : {vpProximityArray::paperMinimal(), vpProximityArray::paperRedundant()}) {
    const Plane board = paperBoard();
    const std::vector<Sample> samples = makeSamples(truth.getSensors(), {board}, 30, rng);
    const Calib calib(vpProximityArray(caseThree(truth.getExtrinsics()), truth.getC()), {guess(board)});
    const Calib::Result res = calib.solve(samples);
    for (unsigned int i = 0; i < truth.size(); ++i) {
      EXPECT_NEAR(res.rings[i].alpha, truth.getExtrinsics()[i].alpha, 1e-9) << "sensor " << i + 1;
      EXPECT_NEAR(res.rings[i].r, truth.getExtrinsics()[i].r, 1e-9) << "sensor " << i + 1;
      EXPECT_NEAR(res.rings[i].d, truth.getExtrinsics()[i].d, 1e-9) << "sensor " << i + 1;
    }
    EXPECT_TRUE(nearVp(res.planes[0].normal, board.normal, 3, 1, 0.0, 1e-9));
    EXPECT_NEAR(res.planes[0].offset, board.offset, 1e-9);
    EXPECT_LT(res.residualRms, 1e-10);
    const vpProximityArray calibrated = calib.calibratedArray(res);
    EXPECT_EQ(calibrated.size(), truth.size());
    EXPECT_TRUE(nearVp(calibrated.getC(), truth.getC(), 3, truth.size(), 0.0, 0.0));
  }
}

TEST(ProximityCalibration, GeneralModelRecoversAnyLayoutAndTwoPlanes)
{
  std::mt19937 rng(5);
  const std::vector<vpThinFieldSensor> truth = prototypeSensors();  // axes off the ring planes
  const Plane board = paperBoard();
  const std::vector<Plane> two = {board, otherPlane(board, vec3(0.6, 0, 0.25), 25.0, -15.0)};
  const std::vector<Sample> samples = makeSamples(truth, two, 40, rng);
  Calib::Options opt;
  opt.model = Calib::GENERAL;
  const vpProximityArray initial(perturbSensors(truth, rng, 0.01, 8.0), vpProximityArray::redundantC());
  const Calib::Result res = Calib(initial, {guess(two[0]), guess(two[1])}, opt).solve(samples);
  for (unsigned int i = 0; i < truth.size(); ++i) {
    EXPECT_TRUE(nearVp(res.sensors[i].getOrigin(), truth[i].getOrigin(), 3, 1, 0.0, 1e-9)) << "sensor " << i + 1;
    EXPECT_TRUE(nearVp(res.sensors[i].getAxis(), truth[i].getAxis(), 3, 1, 0.0, 1e-9)) << "sensor " << i + 1;
  }
  for (unsigned int j = 0; j < 2; ++j) {
    EXPECT_TRUE(nearVp(res.planes[j].normal, two[j].normal, 3, 1, 0.0, 1e-9)) << "plane " << j + 1;
    EXPECT_NEAR(res.planes[j].offset, two[j].offset, 1e-9) << "plane " << j + 1;
  }
}

TEST(ProximityCalibration, RangeOffsetsWithTheRadiiFixed)
{
  std::mt19937 rng(8);
  const vpProximityArray truth = vpProximityArray::paperRedundant();
  const std::vector<double> b = {0.003, -0.002, 0.004, 0.001};
  const Plane board = paperBoard();
  const std::vector<Sample> samples = makeSamples(truth.getSensors(), {board}, 30, rng, b);
  // r_i and b_i move the hit point alike: the radii are held (at their true values), alpha and d start wrong
  std::vector<vpRingExtrinsics> x0 = caseThree(truth.getExtrinsics());
  for (unsigned int i = 0; i < x0.size(); ++i)
    x0[i].r = truth.getExtrinsics()[i].r;
  Calib::Options opt;
  opt.rangeOffsets = true;
  opt.fixed = {"r_1", "r_2", "r_3", "r_4"};
  const Calib::Result res = Calib(vpProximityArray(x0, truth.getC()), {guess(board)}, opt).solve(samples);
  for (unsigned int i = 0; i < truth.size(); ++i) {
    EXPECT_NEAR(res.rangeOffsets[i], b[i], 1e-9) << "sensor " << i + 1;
    EXPECT_NEAR(res.rings[i].alpha, truth.getExtrinsics()[i].alpha, 1e-9) << "sensor " << i + 1;
    EXPECT_NEAR(res.rings[i].d, truth.getExtrinsics()[i].d, 1e-9) << "sensor " << i + 1;
  }
}

// Over seeds, the error of (alpha_i, r_i, d_i, D) against its reported marginal covariance:
// e^T Sigma^-1 e is chi-square with q degrees of freedom when the covariance is right; the sum over
// S seeds has mean S q and standard deviation sqrt(2 S q). Uniform noise of the paper (5 mm).
TEST(ProximityCalibration, ReportedCovarianceMatchesTheErrorsOverSeeds)
{
  const vpProximityArray truth = vpProximityArray::paperRedundant();
  const Plane board = paperBoard();
  const unsigned int seeds = 150;
  std::vector<unsigned int> idx;  // alpha, r, d of each sensor and plane_1.D
  double sum = 0.0;
  unsigned int q = 0;
  std::mt19937 poses(21);
  const std::vector<Sample> clean = makeSamples(truth.getSensors(), {board}, 40, poses);
  double sigmaSum = 0.0;
  for (unsigned int seed = 1; seed <= seeds; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> U(-0.005, 0.005);
    std::vector<Sample> samples = clean;
    for (Sample &s : samples)
      for (unsigned int i = 0; i < s.delta.size(); ++i)
        s.delta[i] += U(rng);
    const Calib calib(vpProximityArray(caseThree(truth.getExtrinsics()), truth.getC()), {guess(board)});
    const Calib::Result res = calib.solve(samples);
    sigmaSum += res.sigma;
    std::vector<double> e;
    idx.clear();
    for (unsigned int k = 0; k < res.names.size(); ++k)
      if (res.names[k].find("plane_1.u") == std::string::npos && res.names[k].find("plane_1.v") == std::string::npos)
        idx.push_back(k);
    for (unsigned int i = 0; i < truth.size(); ++i) {
      e.push_back(res.rings[i].alpha - truth.getExtrinsics()[i].alpha);
      e.push_back(res.rings[i].r - truth.getExtrinsics()[i].r);
      e.push_back(res.rings[i].d - truth.getExtrinsics()[i].d);
    }
    e.push_back(res.planes[0].offset - board.offset);
    ASSERT_EQ(e.size(), idx.size());
    q = static_cast<unsigned int>(e.size());
    vpMatrix Sigma(q, q);
    vpColVector ev(q);
    for (unsigned int a = 0; a < q; ++a) {
      ev[a] = e[a];
      for (unsigned int b = 0; b < q; ++b)
        Sigma[a][b] = res.covariance[idx[a]][idx[b]];
    }
    sum += ev.t() * (Sigma.inverseByCholesky() * ev);
  }
  const double mean = seeds * q, sd = std::sqrt(2.0 * seeds * q);
  std::cout << "chi-square over " << seeds << " seeds: " << sum << " (expected " << mean << " +- " << sd
            << "); mean sigma " << sigmaSum / seeds << " m (uniform noise: " << 0.005 / std::sqrt(3.0) << ")" << std::endl;
  EXPECT_LT(std::fabs(sum - mean), 4.0 * sd);
  EXPECT_NEAR(sigmaSum / seeds, 0.005 / std::sqrt(3.0), 0.05 * 0.005 / std::sqrt(3.0));
}

TEST(ProximityCalibration, RefusesRadiusAgainstRangeOffsetNamingTheCombination)
{
  std::mt19937 rng(2);
  const vpProximityArray truth = vpProximityArray::paperMinimal();
  const std::vector<Sample> samples = makeSamples(truth.getSensors(), {paperBoard()}, 20, rng);
  Calib::Options opt;
  opt.rangeOffsets = true;
  const Thrown t = thrown([&] { Calib(truth, {paperBoard()}, opt).solve(samples); });
  EXPECT_EQ(t.code, vpProximityException::unidentifiable) << t.message;
  // the smallest singular vector pairs an r_i with its b_i, equal weights of opposite signs
  bool named = false;
  for (const char *i : {"1", "2", "3"})
    named = named || (t.message.find(std::string("r_") + i) != std::string::npos &&
                      t.message.find(std::string("b_") + i) != std::string::npos);
  EXPECT_TRUE(named) << t.message;
  EXPECT_NE(t.message.find("0.707"), std::string::npos) << t.message;
  // the general model: the origin's component along the axis against b
  opt.model = Calib::GENERAL;
  const Thrown g = thrown([&] { Calib(truth, {paperBoard()}, opt).solve(samples); });
  EXPECT_EQ(g.code, vpProximityException::unidentifiable) << g.message;
  EXPECT_NE(g.message.find("b_"), std::string::npos) << g.message;
}

TEST(ProximityCalibration, RefusesPureTranslationsThePlaneAgainstArrayGauge)
{
  std::mt19937 rng(4);
  const vpProximityArray truth = vpProximityArray::paperRedundant();
  const Plane board = paperBoard();
  std::vector<Sample> samples = makeSamples(truth.getSensors(), {board}, 20, rng);
  std::uniform_real_distribution<double> U(-0.1, 0.1);
  for (Sample &s : samples) {  // one orientation, translations only
    const vpTranslationVector t(samples[0].fMe[0][3] + U(rng), samples[0].fMe[1][3] + U(rng), samples[0].fMe[2][3] + U(rng));
    s.fMe = vpHomogeneousMatrix(t, samples[0].fMe.getRotationMatrix());
    s.delta = readings(truth.getSensors(), s.fMe, board);
  }
  const Thrown t = thrown([&] { Calib(truth, {board}).solve(samples); });
  EXPECT_EQ(t.code, vpProximityException::unidentifiable) << t.message;
  EXPECT_NE(t.message.find("plane_1.D"), std::string::npos) << t.message;
}

TEST(ProximityCalibration, RefusesBadInputNamingIt)
{
  std::mt19937 rng(6);
  const vpProximityArray truth = vpProximityArray::paperMinimal();
  const Plane board = paperBoard();
  const std::vector<Sample> good = makeSamples(truth.getSensors(), {board}, 10, rng);
  const Calib calib(truth, {board});
  {
    std::vector<Sample> s = good;
    s[3].delta[1] = std::numeric_limits<double>::quiet_NaN();
    const Thrown t = thrown([&] { calib.solve(s); });
    EXPECT_EQ(t.code, vpProximityException::noIntersection);
    EXPECT_NE(t.message.find("sample 3, sensor 2"), std::string::npos) << t.message;
    s[3].delta[1] = -1.0;
    EXPECT_EQ(thrown([&] { calib.solve(s); }).code, vpProximityException::noIntersection);
  }
  {
    std::vector<Sample> s = good;
    s[2].delta.resize(4);
    const Thrown t = thrown([&] { calib.solve(s); });
    EXPECT_EQ(t.code, vpProximityException::badDimension);
    EXPECT_NE(t.message.find("sample 2: 4 readings, 3 expected"), std::string::npos) << t.message;
  }
  {
    std::vector<Sample> s = good;
    s[1].plane = 1;
    EXPECT_EQ(thrown([&] { calib.solve(s); }).code, vpProximityException::badDimension);
    s = good;
    s[5].fMe[0][3] = std::numeric_limits<double>::infinity();
    EXPECT_EQ(thrown([&] { calib.solve(s); }).code, vpProximityException::nonFinite);
    s = {good[0], good[1], good[2]};  // 9 residuals for 12 parameters
    EXPECT_EQ(thrown([&] { calib.solve(s); }).code, vpProximityException::badDimension);
  }
  {
    Calib::Options opt;
    opt.fixed = {"r_9"};
    const Thrown t = thrown([&] { Calib(truth, {board}, opt); });
    EXPECT_EQ(t.code, vpProximityException::badParameter);
    EXPECT_NE(t.message.find("'r_9'"), std::string::npos) << t.message;
    Plane p = board;
    p.normal *= 2.0;
    EXPECT_EQ(thrown([&] { Calib(truth, {p}); }).code, vpProximityException::badParameter);
    p.normal[0] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(thrown([&] { Calib(truth, {p}); }).code, vpProximityException::nonFinite);
    EXPECT_EQ(thrown([&] { Calib(truth, {}); }).code, vpProximityException::badDimension);
    const vpProximityArray plate(plateSensors(), vpProximityArray::redundantC());
    EXPECT_EQ(thrown([&] { Calib(plate, {board}); }).code, vpProximityException::badParameter);  // RING of a plate
  }
}

// The greedy D-optimal plan beats random plans of the same size on log det(J^T J) (columns scaled
// as the planner does), and a noise-free solve on it recovers the truth.
TEST(ProximityCalibration, DOptimalPlanBeatsRandomPlans)
{
  std::mt19937 rng(9);
  const vpProximityArray truth = vpProximityArray::paperRedundant();
  const Plane board = paperBoard();
  const std::vector<Sample> candidates = makeSamples(truth.getSensors(), {board}, 200, rng);
  const vpProximityArray initial(caseThree(truth.getExtrinsics()), truth.getC());
  const Calib calib(initial, {guess(board)});
  const unsigned int K = 12;
  const std::vector<unsigned int> chosen = calib.selectDOptimal(candidates, K);
  ASSERT_EQ(chosen.size(), K);
  // scale of the planner: column norms over all candidates
  const vpMatrix Jall = calib.jacobian(calib.initialParameters(), candidates);
  vpColVector scale(Jall.getCols(), 0.0);
  for (unsigned int j = 0; j < Jall.getCols(); ++j) {
    for (unsigned int i = 0; i < Jall.getRows(); ++i)
      scale[j] += Jall[i][j] * Jall[i][j];
    scale[j] = std::sqrt(scale[j]);
  }
  auto logdet = [&](const std::vector<unsigned int> &set) {
    std::vector<Sample> s;
    for (unsigned int c : set)
      s.push_back(candidates[c]);
    vpMatrix J = calib.jacobian(calib.initialParameters(), s);
    for (unsigned int i = 0; i < J.getRows(); ++i)
      for (unsigned int j = 0; j < J.getCols(); ++j)
        J[i][j] /= scale[j];
    vpMatrix A = J.t() * J;
    for (unsigned int j = 0; j < A.getRows(); ++j)
      A[j][j] += 1e-8;
    return std::log(A.det());
  };
  const double best = logdet(chosen);
  std::uniform_int_distribution<unsigned int> Uc(0, static_cast<unsigned int>(candidates.size()) - 1);
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<unsigned int> set;
    while (set.size() < K) {
      const unsigned int c = Uc(rng);
      if (std::find(set.begin(), set.end(), c) == set.end())
        set.push_back(c);
    }
    EXPECT_GT(best, logdet(set)) << "random plan " << trial;
  }
  std::vector<Sample> plan;
  for (unsigned int c : chosen)
    plan.push_back(candidates[c]);
  const Calib::Result res = calib.solve(plan);
  for (unsigned int i = 0; i < truth.size(); ++i)
    EXPECT_NEAR(res.rings[i].alpha, truth.getExtrinsics()[i].alpha, 1e-9) << "sensor " << i + 1;
  EXPECT_EQ(thrown([&] { calib.selectDOptimal(candidates, 201); }).code, vpProximityException::badDimension);
}
