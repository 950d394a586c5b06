// What erc-fault changes in a running swarm's live faults, as pure edits: each returns the
// one-line description that becomes the revision's `change` (and an event in the recording).
// Times are the run's simulated time, read from the world's status when the command is given.
#pragma once

#include <cstdint>
#include <optional>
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

// "12,3" -> {12, 3}; "world" and "w" name the world; for link ends "*" is every endpoint and
// "robots" every robot. Throws std::invalid_argument naming what is wrong.
std::vector<int> parse_ids(const std::string& text);
faults::EndpointSet parse_endpoints(const std::string& text);
// Throws std::invalid_argument when `rule` (link --from --to) can match no link of a swarm of
// robots `robot_ids` and the world ("--from 3 --to 3"). Without the ids (the swarm not seen
// yet) only ends that are both lists are checked.
void check_link_ends(const faults::LinkRule& rule, const std::optional<std::vector<int>>& robot_ids);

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
// erc-fault list's report: a head line with the time, the revision and how many, then one
// indented line per active fault with its window.
std::string list_report(const LiveFaults& live, double now_s);

// A host's cut-off as a change of the live faults (cut-host, heal-host): its text names the host
// and what it holds of the swarm, `holds` ("the world, robots 0, 1"; host_holds).
std::string host_holds(bool world, const std::vector<int>& robots);
std::string cut_host_change(const std::string& host, double loss, const std::string& holds);
std::string heal_host_change(const std::string& host, const std::string& holds);

}  // namespace erc::fault_tool
