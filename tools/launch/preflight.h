// erc-launch's checks before anything starts: the scenario with every override, a secure swarm's
// certificates, where every process runs, the DDS ports on this host, the programs, the agent
// program's controllers, where the results go; and the warnings. A problem is one line and exit
// code 2, before any process of the swarm exists.
#pragma once

#include <string>
#include <vector>

#include "common/cli/swarm_options.h"
#include "common/log.h"
#include "tools/launch/launch_args.h"
#include "tools/launch/supervisor.h"
#include "tools/launch/swarm_processes.h"

namespace erc::launch {

// erc-launch's command line.
struct LaunchRequest {
  cli::SwarmFlags swarm;
  RunFlags run;
  std::string summary_path, record_dir;
  std::string agent_bin;         // the agent program
  bool agent_bin_given = false;  // --agent-bin: ask it which controllers it runs
  bool quiet = false, monitor = false;
  std::string foxglove;  // [ADDR:]PORT of the live view for Foxglove; "": none
  log::Level log_level = log::Level::info;
};

// The checks that need no file of the run; logs the warnings. Throws std::exception (the
// scenario's or hosts file's own errors among them) naming the first problem.
SwarmSetup preflight(LaunchRequest request);

// The checks that need the run's files, once they are in `dir` (`names`, relative to it): every
// host in use answers and has its programs; an ssh host is connected (`supervisor`) and gets
// those files at the same paths. A secure swarm (`security_dir`, the user's, not empty) gets its
// copy in dir/security on every host: every certificate, and the private keys of the members
// whose processes run on that host (members_on). Throws std::runtime_error naming the host and
// how it was reached.
void prepare_hosts(const SwarmSetup& setup, const std::string& security_dir, Supervisor& supervisor, const std::string& dir,
                   const std::vector<std::string>& names);

// A secure swarm's files for a host with `members`: "security/..." (as in `security_dir`), the
// keys private (600).
std::vector<Supervisor::RunFile> security_copies(const std::string& security_dir, const Scenario& scenario,
                                                 const std::vector<std::string>& members);

}  // namespace erc::launch
