// SPDX-License-Identifier: GPL-2.0-or-later
// libFuzzer target for the loaders of the input files (issue 5.3, issue 15 item 1).
// Three modes, chosen by the first byte:
//   '!' : the rest is a list of "key=value" lines, applied as --set overrides to config/paper.yaml,
//         one at a time and all at once (applyOverrides)
//   '%' : the rest is a robot data file (data/panda.yaml), walked with its schema
//         (src/sim/vpPandaModelSchema.h; the model's own checks, with ViSP, are not linked here)
//   '@' : the rest is a sweep file (config/sweeps/*.yaml), loaded against config/paper.yaml
//   '^' : the rest is a journal (points.journal.csv) of a small fixed sweep, read back
//   '$' : the rest is a shard's points.csv (shard 1 of 2 of that sweep), read back
//   '&' : the rest is a shard folder's shard.txt
//   else: the whole input is a YAML document given to loadCaseConfigFromString.
// The only exceptions allowed out of the loaders are vpConfigError and vpYamlSchema::Error:
// anything else (a yaml-cpp exception, std::out_of_range, ...) escapes, std::terminate aborts and
// libFuzzer reports a crash.
#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpSweep.h>

#include "../../src/casestudy/vpSweepDetail.h"
#include "../../src/sim/vpPandaModelSchema.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace
{
const vpCaseConfig *paperConfig()
{
  static const vpCaseConfig *cfg = [] {
    std::ifstream in(std::string(VPPROX_CONFIG_DIR) + "/paper.yaml", std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return new vpCaseConfig(loadCaseConfigFromString(ss.str(), "paper.yaml"));
  }();
  return cfg;
}

// A small sweep (2 points x 2 arrays x 2 laws) whose journal and shards the readers check.
const vpSweepPlan *smallPlan()
{
  static const vpSweepPlan *plan = [] {
    const std::string text = "sweep:\n  case: 4\n  plant: kinematic\n  axes:\n    - key: initial.rz_deg\n"
                             "      values: [0, 10]\n";
    return new vpSweepPlan(*paperConfig(), loadSweepFromString(text, "small.yaml", *paperConfig()));
  }();
  return plan;
}
const std::string kFingerprint(64, 'a');

// A validated configuration never holds a non-finite number or an out-of-range essential.
void checkInvariants(const vpCaseConfig &c)
{
  bool ok = std::isfinite(c.control.lambda) && c.control.lambda > 0 && c.control.period_s > 0 &&
            c.control.duration_s >= c.control.period_s && c.sensors.noise_amplitude_m >= 0 &&
            std::isfinite(c.desired_distance_m) && !c.arrays.empty() && !c.cases.empty();
  for (const auto &a : c.arrays) {
    ok = ok && a.sensors.size() >= 3 && a.sensors.size() <= 16 && a.C.size() == 3;
    for (const auto &row : a.C)
      ok = ok && row.size() == a.sensors.size();
    for (const auto &s : a.sensors)
      ok = ok && std::isfinite(s.r) && std::isfinite(s.d) && std::isfinite(s.alpha);
  }
  for (int j = 0; j < 7; ++j)
    ok = ok && c.robot.q0_rad[j] >= kPandaQMin[j] && c.robot.q0_rad[j] <= kPandaQMax[j];
  if (!ok)
    std::abort();
}

// A robot data file that passed its schema holds finite values within the documented ranges.
void checkPanda(const vpPandaModelData &d)
{
  bool ok = !d.capsules.empty() && d.capsules.size() <= 64;
  for (int i = 0; i < 7; ++i)
    ok = ok && d.links[i].mass >= 0.01 && d.links[i].mass <= 50 && d.qdotMax[i] > 0 && d.qdotMax[i] <= 10 &&
         d.tauMax[i] >= 1 && d.tauMax[i] <= 1000 && std::isfinite(d.qMin[i]) && std::isfinite(d.qMax[i]);
  for (const auto &c : d.capsules) {
    const double n = c.axis[0] * c.axis[0] + c.axis[1] * c.axis[1] + c.axis[2] * c.axis[2];
    ok = ok && c.link >= 0 && c.link <= 7 && std::fabs(n - 1.0) < 1e-9 && c.radius > 0 && std::isfinite(c.center[0]) &&
         std::isfinite(c.center[1]) && std::isfinite(c.center[2]);
  }
  if (!ok)
    std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
  const std::string input(reinterpret_cast<const char *>(data), size);
  if (!input.empty() && input[0] == '!') {
    vpCaseConfig cfg = *paperConfig();
    std::istringstream lines(input.substr(1));
    std::string line;
    std::vector<std::string> all;
    int n = 0;
    while (std::getline(lines, line) && n++ < 8) {
      all.push_back(line);
      try {
        applyOverride(cfg, line);
        checkInvariants(cfg);
      } catch (const vpConfigError &) {
      }
    }
    try {
      vpCaseConfig c = *paperConfig();
      applyOverrides(c, all);
      checkInvariants(c);
    } catch (const vpConfigError &) {
    }
    return 0;
  }
  if (!input.empty() && input[0] == '@') {
    try {
      const vpSweepSpec s = loadSweepFromString(input.substr(1), "sweep.yaml", *paperConfig());
      if (s.axes.empty() || s.axes.size() > 8 || s.laws.empty())
        std::abort();
      for (const auto &a : s.axes)
        if (a.values.empty() && !(std::isfinite(a.start) && std::isfinite(a.stop)))
          std::abort();
    } catch (const vpConfigError &) {
    }
    return 0;
  }
  if (!input.empty() && input[0] == '^') {
    // The rows read back must be rows of the plan, each at most once, in the range.
    try {
      const std::string magic = std::string(vpSweepDetail::kJournalMagic) + "fingerprint=" + kFingerprint;
      const vpSweepDetail::vpSweepJournalRead js =
          vpSweepDetail::readJournalText(*smallPlan(), input.substr(1), "journal", magic, kFingerprint, 0, smallPlan()->runs());
      std::size_t done = 0;
      for (const auto &l : js.lines) done += l.empty() ? 0 : 1;
      if (done != js.done || js.complete > js.size || js.lines.size() != smallPlan()->runs()) std::abort();
    } catch (const vpConfigError &) {
    }
    return 0;
  }
  if (!input.empty() && input[0] == '$') {
    try {
      std::vector<vpSweepRow> rows;
      vpSweepDetail::shardRowsText(*smallPlan(), input.substr(1), "points.csv", kFingerprint, 1, 2, rows);
      if (rows.size() != vpSweepShardRange(smallPlan()->runs(), 1, 2).second) std::abort();
    } catch (const vpConfigError &) {
    }
    return 0;
  }
  if (!input.empty() && input[0] == '&') {
    try {
      const vpSweepDetail::vpSweepShardInfo info = vpSweepDetail::parseShardInfo(input.substr(1), "shard.txt");
      if (info.k < 1 || info.k > info.n || info.n > vpSweepDetail::kMaxShards) std::abort();
    } catch (const vpConfigError &) {
    }
    return 0;
  }
  if (!input.empty() && input[0] == '%') {
    try {
      vpPandaModelData d;
      const YAML::Node doc = vpYamlSchema::parseYaml(input.substr(1), "panda.yaml");
      vpPandaModelSchema::schema().load(vpYamlSchema::Reader("panda.yaml", {}), doc, d);
      checkPanda(d);
    } catch (const vpYamlSchema::Error &) {
    }
    return 0;
  }
  try {
    const vpCaseConfig cfg = loadCaseConfigFromString(input, "fuzz.yaml");
    checkInvariants(cfg);
  } catch (const vpConfigError &) {
  }
  return 0;
}
