#include "world/world_messages.h"

#include <algorithm>
#include <utility>

namespace erc::world {

wire::SensorsMessage sensors_message(const World& world, const Scenario& scenario, int index, SensorScan scan,
                                     const wire::Header& header) {
  wire::SensorsMessage m{scenario.robots[index].id,
                         header,
                         world.body(index),
                         {},
                         {},
                         world.scan_range_m(),
                         std::move(scan.obstacle_points),
                         std::move(scan.robot_points),
                         world.command_step(index)};
  if (scenario.comm_range_m > 0.0) {
    m.in_range = world.heard_by(index);
    for (int near : world.robots_within(index, scenario.comm_range_m + scenario.comm_margin_m)) {
      if (!std::binary_search(m.in_range.begin(), m.in_range.end(), near)) m.nearby.push_back(near);
    }
  }
  return m;
}

wire::StatusMessage status_message(const World& world, const Scenario& scenario, wire::WorldPhase phase,
                                   const wire::Header& header) {
  wire::StatusMessage s;
  s.header = header;
  s.scenario = scenario.name;
  s.realtime = scenario.run.clock != ClockMode::kLockstep;
  s.sim_time_s = world.time_s();
  s.step_s = scenario.step_s;
  s.phase = phase;
  s.outcome = world.outcome();
  s.robots_expected = world.robot_count();
  s.lost_robots = world.lost_robots();
  s.robots_alive = world.robot_count() - static_cast<int>(s.lost_robots.size());
  s.min_robot_distance_m = world.min_robot_distance_m();
  s.min_obstacle_clearance_m = world.min_obstacle_clearance_m();
  s.run_min_robot_distance_m = world.run_min_robot_distance_m();
  s.run_min_obstacle_clearance_m = world.run_min_obstacle_clearance_m();
  s.order_polarization = world.step_metrics().order_polarization;
  s.order_pairwise = world.step_metrics().order_pairwise;
  s.run_order_polarization = world.run_order_polarization();
  s.run_order_pairwise = world.run_order_pairwise();
  s.collisions = world.collisions();
  return s;
}

wire::CommandMessage command_message(const Scenario& scenario, int index, const ControlInput& command) {
  return wire::CommandMessage{scenario.robots[index].id, wire::Header{0, 0, command.step, 0}, command.acceleration,
                              command.mode, command.kappa, command.leader};
}

}  // namespace erc::world
