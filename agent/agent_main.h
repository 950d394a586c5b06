// erc-agent's whole program as a function, for programs that bring their own controllers:
// register them (agent/controller.h, register_controller), then call agent_main.
#pragma once

namespace erc::agent {

// Parses the command line (scenario, --id, --set, --domain, --dds-profiles,
// --list-controllers), installs SIGINT/SIGTERM handlers and runs one robot of the swarm.
// Returns the exit code: 0 the run ended, 1 the world was lost, 2 bad input or failed start.
int agent_main(int argc, char** argv);

}  // namespace erc::agent
