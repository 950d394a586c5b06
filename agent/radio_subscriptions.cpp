#include "agent/radio_subscriptions.h"

#include <stdexcept>
#include <string>

namespace erc::agent {

RadioSubscriptions::RadioSubscriptions(const Scenario& scenario, int self_id) : ranged_(scenario.comm_range_m > 0.0) {
  const int index = scenario.index_of(self_id);
  if (index < 0) {
    throw std::invalid_argument("radio subscriptions: robot " + std::to_string(self_id) + " is not one of the scenario's");
  }
  const double reach_m = scenario.comm_range_m + scenario.comm_margin_m;
  const Vec3 self = scenario.robots[static_cast<std::size_t>(index)].start;
  for (const RobotSpec& r : scenario.robots) {
    if (r.id != self_id && (!ranged_ || (r.start - self).norm() <= reach_m)) last_near_[r.id] = 0;
  }
}

std::vector<int> RadioSubscriptions::peers() const {
  std::vector<int> ids;
  for (const auto& [peer, step] : last_near_) ids.push_back(peer);
  return ids;
}

bool RadioSubscriptions::follow(std::int64_t step, const std::vector<int>& in_range, const std::vector<int>& nearby) {
  if (!ranged_) return false;
  bool changed = false;
  for (const std::vector<int>* list : {&in_range, &nearby}) {
    for (int peer : *list) {
      const auto [it, added] = last_near_.try_emplace(peer, step);
      it->second = step;
      changed = changed || added;
    }
  }
  for (auto it = last_near_.begin(); it != last_near_.end();) {
    if (step - it->second > kKeepSubscribedSteps) {
      it = last_near_.erase(it);
      changed = true;
    } else {
      ++it;
    }
  }
  return changed;
}

}  // namespace erc::agent
