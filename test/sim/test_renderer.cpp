// Tests of the headless scene renderer and video writer (issue 6, point 3).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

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

int nonBackgroundPixels(const cv::Mat &img, const cv::Scalar &bg)
{
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      if (std::abs(p[0] - bg[0]) + std::abs(p[1] - bg[1]) + std::abs(p[2] - bg[2]) > 30) ++n;
    }
  return n;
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
}  // namespace

TEST(SceneRenderer, ImageHasViewpointSizeAndContent)
{
  const vpSceneRenderer renderer;
  const cv::Mat img = renderer.render(syntheticScene());
  ASSERT_EQ(img.type(), CV_8UC3);
  EXPECT_EQ(img.cols, 960);
  EXPECT_EQ(img.rows, 720);
  // The arm, the board and the floor grid cover far more than 2 % of the image in the default view.
  const int n = nonBackgroundPixels(img, renderer.viewpoint().background);
  EXPECT_GT(n, img.total() / 50) << n << " non-background pixels";
  // An empty snapshot is the background plus floor, legend and text only: much less.
  vpSceneSnapshot empty;
  empty.targetCorners = {};
  const int nEmpty = nonBackgroundPixels(renderer.render(empty), renderer.viewpoint().background);
  EXPECT_LT(nEmpty, n / 2) << nEmpty << " vs " << n;
  // Example image for a human (and the final report).
  EXPECT_TRUE(cv::imwrite(std::string(VPPROX_BINARY_DIR) + "/test_renderer_example.png", img));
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

TEST(SceneRenderer, ImageChangesWhenRobotMoves)
{
  const vpSceneRenderer renderer;
  vpSceneSnapshot s = syntheticScene();
  const cv::Mat before = renderer.render(s);
  // Swing the forearm and flange 0.15 m to the side (and the array and rays with them).
  for (size_t i = 3; i < s.capsules.size(); ++i) {
    s.capsules[i].p1[1] += 0.15;
    if (i > 3) s.capsules[i].p0[1] += 0.15;
  }
  for (auto &r : s.rays) {
    r.origin[1] += 0.15;
    if (r.hit) (*r.hit)[1] += 0.15;
  }
  const cv::Mat after = renderer.render(s);
  // A 5 cm-radius capsule moving 15 cm at ~2.5 m spans tens of pixels: thousands of pixels change.
  const int n = changedPixels(before, after, 30);
  EXPECT_GT(n, 1000) << n << " pixels changed";
  // ...and rendering is deterministic: the same snapshot gives the same image.
  EXPECT_EQ(changedPixels(after, renderer.render(s), 0), 0);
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
  EXPECT_GT(nonBackgroundPixels(img, vp.background), 1000);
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
