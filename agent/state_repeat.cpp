#include "agent/state_repeat.h"

#include <algorithm>
#include <stdexcept>

namespace erc::agent {

StateRepeat::StateRepeat(Clock::duration shortest, Clock::duration longest)
    : shortest_(shortest), longest_(longest), wait_(shortest) {
  if (shortest <= Clock::duration::zero() || longest < shortest) {
    throw std::invalid_argument("StateRepeat: expected 0 < shortest <= longest");
  }
}

void StateRepeat::wrote(std::int64_t step, Clock::time_point now) {
  wait_ = step_ >= 0 && step > step_ ? std::clamp<Clock::duration>(2 * (now - written_), shortest_, longest_) : shortest_;
  step_ = step;
  written_ = last_ = now;
}

void StateRepeat::repeated(Clock::time_point now) {
  last_ = now;
  wait_ = std::min(longest_, 2 * wait_);
}

std::optional<StateRepeat::Clock::time_point> StateRepeat::due(std::int64_t sensors_step) const {
  if (step_ < 0 || sensors_step > step_) return std::nullopt;
  return last_ + wait_;
}

}  // namespace erc::agent
