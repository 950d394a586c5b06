#include "agent/realtime_loop.h"

#include <algorithm>
#include <cassert>
#include <utility>

#include "common/process_faults.h"

namespace erc::agent {

RealtimeLoop::RealtimeLoop(const Scenario& scenario, int self_id, std::function<double()> clock_s)
    : processes_(scenario.faults.processes),
      self_id_(self_id),
      step_s_(scenario.step_s),
      startup_timeout_s_(scenario.run.startup_timeout_s),
      agent_timeout_s_(scenario.run.agent_timeout_s),
      clock_s_(std::move(clock_s)),
      last_odometry_s_(clock_s_()) {}

bool RealtimeLoop::startup_report_due() {
  if (state_ != RealtimeState::kStarting || reported_startup_ || clock_s_() <= 0.5 * startup_timeout_s_) return false;
  reported_startup_ = true;
  return true;
}

RealtimeEvent RealtimeLoop::look(bool ended, std::uint64_t sensors_count, const Sensors* newest) {
  if (ended) return RealtimeEvent::kEnded;
  const bool fresh = sensors_count > sensors_seen_;
  sensors_seen_ = sensors_count;
  if (!fresh) return RealtimeEvent::kQuiet;
  assert(newest != nullptr);
  if (newest->step == last_step_) return RealtimeEvent::kRepeatedStep;
  body_ = newest->body;
  body_step_ = newest->step;
  std::map<int, std::int64_t> from;
  came_in_range_.clear();
  for (int peer : newest->in_range) {
    const auto it = in_range_from_.find(peer);
    const std::int64_t first = it != in_range_from_.end() ? it->second : newest->step;
    from[peer] = first;
    if (newest->step - first < 2) came_in_range_.push_back(peer);
  }
  in_range_from_ = std::move(from);
  in_range_ = newest->in_range;
  nearby_ = newest->nearby;
  have_state_ = true;
  return RealtimeEvent::kNewStep;
}

RealtimeState RealtimeLoop::handle(RealtimeEvent event, RealtimeActions& actions) {
  assert(!over());
  switch (event) {
    case RealtimeEvent::kEnded:
      return state_ = RealtimeState::kEnded;
    case RealtimeEvent::kNewStep:
      return state_ = new_step(actions);
    case RealtimeEvent::kRepeatedStep:
      // The world repeats a step while it waits for commands (the start). Best effort sends a
      // command once: if it left before this writer had matched the world's reader, it is
      // gone, and the world would wait for it forever. A repeated step is answered again.
      last_odometry_s_ = clock_s_();
      actions.repeat_command(last_step_);
      break;
    case RealtimeEvent::kQuiet:
      break;
  }
  if (have_state_) actions.publish_state(body_step_, body_);  // keep peers and monitors informed
  actions.report(body_step_);
  if (world_silent()) state_ = RealtimeState::kWorldLost;
  return state_;
}

RealtimeState RealtimeLoop::new_step(RealtimeActions& actions) {
  // Scheduled process faults land at their simulated time; a restarted agent starts after its
  // own restart's time and so does not carry it out again.
  const double t = static_cast<double>(body_step_) * step_s_;
  if (time_seen_) {
    for (const ProcessFault& f : faults_due(processes_, self_id_, *time_seen_, t)) actions.carry_out(f);
  }
  time_seen_ = t;
  last_odometry_s_ = clock_s_();  // after a pause, not before it
  actions.follow_radio(body_step_, in_range_, nearby_);
  if (state_ == RealtimeState::kRunning) {
    const PeerTable::Delivery d = actions.delivery_of(body_step_ - 1, came_in_range_);
    states_due_ += static_cast<std::uint64_t>(d.peers);
    states_on_time_ += static_cast<std::uint64_t>(d.delivered);
  }
  actions.publish_state(body_step_, body_);
  // The swarm starts together: no command until every peer has been heard (the world keeps
  // publishing the start meanwhile), unless the start-up timeout runs out.
  if (!actions.heard_from_all() && clock_s_() < startup_timeout_s_) return state_;
  last_step_ = body_step_;
  actions.command(body_step_, body_, came_in_range_);
  actions.report(body_step_);
  return RealtimeState::kRunning;
}

bool RealtimeLoop::world_silent() {
  const double silent_s = clock_s_() - last_odometry_s_;
  const double limit_s = last_step_ < 0 ? startup_timeout_s_ : agent_timeout_s_ * 2;
  if (silent_s <= limit_s) return false;
  silent_s_ = silent_s;
  return true;
}

std::vector<StalePeers::Change> StalePeers::update(const PeerTable& peers, std::int64_t step,
                                                   const std::vector<int>& came_in_range) {
  std::vector<Change> changes;
  for (int peer : peers.audible_ids()) {
    if (std::find(came_in_range.begin(), came_in_range.end(), peer) != came_in_range.end()) continue;
    const PeerSample* s = peers.latest(peer);
    if (s == nullptr) continue;
    const std::int64_t behind = step - s->step;
    const bool stale = behind > kStalePeerSteps;
    if (stale == (stale_.count(peer) > 0)) continue;
    if (stale) {
      stale_.insert(peer);
    } else {
      stale_.erase(peer);
    }
    changes.push_back(Change{peer, stale, behind});
  }
  return changes;
}

}  // namespace erc::agent
