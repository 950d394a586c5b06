// When the world says what: its status (erc/world_status, for monitors and tools) at 50 Hz of
// wall time at most while it runs, and its events (erc/world_events, read by the agents) only
// when the status is news. The phase is the wire's (common/wire/wire.h), which this core does not
// know: it is a parameter.
#pragma once

#include <chrono>
#include <cstddef>
#include <vector>

#include "common/run_record.h"

namespace erc::world {

template <typename Phase>
class StatusNews {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr Clock::duration kRunningPeriod = std::chrono::milliseconds(20);

  // Whether a status says what the agents' events have not said yet: another phase (the first
  // one included), outcome or set of lost robots than the last event.
  bool is_news(Phase phase, Outcome outcome, const std::vector<int>& lost_robots) const {
    return !told_ || phase != phase_ || outcome != outcome_ || lost_robots != lost_robots_;
  }
  // The events said this.
  void told(Phase phase, Outcome outcome, const std::vector<int>& lost_robots) {
    told_ = true;
    phase_ = phase;
    outcome_ = outcome;
    lost_robots_ = lost_robots;
  }

  // Whether the running world publishes its status at `now`, with `collisions` collisions so far:
  // a period after the last one, at every collision and at every change the agents' events must
  // carry, so that the status costs the lockstep loop little. When it does, from `now` on the
  // period counts again.
  bool running_status_due(Clock::time_point now, std::size_t collisions, Phase running, Outcome outcome,
                          const std::vector<int>& lost_robots) {
    if (now - last_running_ < kRunningPeriod && collisions == collisions_published_ &&
        !is_news(running, outcome, lost_robots)) {
      return false;
    }
    last_running_ = now;
    collisions_published_ = collisions;
    return true;
  }

 private:
  bool told_ = false;
  Phase phase_{};
  Outcome outcome_ = Outcome::kRunning;
  std::vector<int> lost_robots_;
  Clock::time_point last_running_{};
  std::size_t collisions_published_ = 0;
};

}  // namespace erc::world
