# erc::controller_params: the built-in controllers' parameters and the catalog of controller
# tables, which every program that reads scenarios checks their keys with (pure, no controller).
add_library(erc_controller_params STATIC controller_params.cpp)
add_library(erc::controller_params ALIAS erc_controller_params)
target_link_libraries(erc_controller_params PUBLIC erc::core)

# erc::agent_core: controllers, the peer table and the agent's loops, without DDS: pure but for
# the lockstep runner, which holds the node's mutex for the threads that drive the steps.
add_library(erc_agent_core STATIC
  agent_inputs.cpp
  agent_reports.cpp
  body_track.cpp
  behaviors.cpp
  controllers.cpp
  lockstep_drive.cpp
  lockstep_runner.cpp
  own_latency.cpp
  peer_table.cpp
  peer_inbox.cpp
  radio_subscriptions.cpp
  sensors_link.cpp
  realtime_loop.cpp
  slot_assignment.cpp
  stall_escape.cpp
  state_repeat.cpp)
add_library(erc::agent_core ALIAS erc_agent_core)
target_link_libraries(erc_agent_core PUBLIC erc::controller_params)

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
