// erc-agent's DDS edge: one robot's onboard loop around its controller. It reads its own
// sensors (odometry and scan, one sample a step) and its peers' states, and publishes its state and command.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "common/participant_ids.h"
#include "common/scenario.h"

namespace erc::agent {

struct AgentNodeOptions {
  int domain_id = 0;
  std::string profiles_file;
  int robot_id = 0;
  std::vector<std::string> restart_argv;  // to start this agent again (a restart fault)
  std::string hosts_file;                 // empty: the swarm runs on this host alone
  ids::Discovery discovery = ids::Discovery::kSimple;
};

// Throws std::invalid_argument, naming the scenario's ids, if `robot_id` is not among them.
void check_robot_id(const Scenario& scenario, int robot_id);

// Checks the robot id first, then creates the participant. Runs until the world ends the run (returns 0), or the world is lost (returns 1).
int run_agent_node(const Scenario& scenario, const AgentNodeOptions& options,
                   const std::atomic<bool>& stop);

}  // namespace erc::agent
