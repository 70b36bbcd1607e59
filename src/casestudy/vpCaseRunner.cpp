// One closed-loop run of the case study (Section IV). See vpCaseRunner.h and the README.
#include <casestudy/vpCaseRunner.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include <casestudy/vpClosedLoop.h>

const char *toString(vpCaseLaw law) { return law == vpCaseLaw::classical ? "classical" : "new"; }

const char *toString(vpSimRangeStatus s)
{
  switch (s) {
  case vpSimRangeStatus::Hit: return "hit";
  case vpSimRangeStatus::OutOfRange: return "out of range";
  case vpSimRangeStatus::NoHit: return "no hit";
  }
  return "unknown";
}

// First capsule of the snapshot that touches the board (plane z = 0 of F_T, |x| <= w/2, |y| <= h/2),
// or -1. A segment is closest to a plane at an end point or where it crosses it; the board's edges
// are widened by the radius (conservative by at most a radius at the corners).
int vpCapsuleTouchingBoard(const vpSceneSnapshot &snap, const vpHomogeneousMatrix &tMf, double w, double h)
{
  for (std::size_t c = 0; c < snap.capsules.size(); ++c) {
    const vpSnapshotCapsule &cap = snap.capsules[c];
    double a[3], b[3];
    for (int r = 0; r < 3; ++r) {
      a[r] = tMf[r][3];
      b[r] = tMf[r][3];
      for (int k = 0; k < 3; ++k) {
        a[r] += tMf[r][k] * cap.p0[k];
        b[r] += tMf[r][k] * cap.p1[k];
      }
    }
    auto inside = [&](const double *p, double margin) {
      return std::fabs(p[0]) <= 0.5 * w + margin && std::fabs(p[1]) <= 0.5 * h + margin;
    };
    if ((std::fabs(a[2]) < cap.radius && inside(a, cap.radius)) || (std::fabs(b[2]) < cap.radius && inside(b, cap.radius)))
      return static_cast<int>(c);
    if ((a[2] > 0) != (b[2] > 0)) {  // crosses the plane
      const double s = a[2] / (a[2] - b[2]);
      const double p[3] = {a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]), 0.0};
      if (inside(p, cap.radius)) return static_cast<int>(c);
    }
  }
  return -1;
}

vpRunResult runCase(const vpCaseConfig &cfg, const vpRunSpec &spec)
{
  vpClosedLoop loop(cfg, spec);
  while (loop.step()) {
  }
  return loop.finish();
}

void writeSummary(const std::string &path, const std::vector<vpRunResult> &results)
{
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot open '" + path + "' for writing");
  f << "case,array,law,status,final_error_true_m,time_to_converge_s,min_criterion,min_lambda_min,"
       "initial_error_true_m,t_end_s,steps,message\n";
  char buf[64];
  auto num = [&](double x) {
    std::snprintf(buf, sizeof(buf), "%.9g", x);
    return std::string(buf);
  };
  for (const vpRunResult &r : results) {
    std::string msg = r.message;
    std::replace(msg.begin(), msg.end(), ',', ';');
    std::replace(msg.begin(), msg.end(), '"', '\'');
    f << r.spec.caseId << ',' << r.spec.array << ',' << toString(r.spec.law) << ',' << toString(r.status) << ','
      << num(r.finalErrorTrue) << ',' << (r.timeToConverge ? num(*r.timeToConverge) : std::string()) << ','
      << num(r.minCriterion) << ',' << num(r.minLambdaMin) << ',' << num(r.initialErrorTrue) << ',' << num(r.tEnd)
      << ',' << r.steps << ',' << msg << '\n';
  }
}
