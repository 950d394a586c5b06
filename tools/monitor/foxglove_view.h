// The live view for Foxglove (erc-monitor --foxglove): what the monitor reads of a swarm, served
// over the Foxglove WebSocket protocol with the recording's channels (common/recording/
// swarm_channels.h): the world's status, every robot's state and the link reports as their DDS
// topics carry them, and the scene, the robots' frames and the log built from them. Times are
// the swarm's simulated time. Thread-safe: the DDS readers' threads call it.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

#include "common/foxglove/foxglove_server.h"
#include "common/run_record.h"
#include "common/scenario.h"
#include "common/wire/wire.h"

namespace erc::monitor {

class FoxgloveView {
 public:
  // Listens at once (std::runtime_error when it cannot). Without a scenario there is no map.
  FoxgloveView(foxglove::ServerOptions options, const Scenario* scenario);

  // Each with the sample's bytes as the topic carried them.
  void on_state(const wire::StateMessage& m, std::string_view cdr);
  void on_status(const wire::StatusMessage& m, std::string_view cdr);
  void on_links(const wire::LinkReportMessage& m, std::string_view cdr);

  std::uint16_t port() const { return server_.port(); }
  foxglove::ServerStats stats() const { return server_.stats(); }

 private:
  using Clock = std::chrono::steady_clock;
  std::uint64_t time_of(std::int64_t step) const;  // under mutex_
  void publish_robots(std::uint64_t ns);          // under mutex_

  const Scenario* scenario_;
  std::string map_;  // the map's scene update, "" without a scenario
  foxglove::Server server_;
  std::mutex mutex_;
  double step_s_ = 0.0;  // from the scenario, else from the world's status
  std::map<int, StepRow> robots_;  // each robot's newest state, by id
  std::size_t collisions_logged_ = 0;
  bool end_logged_ = false;
  std::optional<Clock::time_point> last_scene_, last_map_;
};

}  // namespace erc::monitor
