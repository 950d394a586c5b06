#include "common/lockstep.h"

#include <algorithm>

namespace erc {

LockstepSchedule::LockstepSchedule(UpdateOrder update, std::vector<int> robot_ids)
    : update_(update), order_(std::move(robot_ids)) {
  std::sort(order_.begin(), order_.end());
}

LockstepSchedule::LockstepSchedule(const Scenario& scenario)
    : LockstepSchedule(scenario.run.update, scenario.robot_ids()) {}

std::int64_t LockstepSchedule::peer_step_seen(int self, int peer, std::int64_t k) const {
  return update_ == UpdateOrder::kSequential && peer < self ? k + 1 : k;
}

}  // namespace erc
