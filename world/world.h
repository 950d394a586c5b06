// The simulated world: bodies, obstacles, range sensors and ground truth. One step of the world
// is one call of advance(); the tick order is fixed there.
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "common/dynamics.h"
#include "common/metrics.h"
#include "common/run_record.h"
#include "common/scenario.h"
#include "world/obstacle_scene.h"

namespace erc::world {

// The command watchdog's acceleration: toward rest, at most u_max (what a controller's
// acceleration_toward(0) gives), so that a robot at rest stays at rest.
Vec3 watchdog_acceleration(const Vec3& velocity, double step_s, double u_max_mps2);

// A realtime command's age in simulated seconds (ControlInput::age_s): the lesser of the world's
// steps since it arrived times tau and the wall time since then times run.time_scale, so that on
// a loaded machine neither the world's own late ticks nor the burst of ticks that catches up
// after them count against the robot's controller.
double realtime_command_age_s(std::int64_t steps_since_arrival, double wall_since_arrival_s, const Scenario& scenario);

// What a robot's controller asked for at one step, as the world records it.
struct ControlInput {
  Vec3 acceleration = Vec3::Zero();
  Mode mode = Mode::kFormation;
  double kappa = 1.0;
  int leader = -1;
  // How old the command is when the world applies it, in simulated seconds: 0 for the step's own
  // command (lockstep, the in-process runner), (k - j) tau for one of an earlier step j, and in
  // realtime realtime_command_age_s since it arrived. Older than run.command_timeout_s, the
  // robot's watchdog brakes it instead.
  double age_s = 0.0;
  std::int64_t step = -1;  // the step the command was decided at; -1: none (the robot never commanded)
};

// One robot's range scan, as a sensor driver that segments the robots out of the returns
// delivers it: the controller's width estimate (eq. 12) and mode switch keep reading obstacle
// points only, and a controller that knows nothing of robot points sees what it always saw.
struct SensorScan {
  std::vector<Vec3> obstacle_points;  // nearest point of every obstacle within scan_range_m(), by obstacle index
  std::vector<Vec3> robot_points;     // with sensing.detect_robots, else none: see World::scan
};

class World {
 public:
  explicit World(const Scenario& scenario);

  const Scenario& scenario() const { return scenario_; }
  int robot_count() const { return static_cast<int>(bodies_.size()); }
  std::int64_t step() const { return step_; }
  double time_s() const { return static_cast<double>(step_) * scenario_.step_s; }
  const BodyState& body(int index) const { return bodies_.at(index); }
  // Range of the synthesized sensor: the sensing range, or unlimited for the published
  // implementation's width estimate (controller.width_range: unlimited).
  double scan_range_m() const { return scan_range_m_; }
  // Robot `index`'s scan. Obstacle points: the nearest point of every obstacle within
  // scan_range_m(), by obstacle index, then the nearest point of the body of every other robot
  // that is lost or that the watchdog's timeout braked at the last step, within that range, in
  // robot order.
  // Robot points (sensing.detect_robots): the nearest point of the body (a sphere of radius r)
  // of every other robot within the sensing range, nearest first (ties by robot index).
  SensorScan scan(int index) const;
  // The radio: whether what robot `from` sends at this step reaches robot `to` (indices), by
  // their true positions: within sensing.comm_range_m, or always when that is 0.
  bool in_comm_range(int from, int to) const;
  // The ids of the other robots whose messages reach robot `index` at this step, by id; with
  // sensing.comm_range_m 0 every other robot.
  std::vector<int> heard_by(int index) const;
  // The ids of the other robots within `distance_m` of robot `index` (true positions), by id.
  std::vector<int> robots_within(int index, double distance_m) const;

  // Applies one command per robot (in robot order), integrates to the next step, checks
  // collisions, the goal and the time limit. A robot that is lost, or whose command is older
  // than run.command_timeout_s (with run.stale_command: brake, older than the step's own),
  // brakes instead (watchdog_acceleration); the row reads braking. Returns the outcome so
  // far (kRunning to go on): success once every robot not lost is past the goal.
  Outcome advance(const std::vector<ControlInput>& commands);
  // The step of robot `index`'s command the last advance held (ControlInput::step; -1 before the
  // first): the sensors tell the robot how late its commands take effect.
  std::int64_t command_step(int index) const { return command_steps_.at(index); }
  // Ends the run from outside (an interrupt, agents that never joined: `lost`, from this step).
  void finish(Outcome outcome, const std::string& reason, const std::vector<int>& lost = {});
  // Agents that never sent their first command (ids) within run.startup_timeout_s: the start
  // failed, and they are lost. The reason names every one (a fixed buffer once cut "(start-up)"
  // off a long list, and scripts look for it).
  void fail_start(const std::vector<int>& missing);

  // Agents: the node decides when one is lost (nothing heard for run.agent_timeout_s of wall
  // time) and when it is back (heard again, e.g. a restarted agent). From the current step a
  // lost robot stays in the world braked to rest: collided with, seen by the others' scans,
  // not waited for at the goal. Once every robot is lost the run ends with kAgentLost.
  void set_lost(int index, bool lost);
  bool lost(int index) const { return lost_.at(index); }
  std::vector<int> lost_robots() const;  // ids of the robots lost now, in robot order
  const std::vector<LossEvent>& losses() const { return losses_; }

  Outcome outcome() const { return outcome_; }
  // Rows of the current step, one per robot (after construction: the start, step 0).
  const std::vector<StepRow>& rows() const { return rows_; }
  double min_robot_distance_m() const { return metrics_row_.min_robot_distance_m; }
  double min_obstacle_clearance_m() const { return metrics_row_.min_obstacle_clearance_m; }
  // Everything measured at the current step (order, distances, clearance, modes): metrics.csv.
  const StepMetrics& step_metrics() const { return metrics_row_; }
  // The same over the run so far, the start included.
  double run_min_robot_distance_m() const { return metrics_.min_robot_distance_m(); }
  double run_min_obstacle_clearance_m() const { return metrics_.min_obstacle_clearance_m(); }
  double run_order_polarization() const { return metrics_.mean_polarization(); }
  double run_order_pairwise() const { return metrics_.mean_pairwise(); }
  const std::vector<CollisionEvent>& collisions() const { return collisions_; }
  // Metrics so far, outcome and collisions included; wall time is the caller's to fill.
  RunSummary summary() const;

 private:
  void measure();  // ground-truth distances and collisions at the current step
  std::string every_robot_lost_reason() const;

  Scenario scenario_;
  std::vector<Obstacle> obstacles_;  // solid_obstacles(map): the scene's, by index
  ObstacleScene scene_;
  BodyLimits limits_;
  double scan_range_m_;
  std::vector<BodyState> bodies_;
  std::vector<StepRow> rows_;
  std::int64_t step_ = 0;
  MetricsAccumulator metrics_;
  StepMetrics metrics_row_;
  std::vector<CollisionEvent> collisions_;
  Outcome outcome_ = Outcome::kRunning;
  std::string reason_;
  std::vector<bool> lost_;  // by robot index, now
  std::vector<bool> timed_out_;  // by robot index: the watchdog's timeout braked it at the last step
  std::vector<std::int64_t> command_steps_;  // by robot index: of the command the last step held
  std::vector<LossEvent> losses_;
  std::set<int> left_arena_;  // ids
};

}  // namespace erc::world
