// When a lockstep robot writes its newest state again. The states go best-effort, as in
// realtime: no heartbeats, no acknowledgements (with every robot hearing every robot those were
// more than half of a 100-robot swarm's datagrams, docs/benchmarks.md). What a lost state costs
// instead: its writer repeats the newest state as long as a peer may still wait for it, that is
// until the world's sensors of a later step show that every robot has decided that state's step
// (simultaneous update; with the sequential one the state is the next step's, and the rule is
// the same). The first repeat comes after twice the time between the robot's last two states
// (a step that takes twice as long as the one before is waiting for something), at least
// `shortest`; each later one after twice the wait before, at most `longest`, so that a swarm
// that waits long (discovery still going on at step 0) does not flood itself with repeats.
//
// Pure: the caller passes the times and says what it wrote.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>

namespace erc::agent {

class StateRepeat {
 public:
  using Clock = std::chrono::steady_clock;
  StateRepeat(Clock::duration shortest, Clock::duration longest);

  // A new state, of `step`, went out at `now`.
  void wrote(std::int64_t step, Clock::time_point now);
  // The newest state went out again at `now`.
  void repeated(Clock::time_point now);
  // When the newest state is due again, when the newest sensors are of `sensors_step` (-1: none
  // yet); nullopt: no state yet, or its step is decided by every robot.
  std::optional<Clock::time_point> due(std::int64_t sensors_step) const;
  // The step of the newest state (-1: none yet).
  std::int64_t step() const { return step_; }

 private:
  Clock::duration shortest_, longest_;
  std::int64_t step_ = -1;
  Clock::time_point written_{};  // the newest state's first write
  Clock::time_point last_{};     // its last write, repeats included
  Clock::duration wait_{};
};

}  // namespace erc::agent
