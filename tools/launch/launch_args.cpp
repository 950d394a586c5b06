#include "tools/launch/launch_args.h"

#include <charconv>
#include <stdexcept>

namespace erc::launch {

std::string exact_number(double x) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  if (res.ec != std::errc()) throw std::runtime_error("cannot format a number");
  return std::string(buf, res.ptr);
}

std::vector<std::string> run_overrides(const RunFlags& flags) {
  std::vector<std::string> out;
  if (!flags.clock.empty()) out.push_back("run.clock=" + flags.clock);
  if (!flags.update.empty()) out.push_back("run.update=" + flags.update);
  if (flags.time_scale > 0.0) out.push_back("run.time_scale=" + exact_number(flags.time_scale));
  if (flags.pace >= 0.0) out.push_back("run.lockstep_pace=" + exact_number(flags.pace));
  return out;
}

}  // namespace erc::launch
