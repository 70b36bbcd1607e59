// SPDX-License-Identifier: GPL-2.0-or-later
// The paper's scene as a public helper (issue 17, items 2-3): its numbers are config/paper.yaml's,
// one tilt convention (from the horizontal), the desired and initial poses, the inverse kinematics
// within the joint limits, loadDefault() without a macro, the capsule/board query.
#include <cmath>
#include <cstdlib>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/sim/vpPandaPaperScene.h>
#include <visp_proximity/sim/vpRobotPandaSim.h>
#include <visp_proximity/sim/vpSimException.h>
#include <visp_proximity/sim/vpSimProximitySensors.h>

#include "vpSimTestUtil.h"

namespace
{
constexpr double kDeg = M_PI / 180.0;
}

TEST(PandaPaperScene, DefaultsAreThoseOfConfigPaperYaml)
{
  const YAML::Node cfg = YAML::LoadFile(std::string(VPPROX_CONFIG_DIR) + "/paper.yaml");
  const vpPandaPaperSceneParams p;
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(p.mountTranslation[i], cfg["robot"]["mount"]["translation_m"][i].as<double>()) << i;
    EXPECT_EQ(p.mountRxyz[i], cfg["robot"]["mount"]["rxyz_deg"][i].as<double>() * kDeg) << i;
    EXPECT_EQ(p.targetPosition[i], cfg["scene"]["target"]["position_m"][i].as<double>()) << i;
  }
  EXPECT_EQ(p.targetWidth, cfg["scene"]["target"]["size_m"][0].as<double>());
  EXPECT_EQ(p.targetHeight, cfg["scene"]["target"]["size_m"][1].as<double>());
  EXPECT_EQ(p.targetTilt, cfg["scene"]["target"]["tilt_deg"].as<double>() * kDeg);
  EXPECT_EQ(p.desiredDistance, cfg["desired"]["distance_m"].as<double>());
  EXPECT_EQ(p.initialDistance, cfg["initial"]["distance_m"].as<double>());
  EXPECT_EQ(p.initialRx, cfg["initial"]["rx_deg"].as<double>() * kDeg);
  EXPECT_EQ(p.initialRz, cfg["initial"]["rz_deg"].as<double>() * kDeg);
  for (std::size_t j = 0; j < 7; ++j)
    EXPECT_EQ(p.q0[j], cfg["robot"]["q0_rad"][j].as<double>()) << j;
}

TEST(PandaPaperScene, TiltIsFromTheHorizontal)
{
  // README / config: 30 deg gives n = (-sin 30, 0, cos 30) = (-0.5, 0, 0.866).
  const vpSimBoard board(vpSimBoard::tiltedPose(vpTranslationVector(0.6, 0.0, 0.25), 30.0 * kDeg), 0.8, 0.8);
  const vpPlane P = board.getPlane();
  EXPECT_NEAR(P.getA(), -0.5, 1e-15);
  EXPECT_NEAR(P.getB(), 0.0, 1e-15);
  EXPECT_NEAR(P.getC(), std::sqrt(3.0) / 2.0, 1e-15);
  EXPECT_NEAR(P.getA() * 0.6 + P.getC() * 0.25 + P.getD(), 0.0, 1e-15);
  const vpPandaPaperScene scene;
  EXPECT_TRUE(vpsim_test::near(scene.getBoard().get_fMt(), board.get_fMt(), 0.0));
  EXPECT_THROW(vpSimBoard::tiltedPose(vpTranslationVector(), std::nan("")), vpSimException);
  EXPECT_THROW(vpSimBoard(vpHomogeneousMatrix(), 0.0, 1.0), vpSimException);
}

TEST(PandaPaperScene, DesiredAndInitialPoses)
{
  const vpPandaPaperScene scene;
  // Desired: the board's normal is +y_E, the face 20 cm away along -y_E.
  const vpHomogeneousMatrix eMt = scene.get_fMe_desired().inverse() * scene.getBoard().get_fMt();
  EXPECT_NEAR(eMt[0][2], 0.0, 1e-15);
  EXPECT_NEAR(eMt[1][2], 1.0, 1e-15);
  EXPECT_NEAR(eMt[2][2], 0.0, 1e-15);
  EXPECT_NEAR(eMt[1][3], -0.20, 1e-15);
  // Initial: 57 cm from the face centre along y_E of the desired pose, then turned 10 deg about x_E, z_E.
  const vpHomogeneousMatrix dMi = scene.get_fMe_desired().inverse() * scene.get_fMe_initial();
  EXPECT_NEAR(dMi[1][3], 0.37, 1e-15);
  EXPECT_TRUE(vpsim_test::near(dMi.getRotationMatrix(), vpRotationMatrix(vpRxyzVector(10 * kDeg, 0.0, 10 * kDeg)), 1e-15));
}

TEST(PandaPaperScene, InitialJointsAndSetUp)
{
  const vpPandaModel panda = vpPandaModel::loadDefault();
  const vpPandaPaperScene scene;
  vpColVector q;
  ASSERT_TRUE(scene.initialJoints(panda, q));
  EXPECT_TRUE(panda.withinLimits(q));
  EXPECT_TRUE(vpsim_test::near(panda.get_fMflange(q) * scene.get_flMe(), scene.get_fMe_initial(), 1e-9));
  vpRobotPandaSim robot(panda);
  scene.setUp(robot);
  EXPECT_TRUE(vpsim_test::near(robot.get_fMe(), scene.get_fMe_initial(), 1e-9));
  // Every sensor of both arrays sees the board, near 50 cm (Section IV; 41-61 cm with the 10 deg turns).
  for (const vpProximityArray &array : {vpProximityArray::paperMinimal(), vpProximityArray::paperRedundant()}) {
    vpSimProximitySensors sensors(array);
    const vpSimProximityScan scan = sensors.sampleNow(robot);
    ASSERT_TRUE(scan.allHit());
    for (const vpSimProximityReading &r : scan.readings)
      EXPECT_NEAR(*r.trueDistance, 0.51, 0.11);
  }
  // The IK reports an unreachable pose.
  vpPandaPaperSceneParams far;
  far.initialDistance = 3.0;
  EXPECT_FALSE(vpPandaPaperScene(far).initialJoints(panda, q));
  vpRobotPandaSim robot2(panda);
  EXPECT_THROW(vpPandaPaperScene(far).setUp(robot2), vpSimException);
}

TEST(PandaPaperScene, LoadDefaultFindsThePackageData)
{
  // In this build tree the sim target gives its users the source data/ (no macro written here).
  EXPECT_EQ(vpPandaModel::defaultModelFile(), std::string(VPPROX_DATA_DIR) + "/panda.yaml");
  EXPECT_EQ(vpPandaModel::defaultModelFile(std::string(VPPROX_DATA_DIR)), std::string(VPPROX_DATA_DIR) + "/panda.yaml");
  // A missing package directory falls back on the library's own places.
  EXPECT_NO_THROW(vpPandaModel::defaultModelFile("/nonexistent"));
  // The environment comes first.
  ASSERT_EQ(setenv("VISP_PROXIMITY_DATA_DIR", VPPROX_DATA_DIR, 1), 0);
  EXPECT_EQ(vpPandaModel::defaultModelFile("/nonexistent"), std::string(VPPROX_DATA_DIR) + "/panda.yaml");
  unsetenv("VISP_PROXIMITY_DATA_DIR");
  const vpPandaModel m = vpPandaModel::loadDefault();
  EXPECT_EQ(m.data().name, vpPandaModel::load(std::string(VPPROX_DATA_DIR) + "/panda.yaml").data().name);
}

TEST(PandaPaperScene, CapsuleTouchingBoard)
{
  const vpSimBoard board(vpHomogeneousMatrix(), 0.8, 0.6);  // the plane z = 0 of F_0
  vpSceneSnapshot snap;
  snap.capsules.push_back({{0.0, 0.0, 0.2}, {0.0, 0.0, 0.5}, 0.05, 1});   // above, clear
  EXPECT_EQ(board.firstCapsuleTouching(snap), -1);
  snap.capsules.push_back({{0.1, 0.0, 0.04}, {0.1, 0.0, 0.5}, 0.05, 2});  // end sphere reaches the face
  EXPECT_EQ(board.firstCapsuleTouching(snap), 1);
  snap.capsules[1] = {{0.1, 0.0, 0.2}, {0.1, 0.0, -0.2}, 0.01, 2};       // crosses the board
  EXPECT_EQ(board.firstCapsuleTouching(snap), 1);
  snap.capsules[1] = {{0.6, 0.0, 0.2}, {0.6, 0.0, -0.2}, 0.01, 2};       // crosses the plane beside the board
  EXPECT_EQ(board.firstCapsuleTouching(snap), -1);
  EXPECT_EQ(vpSimBoard::firstCapsuleTouching(snap, board.get_tMf(), 1.4, 0.6), 1);  // a wider board
}
