// erc-agent: one robot's onboard software, as its own process.
#include "agent/agent_main.h"

int main(int argc, char** argv) { return erc::agent::agent_main(argc, argv); }
