// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpBenchReporter.h
  \brief The console reporter of the benchmark binaries, remembering the benchmarks that reported
  an error (State::SkipWithError), so that the binary can exit non-zero: a smoke pass then fails
  on a benchmark that cannot run, not only on a crash.
*/
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

class vpBenchReporter : public benchmark::ConsoleReporter
{
public:
  void ReportRuns(const std::vector<Run> &runs) override
  {
    ConsoleReporter::ReportRuns(runs);
    for (const Run &r : runs)
      if (r.error_occurred) m_failed.push_back(r.benchmark_name() + ": " + r.error_message);
  }
  /*! 0 when every benchmark ran; else lists the failed ones on stderr (prefixed by \p program) and returns 1. */
  int exitCode(const char *program) const
  {
    for (const std::string &f : m_failed) std::fprintf(stderr, "%s: benchmark failed: %s\n", program, f.c_str());
    return m_failed.empty() ? 0 : 1;
  }

private:
  std::vector<std::string> m_failed;
};
