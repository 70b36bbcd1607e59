// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpSimBoard.h
  \brief The simulated target board as geometry (no Bullet): its pose, the paper's tilt
  convention, the plane it lies in, and the geometric query "does a capsule touch it".
*/
#pragma once

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpPlane.h>
#include <visp3/core/vpTranslationVector.h>

#include <visp_proximity/sim/vpSceneSnapshot.h>

/*!
  \class vpSimBoard
  \brief A rectangular board: |x| <= width/2, |y| <= height/2 of the plane z = 0 of its frame F_T,
  the face the sensors see is +z_T (it should face the robot). Both simulated plants
  (vpRobotPandaSim::setTarget, vpSimKinematicEndEffector::setTarget) take this geometry.

  Tilt convention (the README, config/paper.yaml scene.target.tilt_deg): tiltedPose() turns a
  horizontal board (face up, +z_T = +z_0) by \p tilt about the base's lateral axis y_0 so that its
  face leans toward the robot: fMt = Trans(center) R_y(-tilt), normal n = (-sin tilt, 0, cos tilt)
  in F_0; 30 deg gives n = (-0.5, 0, 0.866).

  \code
  const vpSimBoard board(vpSimBoard::tiltedPose(vpTranslationVector(0.6, 0.0, 0.25), vpMath::rad(30)), 0.8, 0.8);
  robot.setTarget(board);
  vpSceneSnapshot snap;
  robot.fillSnapshot(snap);
  if (board.firstCapsuleTouching(snap) >= 0) { ... }   // the arm or the array body touches it
  \endcode
*/
class vpSimBoard
{
public:
  /*! An empty board (size 0): isValid() is false until one is assigned. */
  vpSimBoard() = default;
  /*! \p fMt pose of F_T in F_0 (a rigid transform), \p width along x_T and \p height along y_T
      (m, finite and > 0). \throw vpSimException::badParameter naming the value. */
  vpSimBoard(const vpHomogeneousMatrix &fMt, double width, double height);

  /*! The paper's board pose (see the class description): centre \p center (F_0, m), \p tilt (rad,
      finite) from the horizontal about y_0. \throw vpSimException::badParameter when tilt is not
      finite. */
  static vpHomogeneousMatrix tiltedPose(const vpTranslationVector &center, double tilt);

  bool isValid() const { return m_width > 0.0; }                 //!< a board was set (a default board has none)
  const vpHomogeneousMatrix &get_fMt() const { return m_fMt; }  //!< F_T in F_0
  const vpHomogeneousMatrix &get_tMf() const { return m_tMf; }  //!< F_0 in F_T
  double getWidth() const { return m_width; }                    //!< m, along x_T
  double getHeight() const { return m_height; }                  //!< m, along y_T
  /*! The board's plane in F_0: (A, B, C) = +z_T, A x + B y + C z + D = 0 (ViSP's vpPlane). */
  vpPlane getPlane() const;

  /*! Index of the first capsule of \p snap (F_0) that touches this board, or -1. */
  int firstCapsuleTouching(const vpSceneSnapshot &snap) const { return firstCapsuleTouching(snap, m_tMf, m_width, m_height); }
  /*! Same for a board of \p width x \p height centred in the plane z = 0 of F_T, \p tMf = F_0
      expressed in F_T (no allocation: the 100 Hz collision check of the case study). A segment is
      closest to a plane at an end point or where it crosses it; the board's edges are widened by
      the capsule's radius (conservative by at most a radius at the corners). */
  static int firstCapsuleTouching(const vpSceneSnapshot &snap, const vpHomogeneousMatrix &tMf, double width, double height);

private:
  vpHomogeneousMatrix m_fMt, m_tMf;
  double m_width{0.0}, m_height{0.0};
};
