// What an agent's readers have brought: its newest sensors, its peers' states and the world's
// status. Every sample is checked before anything uses it, in the order common/sample_check.h
// gives: its content, then its sender (a robot's state from that robot's participant, sensors
// and status from the world's), then against what this robot knows and holds. What fails is
// refused (the node counts it) and changes nothing.
//
// Not thread-safe: the node's mutex guards it.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "agent/controller.h"
#include "agent/peer_table.h"
#include "agent/sensors.h"
#include "common/sample_check.h"
#include "common/scenario.h"

namespace erc::agent {

class AgentInputs {
 public:
  AgentInputs(const Scenario& scenario, int self_id);

  struct StateVerdict {
    bool taken = false;
    bool restarted = false;  // taken: a new incarnation of a peer heard before
    std::optional<checks::Reason> refused;
  };
  // A peer's state, received at `now_s` (the agent's clock). Realtime with a communication range,
  // one of a peer out of range now is neither taken nor refused: the radio did not let it through.
  StateVerdict take_state(const PeerSample& state, const checks::Sender& sender, double now_s);
  // Sensors for robot `robot_id`, with the scan's range `range_m`: refused unless for this robot,
  // from the world, and not of a step before the newest held.
  std::optional<checks::Reason> take_sensors(Sensors sensors, int robot_id, double range_m,
                                             const checks::Sender& sender);
  // The world's status of `step`: whether it ended the run, and the robots it reports lost now.
  std::optional<checks::Reason> take_status(std::int64_t step, bool ended, std::vector<int> lost,
                                            const checks::Sender& sender);

  // The newest sensors (null before the first), and how many came in all, repeats included.
  const Sensors* sensors() const { return sensors_ ? &*sensors_ : nullptr; }
  std::uint64_t sensors_count() const { return sensors_count_; }
  bool ended() const { return ended_; }
  const std::vector<int>& world_lost() const { return world_lost_; }
  const PeerTable& peers() const { return peers_; }

  // With a communication range: the peers in range are those the newest sensors list.
  void hear_in_range();
  // Of the peers in range, not reported lost by the world and not in `skip`: how many there are,
  // and how many have sent a state of `step` or later.
  PeerTable::Delivery delivery_of(std::int64_t step, const std::vector<int>& skip) const;
  // The peers as the controller sees them at `step`.
  std::vector<PeerState> known_peers(std::int64_t step) const;

 private:
  int self_id_;
  bool lockstep_;
  bool ranged_;  // sensing.comm_range_m > 0: the world's odometry says whose states reach this robot
  double step_s_;
  double forget_after_s_;
  checks::Envelope envelope_;
  PeerTable peers_;  // what DDS delivers
  std::optional<Sensors> sensors_;
  std::uint64_t sensors_count_ = 0;
  std::int64_t world_step_ = 0;  // the newest step the world has told this robot of (odometry, status)
  bool ended_ = false;
  std::vector<int> world_lost_;
};

}  // namespace erc::agent
