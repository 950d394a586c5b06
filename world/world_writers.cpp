#include "world/world_writers.h"

#include <chrono>
#include <thread>
#include <utility>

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

void WorldWriters::sensors(const World& world, std::vector<wire::SensorsMessage>* sent) {
  const std::int64_t step = world.step();
  for (int i = 0; i < world.robot_count(); ++i) {
    wire::SensorsMessage m = sensors_message(world, scenario_, i, world.scan(i), sensors_stamper_.next(step));
    msg::Sensors wire = wire::to_wire(m);
    sensors_[i]->write(wire);
    if (sent) sent->push_back(std::move(m));
  }
}

void WorldWriters::status(const World& world, wire::WorldPhase phase, recording::RunRecording* recording) {
  write_status(status_message(world, scenario_, phase, status_stamper_.next(world.step())), recording);
}

void WorldWriters::write_status(const wire::StatusMessage& s, recording::RunRecording* recording) {
  if (recording) recording->status(s);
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

void WorldWriters::running_status(const World& world, std::optional<wire::StatusMessage>* every_step) {
  const bool due = news_.running_status_due(std::chrono::steady_clock::now(), world.collisions().size(),
                                            wire::WorldPhase::kRunning, world.outcome(), world.lost_robots());
  if (!due && !every_step) return;
  wire::StatusMessage s = status_message(world, scenario_, wire::WorldPhase::kRunning, status_stamper_.next(world.step()));
  if (due) write_status(s, nullptr);
  if (every_step) *every_step = std::move(s);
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
