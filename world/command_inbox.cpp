#include "world/command_inbox.h"

#include <algorithm>

namespace erc::world {

CommandInbox::CommandInbox(const Scenario& scenario)
    : scenario_(scenario),
      envelope_(checks::Envelope::of(scenario)),
      schedule_(scenario),
      lost_since_(scenario.robots.size()) {}

CommandInbox::Taken CommandInbox::take(const Command& c, bool from_its_robot, std::int64_t sensors_step,
                                       Clock::time_point now) {
  Taken taken;
  taken.refused = checks::check_command(envelope_, c.robot_id, c.step, c.input.acceleration, c.input.kappa, c.input.leader);
  if (!taken.refused && !from_its_robot) taken.refused = checks::Reason::kWrongSender;
  if (!taken.refused && c.step > sensors_step) taken.refused = checks::Reason::kFutureStep;
  if (taken.refused) return taken;
  const auto it = latest_.try_emplace(c.robot_id).first;
  Latest& l = it->second;
  if (c.step < l.step) {
    taken.refused = checks::Reason::kPastStep;
  } else if (c.incarnation == l.incarnation && c.seq <= l.seq) {
    taken.refused = checks::Reason::kOldSequence;
  }
  if (taken.refused) {
    if (l.step < 0) latest_.erase(it);  // nothing was ever taken from this robot
    return taken;
  }
  taken.new_agent = l.incarnation != 0 && c.incarnation != l.incarnation;
  l = Latest{c.step, c.input, now, world_step_, c.incarnation, c.seq};
  return taken;
}

std::vector<int> CommandInbox::never_heard() const {
  std::vector<int> ids;
  for (const RobotSpec& r : scenario_.robots) {
    if (!latest_.count(r.id)) ids.push_back(r.id);
  }
  return ids;
}

void CommandInbox::set_lost(int index, bool lost, Clock::time_point now) {
  lost_since_.at(index) = lost ? std::optional<Clock::time_point>(now) : std::nullopt;
}

bool CommandInbox::any_lost() const {
  return std::any_of(lost_since_.begin(), lost_since_.end(), [](const auto& t) { return t.has_value(); });
}

std::vector<int> CommandInbox::back() const {
  std::vector<int> out;
  for (int i = 0; i < scenario_.robot_count(); ++i) {
    if (heard_since_lost(i)) out.push_back(i);
  }
  return out;
}

std::vector<int> CommandInbox::missing(std::int64_t step) const {
  std::vector<int> out;
  for (int i = 0; i < scenario_.robot_count(); ++i) {
    if (!lost_since_[i] && latest(i).step < schedule_.command_step_awaited(step)) out.push_back(i);
  }
  return out;
}

std::vector<ControlInput> CommandInbox::lockstep_commands(std::int64_t step) const {
  std::vector<ControlInput> out;
  for (int i = 0; i < scenario_.robot_count(); ++i) {
    const Latest& l = latest(i);
    out.push_back(l.input);
    out.back().age_s = static_cast<double>(std::max<std::int64_t>(0, step - l.step)) * scenario_.step_s;
    out.back().step = l.step;
  }
  return out;
}

CommandInbox::Tick CommandInbox::realtime_tick(Clock::time_point now) const {
  Tick tick;
  for (int i = 0; i < scenario_.robot_count(); ++i) {
    const Latest& l = latest(i);
    const double age_wall_s = std::chrono::duration<double>(now - l.received).count();
    tick.commands.push_back(l.input);
    tick.commands.back().age_s = realtime_command_age_s(world_step_ - l.received_at_step, age_wall_s, scenario_);
    tick.commands.back().step = l.step;
    if (lost_since_[i]) {
      if (heard_since_lost(i)) tick.back.push_back(i);
      continue;
    }
    ++tick.applied;
    if (l.step != world_step_) ++tick.late;
    if (age_wall_s > scenario_.run.agent_timeout_s) tick.silent.push_back(i);
  }
  return tick;
}

const CommandInbox::Latest& CommandInbox::latest(int index) const {
  static const Latest kNone;
  const auto it = latest_.find(scenario_.robots.at(index).id);
  return it == latest_.end() ? kNone : it->second;
}

bool CommandInbox::heard_since_lost(int index) const {
  return lost_since_[index] && latest(index).received > *lost_since_[index];
}

}  // namespace erc::world
