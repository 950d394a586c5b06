#include "tools/launch/launch_args.h"

#include <algorithm>

#include "common/yaml_reader.h"

namespace erc::launch {

std::vector<std::string> run_overrides(const RunFlags& flags) {
  std::vector<std::string> out;
  if (!flags.clock.empty()) out.push_back("run.clock=" + flags.clock);
  if (!flags.update.empty()) out.push_back("run.update=" + flags.update);
  if (flags.time_scale > 0.0) out.push_back("run.time_scale=" + yaml::format_double(flags.time_scale));
  if (flags.pace >= 0.0) out.push_back("run.lockstep_pace=" + yaml::format_double(flags.pace));
  return out;
}

std::vector<std::string> with_dashboard_delay(std::vector<std::string> overrides) {
  const bool delayed = std::any_of(overrides.begin(), overrides.end(),
                                   [](const std::string& o) { return o.rfind("run.start_delay_s=", 0) == 0; });
  if (!delayed) overrides.insert(overrides.begin(), "run.start_delay_s=2");
  return overrides;
}

}  // namespace erc::launch
