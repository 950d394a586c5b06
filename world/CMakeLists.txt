# erc::world_core: dynamics, FCL scene, sensor synthesis, ground truth. No DDS.
add_library(erc_world_core STATIC
  obstacle_scene.cpp
  world.cpp)
add_library(erc::world_core ALIAS erc_world_core)
target_link_libraries(erc_world_core PUBLIC erc::controller_params fcl)

# erc-world: the simulator process, a DDS edge around the world core.
add_executable(erc-world world_main.cpp world_node.cpp)
target_link_libraries(erc-world PRIVATE erc::world_core erc::dds erc::os erc::cli spdlog::spdlog)
