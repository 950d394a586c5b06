#include "world/world.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>

#include "common/yaml_reader.h"
#include "agent/controller_params.h"

namespace erc::world {

double realtime_command_age_s(std::int64_t steps_since_arrival, double wall_since_arrival_s, const Scenario& scenario) {
  return std::min(static_cast<double>(steps_since_arrival) * scenario.step_s,
                  wall_since_arrival_s * scenario.run.time_scale);
}

Vec3 watchdog_acceleration(const Vec3& velocity, double step_s, double u_max_mps2) {
  return clip_norm((Vec3::Zero() - velocity) / step_s, u_max_mps2);  // not -v: no -0 in the records
}

World::World(const Scenario& scenario)
    : scenario_(scenario),
      obstacles_(solid_obstacles(scenario.map)),
      scene_(obstacles_),
      limits_{scenario.v_max_mps, scenario.u_max_mps2},
      scan_range_m_(agent::builtin_params(scenario).width_range == agent::WidthRange::kUnlimited
                        ? std::numeric_limits<double>::infinity()
                        : scenario.sensing_range_m),
      metrics_(scenario.robot_count(), scenario.step_s),
      lost_(scenario.robots.size(), false),
      timed_out_(scenario.robots.size(), false),
      command_steps_(scenario.robots.size(), -1) {
  for (const RobotSpec& r : scenario.robots) {
    bodies_.push_back(BodyState{r.start, Vec3::Zero()});
    StepRow row;
    row.robot = r.id;
    row.p = r.start;
    rows_.push_back(row);
  }
  std::vector<Vec3> at_rest(bodies_.size(), Vec3::Zero());
  const StepOrder order = step_order(at_rest);
  metrics_row_.order_polarization = order.polarization;
  metrics_row_.order_pairwise = order.pairwise;
  measure();
}

SensorScan World::scan(int index) const {
  SensorScan scan;
  const Vec3& p = bodies_.at(index).position;
  for (const ObstaclePoint& o : scene_.nearest_points(p, scan_range_m_)) scan.obstacle_points.push_back(o.point);
  // A robot its agent no longer drives (braked by the watchdog after its timeout, or lost) has
  // most likely stopped telling the others where it is: their sensors see its body like any
  // obstacle's surface, whose contact distance r from a robot's centre is then 2r centre to
  // centre. A command late by less than the timeout is a late tick, not yet a silent agent.
  for (std::size_t j = 0; j < bodies_.size(); ++j) {
    if (static_cast<int>(j) == index || !(lost_[j] || timed_out_[j])) continue;
    const Vec3 toward_self = p - bodies_[j].position;
    const double d = toward_self.norm();
    if (!(d > 0.0) || d - scenario_.radius_m > scan_range_m_) continue;
    scan.obstacle_points.push_back(bodies_[j].position + toward_self * (scenario_.radius_m / d));
  }
  if (!scenario_.detect_robots) return scan;
  // Bodies are spheres of radius r: their nearest point is exact in closed form, without FCL.
  // The range is the sensor's own, also when the width estimate takes every obstacle however
  // far (width_range: unlimited only concerns the published width estimate). As for obstacles,
  // a body counts when its surface is within range, and a sensor inside a body (contact, the
  // run is over) gets its own position.
  const double r = scenario_.radius_m;
  std::vector<std::pair<double, int>> in_range;  // (distance to the surface, robot index)
  for (int j = 0; j < robot_count(); ++j) {
    if (j == index) continue;
    const double surface_m = std::max(0.0, (p - bodies_[j].position).norm() - r);
    if (surface_m <= scenario_.sensing_range_m) in_range.emplace_back(surface_m, j);
  }
  // Nearest first: the order a bounded message (idl/erc_msgs.idl) keeps when it has to cut.
  std::sort(in_range.begin(), in_range.end());
  for (const auto& [surface_m, j] : in_range) {
    const Vec3 from_centre = p - bodies_[j].position;
    const double d = from_centre.norm();
    scan.robot_points.push_back(d <= r ? p : Vec3(bodies_[j].position + (r / d) * from_centre));
  }
  return scan;
}

bool World::in_comm_range(int from, int to) const {
  const double range = scenario_.comm_range_m;
  return range <= 0.0 || (bodies_.at(from).position - bodies_.at(to).position).norm() <= range;
}

std::vector<int> World::heard_by(int index) const {
  return robots_within(index, scenario_.comm_range_m > 0.0 ? scenario_.comm_range_m
                                                           : std::numeric_limits<double>::infinity());
}

std::vector<int> World::robots_within(int index, double distance_m) const {
  std::vector<int> ids;
  for (int j = 0; j < robot_count(); ++j) {
    if (j != index && (bodies_.at(j).position - bodies_.at(index).position).norm() <= distance_m) {
      ids.push_back(scenario_.robots[j].id);
    }
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

Outcome World::advance(const std::vector<ControlInput>& commands) {
  if (outcome_ != Outcome::kRunning) throw std::logic_error("World::advance after the run ended");
  if (commands.size() != bodies_.size()) throw std::invalid_argument("one command per robot");
  ++step_;
  std::vector<Vec3> velocities, accelerations;
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    const ControlInput& c = commands[i];
    command_steps_[i] = c.step;
    // The robot's own watchdog: without a fresh command it stops rather than hold the last one,
    // after the timeout, or (run.stale_command: brake) once its command is two steps old: one
    // late tick is held (a realtime command that missed the tick by a little), the next brakes.
    timed_out_[i] = lost_[i] || c.age_s > scenario_.run.command_timeout_s;
    const bool braking =
        timed_out_[i] || (scenario_.run.stale_command == StaleCommand::kBrake && c.age_s > scenario_.step_s);
    const Vec3 commanded =
        braking ? watchdog_acceleration(bodies_[i].velocity, scenario_.step_s, limits_.u_max_mps2) : c.acceleration;
    const Vec3 applied = integrate(bodies_[i], commanded, scenario_.step_s, limits_);
    StepRow& row = rows_[i];
    row.step = step_;
    row.t_s = time_s();
    row.p = bodies_[i].position;
    row.v = bodies_[i].velocity;
    row.u = applied;
    row.mode = braking ? Mode::kNone : c.mode;
    row.kappa = braking ? 1.0 : c.kappa;
    row.leader = braking ? -1 : c.leader;
    row.braking = braking;
    velocities.push_back(row.v);
    accelerations.push_back(applied);
  }
  const StepOrder order = metrics_.add_step(velocities, accelerations);
  metrics_row_.order_polarization = order.polarization;
  metrics_row_.order_pairwise = order.pairwise;
  measure();

  // Judged on the robots still running; a lost one stands where it stopped.
  bool all_past_goal = true;
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    if (!lost_[i]) all_past_goal = all_past_goal && bodies_[i].position.x() > scenario_.goal_x_m;
  }
  if (!collisions_.empty()) {
    outcome_ = Outcome::kCollision;
  } else if (all_past_goal) {
    outcome_ = Outcome::kSuccess;
  } else if (step_ >= scenario_.steps_limit()) {
    outcome_ = Outcome::kTimeout;
    char limit[32];
    std::snprintf(limit, sizeof limit, "%g", scenario_.time_limit_s);  // 60, not 60.000000
    reason_ = std::string("time limit of ") + limit + " s reached";
  }
  return outcome_;
}

void World::finish(Outcome outcome, const std::string& reason, const std::vector<int>& lost) {
  for (int id : lost) set_lost(scenario_.index_of(id), true);
  outcome_ = outcome;
  reason_ = reason;
}

void World::fail_start(const std::vector<int>& missing) {
  char tail[96];
  std::snprintf(tail, sizeof tail, " sent no command for step %ld within %.1f s (start-up)", static_cast<long>(step_),
                scenario_.run.startup_timeout_s);
  finish(Outcome::kAgentLost, (missing.size() > 1 ? "robots " : "robot ") + yaml::join(missing) + tail, missing);
}

void World::set_lost(int index, bool lost) {
  if (lost_.at(index) == lost) return;
  lost_[index] = lost;
  const int id = scenario_.robots[index].id;
  if (lost) {
    losses_.push_back({id, step_, time_s()});
    if (outcome_ == Outcome::kRunning && std::all_of(lost_.begin(), lost_.end(), [](bool l) { return l; })) {
      outcome_ = Outcome::kAgentLost;
      reason_ = every_robot_lost_reason();
    }
    return;
  }
  for (auto it = losses_.rbegin(); it != losses_.rend(); ++it) {
    if (it->robot != id) continue;
    it->rejoined = true;
    it->rejoined_step = step_;
    it->rejoined_t_s = time_s();
    break;
  }
}

std::vector<int> World::lost_robots() const {
  std::vector<int> ids;
  for (std::size_t i = 0; i < lost_.size(); ++i) {
    if (lost_[i]) ids.push_back(scenario_.robots[i].id);
  }
  return ids;
}

std::string World::every_robot_lost_reason() const {
  std::string when;
  for (const RobotSpec& r : scenario_.robots) {
    const auto last = std::find_if(losses_.rbegin(), losses_.rend(), [&](const LossEvent& l) { return l.robot == r.id; });
    char buf[64];
    std::snprintf(buf, sizeof buf, "%srobot %d at %.2f s", when.empty() ? "" : ", ", r.id, last->t_s);
    when += buf;
  }
  char head[96];
  std::snprintf(head, sizeof head, "every robot lost (no command for %.1f s): ", scenario_.run.agent_timeout_s);
  return head + when;
}

void World::measure() {
  const double r = scenario_.radius_m;
  StepMetrics& m = metrics_row_;
  m.step = step_;
  m.t_s = time_s();
  m.min_robot_distance_m = m.min_obstacle_clearance_m = std::numeric_limits<double>::infinity();
  m.closest_robot_a = m.closest_robot_b = m.clearance_robot = -1;
  m.nearest_obstacle.clear();
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    const Vec3& p = bodies_[i].position;
    for (std::size_t j = i + 1; j < bodies_.size(); ++j) {
      const double d = (p - bodies_[j].position).norm();
      if (d < m.min_robot_distance_m) {
        m.min_robot_distance_m = d;
        m.closest_robot_a = scenario_.robots[i].id;
        m.closest_robot_b = scenario_.robots[j].id;
      }
      if (d < 2.0 * r) {
        collisions_.push_back({time_s(), step_, CollisionKind::kRobotRobot, scenario_.robots[i].id,
                               scenario_.robots[j].id, "", d});
      }
    }
    // Wholly outside the arena (centre more than r beyond it): around the walls, not grazing.
    const MapSpec& a = scenario_.map;
    if (p.x() < a.x_min_m - r || p.x() > a.x_max_m + r || p.y() < a.y_min_m - r || p.y() > a.y_max_m + r) {
      left_arena_.insert(scenario_.robots[i].id);
    }
    int nearest = -1;
    const double c = scene_.clearance(p, &nearest);
    if (c < m.min_obstacle_clearance_m) {
      m.min_obstacle_clearance_m = c;
      m.clearance_robot = scenario_.robots[i].id;
      m.nearest_obstacle = obstacles_[nearest].name;
    }
    if (c < r && nearest >= 0) {
      collisions_.push_back({time_s(), step_, CollisionKind::kRobotObstacle, scenario_.robots[i].id,
                             nearest, obstacles_[nearest].name, c});
    }
  }
  count_modes(rows_, m);
  metrics_.add_distances(m.min_robot_distance_m, m.min_obstacle_clearance_m);
}

RunSummary World::summary() const {
  RunSummary s;
  metrics_.fill(s);
  s.outcome = outcome_;
  s.reason = reason_;
  s.collisions = collisions_;
  for (const LossEvent& l : losses_) {
    if (std::find(s.lost_robots.begin(), s.lost_robots.end(), l.robot) == s.lost_robots.end()) s.lost_robots.push_back(l.robot);
  }
  s.losses = losses_;
  s.left_arena.assign(left_arena_.begin(), left_arena_.end());
  s.controller = scenario_.controller.name.text();
  s.scenario = scenario_.name;
  s.seed = scenario_.seed;
  s.clock = to_string(scenario_.run.clock);
  s.update = to_string(scenario_.run.update);
  return s;
}

}  // namespace erc::world
