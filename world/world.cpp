#include "world/world.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace erc::world {

World::World(const Scenario& scenario)
    : scenario_(scenario),
      obstacles_(solid_obstacles(scenario.map)),
      scene_(obstacles_),
      limits_{scenario.v_max_mps, scenario.u_max_mps2},
      scan_range_m_(scenario.controller.width_range == WidthRange::kUnlimited
                        ? std::numeric_limits<double>::infinity()
                        : scenario.sensing_range_m),
      metrics_(scenario.robot_count(), scenario.step_s) {
  for (const RobotSpec& r : scenario.robots) {
    bodies_.push_back(BodyState{r.start, Vec3::Zero()});
    StepRow row;
    row.robot = r.id;
    row.p = r.start;
    rows_.push_back(row);
  }
  measure();
}

std::vector<Vec3> World::scan(int index) const {
  std::vector<Vec3> points;
  for (const ObstaclePoint& o : scene_.nearest_points(bodies_.at(index).position, scan_range_m_)) {
    points.push_back(o.point);
  }
  return points;
}

Outcome World::advance(const std::vector<ControlInput>& commands) {
  if (outcome_ != Outcome::kRunning) throw std::logic_error("World::advance after the run ended");
  if (commands.size() != bodies_.size()) throw std::invalid_argument("one command per robot");
  ++step_;
  std::vector<Vec3> velocities, accelerations;
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    const Vec3 applied = integrate(bodies_[i], commands[i].acceleration, scenario_.step_s, limits_);
    StepRow& row = rows_[i];
    row.step = step_;
    row.t_s = time_s();
    row.p = bodies_[i].position;
    row.v = bodies_[i].velocity;
    row.u = applied;
    row.mode = commands[i].mode;
    row.kappa = commands[i].kappa;
    row.leader = commands[i].leader;
    velocities.push_back(row.v);
    accelerations.push_back(applied);
  }
  metrics_.add_step(velocities, accelerations);
  measure();

  bool all_past_goal = true;
  for (const BodyState& b : bodies_) all_past_goal = all_past_goal && b.position.x() > scenario_.goal_x_m;
  if (!collisions_.empty()) {
    outcome_ = Outcome::kCollision;
  } else if (all_past_goal) {
    outcome_ = Outcome::kSuccess;
  } else if (step_ >= scenario_.steps_limit()) {
    outcome_ = Outcome::kTimeout;
    reason_ = "time limit of " + std::to_string(scenario_.time_limit_s) + " s reached";
  }
  return outcome_;
}

void World::finish(Outcome outcome, const std::string& reason, const std::vector<int>& lost) {
  outcome_ = outcome;
  reason_ = reason;
  lost_ = lost;
}

void World::measure() {
  const double r = scenario_.radius_m;
  double min_robot = std::numeric_limits<double>::infinity();
  double min_clearance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    const Vec3& p = bodies_[i].position;
    for (std::size_t j = i + 1; j < bodies_.size(); ++j) {
      const double d = (p - bodies_[j].position).norm();
      min_robot = std::min(min_robot, d);
      if (d < 2.0 * r) {
        collisions_.push_back({time_s(), step_, CollisionKind::kRobotRobot, scenario_.robots[i].id,
                               scenario_.robots[j].id, "", d});
      }
    }
    // Wholly outside the arena (centre more than r beyond it): around the walls, not grazing.
    const MapSpec& m = scenario_.map;
    if (p.x() < m.x_min_m - r || p.x() > m.x_max_m + r || p.y() < m.y_min_m - r || p.y() > m.y_max_m + r) {
      left_arena_.insert(scenario_.robots[i].id);
    }
    int nearest = -1;
    const double c = scene_.clearance(p, &nearest);
    min_clearance = std::min(min_clearance, c);
    if (c < r && nearest >= 0) {
      collisions_.push_back({time_s(), step_, CollisionKind::kRobotObstacle, scenario_.robots[i].id,
                             nearest, obstacles_[nearest].name, c});
    }
  }
  min_robot_distance_m_ = min_robot;
  min_obstacle_clearance_m_ = min_clearance;
  metrics_.add_distances(min_robot, min_clearance);
}

RunSummary World::summary() const {
  RunSummary s;
  metrics_.fill(s);
  s.outcome = outcome_;
  s.reason = reason_;
  s.collisions = collisions_;
  s.lost_robots = lost_;
  s.left_arena.assign(left_arena_.begin(), left_arena_.end());
  s.controller = scenario_.controller.name;
  s.scenario = scenario_.name;
  s.seed = scenario_.seed;
  s.clock = to_string(scenario_.run.clock);
  s.update = to_string(scenario_.run.update);
  return s;
}

}  // namespace erc::world
