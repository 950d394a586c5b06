// The lockstep schedule: which state of which step each robot sees when it computes step k, and
// what the world waits for before it integrates. The agents, the world and the in-process
// runner all follow this one definition, so that a distributed run equals the in-process one.
#pragma once

#include <cstdint>
#include <vector>

#include "common/scenario.h"

namespace erc {

class LockstepSchedule {
 public:
  LockstepSchedule(UpdateOrder update, std::vector<int> robot_ids);
  explicit LockstepSchedule(const Scenario& scenario);

  UpdateOrder update() const { return update_; }
  // Robot ids in the order they decide: ascending id, what "earlier" means for the sequential
  // update (the simultaneous update has no order, and uses the same one).
  const std::vector<int>& decision_order() const { return order_; }

  // The step of `peer`'s state that robot `self` sees when it computes step k: step k, or, with
  // the sequential update and a peer that decides earlier, that peer's predicted step k + 1.
  std::int64_t peer_step_seen(int self, int peer, std::int64_t k) const;
  // Sequential update: after its command for step k a robot publishes its own step k + 1 state,
  // predicted with the world's dynamics; only its first state comes from odometry. Simultaneous:
  // every state comes from odometry, published before the robot computes.
  bool predicts_next_state() const { return update_ == UpdateOrder::kSequential; }
  // Whether robot `self` publishes its predicted state before its command. A step's critical path
  // runs through every robot in decision order: the later robots wait for this one's state, the
  // world only for the last command. The last robot's state is needed in the next step only,
  // after the world's integration: its command goes first.
  bool state_before_command(int self) const { return predicts_next_state() && self != order_.back(); }
  // The world integrates from step k once every robot's command for this step is in.
  std::int64_t command_step_awaited(std::int64_t k) const { return k; }

 private:
  UpdateOrder update_;
  std::vector<int> order_;
};

}  // namespace erc
