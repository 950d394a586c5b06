// The processes erc-launch starts for a swarm that passed its checks, as command lines: on which
// host each runs, in which process group, where its output goes. Pure: the supervisor
// (supervisor.h) starts them as they are, in this order.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "common/hosts.h"
#include "common/log.h"
#include "common/scenario.h"
#include "tools/launch/host_faults.h"

namespace erc::launch {

// The programs the launcher starts (their paths); `launcher` is this one, its part on an ssh host.
struct Programs {
  std::string world, agent, discovery, fault, monitor, launcher;
};

// What the launcher's own flags hand on to its children.
struct ChildOptions {
  int domain = 0;
  std::string dds_profiles;
  log::Level log_level = log::Level::info;  // passed on only when not info
  std::string discovery = "simple";
  std::string summary_path, record_dir;      // the world's; empty: none
  bool quiet = false;
  bool monitor = false;  // the dashboard on this terminal; the swarm's output then goes to files
  std::string foxglove;  // [ADDR:]PORT: a monitor serves the live view for Foxglove there
};

// A swarm as checked before anything starts (preflight.h).
struct SwarmSetup {
  std::string scenario_path;       // as given, for messages
  Scenario scenario;               // with every override, run.security absolute
  std::optional<HostsFile> hosts;  // none: everything on this host
  std::string hosts_path;          // the hosts file as given (the children read a copy)
  Placement placement;             // with hosts: where the world and every robot run
  HostFaultPlan host_faults;       // faults.hosts as erc-fault runs
  Programs programs;
  ChildOptions options;

  int server_count() const;  // the discovery servers of options.discovery: 0, 1 or 2
};

// The run's own files, in a temporary directory every child can read (on an ssh host: a copy
// at the same path).
struct RunFiles {
  std::string dir;
  std::string scenario() const { return dir + "/scenario.yaml"; }  // the resolved scenario
  std::string hosts() const { return dir + "/hosts.yaml"; }        // the hosts file's copy
  // With the dashboard, what the swarm writes meanwhile (shown once it closes).
  std::string world_out() const { return dir + "/world.out"; }
  std::string world_err() const { return dir + "/world.err"; }
  std::string agents_err() const { return dir + "/agents.err"; }
  // On several hosts, every process's copies: the DDS profiles, and a secure swarm's directory
  // (every certificate, the private keys of the members on that host only).
  std::string dds_profiles() const { return dir + "/dds_profiles.xml"; }
  std::string security() const { return dir + "/security"; }
};

enum class ProcessGroup {
  kOwn,       // a new group of its own, led by the process
  kSwarm,     // the swarm's group: the first such process leads it, the others join
  kTerminal,  // the launcher's own, for a process that needs the terminal (no input pipe)
};

// One process as the supervisor starts it.
struct ProcessSpec {
  std::vector<std::string> argv;
  int host = 0;  // index in the hosts file (ignored on one host)
  ProcessGroup group = ProcessGroup::kSwarm;
  std::string out, err;  // files its output is appended to; empty: the launcher's
};

enum class Role { kServer, kWorld, kAgent, kHostFault, kMonitor };

struct SwarmProcess {
  std::string name;  // in messages: "erc-world", "erc-agent 3", "erc-discovery 0", ...
  Role role = Role::kAgent;
  ProcessSpec spec;
  std::size_t step = 0;         // kHostFault: its step in SwarmSetup::host_faults.steps
  bool killed_by_plan = false;  // kAgent: faults.processes kill or restart it (a SIGKILL is no failure)
};

// The members of a secure swarm (common/security/security.h) whose processes run on host `host`:
// the world and the dashboard on the world's host, erc-fault on the host acting for
// faults.hosts, and the robots placed there. On one host (no hosts file): every member.
std::vector<std::string> members_on(const SwarmSetup& setup, int host);

// In the order they start: the discovery servers (each in a group of its own, so that a Ctrl-C
// forwarded to the swarm does not end them while the others still say goodbye), the world
// (which leads the swarm's group), the agents in scenario order, an erc-fault per step of
// faults.hosts, and with options.monitor the dashboard. Every one reads files.scenario().
std::vector<SwarmProcess> swarm_processes(const SwarmSetup& setup, const RunFiles& files);

}  // namespace erc::launch
