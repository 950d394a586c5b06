// erc-agent's whole program as a function, for programs that bring their own controllers:
// register them (agent/controller.h, register_controller), then call agent_main.
#pragma once

namespace erc::agent {

// Parses the command line (scenario, --id, --set, --domain, --dds-profiles,
// --list-controllers), installs SIGINT/SIGTERM handlers and runs one robot of the swarm.
// Returns the exit code: 0 the run ended, 1 the world was lost, 2 bad input or failed start.
// erc-agent ends with erc::dds::exit_process(agent_main(argc, argv)) (common/dds/dds_node.h),
// which saves Fast DDS's 100 ms at static teardown; returning the code works as well.
int agent_main(int argc, char** argv);

}  // namespace erc::agent
