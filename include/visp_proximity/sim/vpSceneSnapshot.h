// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpSceneSnapshot.h
  \brief Plain geometric description of the simulated scene at one instant, in the robot base
  frame F_0 (m). Filled by the simulator, drawn by vpSceneRenderer. No Bullet, no OpenCV.
*/
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>

/*! A capsule: segment [p0, p1] swept by a sphere of radius r (F_0, m). */
struct vpSnapshotCapsule {
  std::array<double, 3> p0{};  //!< first end of the segment (F_0, m)
  std::array<double, 3> p1{};  //!< second end of the segment (F_0, m)
  double radius{0.0};          //!< m
  int link{0};  //!< 0 = base, 1..7 = links, 8 = flange / array mount
};

/*! A sensor ray from its origin along its axis (F_0). hit = end point when the target is seen. */
struct vpSnapshotRay {
  std::array<double, 3> origin{};     //!< the sensor's origin (F_0, m)
  std::array<double, 3> direction{};  //!< unit
  double maxRange{0.0};               //!< m, used to draw a missed ray
  std::optional<std::array<double, 3>> hit;  //!< the point seen on the target (F_0, m), if any
};

/*! The scene at one instant: what vpSceneRenderer draws (F_0, m). */
struct vpSceneSnapshot {
  double time{0.0};                          //!< simulated time (s)
  std::vector<vpSnapshotCapsule> capsules;   //!< the arm's collision capsules
  std::array<std::array<double, 3>, 4> targetCorners{};  //!< the target board's corners, in order
  std::vector<vpSnapshotRay> rays;           //!< one per sensor
  vpHomogeneousMatrix fMe;                   //!< pose of F_E (the array frame) in F_0
};
