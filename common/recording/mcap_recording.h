// run.mcap: a run's recording in the container the robotics tools open (Foxglove, the mcap CLI,
// rosbag2's default storage), beside the CSV files. It holds:
//   - the swarm's own messages as the DDS topics carry them: schema encoding omgidl with the text
//     of idl/erc_msgs.idl, message encoding cdr (Fast CDR with its encapsulation header), one
//     channel per topic: /erc/world_status, /erc/sensors/<id>, /erc/command, and in realtime
//     /erc/links and /erc/rejected;
//   - what to look at, in Foxglove's well-known schemas as JSON: /erc/scene
//     (foxglove.SceneUpdate: the map once, the robots at every step, a ring at each contact),
//     /erc/scan (foxglove.PointCloud: every step's sensed points, from the sensors), /erc/frames
//     (foxglove.FrameTransforms: a frame per robot), /erc/log (foxglove.Log: the run's events);
//     and /erc/metrics (erc.StepMetrics, metrics.csv's row) to plot.
// Log and publish times are simulated time. In a lockstep run (and the in-process runner's) the
// headers' incarnation, seq and stamp_ns, the only facts of the processes and their wall clocks
// in a message, are written as 0: the recording is then the scenario's alone, byte for byte the
// same from either runner. A realtime recording keeps them as sent.
#pragma once

#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "common/mcap/mcap_writer.h"
#include "common/run_record.h"
#include "common/scenario.h"
#include "common/wire/wire.h"

namespace erc::recording {

inline constexpr const char* kMcapFile = "run.mcap";

class McapRecording {
 public:
  // What a recording holds beside the scene, frames, metrics and log: the world's sensors and
  // status (a run's recording), or every robot's state (one made from an older recording's
  // steps.csv by erc-mcap, which has neither scans nor the world's status).
  enum class Source { kWorld, kStepsCsv };

  // Creates the file at `path` (its folder must exist) with its schemas and channels. Throws
  // RecordError naming the file when it cannot be written; every call below too.
  McapRecording(const std::string& path, const Scenario& scenario, Source source = Source::kWorld);
  ~McapRecording();
  McapRecording(const McapRecording&) = delete;
  McapRecording& operator=(const McapRecording&) = delete;

  // One step of ground truth, as RunRecorder::add has it: the robots' scene and frames, and the
  // metrics. The first call also writes the map.
  void step(const std::vector<StepRow>& rows, const StepMetrics& metrics);
  // The world's messages as it sent (or, for a status it sent less often than every step, as it
  // had them): at the time of the header's step. A status also writes the step's scan (the
  // sensors' points since the last status) and a marker at each collision it lists first.
  void sensors(wire::SensorsMessage message);
  void status(const wire::StatusMessage& message);
  // A robot's command as it reached the world, at simulated time `at_s`: in simulated time (a
  // lockstep world, the in-process runner) at the step whose integration first applied it, in
  // realtime when the world kept it. A command lost or overtaken on its link never reached it.
  void command(const wire::CommandMessage& message, double at_s);
  // A realtime recording's: an agent's report of its links' counts (/erc/links) or of the
  // samples it refused (/erc/rejected) as it reached the world, at the world's simulated time
  // `at_s`. (In simulated time the reports come on wall-clock time, so their place in the file
  // would be the machine's, not the scenario's: their counts are in the log at the end.)
  void link_report(const wire::LinkReportMessage& message, double at_s);
  void rejected_report(const wire::RejectedReportMessage& message, double at_s);
  // Source::kStepsCsv: a robot's state, as its agent would have sent it (erc::msg::RobotState).
  void state(const wire::StateMessage& message);
  // The run's events in the log, then the summary section and the footer.
  void finish(const RunSummary& summary);

 private:
  void write(std::uint16_t channel, std::int64_t step, const std::string& data);  // at the step's time
  void write_at(std::uint16_t channel, std::uint64_t time_ns, const std::string& data);
  wire::Header recorded(const wire::Header& header) const;

  std::string path_;
  const Scenario& scenario_;
  std::ofstream file_;
  std::unique_ptr<mcap::Writer> writer_;
  bool keep_stamps_ = false;
  bool map_written_ = false;
  std::uint16_t status_channel_ = 0, command_channel_ = 0, links_channel_ = 0, rejected_channel_ = 0, state_channel_ = 0, scene_channel_ = 0, frames_channel_ = 0, log_channel_ = 0, metrics_channel_ = 0;
  std::uint16_t scan_channel_ = 0;
  std::vector<std::uint16_t> sensors_channels_;  // by robot index
  std::vector<Vec3> scan_;                       // the points of the sensors since the last status
  bool scanned_ = false;
  std::vector<Vec3> positions_;                  // by robot index, as the newest sensors had them
  std::size_t contacts_ = 0;                     // the status's collisions marked so far
  std::vector<std::uint32_t> sequence_;          // per channel id, the next message's
};

}  // namespace erc::recording
