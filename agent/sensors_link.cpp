#include "agent/sensors_link.h"

#include <algorithm>
#include <utility>

namespace erc::agent {
namespace {
// Arrival times are sums of send times and delays: a sample due exactly at a step must not miss
// it by a rounding error.
constexpr double kTimeSlackS = 1e-9;
}  // namespace

std::size_t sensors_sample_bytes(const Sensors& s) {
  // Headers and the body, 24 bytes a point, 4 an id of the radio's lists.
  return 120 + 24 * (s.points.size() + s.robot_points.size()) + 4 * (s.in_range.size() + s.nearby.size());
}

SensorsLink::SensorsLink(int self_id, const faults::NetworkFaults& faults, double step_s)
    : self_id_(self_id), step_s_(step_s), model_(faults) {}

const Sensors& SensorsLink::deliver(Sensors sensors) {
  const double now_s = static_cast<double>(sensors.step) * step_s_;
  if (sensors.step == 0) {
    held_.push_back({now_s, std::move(sensors)});
  } else {
    const faults::Fate fate = model_.send(faults::kWorld, self_id_, now_s, sensors_sample_bytes(sensors));
    // A second copy can only arrive with the same content: the first that arrives counts.
    if (fate.arrives()) {
      const double delay_s = fate.copies > 1 ? std::min(fate.delay_s[0], fate.delay_s[1]) : fate.delay_s[0];
      held_.push_back({now_s + delay_s, std::move(sensors)});
    }
  }
  // What has arrived by now, and of it the newest step.
  for (auto it = held_.begin(); it != held_.end();) {
    if (it->arrive_s > now_s + kTimeSlackS) {
      ++it;
      continue;
    }
    if (!have_ || it->sensors.step > newest_.step) {
      newest_ = std::move(it->sensors);
      have_ = true;
    }
    it = held_.erase(it);
  }
  return newest_;
}

}  // namespace erc::agent
