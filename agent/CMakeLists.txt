# erc::agent_core: controllers, the peer table and the agent's loops, without DDS: pure but for
# the lockstep runner, which holds the node's mutex for the threads that drive the steps.
add_library(erc_agent_core STATIC
  agent_inputs.cpp
  agent_reports.cpp
  behaviors.cpp
  controllers.cpp
  lockstep_drive.cpp
  lockstep_runner.cpp
  peer_table.cpp
  peer_inbox.cpp
  radio_subscriptions.cpp
  realtime_loop.cpp
  slot_assignment.cpp
  stall_escape.cpp)
add_library(erc::agent_core ALIAS erc_agent_core)
target_link_libraries(erc_agent_core PUBLIC erc::core)

# erc::agent_node: one robot's DDS edge and erc-agent's whole program (agent_main), for programs
# that register controllers of their own.
add_library(erc_agent_node STATIC
  agent_main.cpp
  agent_node.cpp)
add_library(erc::agent_node ALIAS erc_agent_node)
target_link_libraries(erc_agent_node PUBLIC erc::agent_core erc::dds PRIVATE erc::os erc::cli spdlog::spdlog)

# erc-agent: one robot's process.
add_executable(erc-agent erc_agent.cpp)
target_link_libraries(erc-agent PRIVATE erc::agent_node)
