// erc-agent: one robot's onboard software, as its own process.
#include "agent/agent_main.h"
#include "common/dds/dds_node.h"

int main(int argc, char** argv) { erc::dds::exit_process(erc::agent::agent_main(argc, argv)); }
