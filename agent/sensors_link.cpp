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
    held_.push_back({now_s, std::nullopt, std::move(sensors)});
  } else {
    const faults::Fate fate = model_.send(faults::kWorld, self_id_, now_s, sensors_sample_bytes(sensors));
    // The copy that arrives first decides; the other is a copy (a reader drops it).
    if (fate.arrives()) {
      held_.push_back({now_s + fate.delay_s[static_cast<std::size_t>(fate.first_copy())], fate, std::move(sensors)});
    }
  }
  // What has arrived by now, in arrival order (equal times: sending order): each is taken if it
  // is newer than what was taken before, else it was overtaken.
  std::stable_sort(held_.begin(), held_.end(), [](const Held& a, const Held& b) { return a.arrive_s < b.arrive_s; });
  auto it = held_.begin();
  for (; it != held_.end() && it->arrive_s <= now_s + kTimeSlackS; ++it) {
    if (!have_ || it->sensors.step > newest_.step) {
      newest_ = std::move(it->sensors);
      have_ = true;
    } else {
      model_.overtake(faults::kWorld, self_id_, *it->fate);  // step 0 is the first: never overtaken
    }
  }
  held_.erase(held_.begin(), it);
  return newest_;
}

}  // namespace erc::agent
