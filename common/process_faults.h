// What a scenario's process faults (faults.processes) do to each agent over simulated time: one
// definition for every runtime that carries them out.
#pragma once

#include <cstdint>
#include <vector>

#include "common/fault_model.h"
#include "common/scenario.h"

namespace erc {

// A process fault given to a running swarm (erc-fault): meant for one process, the incarnation
// of the target that was running when it was given (a restarted one ignores it).
struct ProcessCommand {
  std::uint32_t command_id = 0;  // increasing in the control stream
  int target = 0;                // robot id or faults::kWorld
  std::uint64_t incarnation = 0;
  ProcessAction action = ProcessAction::kKill;
  double for_s = 0.0;            // pause, restart: simulated seconds
};

enum class AgentCondition { kRunning, kPaused, kDead };

struct AgentStatus {
  AgentCondition condition = AgentCondition::kRunning;
  int restarts = 0;  // restarts completed by now: each one is a new agent (a new incarnation)
};

// Robot `robot`'s agent at simulated time t_s. Its faults apply in time order: kill leaves it
// dead; pause stops a running agent for for_s; restart kills it and starts a new one for_s later.
AgentStatus agent_status(const std::vector<ProcessFault>& faults, int robot, double t_s);

// The simulated time the world is killed, or +infinity.
double world_kill_time_s(const std::vector<ProcessFault>& faults);

// One event per change of an agent (killed, paused, resumed, restarted) and the world's kill, in
// time order, for the summary and faults.csv.
std::vector<faults::FaultEvent> process_fault_events(const std::vector<ProcessFault>& faults);

// The scheduled process faults of `target` (a robot id or faults::kWorld) that a process seeing
// its simulated time go from `before_s` to `now_s` must carry out: those with before_s < at_s <=
// now_s. A process that starts after a fault's time (a restarted one: before_s is then its first
// time) never carries it out.
std::vector<ProcessFault> faults_due(const std::vector<ProcessFault>& faults, int target, double before_s, double now_s);

}  // namespace erc
