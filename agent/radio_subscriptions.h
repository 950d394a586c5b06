// Which peers' states an agent subscribes to (its state reader lists one DDS partition per peer:
// agent/agent_node.cpp): every other robot or, with a communication range, the robots near it,
// so that DDS delivers a state only near its robot. At the start those that start within the
// range and its margin; from the world's first odometry on, those the world's lists of each step
// name in range or nearby.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "common/scenario.h"

namespace erc::agent {

// A peer that left the lists stays subscribed this many steps, so that a robot moving along the
// margin's edge does not rematch at every step.
constexpr std::int64_t kKeepSubscribedSteps = 20;

class RadioSubscriptions {
 public:
  // The subscriptions of robot `self_id` at the start; throws std::invalid_argument if the
  // scenario has no such robot.
  RadioSubscriptions(const Scenario& scenario, int self_id);

  // The subscribed peers, sorted by id.
  std::vector<int> peers() const;
  // After the radio's lists of `step`: whether peers() changed. Without a range it never does.
  bool follow(std::int64_t step, const std::vector<int>& in_range, const std::vector<int>& nearby);

 private:
  bool ranged_;
  std::map<int, std::int64_t> last_near_;  // subscribed peer: the last step it was near (0 at the start)
};

}  // namespace erc::agent
