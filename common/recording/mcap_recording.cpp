#include "common/recording/mcap_recording.h"

#include <map>
#include <stdexcept>
#include <utility>

#include "common/wire/cdr_bytes.h"
#include "common/recording/swarm_channels.h"

namespace erc::recording {

McapRecording::McapRecording(const std::string& path, const Scenario& scenario, Source source)
    : path_(path), scenario_(scenario), keep_stamps_(scenario.run.clock != ClockMode::kLockstep) {
  file_.open(path_, std::ios::binary | std::ios::trunc);
  if (!file_) throw RecordError(path_ + ": cannot be written");
  try {
    writer_ = std::make_unique<mcap::Writer>(file_);
    // One schema per type, shared by the channels of that type.
    std::map<std::string, std::uint16_t> schema_ids;
    const auto channel = [&](const SwarmChannel& c) {
      auto [it, added] = schema_ids.try_emplace(c.schema_name, 0);
      if (added) it->second = writer_->add_schema({c.schema_name, c.schema_encoding, c.schema});
      std::map<std::string, std::string> metadata;
      if (!c.dds_topic.empty()) metadata["dds_topic"] = c.dds_topic;
      const std::uint16_t id = writer_->add_channel({it->second, c.topic, c.message_encoding, std::move(metadata)});
      if (sequence_.size() <= id) sequence_.resize(id + 1, 0);
      return id;
    };
    if (source == Source::kWorld) {
      status_channel_ = channel(world_status_channel());
      for (const RobotSpec& r : scenario.robots) sensors_channels_.push_back(channel(sensors_channel(r.id)));
      command_channel_ = channel(command_channel());
      if (keep_stamps_) {
        links_channel_ = channel(links_channel());
        rejected_channel_ = channel(rejected_channel());
      }
    } else {
      state_channel_ = channel(state_channel());
    }
    if (source == Source::kWorld) scan_channel_ = channel(scan_channel());
    positions_.assign(scenario.robots.size(), Vec3::Zero());
    scene_channel_ = channel(scene_channel());
    frames_channel_ = channel(frames_channel());
    log_channel_ = channel(log_channel());
    metrics_channel_ = channel(metrics_channel());
  } catch (const std::runtime_error& e) {
    throw RecordError(path_ + ": " + e.what());
  }
}

McapRecording::~McapRecording() = default;

void McapRecording::write(std::uint16_t channel, std::int64_t step, const std::string& data) {
  write_at(channel, time_ns(static_cast<double>(step) * scenario_.step_s), data);
}

void McapRecording::write_at(std::uint16_t channel, std::uint64_t ns, const std::string& data) {
  try {
    writer_->write({channel, sequence_[channel]++, ns, ns, data});
  } catch (const std::runtime_error& e) {
    throw RecordError(path_ + ": " + e.what());
  }
}

wire::Header McapRecording::recorded(const wire::Header& header) const {
  return keep_stamps_ ? header : wire::Header{0, 0, header.step, 0};
}

void McapRecording::step(const std::vector<StepRow>& rows, const StepMetrics& metrics) {
  if (!map_written_) {
    write(scene_channel_, 0, map_scene_json(scenario_));
    map_written_ = true;
  }
  const SceneAndFrames robots = robots_json(rows, time_ns(static_cast<double>(metrics.step) * scenario_.step_s), scenario_.radius_m);
  write(scene_channel_, metrics.step, robots.scene);
  write(frames_channel_, metrics.step, robots.frames);
  write(metrics_channel_, metrics.step, metrics_json(metrics));
}

void McapRecording::sensors(wire::SensorsMessage message) {
  const int index = scenario_.index_of(message.robot_id);
  message.header = recorded(message.header);
  scan_.insert(scan_.end(), message.points.begin(), message.points.end());
  scan_.insert(scan_.end(), message.robot_points.begin(), message.robot_points.end());
  scanned_ = true;
  positions_.at(static_cast<std::size_t>(index)) = message.body.position;
  write(sensors_channels_.at(static_cast<std::size_t>(index)), message.header.step, wire::cdr_bytes(wire::to_wire(message)));
}

void McapRecording::state(const wire::StateMessage& message) {
  if (state_channel_ == 0) throw std::logic_error("McapRecording: no state channel in a recording of the world's messages");
  wire::StateMessage m = message;
  m.header = recorded(message.header);
  write(state_channel_, message.header.step, wire::cdr_bytes(wire::to_wire(m)));
}

void McapRecording::status(const wire::StatusMessage& message) {
  wire::StatusMessage m = message;
  m.header = recorded(message.header);
  write(status_channel_, message.header.step, wire::cdr_bytes(wire::to_wire(m)));
  const std::uint64_t ns = time_ns(static_cast<double>(message.header.step) * scenario_.step_s);
  if (scanned_) write_at(scan_channel_, ns, scan_json(scan_, ns));
  scan_.clear();
  scanned_ = false;
  // Contacts, where the newest sensors had the robots: between the two, or at the robot.
  for (; contacts_ < message.collisions.size(); ++contacts_) {
    const CollisionEvent& c = message.collisions[contacts_];
    const int a = scenario_.index_of(c.robot);
    const int b = c.kind == CollisionKind::kRobotRobot ? scenario_.index_of(c.other) : -1;
    if (a < 0) continue;
    const Vec3 at = b < 0 ? positions_[static_cast<std::size_t>(a)]
                          : 0.5 * (positions_[static_cast<std::size_t>(a)] + positions_[static_cast<std::size_t>(b)]);
    write_at(scene_channel_, ns, contact_json(static_cast<int>(contacts_), at, ns, scenario_.radius_m));
  }
}

void McapRecording::command(const wire::CommandMessage& message, double at_s) {
  if (command_channel_ == 0) throw std::logic_error("McapRecording: no command channel in a recording made from steps.csv");
  wire::CommandMessage m = message;
  m.header = recorded(message.header);
  write_at(command_channel_, time_ns(at_s), wire::cdr_bytes(wire::to_wire(m)));
}

void McapRecording::link_report(const wire::LinkReportMessage& message, double at_s) {
  if (links_channel_ == 0) throw std::logic_error("McapRecording: link reports are recorded in realtime only");
  write_at(links_channel_, time_ns(at_s), wire::cdr_bytes(wire::to_wire(message)));
}

void McapRecording::rejected_report(const wire::RejectedReportMessage& message, double at_s) {
  if (rejected_channel_ == 0) throw std::logic_error("McapRecording: reports of refused samples are recorded in realtime only");
  write_at(rejected_channel_, time_ns(at_s), wire::cdr_bytes(wire::to_wire(message)));
}

void McapRecording::finish(const RunSummary& summary) {
  for (const LogEntry& entry : run_events(summary, scenario_.step_s)) write_at(log_channel_, entry.time_ns, log_json(entry));
  try {
    writer_->close();
    file_.close();
    if (!file_) throw std::runtime_error("cannot be closed");
  } catch (const std::runtime_error& e) {
    throw RecordError(path_ + ": " + e.what());
  }
}

}  // namespace erc::recording
