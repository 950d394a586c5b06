# erc::sim: world and controllers stepped in one process, without DDS (the reference the
# distributed lockstep run equals, and batch work); erc-sim its program.
add_library(erc_sim STATIC inprocess_runner.cpp)
add_library(erc::sim ALIAS erc_sim)
target_link_libraries(erc_sim PUBLIC erc::world_core erc::agent_core erc::recording)

add_executable(erc-sim erc_sim.cpp)
target_link_libraries(erc-sim PRIVATE erc::sim erc::os erc::cli)
