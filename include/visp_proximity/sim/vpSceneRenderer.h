// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpSceneRenderer.h
  \brief Headless (CPU, no display) renderer of a vpSceneSnapshot into an OpenCV image, plus a
  video writer.

  The scene is drawn with a perspective pinhole camera placed in the robot base frame F_0 and a
  painter's algorithm: every object is split into small primitives (capsule pieces, board grid
  cells, ray segments, axis segments) which are sorted by their distance to the camera and drawn
  far to near with anti-aliased OpenCV primitives. What lies behind the camera's near plane is
  clipped. No GPU, no window, no Bullet.

  \code
  vpSceneRenderer renderer;                 // default viewpoint framing a Panda and its target
  cv::Mat bgr = renderer.render(snapshot);  // CV_8UC3
  renderer.writePng(snapshot, "initial.png");

  vpSceneVideoWriter video;                 // MJPG in .avi (or mp4v in .mp4)
  if (!video.open("run.avi", 25.0, cv::Size(960, 720))) std::cerr << video.lastError() << "\n";
  for (const auto &s : snapshots) video.add(s);
  video.close();
  \endcode
*/
#pragma once

#include <array>
#include <optional>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <visp3/core/vpHomogeneousMatrix.h>

#include <visp_proximity/sim/vpSceneSnapshot.h>

/*!
  \brief Where the virtual camera is, in F_0, and what image it makes.

  The eye is either given explicitly (eye) or placed on a sphere around lookAt by azimuth
  (rad, angle around z_0 measured from +x_0), elevation (rad, above the x_0-y_0 plane) and
  distance (m). The camera looks at lookAt with up (F_0) pointing up in the image.
*/
struct vpSceneViewpoint {
  std::array<double, 3> lookAt{0.40, 0.0, 0.45};  //!< point looked at, F_0 (m)
  double azimuth{-1.83};                           //!< rad (~ -105 deg: from the -y_0 side, a bit behind the base)
  double elevation{0.40};                          //!< rad (~ 23 deg above the ground)
  double distance{2.2};                            //!< m, eye to lookAt; > 0
  std::optional<std::array<double, 3>> eye;        //!< explicit eye in F_0 (m); overrides azimuth/elevation/distance
  std::array<double, 3> up{0.0, 0.0, 1.0};         //!< up direction in F_0; not parallel to the view direction
  double fovY{0.70};                               //!< vertical field of view (rad, ~40 deg), in (0, 3]
  int width{960};                                  //!< image width (px), in [16, 8192]
  int height{720};                                 //!< image height (px), in [16, 8192]
  cv::Scalar background{246, 243, 240};           //!< BGR background colour

  /*! Eye position in F_0 (m): eye if set, else from azimuth/elevation/distance around lookAt. */
  std::array<double, 3> eyePosition() const;
};

/*! What is drawn and how finely objects are split for the depth sort. */
struct vpSceneRenderOptions {
  bool drawFloor{true};          //!< grid on the z_0 = 0 plane (only when the eye is above it)
  bool drawShadows{true};        //!< vertical shadows of the capsules on the floor
  bool drawFrames{true};         //!< RGB axes of F_0 and F_E with labels
  bool drawLegend{true};         //!< legend box, top left
  bool drawText{true};           //!< time stamp and hit count, top right
  double pieceLength{0.03};      //!< m, max length of a capsule / ray / axis piece for the sort; > 0
  int boardCells{8};             //!< the board is split into boardCells x boardCells cells; in [1, 64]
  double boardAlpha{0.55};       //!< opacity of the board, in [0, 1]
  double frameAxisLength0{0.20}; //!< m, length of the F_0 axes
  double frameAxisLengthE{0.08}; //!< m, length of the F_E axes
  double floorHalfSize{1.0};     //!< m, the floor grid covers [-s, s]^2 around the base
  double depthFade{0.28};        //!< surfaces fade towards the background by up to this fraction with depth, in [0, 1]
};

/*!
  \class vpSceneRenderer
  \brief Draws a vpSceneSnapshot from a viewpoint into a BGR 8-bit image (see file doc).

  Colours (BGR): capsule of link i: linkColour(i), shaded by the angle between its axis and the
  light and faded towards the background with depth; target board: boardColour() blended with
  opacity boardAlpha and a darker grid; a ray that hits: hitRayColour(), solid, with a dot at the
  hit point; a missed ray: missedRayColour(), dashed, up to its maxRange; sensors: small dark dots
  at the ray origins; frames: x red, y green, z blue, drawn depth-sorted and again as thin lines on
  top (the frames lie inside the links).
*/
class vpSceneRenderer
{
public:
  /*!
    \throw vpProximityException (badParameter) if the viewpoint or the options are out of range
    (the message names the field, its value and the allowed range), or if the eye coincides with
    lookAt or up is parallel to the viewing direction.
  */
  explicit vpSceneRenderer(const vpSceneViewpoint &viewpoint = vpSceneViewpoint(),
                           const vpSceneRenderOptions &options = vpSceneRenderOptions());

  /*! Render the snapshot: a CV_8UC3 (BGR) image of viewpoint().width x viewpoint().height.
      Non-finite coordinates in the snapshot are skipped, never drawn. */
  cv::Mat render(const vpSceneSnapshot &snapshot) const;

  /*! Render and write a PNG. \return false (and an explanation in lastError()) if writing fails. */
  bool writePng(const vpSceneSnapshot &snapshot, const std::string &path) const;

  /*! Project a point of F_0 into the image (px, sub-pixel); nullopt if behind the near plane. */
  std::optional<cv::Point2d> project(const std::array<double, 3> &f_p) const;

  /*! Pose of F_0 in the camera frame (camera: x right, y down, z along the view). */
  vpHomogeneousMatrix cMf() const;

  const vpSceneViewpoint &viewpoint() const { return m_viewpoint; }  //!< the camera's viewpoint
  const vpSceneRenderOptions &options() const { return m_options; }  //!< image size and colours
  /*! Change the viewpoint. \throw vpProximityException as the constructor. */
  void setViewpoint(const vpSceneViewpoint &viewpoint);
  /*! Message of the last failed writePng(), empty otherwise. */
  const std::string &lastError() const { return m_lastError; }

  static cv::Scalar linkColour(int link);  //!< base colour of a capsule of link `link` (any int)
  static cv::Scalar boardColour();         //!< base colour of the target board
  static cv::Scalar hitRayColour();        //!< colour of a ray that hits
  static cv::Scalar missedRayColour();     //!< colour of a missed ray (dashed)

private:
  void updateCamera();

  vpSceneViewpoint m_viewpoint;
  vpSceneRenderOptions m_options;
  std::array<double, 3> m_eye{};
  std::array<double, 3> m_right{}, m_down{}, m_forward{};  //!< camera axes in F_0
  double m_focal{1.0};                                    //!< px
  mutable std::string m_lastError;
};

/*!
  \class vpSceneVideoWriter
  \brief Writes rendered snapshots into a video with cv::VideoWriter: MJPG in an .avi (decoded by
  any stock player and by Debian's OpenCV without extra codecs), or mp4v in an .mp4.
*/
class vpSceneVideoWriter
{
public:
  /*! \param renderer renderer to use; its image size is replaced by the size given to open(). */
  explicit vpSceneVideoWriter(const vpSceneRenderer &renderer = vpSceneRenderer());
  ~vpSceneVideoWriter();
  vpSceneVideoWriter(const vpSceneVideoWriter &) = delete;
  vpSceneVideoWriter &operator=(const vpSceneVideoWriter &) = delete;

  /*!
    Open a video file. \param path must end in ".avi" (MJPG) or ".mp4" (mp4v).
    \param fps frame rate (Hz), in (0, 240]. \param size frame size (px), each in [16, 8192]
    (and even, as most codecs require).
    The frames are written to a temporary in the same folder until finish().
    \return false if the arguments are invalid or OpenCV cannot open the writer; lastError() then
    says why (path, codec, fps, size). Closes a previously opened file first.
  */
  bool open(const std::string &path, double fps, const cv::Size &size);
  /*! Render and append one frame. \throw vpProximityException (badParameter) if not opened. */
  void add(const vpSceneSnapshot &snapshot);
  /*! Finishes the file: the frames go to a temporary in the same folder (".<name>.tmp.<pid>.<ext>"),
      which is closed, read back (its frame count must be frameCount(): a file cut by a full disk
      is caught), synced and renamed onto the path given to open(). A symbolic link or a folder
      there is refused, never followed. \return false (lastError() names the file and the OS
      error; nothing is left under the final name) on any failure; true when nothing is open. */
  bool finish();
  /*! Stops writing and removes the temporary: nothing appears under the final name. */
  void abandon();
  /*! finish() (also done by the destructor). */
  void close();
  bool isOpened() const { return m_writer.isOpened(); }  //!< open() succeeded and close() was not called
  int frameCount() const { return m_frames; }  //!< frames added since open()
  const std::string &lastError() const { return m_lastError; }  //!< why the last open() or finish() failed (empty if it did not)

private:
  vpSceneRenderer m_renderer;
  cv::VideoWriter m_writer;
  std::string m_path, m_temp;  //!< the final name, the temporary being written
  int m_frames{0};
  std::string m_lastError;
};
