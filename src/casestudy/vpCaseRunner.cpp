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
