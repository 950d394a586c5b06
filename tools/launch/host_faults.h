// The scenario's faults.hosts as the launcher carries them out on a swarm on several hosts: each
// fault is a cut (erc-fault cut-host, with its loss) at at_s and, when it ends, a heal
// (erc-fault heal-host) at until_s, run from a host that none of them cuts.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "common/hosts.h"
#include "common/scenario.h"

namespace erc::launch {

struct HostFaultStep {
  double t_s = 0.0;     // simulated time
  std::size_t fault = 0;  // index in faults.hosts
  int host = 0;         // index in the hosts file
  bool cut = true;      // false: the heal
  double loss = 1.0;
};

struct HostFaultPlan {
  std::vector<HostFaultStep> steps;  // in time order
  int acting_host = -1;              // where erc-fault runs
};

// Every step's erc-fault waits from the start of the run with a participant of its own (a tool's
// port slot; common/participant_ids.h), so that it acts at its time also while a host is cut off;
// two slots stay free for a monitor and a user's erc-fault.
inline constexpr std::size_t kMaxHostFaultSteps = 4;
// Steps this close in simulated time would race for the live faults' next revision.
inline constexpr double kMinHostFaultGapS = 1.0;

// Throws std::invalid_argument naming faults.hosts[i] and what is wrong: a host not in the file,
// one that cannot be cut off (only network-namespace hosts can), two windows of one host that
// overlap, steps closer than kMinHostFaultGapS or more than kMaxHostFaultSteps, every host cut.
HostFaultPlan plan_host_faults(const HostsFile& hosts, const std::vector<HostFault>& faults);

// erc-fault's subcommand and arguments for a step (after the options common to every step).
std::vector<std::string> host_fault_command(const HostsFile& hosts, const HostFaultStep& step);

}  // namespace erc::launch
