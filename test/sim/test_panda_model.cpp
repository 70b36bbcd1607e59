// SPDX-License-Identifier: GPL-2.0-or-later
// Panda model: data file loading, forward kinematics and geometric Jacobians vs central finite
// differences taken on SE(3) through the exponential map.
#include <cmath>
#include <fstream>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpTranslationVector.h>

#include <visp_proximity/sim/vpPandaModel.h>
#include <visp_proximity/sim/vpSimException.h>

#include "vpSimTestUtil.h"

namespace
{
const std::string kPandaFile = std::string(VPPROX_DATA_DIR) + "/panda.yaml";

vpColVector randomQ(const vpPandaModel &m, std::mt19937 &rng)
{
  vpColVector q(7);
  for (unsigned i = 0; i < 7; ++i)
    q[i] = std::uniform_real_distribution<double>(m.data().qMin[i], m.data().qMax[i])(rng);
  return q;
}

vpHomogeneousMatrix randomPose(std::mt19937 &rng, double tmax)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return vpHomogeneousMatrix(tmax * u(rng), tmax * u(rng), tmax * u(rng), M_PI * u(rng), M_PI * u(rng), M_PI * u(rng));
}

// Generic composition with ViSP types: Rx(alpha) Tx(a) Rz(q) Tz(d), independent of the kernel.
vpHomogeneousMatrix dhGeneric(double a, double d, double alpha, double q)
{
  vpHomogeneousMatrix Rx(0, 0, 0, alpha, 0, 0), Tx(a, 0, 0, 0, 0, 0), Rz(0, 0, 0, 0, 0, q), Tz(0, 0, d, 0, 0, 0);
  return Rx * Tx * Rz * Tz;
}

std::string writeTemp(const std::string &name, const std::string &content)
{
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << content;
  return path;
}

std::string fileText(const std::string &path)
{
  std::ifstream f(path);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}
}  // namespace

TEST(PandaModel, LoadsTheDataFile)
{
  const vpPandaModel m = vpPandaModel::load(kPandaFile);
  EXPECT_EQ(m.data().name, "franka_panda");
  EXPECT_DOUBLE_EQ(m.data().flange.d, 0.107);
  EXPECT_DOUBLE_EQ(m.data().dh[4].a, -0.0825);
  EXPECT_DOUBLE_EQ(m.data().tauMax[6], 12.0);
  EXPECT_DOUBLE_EQ(m.data().qMax[3], -0.0698);
  EXPECT_EQ(m.data().capsules.size(), 10u);
  // link 7's capsules are given in a frame turned by pi/4: (0.06, 0, 0.082) -> (0.06 c, 0.06 s, 0.082)
  EXPECT_NEAR(m.data().capsules[9].center[0], 0.06 * std::cos(M_PI / 4), 1e-15);
  EXPECT_NEAR(m.data().capsules[9].center[1], 0.06 * std::sin(M_PI / 4), 1e-15);
  EXPECT_TRUE(m.withinLimits(vpPandaModel::getQNeutral()));
}

TEST(PandaModel, MissingFileAndBadKeysAreNamed)
{
  try {
    vpPandaModel::load("/nonexistent/panda.yaml");
    FAIL() << "no throw";
  } catch (const vpSimException &e) {
    EXPECT_NE(e.getStringMessage().find("/nonexistent/panda.yaml"), std::string::npos) << e.getStringMessage();
  }
  std::string text = fileText(kPandaFile);
  ASSERT_FALSE(text.empty());
  // remove tau_max
  {
    std::string t = text;
    const auto p = t.find("  tau_max:");
    ASSERT_NE(p, std::string::npos);
    t.erase(p, t.find('\n', p) - p + 1);
    const std::string path = writeTemp("panda_no_tau.yaml", t);
    try {
      vpPandaModel::load(path);
      FAIL() << "no throw";
    } catch (const vpSimException &e) {
      EXPECT_NE(e.getStringMessage().find(path), std::string::npos) << e.getStringMessage();
      EXPECT_NE(e.getStringMessage().find("limits.tau_max"), std::string::npos) << e.getStringMessage();
    }
  }
  // a non-numeric mass
  {
    std::string t = text;
    const auto p = t.find("mass: 0.646926");
    ASSERT_NE(p, std::string::npos);
    t.replace(p, 14, "mass: heavy");
    const std::string path = writeTemp("panda_bad_mass.yaml", t);
    try {
      vpPandaModel::load(path);
      FAIL() << "no throw";
    } catch (const vpSimException &e) {
      EXPECT_NE(e.getStringMessage().find("links[1].mass"), std::string::npos) << e.getStringMessage();
    }
  }
  // q_min >= q_max
  {
    vpPandaModelData d = vpPandaModel::load(kPandaFile).data();
    d.qMin[2] = d.qMax[2];
    EXPECT_THROW(vpPandaModel{d}, vpSimException);
    d = vpPandaModel::load(kPandaFile).data();
    d.links[3].inertia[0] = -1.0;
    EXPECT_THROW(vpPandaModel{d}, vpSimException);
  }
  EXPECT_THROW(vpPandaModel::checkJoints(vpColVector(6)), vpSimException);
  vpColVector q(7, 0.0);
  q[3] = std::nan("");
  EXPECT_THROW(vpPandaModel::checkJoints(q), vpSimException);
}

TEST(PandaModel, ForwardKinematicsAtZeroIsTheKnownPose)
{
  // At q = 0 the Panda flange is at (0.088, 0, 0.333 + 0.316 + 0.384 - 0.107) pointing down.
  const vpPandaModel m = vpPandaModel::load(kPandaFile);
  const vpHomogeneousMatrix M = m.get_fMflange(vpColVector(7, 0.0));
  vpHomogeneousMatrix expected(0.088, 0.0, 0.926, M_PI, 0, 0);
  EXPECT_TRUE(vpsim_test::near(M, expected, 1e-15));
}

TEST(PandaModel, ForwardKinematicsMatchesGenericComposition)
{
  const vpPandaModel m = vpPandaModel::load(kPandaFile);
  std::mt19937 rng(1234);
  for (int k = 0; k < 200; ++k) {
    const vpColVector q = randomQ(m, rng);
    const std::vector<vpHomogeneousMatrix> poses = m.getLinkPoses(q);
    ASSERT_EQ(poses.size(), 9u);
    vpHomogeneousMatrix M;
    EXPECT_TRUE(vpsim_test::near(poses[0], M, 0.0));
    for (unsigned i = 0; i < 7; ++i) {
      const vpPandaDH &dh = m.data().dh[i];
      M = M * dhGeneric(dh.a, dh.d, dh.alpha, q[i]);
      EXPECT_TRUE(vpsim_test::near(poses[i + 1], M, 1e-14)) << "frame " << i + 1;
    }
    M = M * dhGeneric(0.0, m.data().flange.d, m.data().flange.alpha, 0.0);
    EXPECT_TRUE(vpsim_test::near(poses[8], M, 1e-14));
    EXPECT_TRUE(vpsim_test::near(m.get_fMflange(q), M, 1e-14));
  }
}

// eJe column i = d/dh log(fMe(q)^-1 fMe(q + h e_i)) at h = 0, central differences.
TEST(PandaModel, eJeMatchesFiniteDifferencesOnSE3)
{
  const vpPandaModel m = vpPandaModel::load(kPandaFile);
  std::mt19937 rng(42);
  const double h = 1e-6;
  for (int k = 0; k < 100; ++k) {
    const vpColVector q = randomQ(m, rng);
    const vpHomogeneousMatrix flMe = (k == 0) ? vpHomogeneousMatrix() : randomPose(rng, 0.2);
    const vpHomogeneousMatrix fMe = m.get_fMflange(q) * flMe;
    const vpMatrix eJe = m.get_eJe(q, flMe);
    ASSERT_EQ(eJe.getRows(), 6u);
    ASSERT_EQ(eJe.getCols(), 7u);
    vpMatrix fd(6, 7);
    for (unsigned i = 0; i < 7; ++i) {
      vpColVector qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const vpColVector vp = vpExponentialMap::inverse(fMe.inverse() * m.get_fMflange(qp) * flMe);
      const vpColVector vm = vpExponentialMap::inverse(fMe.inverse() * m.get_fMflange(qm) * flMe);
      for (unsigned r = 0; r < 6; ++r)
        fd[r][i] = (vp[r] - vm[r]) / (2 * h);
    }
    EXPECT_TRUE(vpsim_test::near(eJe, fd, 2e-8)) << "sample " << k;
  }
}

// fJe: linear part = d(f t_e)/dq, angular part = d/dh log(fRe(q + h e_i) fRe(q)^T).
TEST(PandaModel, fJeMatchesFiniteDifferencesAndeJe)
{
  const vpPandaModel m = vpPandaModel::load(kPandaFile);
  std::mt19937 rng(7);
  const double h = 1e-6;
  for (int k = 0; k < 100; ++k) {
    const vpColVector q = randomQ(m, rng);
    const vpHomogeneousMatrix flMe = randomPose(rng, 0.2);
    const vpMatrix fJe = m.get_fJe(q, flMe);
    const vpHomogeneousMatrix fMe = m.get_fMflange(q) * flMe;
    vpMatrix fd(6, 7);
    for (unsigned i = 0; i < 7; ++i) {
      vpColVector qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const vpHomogeneousMatrix Mp = m.get_fMflange(qp) * flMe, Mm = m.get_fMflange(qm) * flMe;
      vpHomogeneousMatrix dRp, dRm;
      dRp.insert(Mp.getRotationMatrix() * fMe.getRotationMatrix().t());
      dRm.insert(Mm.getRotationMatrix() * fMe.getRotationMatrix().t());
      const vpColVector wp = vpExponentialMap::inverse(dRp), wm = vpExponentialMap::inverse(dRm);
      for (unsigned r = 0; r < 3; ++r) {
        fd[r][i] = (Mp[r][3] - Mm[r][3]) / (2 * h);
        fd[r + 3][i] = (wp[r + 3] - wm[r + 3]) / (2 * h);
      }
    }
    EXPECT_TRUE(vpsim_test::near(fJe, fd, 2e-8)) << "sample " << k;
    // eJe = blockdiag(eRf, eRf) fJe
    const vpMatrix eJe = m.get_eJe(q, flMe);
    const vpRotationMatrix eRf = fMe.getRotationMatrix().t();
    vpMatrix V(6, 6, 0.0);
    V.insert(static_cast<vpMatrix>(eRf), 0, 0);
    V.insert(static_cast<vpMatrix>(eRf), 3, 3);
    EXPECT_TRUE(vpsim_test::near(eJe, V * fJe, 1e-14));
  }
  // flange Jacobian = fJe with identity flMe
  const vpColVector q = vpPandaModel::getQNeutral();
  EXPECT_TRUE(vpsim_test::near(m.get_fJflange(q), m.get_fJe(q, vpHomogeneousMatrix()), 0.0));
}
