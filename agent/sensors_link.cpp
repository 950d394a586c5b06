#include "agent/sensors_link.h"

#include <algorithm>
#include <utility>

namespace erc::agent {
std::size_t sensors_sample_bytes(const Sensors& s) {
  // Headers and the body, 24 bytes a point, 4 an id of the radio's lists.
  return 120 + 24 * (s.points.size() + s.robot_points.size()) + 4 * (s.in_range.size() + s.nearby.size());
}

SensorsLink::SensorsLink(int self_id, const faults::NetworkFaults& faults, double step_s)
    : self_id_(self_id), step_s_(step_s), model_(faults) {}

const Sensors& SensorsLink::deliver(Sensors sensors) {
  const double now_s = static_cast<double>(sensors.step) * step_s_;
  const std::size_t bytes = sensors_sample_bytes(sensors);
  const std::int64_t step = sensors.step;
  arrivals_.send(std::move(sensors), step, now_s, model_, faults::kWorld, self_id_, bytes);
  arrivals_.take(now_s, model_, faults::kWorld, self_id_);
  // None yet only for a robot that joined late and lost its first samples: an empty measurement.
  static const Sensors kNone;
  return arrivals_.newest() ? *arrivals_.newest() : kNone;
}

}  // namespace erc::agent
