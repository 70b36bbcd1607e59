// SPDX-License-Identifier: GPL-2.0-or-later
// Headless painter's-algorithm renderer of a vpSceneSnapshot (issue 6, point 1).
#include <visp_proximity/sim/vpSceneRenderer.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <visp_proximity/vpProximityException.h>

namespace
{
using V3 = std::array<double, 3>;

V3 sub(const V3 &a, const V3 &b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 add(const V3 &a, const V3 &b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
V3 mul(const V3 &a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const V3 &a, const V3 &b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 cross(const V3 &a, const V3 &b)
{
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const V3 &a) { return std::sqrt(dot(a, a)); }
V3 lerp(const V3 &a, const V3 &b, double t) { return add(a, mul(sub(b, a), t)); }
bool finite3(const V3 &a) { return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]); }

cv::Scalar mix(const cv::Scalar &a, const cv::Scalar &b, double t)
{
  return cv::Scalar(a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t);
}

// Fixed-point coordinates for OpenCV's sub-pixel drawing (shift bits).
constexpr int kShift = 4;
constexpr double kScale = 1 << kShift;
constexpr double kClampPx = 1e6;  // keeps shifted coordinates inside int range
cv::Point fx(const cv::Point2d &p)
{
  const double x = std::clamp(p.x, -kClampPx, kClampPx), y = std::clamp(p.y, -kClampPx, kClampPx);
  return cv::Point(static_cast<int>(std::lround(x * kScale)), static_cast<int>(std::lround(y * kScale)));
}
int fr(double r) { return std::max(1, static_cast<int>(std::lround(std::min(r, kClampPx) * kScale))); }

// Near clipping plane of the camera (m, along the optical axis).
constexpr double kNear = 0.02;

struct Prim {
  enum class Kind { Piece, Poly, Line, Dot };
  Kind kind{Kind::Line};
  double depth{0.0};  // distance eye - primitive centre (m), sort key (far first)
  cv::Point2d a, b;   // Piece: end centres, Line: ends, Dot: centre (px)
  double ra{0.0}, rb{0.0};  // Piece: projected end radii, Dot: radius (px)
  std::vector<cv::Point2d> poly;
  std::vector<int> edgeThickness;  // Poly: per side (0 = none)
  cv::Scalar fill, edge;
  double alpha{1.0};
  int thickness{1};
  bool capA{false}, capB{false};
  bool fog{false};
  double shade{1.0};  // Piece: lighting factor in [0, 1]
};

void validate(const vpSceneViewpoint &v, const vpSceneRenderOptions &o)
{
  auto fail = [](const std::string &what) {
    throw vpProximityException(vpProximityException::badParameter, "vpSceneRenderer: " + what);
  };
  auto range = [&](const char *name, double value, double lo, double hi, bool openLo) {
    if (!std::isfinite(value) || value > hi || value < lo || (openLo && value == lo)) {
      std::ostringstream os;
      os << name << " = " << value << " out of range " << (openLo ? "(" : "[") << lo << ", " << hi << "]";
      fail(os.str());
    }
  };
  range("viewpoint.width", v.width, 16, 8192, false);
  range("viewpoint.height", v.height, 16, 8192, false);
  range("viewpoint.fovY (rad)", v.fovY, 0.0, 3.0, true);
  if (!finite3(v.lookAt) || !finite3(v.up) || (v.eye && !finite3(*v.eye)))
    fail("viewpoint.lookAt, up and eye must be finite");
  if (!v.eye) {
    range("viewpoint.distance (m)", v.distance, 0.0, 1e4, true);
    range("viewpoint.azimuth (rad)", v.azimuth, -100.0, 100.0, false);
    range("viewpoint.elevation (rad)", v.elevation, -M_PI / 2, M_PI / 2, false);
  }
  range("options.pieceLength (m)", o.pieceLength, 1e-3, 10.0, false);
  range("options.boardCells", o.boardCells, 1, 64, false);
  range("options.boardAlpha", o.boardAlpha, 0.0, 1.0, false);
  range("options.frameAxisLength0 (m)", o.frameAxisLength0, 0.0, 10.0, false);
  range("options.frameAxisLengthE (m)", o.frameAxisLengthE, 0.0, 10.0, false);
  range("options.floorHalfSize (m)", o.floorHalfSize, 0.0, 100.0, false);
  range("options.depthFade", o.depthFade, 0.0, 1.0, false);
}

// Sutherland-Hodgman clip of a polygon (camera coordinates) against z >= kNear.
std::vector<V3> clipNear(const std::vector<V3> &in)
{
  std::vector<V3> out;
  for (size_t i = 0; i < in.size(); ++i) {
    const V3 &p = in[i], &q = in[(i + 1) % in.size()];
    const bool pin = p[2] >= kNear, qin = q[2] >= kNear;
    if (pin) out.push_back(p);
    if (pin != qin) out.push_back(lerp(p, q, (kNear - p[2]) / (q[2] - p[2])));
  }
  return out;
}

// Clip a segment (camera coordinates) against z >= kNear; false if entirely behind.
bool clipSegment(V3 &p, V3 &q)
{
  if (p[2] < kNear && q[2] < kNear) return false;
  if (p[2] < kNear) p = lerp(p, q, (kNear - p[2]) / (q[2] - p[2]));
  else if (q[2] < kNear) q = lerp(q, p, (kNear - q[2]) / (p[2] - q[2]));
  return true;
}

void drawAlphaPoly(cv::Mat &img, const std::vector<cv::Point> &pts, const cv::Scalar &colour, double alpha)
{
  if (alpha >= 0.999) {
    cv::fillConvexPoly(img, pts, colour, cv::LINE_AA, kShift);
    return;
  }
  int x0 = INT32_MAX, y0 = INT32_MAX, x1 = INT32_MIN, y1 = INT32_MIN;
  for (const auto &p : pts) {
    x0 = std::min(x0, p.x >> kShift); y0 = std::min(y0, p.y >> kShift);
    x1 = std::max(x1, (p.x >> kShift) + 2); y1 = std::max(y1, (p.y >> kShift) + 2);
  }
  const cv::Rect box = cv::Rect(x0, y0, x1 - x0, y1 - y0) & cv::Rect(0, 0, img.cols, img.rows);
  if (box.area() <= 0) return;
  cv::Mat roi = img(box);
  cv::Mat layer = roi.clone();
  std::vector<cv::Point> local(pts);
  for (auto &p : local) p -= cv::Point(box.x << kShift, box.y << kShift);
  cv::fillConvexPoly(layer, local, colour, cv::LINE_AA, kShift);
  cv::addWeighted(layer, alpha, roi, 1.0 - alpha, 0.0, roi);
}

void drawPiece(cv::Mat &img, const Prim &p, const cv::Point2d &lightImg)
{
  // Pieces of one capsule tile along its axis: quads only, and the end circles at the caps, so
  // that the silhouette lines and the highlight stay continuous from piece to piece.
  const cv::Point2d d = p.b - p.a;
  const double len = std::hypot(d.x, d.y);
  if (p.capA) cv::circle(img, fx(p.a), fr(p.ra), p.fill, cv::FILLED, cv::LINE_AA, kShift);
  if (p.capB) cv::circle(img, fx(p.b), fr(p.rb), p.fill, cv::FILLED, cv::LINE_AA, kShift);
  if (len < 0.5) {  // seen along its axis: a disc
    const double r = std::max(p.ra, p.rb);
    cv::circle(img, fx(p.a), fr(r), p.fill, cv::FILLED, cv::LINE_AA, kShift);
    if (p.capA || p.capB) cv::circle(img, fx(p.a), fr(r), p.edge, 1, cv::LINE_AA, kShift);
    return;
  }
  const cv::Point2d u = d / len;
  const cv::Point2d n(-u.y, u.x);
  // Overlap neighbouring pieces by ~1 px to hide anti-aliasing seams between them.
  const cv::Point2d a = p.capA ? p.a : p.a - u * 0.8, b = p.capB ? p.b : p.b + u * 0.8;
  const std::vector<cv::Point> quad = {fx(a + n * p.ra), fx(b + n * p.rb), fx(b - n * p.rb), fx(a - n * p.ra)};
  cv::fillConvexPoly(img, quad, p.fill, cv::LINE_AA, kShift);
  // Highlight stripe on the lit side of the tube, then the dark silhouette.
  const double side = (n.dot(lightImg) >= 0.0) ? 1.0 : -1.0;
  const double rmin = std::min(p.ra, p.rb);
  if (rmin > 2.0) {
    const cv::Scalar hl = mix(p.fill, cv::Scalar(255, 255, 255), 0.2 + 0.3 * p.shade);
    const int th = std::max(1, static_cast<int>(std::lround(0.3 * rmin)));
    const cv::Point2d ha = p.capA ? p.a + u * (0.3 * p.ra) : a, hb = p.capB ? p.b - u * (0.3 * p.rb) : b;
    cv::line(img, fx(ha + n * (side * 0.45 * p.ra)), fx(hb + n * (side * 0.45 * p.rb)), hl, th, cv::LINE_AA, kShift);
  }
  cv::line(img, quad[0], quad[1], p.edge, 1, cv::LINE_AA, kShift);
  cv::line(img, quad[2], quad[3], p.edge, 1, cv::LINE_AA, kShift);
  const double ang = std::atan2(u.y, u.x) * 180.0 / M_PI;
  if (p.capA)
    cv::ellipse(img, fx(p.a), cv::Size(fr(p.ra), fr(p.ra)), ang, 90.0, 270.0, p.edge, 1, cv::LINE_AA, kShift);
  if (p.capB)
    cv::ellipse(img, fx(p.b), cv::Size(fr(p.rb), fr(p.rb)), ang, -90.0, 90.0, p.edge, 1, cv::LINE_AA, kShift);
}

void drawPrim(cv::Mat &img, const Prim &p, const cv::Point2d &lightImg)
{
  switch (p.kind) {
  case Prim::Kind::Piece:
    drawPiece(img, p, lightImg);
    break;
  case Prim::Kind::Poly: {
    std::vector<cv::Point> pts;
    for (const auto &q : p.poly) pts.push_back(fx(q));
    drawAlphaPoly(img, pts, p.fill, p.alpha);
    for (size_t i = 0; i < pts.size(); ++i)
      if (p.edgeThickness[i] > 0)
        cv::line(img, pts[i], pts[(i + 1) % pts.size()], p.edge, p.edgeThickness[i], cv::LINE_AA, kShift);
    break;
  }
  case Prim::Kind::Line:
    cv::line(img, fx(p.a), fx(p.b), p.fill, p.thickness, cv::LINE_AA, kShift);
    break;
  case Prim::Kind::Dot:
    cv::circle(img, fx(p.a), fr(p.ra), p.fill, cv::FILLED, cv::LINE_AA, kShift);
    cv::circle(img, fx(p.a), fr(p.ra), p.edge, 1, cv::LINE_AA, kShift);
    break;
  }
}

void outlinedText(cv::Mat &img, const std::string &text, cv::Point org, double scale, const cv::Scalar &colour,
                  const cv::Scalar &halo)
{
  cv::putText(img, text, org, cv::FONT_HERSHEY_SIMPLEX, scale, halo, 4, cv::LINE_AA);
  cv::putText(img, text, org, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

const cv::Scalar kAxisColour[3] = {cv::Scalar(40, 40, 210), cv::Scalar(30, 150, 30), cv::Scalar(210, 90, 30)};
const cv::Scalar kSensorColour(70, 40, 20);
const cv::Scalar kTextColour(40, 40, 40);
}  // namespace

// ---------------------------------------------------------------------------------------------
std::array<double, 3> vpSceneViewpoint::eyePosition() const
{
  if (eye) return *eye;
  const double c = std::cos(elevation);
  return {lookAt[0] + distance * c * std::cos(azimuth), lookAt[1] + distance * c * std::sin(azimuth),
          lookAt[2] + distance * std::sin(elevation)};
}

cv::Scalar vpSceneRenderer::linkColour(int link)
{
  // A Panda is white with dark joints/flange: alternate light and slightly darker blue-greys so
  // neighbouring links stay distinguishable; base and flange dark.
  static const cv::Scalar palette[9] = {
      cv::Scalar(95, 90, 85),    cv::Scalar(232, 226, 220), cv::Scalar(196, 186, 176),
      cv::Scalar(232, 226, 220), cv::Scalar(196, 186, 176), cv::Scalar(232, 226, 220),
      cv::Scalar(196, 186, 176), cv::Scalar(150, 140, 130), cv::Scalar(80, 75, 70)};
  const int i = ((link % 9) + 9) % 9;
  return palette[i];
}
cv::Scalar vpSceneRenderer::boardColour() { return cv::Scalar(120, 200, 238); }   // light wood / yellow
cv::Scalar vpSceneRenderer::hitRayColour() { return cv::Scalar(170, 150, 0); }    // teal
cv::Scalar vpSceneRenderer::missedRayColour() { return cv::Scalar(90, 20, 225); } // crimson

vpSceneRenderer::vpSceneRenderer(const vpSceneViewpoint &viewpoint, const vpSceneRenderOptions &options)
  : m_viewpoint(viewpoint), m_options(options)
{
  validate(m_viewpoint, m_options);
  updateCamera();
}

void vpSceneRenderer::setViewpoint(const vpSceneViewpoint &viewpoint)
{
  validate(viewpoint, m_options);
  const vpSceneViewpoint old = m_viewpoint;
  m_viewpoint = viewpoint;
  try {
    updateCamera();
  } catch (...) {
    m_viewpoint = old;
    updateCamera();
    throw;
  }
}

void vpSceneRenderer::updateCamera()
{
  const V3 eye = m_viewpoint.eyePosition();
  const V3 f = sub(m_viewpoint.lookAt, eye);
  const double fn = norm(f);
  if (fn < 1e-9)
    throw vpProximityException(vpProximityException::badParameter,
                               "vpSceneRenderer: viewpoint eye coincides with lookAt (distance < 1e-9 m)");
  const V3 fw = mul(f, 1.0 / fn);
  const V3 r = cross(fw, m_viewpoint.up);
  const double rn = norm(r);
  if (rn < 1e-6 * std::max(1.0, norm(m_viewpoint.up)))
    throw vpProximityException(vpProximityException::badParameter,
                               "vpSceneRenderer: viewpoint up is zero or parallel to the viewing direction");
  m_eye = eye;
  m_forward = fw;
  m_right = mul(r, 1.0 / rn);
  m_down = cross(m_forward, m_right);
  m_focal = 0.5 * m_viewpoint.height / std::tan(0.5 * m_viewpoint.fovY);
}

vpHomogeneousMatrix vpSceneRenderer::cMf() const
{
  vpHomogeneousMatrix M;
  const V3 *rows[3] = {&m_right, &m_down, &m_forward};
  for (unsigned i = 0; i < 3; ++i) {
    for (unsigned j = 0; j < 3; ++j) M[i][j] = (*rows[i])[j];
    M[i][3] = -dot(*rows[i], m_eye);
  }
  return M;
}

std::optional<cv::Point2d> vpSceneRenderer::project(const std::array<double, 3> &f_p) const
{
  const V3 d = sub(f_p, m_eye);
  const double z = dot(d, m_forward);
  if (!(z >= kNear)) return std::nullopt;
  return cv::Point2d(0.5 * m_viewpoint.width + m_focal * dot(d, m_right) / z,
                     0.5 * m_viewpoint.height + m_focal * dot(d, m_down) / z);
}

cv::Mat vpSceneRenderer::render(const vpSceneSnapshot &s) const
{
  const vpSceneViewpoint &vp = m_viewpoint;
  const vpSceneRenderOptions &opt = m_options;
  cv::Mat img(vp.height, vp.width, CV_8UC3, vp.background);

  auto toCam = [&](const V3 &p) -> V3 {
    const V3 d = sub(p, m_eye);
    return {dot(d, m_right), dot(d, m_down), dot(d, m_forward)};
  };
  auto camToPx = [&](const V3 &c) {
    return cv::Point2d(0.5 * vp.width + m_focal * c[0] / c[2], 0.5 * vp.height + m_focal * c[1] / c[2]);
  };
  auto dist = [&](const V3 &p) { return norm(sub(p, m_eye)); };

  // Light in F_0: from above, slightly behind and left of the camera.
  V3 light = add(add(mul(m_forward, -0.45), mul(V3{0, 0, 1}, 0.8)), mul(m_right, -0.35));
  light = mul(light, 1.0 / norm(light));
  cv::Point2d lightImg(dot(light, m_right), dot(light, m_down));
  if (std::hypot(lightImg.x, lightImg.y) > 1e-9) lightImg /= std::hypot(lightImg.x, lightImg.y);

  std::vector<Prim> prims;
  auto addLine = [&](const V3 &p, const V3 &q, const cv::Scalar &c, int thickness, double bias) {
    V3 cp = toCam(p), cq = toCam(q);
    if (!clipSegment(cp, cq)) return;
    Prim pr;
    pr.kind = Prim::Kind::Line;
    pr.a = camToPx(cp);
    pr.b = camToPx(cq);
    pr.fill = c;
    pr.thickness = thickness;
    pr.depth = dist(lerp(p, q, 0.5)) + bias;
    prims.push_back(pr);
  };
  auto addDot = [&](const V3 &p, double radiusPx, const cv::Scalar &c, const cv::Scalar &e, double bias) {
    const V3 cp = toCam(p);
    if (cp[2] < kNear) return;
    Prim pr;
    pr.kind = Prim::Kind::Dot;
    pr.a = camToPx(cp);
    pr.ra = radiusPx;
    pr.fill = c;
    pr.edge = e;
    pr.depth = dist(p) + bias;
    prims.push_back(pr);
  };

  // --- capsules -> short shaded pieces (and their floor shadows) ---
  struct ShadowPiece {
    cv::Point2d a, b;
    double ra, rb;
  };
  std::vector<ShadowPiece> shadows;
  const bool eyeAboveFloor = m_eye[2] > 0.0;
  for (const auto &c : s.capsules) {
    if (!finite3(c.p0) || !finite3(c.p1) || !std::isfinite(c.radius) || c.radius <= 0.0) continue;
    const V3 axis = sub(c.p1, c.p0);
    const double len = norm(axis);
    const int n = std::max(1, static_cast<int>(std::ceil(len / opt.pieceLength)));
    const double ca = len > 1e-12 ? dot(axis, light) / len : 0.0;
    const double shade = std::sqrt(std::max(0.0, 1.0 - ca * ca));  // 1: axis across the light
    const cv::Scalar base = linkColour(c.link);
    for (int k = 0; k < n; ++k) {
      const V3 A = lerp(c.p0, c.p1, double(k) / n), B = lerp(c.p0, c.p1, double(k + 1) / n);
      const V3 cA = toCam(A), cB = toCam(B);
      if (cA[2] < kNear + c.radius || cB[2] < kNear + c.radius) continue;  // behind / through the camera
      Prim pr;
      pr.kind = Prim::Kind::Piece;
      pr.a = camToPx(cA);
      pr.b = camToPx(cB);
      pr.ra = m_focal * c.radius / cA[2];
      pr.rb = m_focal * c.radius / cB[2];
      pr.shade = shade;
      pr.fill = base * (0.62 + 0.38 * shade);
      pr.edge = base * 0.38;
      pr.capA = (k == 0);
      pr.capB = (k == n - 1);
      pr.fog = true;
      pr.depth = dist(lerp(A, B, 0.5));
      prims.push_back(pr);
      if (opt.drawShadows && eyeAboveFloor) {
        const V3 sA{A[0], A[1], 0.0}, sB{B[0], B[1], 0.0};
        const V3 csA = toCam(sA), csB = toCam(sB);
        if (csA[2] >= kNear + c.radius && csB[2] >= kNear + c.radius)
          shadows.push_back({camToPx(csA), camToPx(csB), m_focal * c.radius / csA[2], m_focal * c.radius / csB[2]});
      }
    }
  }

  // --- target board -> grid cells ---
  const auto &tc = s.targetCorners;
  const bool boardFinite = finite3(tc[0]) && finite3(tc[1]) && finite3(tc[2]) && finite3(tc[3]);
  const V3 boardNormal = boardFinite ? cross(sub(tc[2], tc[0]), sub(tc[3], tc[1])) : V3{0, 0, 0};
  if (boardFinite && norm(boardNormal) * 0.5 > 1e-8) {
    const V3 nb = mul(boardNormal, 1.0 / norm(boardNormal));
    const V3 centre = mul(add(add(tc[0], tc[1]), add(tc[2], tc[3])), 0.25);
    const V3 toEye = sub(m_eye, centre);
    const double facing = std::abs(dot(nb, toEye)) / std::max(1e-12, norm(toEye));
    const cv::Scalar fill = boardColour() * (0.8 + 0.2 * facing);
    const cv::Scalar edge = boardColour() * 0.55;
    const int N = opt.boardCells;
    auto P = [&](double u, double v) {
      return add(add(mul(tc[0], (1 - u) * (1 - v)), mul(tc[1], u * (1 - v))), add(mul(tc[2], u * v), mul(tc[3], (1 - u) * v)));
    };
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) {
        const double u0 = double(i) / N, u1 = double(i + 1) / N, v0 = double(j) / N, v1 = double(j + 1) / N;
        const std::vector<V3> cell = {P(u0, v0), P(u1, v0), P(u1, v1), P(u0, v1)};
        // Side k joins vertex k and k+1: thick on the board's border, thin inside (the grid).
        const int side[4] = {j == 0 ? 2 : 1, i == N - 1 ? 2 : 1, j == N - 1 ? 2 : 1, i == 0 ? 2 : 1};
        std::vector<V3> cam;
        for (const auto &p : cell) cam.push_back(toCam(p));
        const bool allIn = std::all_of(cam.begin(), cam.end(), [](const V3 &c) { return c[2] >= kNear; });
        Prim pr;
        pr.kind = Prim::Kind::Poly;
        if (allIn) {
          for (const auto &c : cam) pr.poly.push_back(camToPx(c));
          pr.edgeThickness.assign(side, side + 4);
        } else {
          const std::vector<V3> clipped = clipNear(cam);
          if (clipped.size() < 3) continue;
          for (const auto &c : clipped) pr.poly.push_back(camToPx(c));
          pr.edgeThickness.assign(clipped.size(), 1);
        }
        pr.fill = fill;
        pr.edge = edge;
        pr.alpha = opt.boardAlpha;
        pr.fog = true;
        pr.depth = dist(mul(add(add(cell[0], cell[1]), add(cell[2], cell[3])), 0.25));
        prims.push_back(pr);
      }
  }

  // --- sensor rays ---
  int hits = 0, validRays = 0;
  for (const auto &r : s.rays) {
    if (!finite3(r.origin) || !finite3(r.direction) || norm(r.direction) < 1e-12) continue;
    ++validRays;
    const V3 dir = mul(r.direction, 1.0 / norm(r.direction));
    const bool hit = r.hit.has_value() && finite3(*r.hit);
    addDot(r.origin, 3.0, kSensorColour, kSensorColour, -0.005);
    V3 end = r.origin;
    if (hit) {
      ++hits;
      end = *r.hit;
    } else if (std::isfinite(r.maxRange) && r.maxRange > 0.0) {
      end = add(r.origin, mul(dir, r.maxRange));
    }
    const double len = norm(sub(end, r.origin));
    if (len <= 0.0) continue;
    if (hit) {
      const int n = std::max(1, static_cast<int>(std::ceil(len / opt.pieceLength)));
      for (int k = 0; k < n; ++k)
        addLine(lerp(r.origin, end, double(k) / n), lerp(r.origin, end, double(k + 1) / n), hitRayColour(), 2, 0.0);
      // Slight bias towards the camera: the dot lies on the board and must not be hidden by its cell.
      addDot(end, 4.0, hitRayColour(), hitRayColour() * 0.5, -0.02);
    } else {
      const double dash = 0.015;  // m; dash and gap of a missed ray
      const int n = std::max(1, static_cast<int>(std::ceil(len / dash)));
      for (int k = 0; k < n; k += 2)
        addLine(lerp(r.origin, end, double(k) / n), lerp(r.origin, end, double(k + 1) / n), missedRayColour(), 2, 0.0);
    }
  }

  // --- frames F_0 and F_E ---
  struct Label {
    V3 at;
    std::string text;
  };
  std::vector<Label> labels;
  struct Overlay {
    V3 a, b;
    cv::Scalar c;
  };
  std::vector<Overlay> axisOverlay;  // drawn thin on top: frames sit inside the links
  if (opt.drawFrames) {
    auto addFrame = [&](const V3 &o, const V3 axes[3], double length, int thickness, const std::string &name) {
      if (!finite3(o) || length <= 0.0) return;
      for (int a = 0; a < 3; ++a) {
        if (!finite3(axes[a])) return;
        const V3 tip = add(o, mul(axes[a], length));
        axisOverlay.push_back({o, tip, kAxisColour[a]});
        const int n = std::max(1, static_cast<int>(std::ceil(length / opt.pieceLength)));
        for (int k = 0; k < n; ++k)
          addLine(lerp(o, tip, double(k) / n), lerp(o, tip, double(k + 1) / n), kAxisColour[a], thickness, -0.002);
      }
      labels.push_back({o, name});
    };
    const V3 I[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    addFrame({0, 0, 0}, I, opt.frameAxisLength0, 3, "F_0");
    const vpHomogeneousMatrix &M = s.fMe;
    const V3 E[3] = {{M[0][0], M[1][0], M[2][0]}, {M[0][1], M[1][1], M[2][1]}, {M[0][2], M[1][2], M[2][2]}};
    addFrame({M[0][3], M[1][3], M[2][3]}, E, opt.frameAxisLengthE, 2, "F_E");
  }

  // --- floor grid and shadows: below everything, drawn first ---
  if (opt.drawFloor && eyeAboveFloor && opt.floorHalfSize > 0.0) {
    const double h = opt.floorHalfSize, step = 0.1;
    const int m = static_cast<int>(std::floor(h / step + 1e-9));
    for (int k = -m; k <= m; ++k) {
      const double t = k * step;
      const cv::Scalar c = mix(vp.background, cv::Scalar(120, 120, 120), k == 0 ? 0.45 : 0.22);
      const V3 seg[2][2] = {{{t, -h, 0}, {t, h, 0}}, {{-h, t, 0}, {h, t, 0}}};
      for (const auto &sg : seg) {
        V3 a = toCam(sg[0]), b = toCam(sg[1]);
        if (clipSegment(a, b)) cv::line(img, fx(camToPx(a)), fx(camToPx(b)), c, 1, cv::LINE_AA, kShift);
      }
    }
  }
  if (!shadows.empty()) {
    cv::Mat mask(img.size(), CV_8UC1, cv::Scalar(0));
    for (const auto &sp : shadows) {
      cv::circle(mask, fx(sp.a), fr(sp.ra), cv::Scalar(255), cv::FILLED, cv::LINE_AA, kShift);
      cv::circle(mask, fx(sp.b), fr(sp.rb), cv::Scalar(255), cv::FILLED, cv::LINE_AA, kShift);
      const cv::Point2d d = sp.b - sp.a;
      const double len = std::hypot(d.x, d.y);
      if (len > 0.5) {
        const cv::Point2d nn(-d.y / len, d.x / len);
        const std::vector<cv::Point> q = {fx(sp.a + nn * sp.ra), fx(sp.b + nn * sp.rb), fx(sp.b - nn * sp.rb), fx(sp.a - nn * sp.ra)};
        cv::fillConvexPoly(mask, q, cv::Scalar(255), cv::LINE_AA, kShift);
      }
    }
    const double strength = 0.16 / 255.0;
    for (int y = 0; y < img.rows; ++y) {
      cv::Vec3b *row = img.ptr<cv::Vec3b>(y);
      const uchar *mr = mask.ptr<uchar>(y);
      for (int x = 0; x < img.cols; ++x)
        if (mr[x]) {
          const double f = 1.0 - strength * mr[x];
          for (int ch = 0; ch < 3; ++ch) row[x][ch] = cv::saturate_cast<uchar>(row[x][ch] * f);
        }
    }
  }

  // --- painter's algorithm: far to near, with a mild depth fade of the surfaces ---
  std::stable_sort(prims.begin(), prims.end(), [](const Prim &a, const Prim &b) { return a.depth > b.depth; });
  if (!prims.empty()) {
    const double dmax = prims.front().depth, dmin = prims.back().depth;
    const double span = std::max(1e-9, dmax - dmin);
    for (auto &p : prims) {
      if (p.fog && opt.depthFade > 0.0) {
        const double t = opt.depthFade * (p.depth - dmin) / span;
        p.fill = mix(p.fill, vp.background, t);
        p.edge = mix(p.edge, vp.background, t);
      }
      drawPrim(img, p, lightImg);
    }
  }

  // --- axes overlay, labels, legend, text (always on top) ---
  for (const auto &ov : axisOverlay) {
    V3 a = toCam(ov.a), b = toCam(ov.b);
    if (clipSegment(a, b)) cv::line(img, fx(camToPx(a)), fx(camToPx(b)), ov.c, 1, cv::LINE_AA, kShift);
  }
  const cv::Scalar halo = vp.background;
  for (const auto &l : labels) {
    if (auto px = project(l.at)) {
      const cv::Point org(static_cast<int>(std::lround(std::clamp(px->x, -1e4, 1e4))) + 6,
                          static_cast<int>(std::lround(std::clamp(px->y, -1e4, 1e4))) + 18);
      outlinedText(img, l.text, org, 0.55, kTextColour, halo);
    }
  }
  if (opt.drawLegend) {
    const int x0 = 10, y0 = 10, w = 200, rowH = 22, rows = 6;
    const cv::Rect box(x0, y0, w, rows * rowH + 10);
    const cv::Rect clipped = box & cv::Rect(0, 0, img.cols, img.rows);
    if (clipped.area() > 0) {
      cv::Mat roi = img(clipped);
      cv::Mat white(roi.size(), roi.type(), cv::Scalar(255, 255, 255));
      cv::addWeighted(white, 0.75, roi, 0.25, 0.0, roi);
      cv::rectangle(img, box, cv::Scalar(170, 170, 170), 1, cv::LINE_AA);
    }
    auto rowY = [&](int r) { return y0 + 5 + r * rowH + rowH / 2; };
    auto text = [&](int r, const std::string &t) {
      cv::putText(img, t, cv::Point(x0 + 52, rowY(r) + 5), cv::FONT_HERSHEY_SIMPLEX, 0.45, kTextColour, 1, cv::LINE_AA);
    };
    const int sx = x0 + 10, ex = x0 + 42;
    // arm
    const cv::Scalar lc = linkColour(1);
    cv::line(img, {sx + 4, rowY(0)}, {ex - 4, rowY(0)}, lc * 0.38, 10, cv::LINE_AA);
    cv::line(img, {sx + 4, rowY(0)}, {ex - 4, rowY(0)}, lc * 0.9, 8, cv::LINE_AA);
    text(0, "arm (capsules)");
    cv::rectangle(img, {sx, rowY(1) - 7}, {ex, rowY(1) + 7}, mix(boardColour(), cv::Scalar(255, 255, 255), 1 - opt.boardAlpha), cv::FILLED);
    cv::rectangle(img, {sx, rowY(1) - 7}, {ex, rowY(1) + 7}, boardColour() * 0.55, 1);
    text(1, "target board");
    cv::line(img, {sx, rowY(2)}, {ex, rowY(2)}, hitRayColour(), 2, cv::LINE_AA);
    cv::circle(img, {ex, rowY(2)}, 4, hitRayColour(), cv::FILLED, cv::LINE_AA);
    text(2, "ray, hit");
    for (int k = 0; k < 4; ++k)
      cv::line(img, {sx + 8 * k, rowY(3)}, {sx + 8 * k + 4, rowY(3)}, missedRayColour(), 2, cv::LINE_AA);
    text(3, "ray, missed");
    cv::circle(img, {(sx + ex) / 2, rowY(4)}, 3, kSensorColour, cv::FILLED, cv::LINE_AA);
    text(4, "sensor");
    for (int a = 0; a < 3; ++a)
      cv::line(img, {sx + 11 * a, rowY(5) + 6}, {sx + 11 * a + 8, rowY(5) - 6}, kAxisColour[a], 2, cv::LINE_AA);
    text(5, "axes x y z");
  }
  if (opt.drawText) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "t = %.3f s", std::isfinite(s.time) ? s.time : 0.0);
    const std::string lines[2] = {buf, "rays hit: " + std::to_string(hits) + "/" + std::to_string(validRays)};
    for (int i = 0; i < 2; ++i) {
      int base = 0;
      const cv::Size ts = cv::getTextSize(lines[i], cv::FONT_HERSHEY_SIMPLEX, 0.6, 1, &base);
      outlinedText(img, lines[i], cv::Point(img.cols - ts.width - 12, 28 + 24 * i), 0.6, kTextColour, halo);
    }
  }
  return img;
}

namespace
{
// A temporary beside \p path: ".<name>.tmp.<pid>.<n><ext>" (the extension kept for OpenCV).
std::string tempBeside(const std::string &path, const std::string &ext)
{
  static std::atomic<unsigned> counter{0};
  const std::size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  return dir + "." + name + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++) + ext;
}

// Why \p path may not receive a result (a link or a non-file there), empty when it may.
std::string refusedTarget(const std::string &path)
{
  struct stat st{};
  if (::lstat(path.c_str(), &st) != 0) return "";
  if (S_ISLNK(st.st_mode)) return "'" + path + "' is a symbolic link (output never follows a link)";
  if (!S_ISREG(st.st_mode)) return "'" + path + "' exists and is not a regular file";
  return "";
}

// fsync and close \p fd; the errno of the first failure, 0 when both succeeded.
int syncClose(int fd)
{
  int err = 0;
  if (::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  return err;
}
}  // namespace

bool vpSceneRenderer::writePng(const vpSceneSnapshot &snapshot, const std::string &path) const
{
  // Encoded in memory, written to a temporary in the same folder, synced, renamed: the PNG
  // appears whole or not at all, and a link at its name is refused, never followed.
  m_lastError.clear();
  std::vector<unsigned char> png;
  try {
    const cv::Mat img = render(snapshot);
    if (!cv::imencode(".png", img, png)) {
      m_lastError = "vpSceneRenderer::writePng: cv::imencode failed for '" + path + "'";
      return false;
    }
  } catch (const cv::Exception &e) {
    m_lastError = "vpSceneRenderer::writePng: OpenCV error encoding '" + path + "': " + e.what();
    return false;
  }
  const std::string refused = refusedTarget(path);
  if (!refused.empty()) {
    m_lastError = "cannot write '" + path + "': " + refused;
    return false;
  }
  const std::string temp = tempBeside(path, "");
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0) {
    m_lastError = "cannot write '" + path + "' (temporary '" + temp + "'): " + std::strerror(errno);
    return false;
  }
  std::size_t done = 0;
  int err = 0;
  while (done < png.size() && err == 0) {
    const ssize_t n = ::write(fd, png.data() + done, png.size() - done);
    if (n < 0 && errno != EINTR) err = errno;
    else if (n > 0) done += static_cast<std::size_t>(n);
  }
  const int closeErr = syncClose(fd);
  if (err == 0) err = closeErr;
  if (err == 0 && ::rename(temp.c_str(), path.c_str()) != 0) err = errno;
  if (err != 0) {
    ::unlink(temp.c_str());
    m_lastError = "cannot write '" + path + "': " + std::strerror(err);
    return false;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
vpSceneVideoWriter::vpSceneVideoWriter(const vpSceneRenderer &renderer) : m_renderer(renderer) {}

vpSceneVideoWriter::~vpSceneVideoWriter() { close(); }

bool vpSceneVideoWriter::open(const std::string &path, double fps, const cv::Size &size)
{
  abandon();
  m_lastError.clear();
  m_frames = 0;
  std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : std::string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  int fourcc = 0;
  std::string codec;
  if (ext == ".avi") {
    fourcc = cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
    codec = "MJPG";
  } else if (ext == ".mp4") {
    fourcc = cv::VideoWriter::fourcc('m', 'p', '4', 'v');
    codec = "mp4v";
  } else {
    m_lastError = "vpSceneVideoWriter: video path '" + path + "' must end in .avi (MJPG) or .mp4 (mp4v)";
    return false;
  }
  std::ostringstream desc;
  desc << "'" << path << "' (codec " << codec << ", " << fps << " fps, " << size.width << "x" << size.height << ")";
  if (!std::isfinite(fps) || fps <= 0.0 || fps > 240.0) {
    m_lastError = "vpSceneVideoWriter: fps = " + std::to_string(fps) + " out of range (0, 240] for " + desc.str();
    return false;
  }
  if (size.width < 16 || size.height < 16 || size.width > 8192 || size.height > 8192 || size.width % 2 ||
      size.height % 2) {
    m_lastError = "vpSceneVideoWriter: frame size " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                  " invalid: each side must be even and in [16, 8192]";
    return false;
  }
  vpSceneViewpoint vp = m_renderer.viewpoint();
  vp.width = size.width;
  vp.height = size.height;
  m_renderer.setViewpoint(vp);
  const std::string refused = refusedTarget(path);
  if (!refused.empty()) {
    m_lastError = "vpSceneVideoWriter: cannot write " + desc.str() + ": " + refused;
    return false;
  }
  m_path = path;
  m_temp = tempBeside(path, ext);
  try {
    m_writer.open(m_temp, fourcc, fps, size, true);
  } catch (const cv::Exception &e) {
    m_lastError = "vpSceneVideoWriter: OpenCV error opening " + desc.str() + ": " + e.what();
    abandon();
    return false;
  }
  if (!m_writer.isOpened()) {
    m_lastError = "vpSceneVideoWriter: cv::VideoWriter could not open " + desc.str() +
                  "; check that the directory exists and that OpenCV was built with a video backend";
    abandon();
    return false;
  }
  return true;
}

void vpSceneVideoWriter::add(const vpSceneSnapshot &snapshot)
{
  if (!m_writer.isOpened())
    throw vpProximityException(vpProximityException::badParameter,
                               "vpSceneVideoWriter::add: no video open (call open() first and check its result)");
  m_writer.write(m_renderer.render(snapshot));
  ++m_frames;
}

bool vpSceneVideoWriter::finish()
{
  if (m_temp.empty()) return true;
  if (m_writer.isOpened()) m_writer.release();
  const std::string temp = m_temp, path = m_path;
  m_temp.clear();
  auto failed = [&](const std::string &why) {
    ::unlink(temp.c_str());
    m_lastError = "cannot write '" + path + "': " + why;
    return false;
  };
  // Read back: a file cut short (a full disk: OpenCV does not report its failed writes) has fewer
  // frames, or none that can be read.
  {
    cv::VideoCapture cap(temp);
    const double n = cap.isOpened() ? cap.get(cv::CAP_PROP_FRAME_COUNT) : -1.0;
    if (!cap.isOpened() || static_cast<int>(std::lround(n)) != m_frames)
      return failed("the video '" + temp + "' reads back with " + (cap.isOpened() ? std::to_string(std::lround(n)) : std::string("no")) +
                    " frames of " + std::to_string(m_frames) + " written (a write failed: is the disk full?)");
  }
  const int fd = ::open(temp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return failed(std::strerror(errno));
  if (const int err = syncClose(fd)) return failed(std::strerror(err));
  const std::string refused = refusedTarget(path);
  if (!refused.empty()) return failed(refused);
  if (::rename(temp.c_str(), path.c_str()) != 0) return failed(std::strerror(errno));
  return true;
}

void vpSceneVideoWriter::abandon()
{
  if (m_writer.isOpened()) m_writer.release();
  if (!m_temp.empty()) ::unlink(m_temp.c_str());
  m_temp.clear();
}

void vpSceneVideoWriter::close() { (void)finish(); }
