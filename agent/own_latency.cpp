#include "agent/own_latency.h"

#include <algorithm>
#include <cmath>

namespace erc::agent {
namespace {
// Commands older than this many steps behind the newest odometry are of no use any more: no
// delay that long is measured (the world's watchdog has braked the robot long before).
constexpr std::int64_t kKeptSteps = 200;
}  // namespace

void OwnLatency::sent(std::int64_t step, const Vec3& acceleration) { sent_[step] = acceleration; }

void OwnLatency::measured(std::int64_t odometry_step, std::int64_t command_step) {
  if (odometry_step <= newest_measured_) return;
  newest_measured_ = odometry_step;
  sent_.erase(sent_.begin(), sent_.lower_bound(odometry_step - kKeptSteps));
  if (command_step < 0 || sent_.count(command_step) == 0) return;  // the start, or not this robot's
  // The integration into this odometry (of odometry_step - 1) held the command of command_step:
  // on time when that is the command of odometry_step - 1; else the next command the robot sent
  // had not arrived, and it is at least odometry_step - next late. When the robot sent none that
  // could have (it decided nothing since), the world held its newest: that says nothing.
  const auto next = sent_.upper_bound(command_step);
  const bool on_time = command_step == odometry_step - 1;
  if (!on_time && (next == sent_.end() || next->first > odometry_step - 1)) return;
  const std::int64_t delay = on_time ? 0 : odometry_step - next->first;
  delays_.push_back(static_cast<int>(std::clamp<std::int64_t>(delay, 0, kKeptSteps)));
  if (delays_.size() > static_cast<std::size_t>(kWindow)) delays_.pop_front();
}

int OwnLatency::command_delay_steps() const {
  return delays_.empty() ? 0 : *std::max_element(delays_.begin(), delays_.end());
}

OwnLatency::Pending OwnLatency::pending(std::int64_t step, std::int64_t odometry_step, double step_s,
                                        double u_max_mps2) const {
  const int longest = command_delay_steps();
  const int shortest = delays_.empty() ? 0 : *std::min_element(delays_.begin(), delays_.end());
  const std::int64_t effect = step + longest;  // the integration the command of `step` drives first
  Pending out;
  out.step_s = step_s;
  const auto clipped = [&](const Vec3& a) { return a.norm() > u_max_mps2 ? Vec3(a.normalized() * u_max_mps2) : a; };
  for (std::int64_t j = odometry_step; j < effect; ++j) {
    // The newest command sent at least the longest delay before j (none: at rest, as at the start).
    const auto newest = sent_.upper_bound(j - longest);
    const Vec3 expected = newest == sent_.begin() ? Vec3::Zero() : clipped(std::prev(newest)->second);
    // Any command sent between the longest and the shortest delay before j may be the one applied.
    std::vector<Vec3> instead;
    for (auto it = sent_.lower_bound(j - longest); it != sent_.end() && it->first <= j - shortest; ++it) {
      instead.push_back(clipped(it->second) - expected);
    }
    out.accelerations.push_back(expected);
    out.instead.push_back(std::move(instead));
  }
  return out;
}

namespace {
double largest(const std::vector<Vec3>& offsets, const Vec3* n) {
  double out = 0.0;
  for (const Vec3& d : offsets) out = std::max(out, n != nullptr ? std::abs(d.dot(*n)) : d.norm());
  return out;
}
}  // namespace

double OwnLatency::Pending::velocity_spread_mps(const Vec3* n) const {
  double sum = 0.0;
  for (const std::vector<Vec3>& offsets : instead) sum += largest(offsets, n) * step_s;
  return sum;
}

double OwnLatency::Pending::position_spread_m(const Vec3* n) const {
  double sum = 0.0;
  const std::size_t count = instead.size();
  for (std::size_t j = 0; j < count; ++j) {
    sum += largest(instead[j], n) * step_s * step_s * static_cast<double>(count - j);
  }
  return sum;
}

}  // namespace erc::agent
