// When the realtime world's next tick is due. Tick k is due one period after tick k - 1: a tick
// that comes a little late (less than a period) is caught up by a shorter sleep before the next.
// When the world itself is more than a period late (its process was descheduled or stopped: on a
// loaded machine or a virtual machine whose host took the CPU, the agents stop with it), it does
// not run the missed ticks back to back: their physics would apply the commands the robots had
// before the stall for several steps, while the agents, stalled too, could not answer; a stall
// of the simulator is not a fault of the robots. The cadence starts again from then instead, and
// simulated time falls behind wall time by the stall (counted, and reported by the world).
#pragma once

#include <chrono>

namespace erc::world {

class RealtimeCadence {
 public:
  using Clock = std::chrono::steady_clock;

  RealtimeCadence(Clock::time_point first_tick, Clock::duration period) : due_(first_tick), period_(period) {}

  // After a tick, at `now`: when the next one is due (now or earlier: at once).
  Clock::time_point next_due(Clock::time_point now) {
    due_ += period_;
    if (now > due_ + period_) {
      ++stalls_;
      behind_ += now - due_;
      due_ = now;
    }
    return due_;
  }

  // How often the world was more than a period late, and the wall time it dropped in all.
  long stalls() const { return stalls_; }
  Clock::duration behind() const { return behind_; }

 private:
  Clock::time_point due_;
  Clock::duration period_;
  long stalls_ = 0;
  Clock::duration behind_{0};
};

}  // namespace erc::world
