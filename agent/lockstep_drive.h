// A lockstep agent's steps, as far as they are neither DDS nor threads (the threads are
// agent/lockstep_runner.h's, the writers the node's). Odometry and scan of step k in hand, the
// robot publishes its state for k (simultaneous update), waits for every peer's state of the
// step it must see (common/lockstep.h), decides and commands. A step's inputs that do not come in time
// end the run (no sensors: the world is lost) or are given up on (a silent peer).
//
// Every state a peer in range published for the step passes the network fault model of its link
// once (PeerInbox, in simulated time, as in the in-process runner); what has arrived by then is
// what the robot knows, and whoever did not report in time is known by an older state, or not
// at all. The robot's own sensors pass the model of its link from the world likewise
// (SensorsLink): the step's sample over DDS says the step has begun, what the robot measures is
// the newest that has arrived.
//
// Not thread-safe: the caller serialises every call (but next_state's, which reads only what
// the constructor set).
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <variant>
#include <vector>

#include "agent/agent_inputs.h"
#include "agent/controller.h"
#include "agent/peer_inbox.h"
#include "agent/peer_table.h"
#include "agent/sensors.h"
#include "agent/sensors_link.h"
#include "common/lockstep.h"
#include "common/scenario.h"

namespace erc::agent {

class LockstepDrive {
 public:
  using Clock = std::chrono::steady_clock;

  LockstepDrive(const Scenario& scenario, int self_id);

  // Step 0 from `now` on, waiting for its sensors.
  void start(Clock::time_point now);

  // A step's progress: which step, and whether its sensors are in hand (then its peers' states
  // are awaited).
  struct Progress {
    std::int64_t step = 0;
    bool have_sensors = false;
    bool operator==(const Progress&) const = default;
  };
  Progress progress() const { return {step_, have_sensors_}; }
  // How long the step may wait for what it waits for now, and until when: from the time it
  // took its sensors, or the previous step ended.
  double timeout_s() const;
  Clock::time_point deadline() const;

  // Whether what the step waits for now is in: its sensors, or the states it must see of every
  // peer in range that the world does not report lost (those of a peer the world reports lost
  // are not waited for at all).
  bool inputs_ready(const AgentInputs& inputs) const;

  // After a wait for `waited_on` that ended at `now` (`ready`: its inputs came). Listener-driven,
  // the DDS listener that brings a step's last input drives it, and the waiting thread only
  // looks out for a step that is late.
  enum class Wake {
    kWait,            // nothing to do: wait again
    kDrive,           // the inputs are in
    kGiveUpOnPeers,   // the peers are late: decide without them
    kWorldLost,       // the sensors are late
  };
  Wake wake(const Progress& waited_on, bool ready, bool listener_driven, Clock::time_point now) const;

  // What the step does next with what has arrived; the caller does it (without its lock) and
  // asks again, until nothing is left to do:
  // - with its sensors in, the step takes them and (StepStart) publishes the state of the step,
  //   from odometry, with the simultaneous update; the sequential one does so only at the first
  //   step, and predicts the others. With a communication range the peers in range are then
  //   those the sensors list (AgentInputs::hear_in_range);
  // - with the peers' states in, or `give_up_on_peers` (cleared then), the step decides
  //   (StepInputs) and the drive moves on to the next step.
  // The body is the newest odometry the robot has at the step: the step's own, or with faults
  // on its link from the world an older one (odometry_step), which its state says.
  struct StepStart {
    std::int64_t step = 0;
    BodyState body;
    std::int64_t odometry_step = 0;
    bool publish_state = false;
    std::vector<int> in_range, nearby;  // the radio's lists of the step
  };
  struct StepInputs {
    std::int64_t step = 0;
    BodyState body;
    std::int64_t odometry_step = 0;
    std::int64_t command_step = -1;  // the robot's command the world held for this odometry
    std::vector<Vec3> points, robot_points;
    std::vector<PeerState> peers;  // what has passed the fault model by the step's time
  };
  using Work = std::variant<std::monostate, StepStart, StepInputs>;
  Work next(AgentInputs& inputs, bool& give_up_on_peers, Clock::time_point now);

  // What a step publishes after its decision besides the command: with the sequential update the
  // state it predicts for the next step (the world will integrate exactly this), before the
  // command or after it (LockstepSchedule::state_before_command).
  struct NextState {
    BodyState body;
    bool before_command = false;
  };
  std::optional<NextState> next_state(BodyState body, const Vec3& acceleration) const;

  // The fault models' counts of this robot's incoming links (from its peers and from the world),
  // and what has passed them (link reports).
  std::map<std::pair<int, int>, faults::LinkCounts> link_counts() const;
  const PeerTable& heard() const { return heard_; }

 private:
  StepStart take_sensors(const Sensors& sensors, Clock::time_point now);
  StepInputs take_peers(const PeerTable& delivered, Clock::time_point now);

  int self_id_;
  double step_s_, startup_timeout_s_, agent_timeout_s_;
  double forget_after_s_;
  BodyLimits limits_;
  LockstepSchedule schedule_;
  // The step in progress.
  std::int64_t step_ = 0;
  bool have_sensors_ = false;
  bool published_initial_ = false;  // sequential: the first state, from odometry
  Clock::time_point since_{};
  BodyState body_;
  std::vector<Vec3> points_, robot_points_;
  std::int64_t odometry_step_ = 0;
  std::int64_t command_step_ = -1;
  SensorsLink sensors_link_;
  PeerInbox inbox_;
  PeerTable heard_;
  std::map<int, std::int64_t> fed_step_;  // by peer: the step of the last state put in the inbox
};

}  // namespace erc::agent
