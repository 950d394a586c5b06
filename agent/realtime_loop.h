// The realtime agent's control loop as a state machine on a clock its caller injects. The loop
// runs when the robot's odometry arrives (as on a robot whose state estimator ticks at the
// control rate), with whatever peer data is newest. Without odometry it keeps re-publishing its
// state once a period, and gives up on the world after the timeout. The loop decides what is
// done, when and in which order; the doing (writers, controller, peer table) is its caller's,
// through RealtimeActions.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "agent/peer_table.h"
#include "agent/sensors.h"
#include "common/scenario.h"

namespace erc::agent {

enum class RealtimeState { kStarting, kRunning, kEnded, kWorldLost };
enum class RealtimeEvent {
  kEnded,         // the world ended the run, or a signal came
  kNewStep,       // odometry of a step after the last command's
  kRepeatedStep,  // odometry of the last command's step again (the world waits for it)
  kQuiet,         // a period without odometry
};

// What the loop has done outside it.
class RealtimeActions {
 public:
  virtual ~RealtimeActions() = default;
  virtual void carry_out(const ProcessFault& fault) = 0;  // a scheduled fault of this agent, due now
  // The radio's lists of `step` (they decide whose states this robot subscribes to).
  virtual void follow_radio(std::int64_t step, const std::vector<int>& in_range, const std::vector<int>& nearby) = 0;
  // Of the peers in range, not reported lost by the world and not in `came_in_range`: how many
  // there are, and how many have sent a state of `step` or later.
  virtual PeerTable::Delivery delivery_of(std::int64_t step, const std::vector<int>& came_in_range) = 0;
  virtual void publish_state(std::int64_t step, const BodyState& body) = 0;
  virtual bool heard_from_all() = 0;  // every peer in range has been heard
  // Computes and publishes the command for `step`, from `body` and the peers (those of
  // `came_in_range` are not called stale yet).
  virtual void command(std::int64_t step, const BodyState& body, const std::vector<int>& came_in_range) = 0;
  virtual void repeat_command(std::int64_t step) = 0;  // the last command, of `step`, again
  virtual void report(std::int64_t step) = 0;          // the periodic reports, at `step`
};

class RealtimeLoop {
 public:
  // The loop of robot `self_id`. `clock_s` reads the agent's clock: seconds since the agent
  // started, on which the start-up timeout counts.
  RealtimeLoop(const Scenario& scenario, int self_id, std::function<double()> clock_s);

  RealtimeState state() const { return state_; }
  bool over() const { return state_ == RealtimeState::kEnded || state_ == RealtimeState::kWorldLost; }

  // True once, while starting after half the start-up timeout: time to say what is missing.
  bool startup_report_due();
  // What came since the last look: the world's end (or a signal), how many sensors samples came
  // in all, and the newest (null before the first).
  RealtimeEvent look(bool ended, std::uint64_t sensors_count, const Sensors* newest);
  // The transition on `event`, with what it does; returns the new state.
  RealtimeState handle(RealtimeEvent event, RealtimeActions& actions);

  std::uint64_t sensors_seen() const { return sensors_seen_; }
  // Peer states of the step before each new one, counted at its odometry while running: how
  // many were due (in range, not reported lost) and how many had come, i.e. within a period.
  std::uint64_t states_due() const { return states_due_; }
  std::uint64_t states_on_time() const { return states_on_time_; }
  // World lost: how long the loop had been without odometry.
  double silent_s() const { return silent_s_; }

 private:
  RealtimeState new_step(RealtimeActions& actions);
  bool world_silent();

  std::vector<ProcessFault> processes_;
  int self_id_;
  double step_s_, startup_timeout_s_, agent_timeout_s_;
  std::function<double()> clock_s_;
  RealtimeState state_ = RealtimeState::kStarting;
  double last_odometry_s_;
  std::int64_t last_step_ = -1;  // of the last command
  std::int64_t body_step_ = 0;   // of `body_`
  std::uint64_t sensors_seen_ = 0;
  BodyState body_;
  std::vector<int> in_range_, nearby_;  // the radio's lists of body_step_
  // Of in_range_, the peers that came into range at most a step ago: their first state this
  // robot takes is of the step after (one of the step they came in may have arrived before this
  // robot's odometry said so, and been dropped), so they are neither counted nor called stale yet.
  std::vector<int> came_in_range_;
  std::map<int, std::int64_t> in_range_from_;  // peer in range: the first step of its time in range
  bool have_state_ = false;
  bool reported_startup_ = false;
  std::optional<double> time_seen_;  // simulated time of the newest odometry this process saw
  std::uint64_t states_due_ = 0, states_on_time_ = 0;
  double silent_s_ = 0.0;
};

// The robot's own view of a peer that hangs or is cut off: when a peer's newest state falls
// behind the robot's step by more than kStalePeerSteps (the controller then extrapolates it; at
// the lost age it counts as lost), and when it is heard again.
class StalePeers {
 public:
  struct Change {
    int peer = 0;
    bool stale = false;             // false: heard again
    std::int64_t behind_steps = 0;  // how far its newest state is behind
    bool operator==(const Change&) const = default;
  };
  // The changes at `step` among the peers in range that have been heard, but for `came_in_range`.
  std::vector<Change> update(const PeerTable& peers, std::int64_t step, const std::vector<int>& came_in_range);

 private:
  std::set<int> stale_;
};

}  // namespace erc::agent
