#include "tools/launch/launch_args.h"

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

}  // namespace erc::launch
