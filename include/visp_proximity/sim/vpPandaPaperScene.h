// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpPandaPaperScene.h
  \brief The set-up of Thomas & Chaumette (RA-L 2023), Section IV, on the simulated Panda: the
  array mount, the tilted board, the desired pose and the initial pose (reached by inverse
  kinematics within the joint limits). The numbers are those of config/paper.yaml.
*/
#pragma once

#include <array>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpRxyzVector.h>
#include <visp3/core/vpTranslationVector.h>

#include <visp_proximity/sim/vpPandaModel.h>
#include <visp_proximity/sim/vpSimBoard.h>

class vpRobotPandaSim;

/*! The scene's numbers (SI, angles in rad); the defaults are config/paper.yaml's (test_sim_paper_scene
    checks them against the file). */
struct vpPandaPaperSceneParams {
  std::array<double, 3> mountTranslation{0.0, 0.0, 0.05};          //!< origin of F_E in the flange frame (m), robot.mount.translation_m
  std::array<double, 3> mountRxyz{-90.0 * M_PI / 180.0, 0.0, 0.0};  //!< flange -> F_E, Rx Ry Rz (rad), robot.mount.rxyz_deg
  std::array<double, 3> targetPosition{0.60, 0.0, 0.25};           //!< centre of the board's face in F_0 (m), scene.target.position_m
  double targetWidth{0.8};                                          //!< m, along x_T, scene.target.size_m[0]
  double targetHeight{0.8};                                         //!< m, along y_T, scene.target.size_m[1]
  double targetTilt{30.0 * M_PI / 180.0};                           //!< rad from the horizontal (vpSimBoard::tiltedPose), scene.target.tilt_deg
  double desiredDistance{0.20};                                     //!< m, desired.distance_m
  double initialDistance{0.57};                                     //!< m, initial.distance_m
  double initialRx{10.0 * M_PI / 180.0};                            //!< rad about x_E, initial.rx_deg
  double initialRz{10.0 * M_PI / 180.0};                            //!< rad about z_E, initial.rz_deg
  std::array<double, 7> q0{0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.785};  //!< IK seed (rad), robot.q0_rad
};

/*!
  \class vpPandaPaperScene
  \brief The paper's scene, frames only (no robot needed to build it).

  - F_E, the array frame, is mounted on the flange by flMe = (t, Rx Ry Rz): 5 cm along the flange
    axis, Rx(-90 deg), so the sensors (alpha 250-290 deg, along -y_E) look along the flange axis;
  - the board: vpSimBoard::tiltedPose(position, tilt), 30 deg from the horizontal, n = (-0.5, 0, 0.866);
  - the desired pose: y_E along the board's normal (the plane is y_E = -distance in F_E, n_T = (0, 1, 0)),
    x_E the base's lateral axis projected on the plane, origin at the distance from the face centre;
  - the initial pose: the desired one moved back along y_E to initialDistance, turned about x_E and
    z_E (readings near 50 cm);
  - the initial joints: vpPandaModel::inverseKinematics of the initial pose from q0.

  \code
  const vpPandaModel panda = vpPandaModel::loadDefault();
  const vpPandaPaperScene scene;                 // config/paper.yaml's numbers
  vpRobotPandaSim robot(panda);
  scene.setUp(robot);                            // mount, board, initial joints
  \endcode
*/
class vpPandaPaperScene
{
public:
  /*! \throw vpSimException::badParameter on a board size that is not finite and > 0. */
  explicit vpPandaPaperScene(const vpPandaPaperSceneParams &params = vpPandaPaperSceneParams());

  const vpPandaPaperSceneParams &getParams() const { return m_params; }  //!< the scene's parameters
  const vpHomogeneousMatrix &get_flMe() const { return m_flMe; }  //!< F_E in the flange frame
  const vpSimBoard &getBoard() const { return m_board; }  //!< the target board
  const vpHomogeneousMatrix &get_fMe_desired() const { return m_fMe_desired; }  //!< F_0
  const vpHomogeneousMatrix &get_fMe_initial() const { return m_fMe_initial; }  //!< F_0
  /*! The seed q0 as a 7-vector. */
  vpColVector getQ0() const;
  /*! \p q: joints of the initial pose (vpPandaModel::inverseKinematics from q0).
      \return false when it is not reachable within the joint limits. */
  bool initialJoints(const vpPandaModel &model, vpColVector &q) const;
  /*! Where setUp() mounts the array: as F_E (set_flMe(flMe), eMc unchanged: the case study's
      mount) or as the tool frame (set_flMe(identity), set_eMc(flMe): F_E is the flange and the
      array is F_C, the mount of a program also written for vpRobotFranka, which commands
      TOOL_FRAME; simulate its sensors with vpSimProximitySensorsParams::mount = vpSimMountFrame::Tool).
      Either way the array frame has the same pose at the same joints. */
  enum class Mount { EndEffector, Tool };
  /*! Mounts the array (see Mount), places the board (setTarget) and the arm at the initial joints
      (setPosition). \throw vpSimException::badState when the initial pose is not reachable. */
  void setUp(vpRobotPandaSim &robot, Mount mount = Mount::EndEffector) const;

  // The construction steps, for a scene built from other numbers (the case study's configuration).
  /*! flMe = (t, R(Rx Ry Rz)). */
  static vpHomogeneousMatrix mountPose(const vpTranslationVector &t, const vpRxyzVector &rxyz);
  /*! The desired pose of F_E (F_0) in front of the board \p fMt at \p distance (m). */
  static vpHomogeneousMatrix desiredPose(const vpHomogeneousMatrix &fMt, double distance);
  /*! fMe_desired Trans(0, initialDistance - desiredDistance, 0) R(Rxyz(rx, 0, rz)). */
  static vpHomogeneousMatrix initialPose(const vpHomogeneousMatrix &fMe_desired, double desiredDistance,
                                         double initialDistance, double rx, double rz);

private:
  vpPandaPaperSceneParams m_params;
  vpHomogeneousMatrix m_flMe, m_fMe_desired, m_fMe_initial;
  vpSimBoard m_board;
};
