// erc-world's progress line on stderr: on a terminal one line redrawn twice a second, in a log
// a line every 5 s, and the run's last line always.
#pragma once

#include <chrono>
#include <string>

#include "world/world.h"

namespace erc::world {

class ProgressLine {
 public:
  using Clock = std::chrono::steady_clock;

  explicit ProgressLine(bool tty) : tty_(tty) {}

  // What to write at `now` for the world's current step (empty: nothing); `final`: the run's
  // last line, which ends the line on a terminal too.
  std::string at(Clock::time_point now, const World& world, bool final = false);

 private:
  bool tty_;
  Clock::time_point last_{};
};

}  // namespace erc::world
