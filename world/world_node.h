// erc-world's DDS edge: publishes each robot's odometry and range scan, collects commands,
// advances the world core, publishes WorldStatus. Lockstep or realtime, as the scenario says.
#pragma once

#include <atomic>
#include <chrono>
#include <string>

#include "common/participant_ids.h"
#include "common/run_record.h"
#include "common/scenario.h"

namespace erc::world {

struct WorldNodeOptions {
  int domain_id = 0;
  std::string profiles_file;
  std::string record_dir;    // empty: no recording
  std::string summary_path;  // empty: none
  bool quiet = false;        // no progress line
  std::string hosts_file;    // empty: the swarm runs on this host alone
  ids::Discovery discovery = ids::Discovery::kSimple;
  // When the process started: the summary's wall time and start-up count from here, so that
  // they include creating the participant and its endpoints (set by erc-world's main).
  std::chrono::steady_clock::time_point launched = std::chrono::steady_clock::now();
};

// Runs the whole run; returns its summary. `stop` set from a signal handler interrupts it.
RunSummary run_world_node(const Scenario& scenario, const WorldNodeOptions& options,
                          const std::atomic<bool>& stop);

}  // namespace erc::world
