// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpBenchCaseConfig.h
  \brief The case-study configurations the benchmark binaries run (vpprox_bench's simulator
  benchmarks and vpprox_bench_peer): config/paper.yaml, and the same with the shortest loop it
  allows, for timing a run's set-up alone; and the run they time.
*/
#pragma once

#include <string>

#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCaseRunner.h>

namespace vpprox_bench
{
/*! config/paper.yaml of the source tree, loaded once. */
inline const vpCaseConfig &paperConfig()
{
  static const vpCaseConfig cfg = loadCaseConfig(std::string(VPPROX_CONFIG_DIR) + "/paper.yaml");
  return cfg;
}

/*! paperConfig() with one control period and the shortest hold: a run is then its set-up (scene,
    initial-pose IK, Bullet world, sensors, first scan, CSV header), two control rows and the safe
    stop. A whole run minus this is its loop alone. */
inline const vpCaseConfig &setupConfig()
{
  static const vpCaseConfig cfg = [] {
    vpCaseConfig c = paperConfig();
    c.control.duration_s = c.control.period_s;
    c.stop.convergence_hold_s = c.control.period_s;
    return c;
  }();
  return cfg;
}

/*! The run every benchmark times: case \p caseId, minimal array, classical law, its CSV written to
    /dev/null (written, as by the app). */
inline vpRunSpec benchSpec(int caseId)
{
  vpRunSpec spec;
  spec.caseId = caseId;
  spec.array = "minimal";
  spec.law = vpCaseLaw::classical;
  spec.csvPath = "/dev/null";
  return spec;
}
}  // namespace vpprox_bench
