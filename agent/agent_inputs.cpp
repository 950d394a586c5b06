#include "agent/agent_inputs.h"

#include <algorithm>
#include <utility>

namespace erc::agent {
namespace {

checks::Reason refusal_reason(PeerVerdict verdict) {
  switch (verdict) {
    case PeerVerdict::kUnknownId:
      return checks::Reason::kUnknownRobot;
    case PeerVerdict::kNonFinite:
      return checks::Reason::kNonFinite;
    case PeerVerdict::kStaleSeq:
      return checks::Reason::kOldSequence;
    case PeerVerdict::kStaleIncarnation:
      return checks::Reason::kStaleIncarnation;
    default:
      return checks::Reason::kWrongSender;  // kSelf: another participant speaking for this robot
  }
}

}  // namespace

AgentInputs::AgentInputs(const Scenario& scenario, int self_id)
    : self_id_(self_id),
      lockstep_(scenario.run.clock == ClockMode::kLockstep),
      ranged_(scenario.comm_range_m > 0.0),
      step_s_(scenario.step_s),
      forget_after_s_(forget_peer_after_s(builtin_params(scenario), scenario.step_s)),
      envelope_(checks::Envelope::of(scenario)),
      peers_(self_id, scenario.robot_ids()) {
  if (ranged_) peers_.set_audible({});  // in range of nobody until the world's first sensors say
}

AgentInputs::StateVerdict AgentInputs::take_state(const PeerSample& s, const checks::Sender& sender, double now_s) {
  // Realtime, with a communication range: only what the world's radio lets through now reaches
  // the robot. (Lockstep filters per step instead, agent/lockstep_drive.h: a peer's state of a
  // step may come before this robot's sensors say who is in range at that step.)
  if (ranged_ && !lockstep_ && !peers_.audible(s.id)) return {};
  StateVerdict v;
  v.refused = checks::check_state(envelope_, s.id, s.step, s.odometry(), s.position, s.velocity, s.kappa, s.leader);
  if (!v.refused && !sender.is_robot(s.id)) v.refused = checks::Reason::kWrongSender;
  if (!v.refused) {
    v.refused = checks::check_step(checks::peer_state_window(world_step_, lockstep_, step_s_, forget_after_s_), s.step);
  }
  if (v.refused) return v;
  const bool known = peers_.latest(s.id) != nullptr;
  const PeerVerdict verdict = peers_.update(s, now_s);
  v.taken = accepted(verdict);
  v.restarted = verdict == PeerVerdict::kNewIncarnation && known;
  if (!v.taken) v.refused = refusal_reason(verdict);
  return v;
}

std::optional<checks::Reason> AgentInputs::take_sensors(Sensors o, int robot_id, double range_m,
                                                        const checks::Sender& sender) {
  std::optional<checks::Reason> refused =
      checks::check_sensors(envelope_, robot_id, o.step, o.body.position, o.body.velocity, range_m);
  if (!refused && robot_id != self_id_) refused = checks::Reason::kUnknownRobot;  // not for this robot
  if (!refused && !sender.is_world()) refused = checks::Reason::kWrongSender;
  if (!refused && sensors_ && o.step < sensors_->step) refused = checks::Reason::kPastStep;
  if (refused) return refused;
  world_step_ = std::max(world_step_, o.step);
  sensors_ = std::move(o);
  ++sensors_count_;
  return std::nullopt;
}

std::optional<checks::Reason> AgentInputs::take_status(std::int64_t step, bool ended, std::vector<int> lost,
                                                       const checks::Sender& sender) {
  std::optional<checks::Reason> refused = checks::check_status(envelope_, step);
  if (!refused && !sender.is_world()) refused = checks::Reason::kWrongSender;
  if (refused) return refused;
  if (ended) ended_ = true;
  world_lost_ = std::move(lost);
  world_step_ = std::max(world_step_, step);
  return std::nullopt;
}

void AgentInputs::hear_in_range() {
  if (ranged_ && sensors_) peers_.set_audible(sensors_->in_range);
}

PeerTable::Delivery AgentInputs::delivery_of(std::int64_t step, const std::vector<int>& skip) const {
  std::vector<int> not_due = world_lost_;
  not_due.insert(not_due.end(), skip.begin(), skip.end());
  return peers_.delivery_of(step, not_due);
}

std::vector<PeerState> AgentInputs::known_peers(std::int64_t step) const {
  return peers_.known_peers(step, step_s_, forget_after_s_);
}

}  // namespace erc::agent
