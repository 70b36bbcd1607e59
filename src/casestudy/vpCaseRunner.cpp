// SPDX-License-Identifier: GPL-2.0-or-later
// One closed-loop run of the case study (Section IV). See vpCaseRunner.h and the README.
#include <casestudy/vpCaseRunner.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <casestudy/vpClosedLoop.h>
#include <casestudy/vpOutputFile.h>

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

vpRunResult runCase(const vpCaseConfig &cfg, const vpRunSpec &spec)
{
  vpClosedLoop loop(cfg, spec);
  while (loop.step()) {
  }
  return loop.finish();
}

vpRunResult runCase(const vpCaseSetup &setup, const vpRunSpec &spec)
{
  vpClosedLoop loop(setup, spec);
  loop.attachOutputs();
  while (loop.step()) {
  }
  return loop.finish();
}

void writeSummary(const std::string &path, const std::vector<vpRunResult> &results)
{
  // The whole summary is built, then written through vpAtomicFile: it appears complete under its
  // name, or not at all (vpWriteError naming the file).
  std::string text = "case,array,law,status,final_error_true_m,time_to_converge_s,min_criterion,min_lambda_min,"
                     "min_min_re_eig,initial_error_true_m,t_end_s,steps,message\n";
  char buf[64];
  auto num = [&](double x) {
    std::snprintf(buf, sizeof(buf), "%.9g", x);
    return std::string(buf);
  };
  // A run stopped before its first row (interrupted at t = 0) measured nothing: those fields are
  // empty, not 0.
  auto measured = [&](const vpRunResult &r, double x) { return r.steps > 0 ? num(x) : std::string(); };
  for (const vpRunResult &r : results) {
    std::string msg = r.message;
    std::replace(msg.begin(), msg.end(), ',', ';');
    std::replace(msg.begin(), msg.end(), '"', '\'');
    std::replace(msg.begin(), msg.end(), '\n', ' ');
    text += std::to_string(r.spec.caseId) + ',' + r.spec.array + ',' + toString(r.spec.law) + ',' + toString(r.status) +
            ',' + measured(r, r.finalErrorTrue) + ',' + (r.timeToConverge ? num(*r.timeToConverge) : std::string()) +
            ',' + measured(r, r.minCriterion) + ',' + measured(r, r.minLambdaMin) + ',' +
            measured(r, r.minMinReEig) + ',' +
            measured(r, r.initialErrorTrue) + ',' + num(r.tEnd) + ',' + std::to_string(r.steps) + ',' + msg + '\n';
  }
  vpAtomicFile f(path);
  f.write(text);
  f.commit();
}
