#include "world/world_writers.h"

#include <algorithm>
#include <chrono>
#include <thread>

namespace erc::world {

WorldWriters::WorldWriters(dds::Participant& participant, const Scenario& scenario, std::uint64_t incarnation)
    : scenario_(scenario),
      sensors_stamper_(incarnation),
      status_stamper_(incarnation),
      status_(participant, dds::kWorldStatusTopic, "control_writer"),
      events_(participant, dds::kWorldEventsTopic, "control_writer") {
  const std::string profile = scenario.run.clock == ClockMode::kLockstep ? "lockstep_writer" : "realtime_writer";
  for (const RobotSpec& r : scenario.robots) {
    sensors_.push_back(std::make_unique<SensorsWriter>(participant, dds::robot_topic(dds::kSensorsTopic, r.id), profile));
  }
}

void WorldWriters::sensors(const World& world) {
  const std::int64_t step = world.step();
  for (int i = 0; i < world.robot_count(); ++i) {
    const int id = scenario_.robots[i].id;
    SensorScan sensed = world.scan(i);
    wire::SensorsMessage m{id,
                          sensors_stamper_.next(step),
                          world.body(i),
                          {},
                          {},
                          world.scan_range_m(),
                          std::move(sensed.obstacle_points),
                          std::move(sensed.robot_points),
                          world.command_step(i)};
    // With a communication range the robot learns whose states reach it (the radio) and who is
    // about to come into range (for its subscriptions), else nothing.
    if (scenario_.comm_range_m > 0.0) {
      m.in_range = world.heard_by(i);
      for (int near : world.robots_within(i, scenario_.comm_range_m + scenario_.comm_margin_m)) {
        if (!std::binary_search(m.in_range.begin(), m.in_range.end(), near)) m.nearby.push_back(near);
      }
    }
    msg::Sensors wire = wire::to_wire(m);
    sensors_[i]->write(wire);
  }
}

void WorldWriters::status(const World& world, wire::WorldPhase phase) {
  wire::StatusMessage s;
  s.header = status_stamper_.next(world.step());
  s.scenario = scenario_.name;
  s.realtime = scenario_.run.clock != ClockMode::kLockstep;
  s.sim_time_s = world.time_s();
  s.step_s = scenario_.step_s;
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
  msg::WorldStatus m = wire::to_wire(s);
  status_.write(m);
  if (news_.is_news(s.phase, s.outcome, s.lost_robots)) {
    events_.write(m);
    news_.told(s.phase, s.outcome, s.lost_robots);
  }
}

void WorldWriters::waiting(const World& world, double for_s, const std::atomic<bool>& stop) {
  using Clock = std::chrono::steady_clock;
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(for_s));
  while (Clock::now() < end && !stop) {
    status(world, wire::WorldPhase::kWaiting);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

void WorldWriters::running_status(const World& world) {
  if (news_.running_status_due(std::chrono::steady_clock::now(), world.collisions().size(), wire::WorldPhase::kRunning,
                               world.outcome(), world.lost_robots())) {
    status(world, wire::WorldPhase::kRunning);
  }
}

void WorldWriters::announce_end(const World& world) {
  status(world, wire::WorldPhase::kEnded);
  events_.wait_for_acknowledgments(1.0);
  status_.wait_for_acknowledgments(1.0);
  if (status_.matched() == 0) return;
  for (int i = 0; i < 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    status(world, wire::WorldPhase::kEnded);
  }
}

std::string WorldWriters::sensor_matches() const {
  std::string per_robot;
  for (std::size_t i = 0; i < scenario_.robots.size(); ++i) {
    per_robot += " " + std::to_string(scenario_.robots[i].id) + ":" + std::to_string(sensors_[i]->matched());
  }
  return per_robot;
}

}  // namespace erc::world
