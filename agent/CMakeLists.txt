# erc::agent_core: controllers and the peer table, pure (no DDS).
add_library(erc_agent_core STATIC
  behaviors.cpp
  controllers.cpp
  peer_table.cpp
  peer_inbox.cpp
  slot_assignment.cpp)
add_library(erc::agent_core ALIAS erc_agent_core)
target_link_libraries(erc_agent_core PUBLIC erc::core)

# erc-agent: one robot's process, a thin DDS edge around the controller.
add_executable(erc-agent agent_main.cpp agent_node.cpp)
target_link_libraries(erc-agent PRIVATE erc::agent_core erc::dds CLI11::CLI11)
