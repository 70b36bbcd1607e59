// libFuzzer target for the case-study configuration loader (issue 5.3).
// Two modes, chosen by the first byte:
//   '!' : the rest is a list of "key=value" lines, applied as --set overrides to config/paper.yaml
//   else: the whole input is a YAML document given to loadCaseConfigFromString.
// The only exception allowed out of the loader is vpConfigError: anything else (a yaml-cpp
// exception, std::out_of_range, ...) escapes, std::terminate aborts and libFuzzer reports a crash.
#include <casestudy/vpCaseConfig.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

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
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
  const std::string input(reinterpret_cast<const char *>(data), size);
  if (!input.empty() && input[0] == '!') {
    vpCaseConfig cfg = *paperConfig();
    std::istringstream lines(input.substr(1));
    std::string line;
    int n = 0;
    while (std::getline(lines, line) && n++ < 8) {
      try {
        applyOverride(cfg, line);
        checkInvariants(cfg);
      } catch (const vpConfigError &) {
      }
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
