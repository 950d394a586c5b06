// What the world writes: each robot's sensors at every step (erc/sensors/<id>), its status
// (erc/world_status, for monitors and tools) and, when the status is news, the agents' events
// (erc/world_events). One thread at a time writes: the world's own, or the lockstep command
// listener that takes a step.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/dds/dds_node.h"
#include "common/recording/run_recording.h"
#include "common/wire/wire.h"
#include "common/scenario.h"
#include "idl/erc_msgsPubSubTypes.h"
#include "world/status_news.h"
#include "world/world.h"
#include "world/world_messages.h"

namespace erc::world {

class WorldWriters {
 public:
  WorldWriters(dds::Participant& participant, const Scenario& scenario, std::uint64_t incarnation);

  // Every robot's sensors at the world's current step; with `sent`, the messages too (for a
  // recording, written once they are out).
  void sensors(const World& world, std::vector<wire::SensorsMessage>* sent = nullptr);
  // The status in `phase`, and the agents' events when it is news for them (recorded likewise).
  void status(const World& world, wire::WorldPhase phase, recording::RunRecording* recording = nullptr);
  // The waiting status every 50 ms for `for_s` seconds, or until `stop`: before the start goes
  // out, so that observers find every participant meanwhile.
  void waiting(const World& world, double for_s, const std::atomic<bool>& stop);
  // While running: the status when it is due (StatusNews::running_status_due); with `every_step`,
  // the step's status whether it went out or not (a recording has every step's).
  void running_status(const World& world, std::optional<wire::StatusMessage>* every_step = nullptr);
  // The run has ended: said until every reliable reader (the agents, tools) has it, and twice
  // more for best-effort monitors, before the participant goes away. (A fixed 3 x 70 ms was a
  // seventh of a lockstep paper run's launch to exit.) The repeats only when the status has
  // readers at all (the agents read the events): without a monitor they were 40 ms of a 0.7 s
  // lockstep run.
  void announce_end(const World& world);
  // For a failed start: how many readers each robot's sensors have matched, " id:count" each.
  std::string sensor_matches() const;

 private:
  void write_status(const wire::StatusMessage& s, recording::RunRecording* recording);

  using SensorsWriter = dds::Writer<msg::Sensors, msg::SensorsPubSubType>;
  using StatusWriter = dds::Writer<msg::WorldStatus, msg::WorldStatusPubSubType>;

  const Scenario& scenario_;
  dds::HeaderStamper sensors_stamper_, status_stamper_;  // seq is per writer
  StatusWriter status_;
  StatusWriter events_;  // for the agents
  std::vector<std::unique_ptr<SensorsWriter>> sensors_;  // by robot index
  StatusNews<wire::WorldPhase> news_;
};

}  // namespace erc::world
