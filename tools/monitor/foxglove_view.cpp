#include "tools/monitor/foxglove_view.h"

#include <stdexcept>
#include <vector>

#include "common/recording/swarm_channels.h"

namespace erc::monitor {
namespace {

// The channels, in the order the server advertises them.
enum ChannelIndex : std::size_t { kStatus, kState, kLinks, kScene, kFrames, kLog };
// The scene and frames at most this often (a swarm's steps come faster than anyone looks), and
// the map again this often for clients that subscribed since.
constexpr std::chrono::milliseconds kScenePeriod(50);
constexpr std::chrono::seconds kMapPeriod(1);

foxglove::Channel to_server(const recording::SwarmChannel& c) {
  return {c.topic, c.message_encoding, c.schema_name, c.schema_encoding, c.schema};
}

std::vector<foxglove::Channel> channels() {
  return {to_server(recording::world_status_channel()), to_server(recording::state_channel()),
          to_server(recording::links_channel()),        to_server(recording::scene_channel()),
          to_server(recording::frames_channel()),       to_server(recording::log_channel())};
}

}  // namespace

FoxgloveView::FoxgloveView(foxglove::ServerOptions options, const Scenario* scenario)
    : scenario_(scenario),
      map_(scenario ? recording::map_scene_json(*scenario) : ""),
      server_(std::move(options), channels()),
      step_s_(scenario ? scenario->step_s : 0.0) {}

std::uint64_t FoxgloveView::time_of(std::int64_t step) const {
  return recording::time_ns(static_cast<double>(step) * step_s_);
}

void FoxgloveView::on_state(const wire::StateMessage& m, std::string_view cdr) {
  std::lock_guard<std::mutex> lock(mutex_);
  server_.publish(kState, time_of(m.header.step), cdr);
  StepRow& row = robots_[m.robot_id];
  row.robot = m.robot_id;
  row.step = m.header.step;
  row.p = m.body.position;
  row.v = m.body.velocity;
  row.mode = m.mode;
  row.kappa = m.kappa;
  row.leader = m.leader;
}

void FoxgloveView::on_status(const wire::StatusMessage& m, std::string_view cdr) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!scenario_ && m.step_s > 0) step_s_ = m.step_s;
  const std::uint64_t ns = recording::time_ns(m.sim_time_s);
  server_.time(ns);
  server_.publish(kStatus, ns, cdr);
  for (; collisions_logged_ < m.collisions.size(); ++collisions_logged_) {
    const CollisionEvent& c = m.collisions[collisions_logged_];
    const std::string other = c.kind == CollisionKind::kRobotRobot ? "robot " + std::to_string(c.other) : "an obstacle";
    server_.publish(kLog, recording::time_ns(c.t_s),
                    recording::log_json({recording::time_ns(c.t_s), recording::kError,
                                         "contact: robot " + std::to_string(c.robot) + " and " + other}));
  }
  if (m.phase == wire::WorldPhase::kEnded && !end_logged_) {
    end_logged_ = true;
    server_.publish(kLog, ns, recording::log_json({ns, m.outcome == Outcome::kSuccess ? recording::kInfo : recording::kWarning,
                                                   std::string("the run ended: ") + to_string(m.outcome)}));
  }
  publish_robots(ns);
}

void FoxgloveView::on_links(const wire::LinkReportMessage& m, std::string_view cdr) {
  std::lock_guard<std::mutex> lock(mutex_);
  server_.publish(kLinks, time_of(m.header.step), cdr);
}

void FoxgloveView::publish_robots(std::uint64_t ns) {
  const Clock::time_point now = Clock::now();
  if (!map_.empty() && (!last_map_ || now - *last_map_ >= kMapPeriod)) {
    server_.publish(kScene, ns, map_);
    last_map_ = now;
  }
  if (last_scene_ && now - *last_scene_ < kScenePeriod) return;
  last_scene_ = now;
  if (!server_.subscribed(kScene) && !server_.subscribed(kFrames)) return;
  std::vector<StepRow> rows;
  for (const auto& [id, row] : robots_) rows.push_back(row);
  const recording::SceneAndFrames robots = recording::robots_json(rows, ns, scenario_ ? scenario_->radius_m : 0.3);
  server_.publish(kScene, ns, robots.scene);
  server_.publish(kFrames, ns, robots.frames);
}

}  // namespace erc::monitor
