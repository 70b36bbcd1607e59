// SPDX-License-Identifier: GPL-2.0-or-later
// Tests of the headless scene renderer and video writer (issue 6, point 3).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <unistd.h>

#include <visp_proximity/sim/vpSceneRenderer.h>
#include <visp_proximity/vpProximityException.h>

namespace
{
using V3 = std::array<double, 3>;

// A Panda-like chain (base at the origin, ~0.8 m tall, flange at x = 0.5 m) in front of a
// 0.6 m x 0.6 m board in the plane x_0 = 0.7 m, with 3 rays that hit it and 1 that misses.
vpSceneSnapshot syntheticScene()
{
  vpSceneSnapshot s;
  s.time = 1.25;
  s.capsules = {{{0, 0, 0.0}, {0, 0, 0.33}, 0.08, 0},   {{0, 0, 0.33}, {0, 0, 0.62}, 0.07, 2},
                {{0, 0, 0.62}, {0.30, 0, 0.78}, 0.06, 4}, {{0.30, 0, 0.78}, {0.45, 0, 0.45}, 0.05, 6},
                {{0.45, 0, 0.45}, {0.50, 0, 0.45}, 0.04, 8}};
  s.targetCorners = {{{0.7, -0.3, 0.15}, {0.7, 0.3, 0.15}, {0.7, 0.3, 0.75}, {0.7, -0.3, 0.75}}};
  // F_E at the flange, z_E along +x_0 (towards the board), x_E = -z_0, y_E = y_0.
  vpHomogeneousMatrix fMe;
  const double R[3][3] = {{0, 0, 1}, {0, 1, 0}, {-1, 0, 0}};
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 3; ++j) fMe[i][j] = R[i][j];
  fMe[0][3] = 0.5;
  fMe[1][3] = 0.0;
  fMe[2][3] = 0.45;
  s.fMe = fMe;
  const V3 origins[3] = {{0.5, 0.05, 0.45}, {0.5, -0.05, 0.45}, {0.5, 0.0, 0.50}};
  for (const auto &o : origins) {
    vpSnapshotRay r;
    r.origin = o;
    r.direction = {1, 0, 0};
    r.maxRange = 0.5;
    r.hit = V3{0.7, o[1], o[2]};
    s.rays.push_back(r);
  }
  vpSnapshotRay miss;  // tilted up: passes above the board (z at x = 0.7 would be > 0.75)
  miss.origin = {0.5, 0.0, 0.40};
  const double n = std::hypot(0.5, 0.87);
  miss.direction = {0.5 / n, 0.0, 0.87 / n};
  miss.maxRange = 0.4;
  s.rays.push_back(miss);
  return s;
}

int pixelsNear(const cv::Mat &img, const cv::Scalar &c, int tol)
{
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      if (std::abs(p[0] - c[0]) <= tol && std::abs(p[1] - c[1]) <= tol && std::abs(p[2] - c[2]) <= tol) ++n;
    }
  return n;
}

int maxChannelDiff(const cv::Vec3b &a, const cv::Vec3b &b)
{
  return std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])});
}

int changedPixels(const cv::Mat &a, const cv::Mat &b, int tol)
{
  int n = 0;
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x)
      if (maxChannelDiff(a.at<cv::Vec3b>(y, x), b.at<cv::Vec3b>(y, x)) > tol) ++n;
  return n;
}

std::string tempPath(const std::string &name) { return testing::TempDir() + "vpprox_" + name; }

// Options that draw the snapshot's objects only (no floor, shadows, frames, legend, text): the
// empty snapshot is then the background everywhere.
vpSceneRenderOptions objectsOnly()
{
  vpSceneRenderOptions o;
  o.drawFloor = o.drawShadows = o.drawFrames = o.drawLegend = o.drawText = false;
  return o;
}

cv::Point px(const cv::Point2d &p) { return cv::Point(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))); }

/* Where the snapshot's objects may cover pixels, drawn here from the projection of their geometry
   (vpSceneRenderer::project, checked against cMf in ProjectionAgreesWithCameraPose): each capsule
   as a segment widened by its projected radius (f r / depth, the larger of its two ends), the
   board's quadrilateral, each ray's segment and its end dots, all widened by margin px. */
cv::Mat coverageMask(const vpSceneRenderer &r, const vpSceneSnapshot &s, int margin)
{
  const vpSceneViewpoint &vp = r.viewpoint();
  const double f = 0.5 * vp.height / std::tan(0.5 * vp.fovY);
  const vpHomogeneousMatrix cMf = r.cMf();
  auto depth = [&](const V3 &p) { return cMf[2][0] * p[0] + cMf[2][1] * p[1] + cMf[2][2] * p[2] + cMf[2][3]; };
  cv::Mat mask(vp.height, vp.width, CV_8UC1, cv::Scalar(0));
  for (const vpSnapshotCapsule &c : s.capsules) {
    const auto a = r.project(c.p0), b = r.project(c.p1);
    if (!a || !b) continue;
    const double rp = f * c.radius / std::min(depth(c.p0), depth(c.p1));
    cv::line(mask, px(*a), px(*b), cv::Scalar(255), 2 * (static_cast<int>(std::ceil(rp)) + margin) + 1);
  }
  std::vector<cv::Point> quad;
  for (const V3 &c : s.targetCorners)
    if (const auto q = r.project(c)) quad.push_back(px(*q));
  if (quad.size() == 4) {
    cv::fillConvexPoly(mask, quad, cv::Scalar(255));
    cv::polylines(mask, quad, true, cv::Scalar(255), 2 * margin + 1);
  }
  for (const vpSnapshotRay &ray : s.rays) {
    const V3 end = ray.hit ? *ray.hit
                           : V3{ray.origin[0] + ray.maxRange * ray.direction[0], ray.origin[1] + ray.maxRange * ray.direction[1],
                                ray.origin[2] + ray.maxRange * ray.direction[2]};
    const auto a = r.project(ray.origin), b = r.project(end);
    if (!a || !b) continue;
    cv::line(mask, px(*a), px(*b), cv::Scalar(255), 2 * margin + 3);
    cv::circle(mask, px(*a), 6 + margin, cv::Scalar(255), cv::FILLED);
    cv::circle(mask, px(*b), 6 + margin, cv::Scalar(255), cv::FILLED);
  }
  return mask;
}

// Pixels of img that differ from the background (max channel difference > tol) outside mask.
int strayPixels(const cv::Mat &img, const cv::Scalar &bg, const cv::Mat &mask, int tol, cv::Point *first)
{
  int n = 0;
  const cv::Vec3b b(static_cast<uchar>(bg[0]), static_cast<uchar>(bg[1]), static_cast<uchar>(bg[2]));
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x)
      if (!mask.at<uchar>(y, x) && std::max({std::abs(img.at<cv::Vec3b>(y, x)[0] - b[0]), std::abs(img.at<cv::Vec3b>(y, x)[1] - b[1]),
                                             std::abs(img.at<cv::Vec3b>(y, x)[2] - b[2])}) > tol) {
        if (n++ == 0 && first) *first = cv::Point(x, y);
      }
  return n;
}
}  // namespace

/* Each object of the snapshot is drawn where its geometry projects, and nothing is drawn elsewhere:
   with floor, shadows, frames, legend and text off, the pixel at the projected middle of every
   capsule, of every ray and of the board differs from the background, and every pixel outside the
   projected geometry (widened by 3 px for anti-aliasing) is the background. Catches objects drawn
   at the wrong place (a projection off by a transpose, a flipped image axis, a wrong radius) or not
   at all, which a count of non-background pixels did not. The default options give an image of
   the viewpoint's size, written as an example for a human (and the final report). */
TEST(SceneRenderer, ImageHasViewpointSizeAndContent)
{
  const vpSceneRenderer full;
  const cv::Mat example = full.render(syntheticScene());
  ASSERT_EQ(example.type(), CV_8UC3);
  EXPECT_EQ(example.cols, 960);
  EXPECT_EQ(example.rows, 720);
  EXPECT_TRUE(cv::imwrite(std::string(VPPROX_BINARY_DIR) + "/test_renderer_example.png", example));

  const vpSceneRenderer renderer(vpSceneViewpoint(), objectsOnly());
  const vpSceneSnapshot s = syntheticScene();
  const cv::Mat img = renderer.render(s);
  const cv::Scalar bg = renderer.viewpoint().background;
  const cv::Vec3b b(static_cast<uchar>(bg[0]), static_cast<uchar>(bg[1]), static_cast<uchar>(bg[2]));
  auto drawnAt = [&](const V3 &p, const std::string &what) {
    const auto q = renderer.project(p);
    ASSERT_TRUE(q.has_value()) << what;
    EXPECT_GT(maxChannelDiff(img.at<cv::Vec3b>(px(*q)), b), 30) << what << " not drawn at its projection " << px(*q);
  };
  auto mid = [](const V3 &a, const V3 &c) { return V3{0.5 * (a[0] + c[0]), 0.5 * (a[1] + c[1]), 0.5 * (a[2] + c[2])}; };
  for (std::size_t i = 0; i < s.capsules.size(); ++i) drawnAt(mid(s.capsules[i].p0, s.capsules[i].p1), "capsule " + std::to_string(i));
  for (std::size_t i = 0; i + 1 < s.rays.size(); ++i) {
    ASSERT_TRUE(s.rays[i].hit.has_value()) << "ray " << i << " of the synthetic scene hits";
    drawnAt(mid(s.rays[i].origin, *s.rays[i].hit), "ray " + std::to_string(i));
  }
  // The board's centre, a bit off its grid lines (0.6 m board, 8 cells: lines every 7.5 cm).
  drawnAt(V3{0.7, 0.02, 0.47}, "board");
  cv::Point where;
  const int stray = strayPixels(img, bg, coverageMask(renderer, s, 3), 0, &where);
  EXPECT_EQ(stray, 0) << "pixels drawn outside the projected geometry, the first at " << where;
  // The empty snapshot is the background everywhere.
  vpSceneSnapshot empty;
  empty.targetCorners = {};
  EXPECT_EQ(strayPixels(renderer.render(empty), bg, cv::Mat(img.size(), CV_8UC1, cv::Scalar(0)), 0, nullptr), 0);
}

TEST(SceneRenderer, PngIsWrittenAndReadableLossless)
{
  const vpSceneRenderer renderer;
  const vpSceneSnapshot s = syntheticScene();
  const std::string path = tempPath("render.png");
  std::remove(path.c_str());
  ASSERT_TRUE(renderer.writePng(s, path)) << renderer.lastError();
  const cv::Mat back = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(back.empty());
  const cv::Mat ref = renderer.render(s);
  ASSERT_EQ(back.size(), ref.size());
  EXPECT_EQ(changedPixels(back, ref, 0), 0);  // PNG is lossless and rendering deterministic
  EXPECT_FALSE(renderer.writePng(s, "/nonexistent_dir_vpprox/x.png"));
  EXPECT_NE(renderer.lastError().find("/nonexistent_dir_vpprox/x.png"), std::string::npos);
  std::remove(path.c_str());
}

/* Moving the forearm, the flange and the rays 0.15 m up changes the image where they were
   and where they are, and nowhere else: the pixel at the moved capsule's old and new projected
   middles changes, and every changed pixel lies in the projected geometry of the moved objects
   before or after the move (objects only: no shadows or text). Rendering keeps no state between
   calls: the same snapshot rendered after another one, or by another renderer, gives the same
   image (a canvas or depth buffer reused without clearing would leak the other scene). */
TEST(SceneRenderer, ImageChangesWhenRobotMoves)
{
  const vpSceneRenderer renderer(vpSceneViewpoint(), objectsOnly());
  vpSceneSnapshot s = syntheticScene();
  const vpSceneSnapshot s0 = s;
  const cv::Mat before = renderer.render(s);
  // Raise the forearm's end, the flange and the rays 0.15 m (across the line of sight, which is
  // close to y_0); the rays still hit the board (z up to 0.65 < 0.75).
  for (size_t i = 3; i < s.capsules.size(); ++i) {
    s.capsules[i].p1[2] += 0.15;
    if (i > 3) s.capsules[i].p0[2] += 0.15;
  }
  for (auto &r : s.rays) {
    r.origin[2] += 0.15;
    if (r.hit) (*r.hit)[2] += 0.15;
  }
  const cv::Mat after = renderer.render(s);
  // Only the moved objects, before and after.
  vpSceneSnapshot moved0 = s0, moved1 = s;
  moved0.capsules.erase(moved0.capsules.begin(), moved0.capsules.begin() + 3);
  moved1.capsules.erase(moved1.capsules.begin(), moved1.capsules.begin() + 3);
  moved0.targetCorners = moved1.targetCorners = {};
  cv::Mat region;
  cv::bitwise_or(coverageMask(renderer, moved0, 3), coverageMask(renderer, moved1, 3), region);
  int outside = 0;
  for (int y = 0; y < before.rows; ++y)
    for (int x = 0; x < before.cols; ++x)
      if (!region.at<uchar>(y, x) && maxChannelDiff(before.at<cv::Vec3b>(y, x), after.at<cv::Vec3b>(y, x)) > 0) ++outside;
  EXPECT_EQ(outside, 0) << "pixels changed away from the moved objects";
  const V3 m0 = {0.475, 0.0, 0.45}, m1 = {0.475, 0.0, 0.60};  // middle of capsule 4 (flange, radius 4 cm)
  for (const V3 &p : {m0, m1}) {
    const auto q = renderer.project(p);
    ASSERT_TRUE(q.has_value());
    EXPECT_GT(maxChannelDiff(before.at<cv::Vec3b>(px(*q)), after.at<cv::Vec3b>(px(*q))), 30) << "at " << px(*q);
  }
  // No state between renders.
  const vpSceneRenderer other(vpSceneViewpoint(), objectsOnly());
  EXPECT_EQ(changedPixels(renderer.render(s0), before, 0), 0) << "the same snapshot after another one";
  EXPECT_EQ(changedPixels(other.render(s), after, 0), 0) << "another renderer";
}

TEST(SceneRenderer, MissedRayIsDrawnInItsColour)
{
  vpSceneRenderOptions opt;
  opt.drawLegend = false;  // the legend has a missed-ray sample
  opt.drawFrames = false;
  const vpSceneRenderer renderer(vpSceneViewpoint(), opt);
  vpSceneSnapshot s = syntheticScene();
  const int withMiss = pixelsNear(renderer.render(s), vpSceneRenderer::missedRayColour(), 25);
  // The same ray, but hitting: no missed-ray pixels at all.
  s.rays.back().hit = V3{0.6, 0.0, 0.57};
  const int without = pixelsNear(renderer.render(s), vpSceneRenderer::missedRayColour(), 25);
  // A 0.4 m dashed ray (half drawn, 2 px wide) at ~2.5 m: ~0.2 m * 620 px/m / 2.5 * 2 ~ 100 px.
  EXPECT_GT(withMiss, 40) << withMiss;
  EXPECT_EQ(without, 0);
  // ... and every missed-ray pixel lies along the missed ray's projected segment (within 4 px).
  vpSceneSnapshot missOnly;
  missOnly.targetCorners = {};
  missOnly.rays = {syntheticScene().rays.back()};
  const cv::Mat mask = coverageMask(renderer, missOnly, 4);
  const cv::Mat img = renderer.render(syntheticScene());
  const cv::Scalar c = vpSceneRenderer::missedRayColour();
  int away = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      if (!mask.at<uchar>(y, x) && std::abs(p[0] - c[0]) <= 25 && std::abs(p[1] - c[1]) <= 25 && std::abs(p[2] - c[2]) <= 25) ++away;
    }
  EXPECT_EQ(away, 0) << "missed-ray pixels away from the missed ray";
}

TEST(SceneRenderer, NearCapsuleOccludesFarBoardAndNotTheOpposite)
{
  // Camera on the x_0 axis looking at a board in the plane x_0 = 1; image centre = (x, 0, 0.5).
  vpSceneViewpoint vp;
  vp.eye = V3{-1.0, 0.0, 0.5};
  vp.lookAt = {1.0, 0.0, 0.5};
  vpSceneRenderOptions opt;
  opt.drawFloor = opt.drawShadows = opt.drawFrames = opt.drawLegend = opt.drawText = false;
  opt.depthFade = 0.0;  // so the colour of an object does not depend on what else is in the scene
  const vpSceneRenderer renderer(vp, opt);
  auto capsuleAt = [](double x) {
    // link 0 (dark grey): clearly unlike both the board and the light background it is blended with
    return vpSnapshotCapsule{{x, -0.15, 0.5}, {x, 0.15, 0.5}, 0.06, 0};
  };
  vpSceneSnapshot board;
  board.targetCorners = {{{1.0, -0.5, 0.0}, {1.0, 0.5, 0.0}, {1.0, 0.5, 1.0}, {1.0, -0.5, 1.0}}};
  vpSceneSnapshot nearScene = board, nearAlone, farScene = board, farAlone;
  nearScene.capsules = nearAlone.capsules = {capsuleAt(0.3)};
  farScene.capsules = farAlone.capsules = {capsuleAt(1.4)};

  const auto centre = renderer.project({0.3, 0.0, 0.5});
  ASSERT_TRUE(centre.has_value());
  EXPECT_NEAR(centre->x, 480.0, 1e-9);
  EXPECT_NEAR(centre->y, 360.0, 1e-9);
  // The image centre is an interior pixel of both capsules (their projected radii are > 20 px)
  // and of a board cell (8 x 8 cells: the centre pixel lies on a grid line, so shift it a bit;
  // downwards, away from the highlight stripe on the lit upper side of the tubes).
  const cv::Point c(490, 368);
  const cv::Vec3b boardOnly = renderer.render(board).at<cv::Vec3b>(c);
  const cv::Vec3b nearWith = renderer.render(nearScene).at<cv::Vec3b>(c);
  const cv::Vec3b nearNo = renderer.render(nearAlone).at<cv::Vec3b>(c);
  const cv::Vec3b farWith = renderer.render(farScene).at<cv::Vec3b>(c);
  const cv::Vec3b farNo = renderer.render(farAlone).at<cv::Vec3b>(c);
  // The near capsule is opaque and drawn after the board: exactly its own colour.
  EXPECT_LE(maxChannelDiff(nearWith, nearNo), 1);
  EXPECT_GT(maxChannelDiff(nearWith, boardOnly), 40);
  // The far capsule is behind the semi-transparent board: the board is blended over it.
  EXPECT_GT(maxChannelDiff(farWith, farNo), 40);
  EXPECT_GT(maxChannelDiff(farWith, boardOnly), 10);  // ...yet it shows through
}

TEST(SceneRenderer, ProjectionAgreesWithCameraPose)
{
  const vpSceneRenderer renderer;
  const vpHomogeneousMatrix cMf = renderer.cMf();
  const double f = 0.5 * renderer.viewpoint().height / std::tan(0.5 * renderer.viewpoint().fovY);
  const V3 pts[3] = {{0.2, -0.1, 0.3}, {0.7, 0.3, 0.75}, {-0.4, 0.5, 0.0}};
  for (const auto &p : pts) {
    vpColVector fp(4, 1.0);
    for (unsigned i = 0; i < 3; ++i) fp[i] = p[i];
    const vpColVector cp = cMf * fp;
    const auto px = renderer.project(p);
    ASSERT_TRUE(px.has_value());
    EXPECT_NEAR(px->x, 480.0 + f * cp[0] / cp[2], 1e-9);
    EXPECT_NEAR(px->y, 360.0 + f * cp[1] / cp[2], 1e-9);
  }
  // The look-at point projects at the image centre; the eye's back is not projected.
  const auto c = renderer.project(renderer.viewpoint().lookAt);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->x, 480.0, 1e-9);
  EXPECT_NEAR(c->y, 360.0, 1e-9);
  const V3 eye = renderer.viewpoint().eyePosition();
  const V3 behind = {2 * eye[0] - 0.4, 2 * eye[1], 2 * eye[2] - 0.4};
  EXPECT_FALSE(renderer.project(behind).has_value());
  // Up (z_0) points up in the image: a point above lookAt has a smaller row.
  const auto above = renderer.project({0.4, 0.0, 0.6});
  ASSERT_TRUE(above.has_value());
  EXPECT_LT(above->y, c->y);
}

TEST(SceneRenderer, GeometryBehindOrThroughTheCameraIsClipped)
{
  vpSceneViewpoint vp;
  vp.eye = V3{0.0, -1.0, 0.5};
  vp.lookAt = {0.0, 0.0, 0.5};
  const vpSceneRenderer renderer(vp);
  vpSceneSnapshot s = syntheticScene();
  s.capsules.push_back({{0.0, -3.0, 0.5}, {0.0, 0.5, 0.5}, 0.05, 1});  // passes through the eye
  s.targetCorners = {{{-1, -3, 0}, {1, -3, 0}, {1, 1, 1}, {-1, 1, 1}}};  // straddles the camera
  s.rays.push_back({{0.0, -2.0, 0.5}, {0, 1, 0}, 3.0, std::nullopt});
  s.capsules.push_back({{NAN, 0, 0}, {0, 0, 1}, 0.05, 1});  // skipped, not drawn
  cv::Mat img;
  ASSERT_NO_THROW(img = renderer.render(s));
  EXPECT_EQ(img.cols, 960);
  // The straddling board's plane z = (y + 3) / 4 passes through the eye (0, -1, 0.5): the board is
  // seen edge-on, as the image row where its plane meets the image, 360 - f / 4. Whatever it
  // changes (its cells in front of the camera, clipped at the near plane) lies on that row: a cell
  // behind the camera projected through it would land elsewhere.
  vpSceneSnapshot noBoard = s;
  noBoard.targetCorners = {};
  const cv::Mat without = renderer.render(noBoard);
  const double f = 0.5 * vp.height / std::tan(0.5 * vp.fovY);
  const double row = 360.0 - f / 4.0;
  int onRow = 0, offRow = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x)
      if (maxChannelDiff(img.at<cv::Vec3b>(y, x), without.at<cv::Vec3b>(y, x)) > 0) (std::fabs(y - row) <= 3.0 ? onRow : offRow)++;
  EXPECT_GT(onRow, 20) << "the board's edge-on line is drawn";
  EXPECT_EQ(offRow, 0) << "board pixels away from its edge-on line (row " << row << ")";
  // The capsule with a NaN end point draws nothing: the image is the one without it.
  vpSceneSnapshot noNaN = s;
  noNaN.capsules.pop_back();
  EXPECT_EQ(changedPixels(renderer.render(noNaN), img, 0), 0);
}

TEST(SceneRenderer, BadViewpointThrowsNamingTheField)
{
  auto expectThrow = [](const vpSceneViewpoint &vp, const std::string &word) {
    try {
      vpSceneRenderer r(vp);
      ADD_FAILURE() << "no exception, expected one naming " << word;
    } catch (const vpProximityException &e) {
      EXPECT_NE(std::string(e.getMessage()).find(word), std::string::npos) << e.getMessage();
    }
  };
  vpSceneViewpoint vp;
  vp.width = 0;
  expectThrow(vp, "width");
  vp = vpSceneViewpoint();
  vp.fovY = 0.0;
  expectThrow(vp, "fovY");
  vp = vpSceneViewpoint();
  vp.distance = -1.0;
  expectThrow(vp, "distance");
  vp = vpSceneViewpoint();
  vp.eye = vp.lookAt;
  expectThrow(vp, "eye");
  vp = vpSceneViewpoint();
  vp.eye = V3{0.4, 0.0, 2.0};  // straight above lookAt, with up = z_0
  expectThrow(vp, "up");
  vpSceneRenderOptions opt;
  opt.boardAlpha = 1.5;
  EXPECT_THROW(vpSceneRenderer(vpSceneViewpoint(), opt), vpProximityException);
}

TEST(SceneVideoWriter, WritesFramesReadableByVideoCapture)
{
  vpSceneVideoWriter video;
  const std::string path = tempPath("render.avi");
  std::remove(path.c_str());
  if (!video.open(path, 10.0, cv::Size(320, 240))) GTEST_SKIP() << "video writer unavailable: " << video.lastError();
  vpSceneSnapshot s = syntheticScene();
  for (int k = 0; k < 5; ++k) {
    s.time = 0.1 * k;
    s.capsules[3].p1[1] = 0.03 * k;
    video.add(s);
  }
  EXPECT_EQ(video.frameCount(), 5);
  video.close();
  cv::VideoCapture cap(path);
  ASSERT_TRUE(cap.isOpened()) << "cannot read back " << path;
  int frames = 0;
  cv::Mat frame;
  while (cap.read(frame)) {
    EXPECT_EQ(frame.cols, 320);
    EXPECT_EQ(frame.rows, 240);
    ++frames;
  }
  EXPECT_EQ(frames, 5);
  std::remove(path.c_str());
}

/* A symbolic link at an output's name is refused and never followed: a PNG written onto a link, a
   video opened onto one, and a video whose name becomes a link while it is being written (planted
   between open() and finish()) all fail with a message naming the link; the link and the file it
   points to stay as they were, and no temporary is left in the folder. */
TEST(SceneVideoWriter, LinksAtTheOutputNameAreRefusedNeverFollowed)
{
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(testing::TempDir()) / ("vpprox_links_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path precious = dir / "precious.txt";
  std::ofstream(precious) << "keep me\n";
  auto bytes = [](const fs::path &f) {
    std::ifstream in(f, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  auto expectUntouched = [&](const fs::path &link, const std::string &error) {
    EXPECT_NE(error.find("symbolic link"), std::string::npos) << error;
    EXPECT_NE(error.find(link.string()), std::string::npos) << error;
    EXPECT_TRUE(fs::is_symlink(link)) << link;
    EXPECT_EQ(bytes(precious), "keep me\n");
    std::size_t entries = 0;
    for ([[maybe_unused]] const fs::directory_entry &e : fs::directory_iterator(dir)) ++entries;
    EXPECT_EQ(entries, 3u) << "a temporary left beside the links";  // precious.txt and the two links
  };
  const vpSceneRenderer renderer;
  const fs::path png = dir / "snapshot.png";
  fs::create_symlink(precious, png);
  EXPECT_FALSE(renderer.writePng(syntheticScene(), png.string()));
  const fs::path avi = dir / "video.avi";
  {
    vpSceneVideoWriter video;
    if (!video.open(avi.string(), 10.0, cv::Size(320, 240))) GTEST_SKIP() << "video writer unavailable: " << video.lastError();
    video.add(syntheticScene());
    fs::create_symlink(precious, avi);  // planted while the video is being written
    EXPECT_FALSE(video.finish());
    expectUntouched(avi, video.lastError());
    vpSceneVideoWriter again;
    EXPECT_FALSE(again.open(avi.string(), 10.0, cv::Size(320, 240)));
    expectUntouched(avi, again.lastError());
  }
  expectUntouched(png, renderer.lastError());
  fs::remove_all(dir);
}

TEST(SceneVideoWriter, RejectsBadArgumentsWithAMessage)
{
  vpSceneVideoWriter video;
  EXPECT_FALSE(video.open(tempPath("x.mkv"), 10.0, cv::Size(320, 240)));
  EXPECT_NE(video.lastError().find(".avi"), std::string::npos) << video.lastError();
  EXPECT_FALSE(video.open(tempPath("x.avi"), 0.0, cv::Size(320, 240)));
  EXPECT_NE(video.lastError().find("fps"), std::string::npos) << video.lastError();
  EXPECT_FALSE(video.open(tempPath("x.avi"), 10.0, cv::Size(321, 240)));
  EXPECT_NE(video.lastError().find("321"), std::string::npos) << video.lastError();
  EXPECT_FALSE(video.isOpened());
  EXPECT_THROW(video.add(syntheticScene()), vpProximityException);
}
