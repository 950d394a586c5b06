// What erc-fault changes in a running swarm's live faults, as pure edits: each returns the
// one-line description that becomes the revision's `change` (and an event in the recording).
// Times are the run's simulated time, read from the world's status when the command is given.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/fault_model.h"
#include "common/process_faults.h"
#include "common/scenario.h"

namespace erc::fault_tool {

// The live faults as a whole, as erc/fault_control carries them.
struct LiveFaults {
  std::uint32_t revision = 0;
  faults::NetworkFaults network;
  std::vector<ProcessCommand> commands;  // the newest last
};

// "12,3" -> {12, 3}; "world" and "w" name the world; "*" (for link ends) is every endpoint.
// Throws std::invalid_argument naming what is wrong.
std::vector<int> parse_ids(const std::string& text);
faults::EndpointSet parse_endpoints(const std::string& text);

// for_s <= 0: until cleared. Rules and partitions whose window is over are dropped first.
std::string add_partition(LiveFaults& live, std::vector<std::vector<int>> groups, double now_s, double for_s);
std::string heal(LiveFaults& live, double now_s);  // ends every live partition now
std::string add_link_rule(LiveFaults& live, faults::LinkRule rule, double now_s, double for_s);
std::string clear(LiveFaults& live, double now_s);  // ends every live rule and partition now
std::string add_process_command(LiveFaults& live, int target, std::uint64_t incarnation, ProcessAction action,
                                double for_s);

struct ActiveLine {
  std::string what;
  double at_s = 0.0;
  double until_s = -1.0;  // < 0: until cleared
};
// The live rules and partitions open at now_s or later, one line each.
std::vector<ActiveLine> active_lines(const LiveFaults& live, double now_s);

}  // namespace erc::fault_tool
