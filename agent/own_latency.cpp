#include "agent/own_latency.h"

#include <algorithm>

namespace erc::agent {
namespace {
// Commands older than this many steps behind the newest odometry are of no use any more: no
// delay that long is measured (the world's watchdog has braked the robot long before).
constexpr std::int64_t kKeptSteps = 200;
}  // namespace

void OwnLatency::sent(std::int64_t step, std::int64_t odometry_step, const Vec3& acceleration) {
  sent_[step] = {odometry_step, acceleration};
}

void OwnLatency::measured(std::int64_t odometry_step, std::int64_t command_step) {
  if (odometry_step <= newest_measured_) return;
  newest_measured_ = odometry_step;
  sent_.erase(sent_.begin(), sent_.lower_bound(odometry_step - kKeptSteps));
  const auto it = sent_.find(command_step);
  if (command_step < 0 || it == sent_.end()) return;
  // The integration into this odometry (odometry_step - 1) applied a command decided on the
  // odometry of it->second.odometry_step.
  const std::int64_t delay = odometry_step - 1 - it->second.odometry_step;
  delays_.push_back(static_cast<int>(std::clamp<std::int64_t>(delay, 0, kKeptSteps)));
  if (delays_.size() > static_cast<std::size_t>(kWindow)) delays_.pop_front();
}

int OwnLatency::delay_steps() const {
  return delays_.empty() ? 0 : *std::max_element(delays_.begin(), delays_.end());
}

OwnLatency::Pending OwnLatency::pending(std::int64_t odometry_step, double step_s, double u_max_mps2) const {
  const int h = delay_steps();
  const int shortest = delays_.empty() ? 0 : *std::min_element(delays_.begin(), delays_.end());
  Pending out;
  out.accelerations.reserve(static_cast<std::size_t>(h));
  const auto clipped = [&](const Vec3& a) { return a.norm() > u_max_mps2 ? Vec3(a.normalized() * u_max_mps2) : a; };
  for (std::int64_t j = odometry_step; j < odometry_step + h; ++j) {
    // The newest command (by the step it speaks at) decided on the odometry of j - h or before.
    Vec3 expected = Vec3::Zero();
    for (auto it = sent_.rbegin(); it != sent_.rend(); ++it) {
      if (it->second.odometry_step <= j - h) {
        expected = clipped(it->second.acceleration);
        break;
      }
    }
    // Any command decided from the longest delay before j to the shortest may be the one applied
    // (a lost command shows as a longer delay: the one before it held a step more).
    double spread = 0.0;
    for (const auto& [step, s] : sent_) {
      if (s.odometry_step >= j - h && s.odometry_step <= j - shortest) {
        spread = std::max(spread, (clipped(s.acceleration) - expected).norm());
      }
    }
    out.accelerations.push_back(expected);
    out.velocity_spread_mps += spread * step_s;
    out.position_spread_m += spread * step_s * step_s * static_cast<double>(odometry_step + h - j);
  }
  return out;
}

}  // namespace erc::agent
