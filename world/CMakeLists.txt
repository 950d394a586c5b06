# erc::world_core: dynamics, FCL scene, sensor synthesis, ground truth, and what the world node
# decides (the command inbox, the lockstep turns, the status news, the agents' reports, the
# progress line), and its messages as the wire's values (world_messages.h). No DDS.
add_library(erc_world_core STATIC
  command_inbox.cpp
  command_links.cpp
  obstacle_scene.cpp
  progress_line.cpp
  run_reports.cpp
  world.cpp
  world_messages.cpp)
add_library(erc::world_core ALIAS erc_world_core)
target_link_libraries(erc_world_core PUBLIC erc::controller_params erc::wire fcl)

# erc-world: the simulator process, a DDS edge around the world core: the node, what it writes,
# the agents' reports it reads, erc-fault's live faults.
add_executable(erc-world world_main.cpp world_node.cpp world_writers.cpp report_readers.cpp world_live_faults.cpp)
target_link_libraries(erc-world PRIVATE erc::world_core erc::recording erc::dds erc::os erc::cli spdlog::spdlog)
