#include "agent/lockstep_drive.h"

#include <algorithm>
#include <utility>

#include "common/dynamics.h"

namespace erc::agent {

LockstepDrive::LockstepDrive(const Scenario& scenario, int self_id)
    : self_id_(self_id),
      step_s_(scenario.step_s),
      startup_timeout_s_(scenario.run.startup_timeout_s),
      agent_timeout_s_(scenario.run.agent_timeout_s),
      forget_after_s_(forget_peer_after_s(builtin_params(scenario), scenario.step_s)),
      limits_{scenario.v_max_mps, scenario.u_max_mps2},
      schedule_(scenario),
      sensors_link_(self_id, scenario.faults.network, scenario.step_s),
      inbox_(self_id, scenario.faults.network),
      heard_(self_id, scenario.robot_ids()) {}

void LockstepDrive::start(Clock::time_point now) {
  step_ = 0;
  have_sensors_ = false;
  published_initial_ = false;
  since_ = now;
}

double LockstepDrive::timeout_s() const {
  // The start may take the whole start-up timeout, and so may step 1's sensors: the world waits
  // that long for the last robot's first command. Later a step waits twice the agent timeout
  // for its sensors, so that the world, not this robot, is the one that declares a loss. A
  // silent peer is given up on at half the agent timeout, so that this robot's command still
  // reaches the world in time and only the silent one is declared lost.
  const double sensors_timeout_s = step_ <= 1 ? startup_timeout_s_ : agent_timeout_s_ * 2;
  return !have_sensors_ || step_ == 0 ? sensors_timeout_s : 0.5 * agent_timeout_s_;
}

LockstepDrive::Clock::time_point LockstepDrive::deadline() const {
  return since_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s()));
}

bool LockstepDrive::inputs_ready(const AgentInputs& inputs) const {
  if (!have_sensors_) return inputs.sensors() != nullptr && inputs.sensors()->step >= step_;
  const PeerTable& delivered = inputs.peers();
  const std::vector<int>& world_lost = inputs.world_lost();
  for (int peer : delivered.audible_ids()) {
    if (std::find(world_lost.begin(), world_lost.end(), peer) != world_lost.end()) continue;
    const PeerSample* s = delivered.latest(peer);
    if (s == nullptr || s->step < schedule_.peer_step_seen(self_id_, peer, step_)) return false;
  }
  return true;
}

LockstepDrive::Wake LockstepDrive::wake(const Progress& waited_on, bool ready, bool listener_driven,
                                        Clock::time_point now) const {
  // Late: nothing came, the time is up, and nobody else has moved the step on meanwhile.
  const bool late = !ready && progress() == waited_on && now >= deadline();
  if (late) return waited_on.have_sensors ? Wake::kGiveUpOnPeers : Wake::kWorldLost;
  return ready && !listener_driven ? Wake::kDrive : Wake::kWait;
}

LockstepDrive::Work LockstepDrive::next(AgentInputs& inputs, bool& give_up_on_peers, Clock::time_point now) {
  if (!have_sensors_) {
    if (!inputs_ready(inputs)) return {};
    inputs.hear_in_range();
    return take_sensors(*inputs.sensors(), now);
  }
  if (!give_up_on_peers && !inputs_ready(inputs)) return {};
  give_up_on_peers = false;
  return take_peers(inputs.peers(), now);
}

LockstepDrive::StepStart LockstepDrive::take_sensors(const Sensors& sensors, Clock::time_point now) {
  step_ = sensors.step;
  const Sensors& measured = sensors_link_.deliver(sensors);
  body_ = measured.body;
  odometry_step_ = measured.step;
  command_step_ = measured.command_step;
  points_ = measured.points;
  robot_points_ = measured.robot_points;
  have_sensors_ = true;
  since_ = now;
  const bool publish = !schedule_.predicts_next_state() || !published_initial_;
  published_initial_ = true;
  // The radio's lists are the world's of this step, whatever the robot measures: they stand for
  // whose states reach it now.
  return StepStart{step_, body_, odometry_step_, publish, sensors.in_range, sensors.nearby};
}

LockstepDrive::StepInputs LockstepDrive::take_peers(const PeerTable& delivered, Clock::time_point now) {
  const double t = static_cast<double>(step_) * step_s_;
  for (int peer : delivered.audible_ids()) {
    const PeerSample* s = delivered.latest(peer);
    std::int64_t& fed = fed_step_.try_emplace(peer, -1).first->second;
    if (s != nullptr && s->step == schedule_.peer_step_seen(self_id_, peer, step_) && s->step > fed) {
      inbox_.send(*s, t, kStateSampleBytes);
      fed = s->step;
    }
  }
  for (const PeerSample& s : inbox_.take_arrived(t)) heard_.update(s, t);
  StepInputs in{step_, body_, odometry_step_, command_step_, std::move(points_), std::move(robot_points_),
                heard_.known_peers(step_, step_s_, forget_after_s_)};
  step_ = in.step + 1;
  have_sensors_ = false;
  since_ = now;
  return in;
}

std::map<std::pair<int, int>, faults::LinkCounts> LockstepDrive::link_counts() const {
  std::map<std::pair<int, int>, faults::LinkCounts> counts = inbox_.model().counts();
  for (const auto& [link, c] : sensors_link_.model().counts()) counts[link] += c;
  return counts;
}

std::optional<LockstepDrive::NextState> LockstepDrive::next_state(BodyState body, const Vec3& acceleration) const {
  if (!schedule_.predicts_next_state()) return std::nullopt;
  integrate(body, acceleration, step_s_, limits_);
  return NextState{body, schedule_.state_before_command(self_id_)};
}

}  // namespace erc::agent
