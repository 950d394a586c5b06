#include "agent/state_repeat.h"

#include <algorithm>
#include <stdexcept>

namespace erc::agent {

StateRepeat::StateRepeat(Clock::duration first, Clock::duration longest) : first_(first), longest_(longest), wait_(first) {
  if (first <= Clock::duration::zero() || longest < first) {
    throw std::invalid_argument("StateRepeat: expected 0 < first <= longest");
  }
}

void StateRepeat::wrote(std::int64_t step, Clock::time_point now) {
  step_ = step;
  last_ = now;
  wait_ = first_;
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
