#include "world/progress_line.h"

#include <cstdio>

namespace erc::world {

std::string ProgressLine::at(Clock::time_point now, const World& world, bool final) {
  const Clock::duration period = tty_ ? Clock::duration(std::chrono::milliseconds(500)) : std::chrono::seconds(5);
  if (!final && now - last_ < period) return {};
  last_ = now;
  const auto format = [&](char* out, std::size_t size) {
    return std::snprintf(out, size, "%serc-world: step %ld/%d  t=%.2f s  min robot distance %.3f m  clearance %.3f m%s",
                         tty_ ? "\r" : "", static_cast<long>(world.step()), world.scenario().steps_limit(),
                         world.time_s(), world.min_robot_distance_m(), world.min_obstacle_clearance_m(),
                         tty_ && !final ? "  " : "\n");
  };
  std::string line(static_cast<std::size_t>(format(nullptr, 0)), '\0');
  format(line.data(), line.size() + 1);  // a string's buffer has room for the terminating zero
  return line;
}

}  // namespace erc::world
