// The parts of erc-launch's checks before anything starts that are rules, not look-ups: the
// port slots a swarm on this host takes, and whether an agent program runs the scenario's
// controller. Pure: the launcher probes the ports and runs the program.
#pragma once

#include <string>
#include <vector>

#include "common/scenario.h"

namespace erc::launch {

// A participant's port slot on this host (common/participant_ids.h), and whose it is.
struct PortSlot {
  int slot = 0;
  std::string who;  // "the world", "robot 3", "discovery server 0"
  bool operator==(const PortSlot&) const = default;
};
// The slots of a swarm on this host alone: the world's, each robot's, then the servers'.
std::vector<PortSlot> swarm_port_slots(const Scenario& scenario, int server_count);

// The names an agent program's --list-controllers prints: one per line, empty lines left out.
std::vector<std::string> listed_controllers(const std::string& output);
// Empty when `names` has `wanted`; else the error that the agent program `agent_bin` does not
// run it, naming what it lists.
std::string controller_refusal(const std::string& agent_bin, const std::vector<std::string>& names,
                               const std::string& wanted);

}  // namespace erc::launch
