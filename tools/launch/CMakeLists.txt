# erc-launch: one scenario as a whole swarm. erc::launch_core is what the launcher's flags and
# planned host faults become for its children (tested alone).
add_library(erc_launch_core STATIC launch_args.cpp host_faults.cpp)
add_library(erc::launch_core ALIAS erc_launch_core)
target_link_libraries(erc_launch_core PUBLIC erc::core erc::os)

add_executable(erc-launch erc_launch.cpp)
target_link_libraries(erc-launch PRIVATE erc::launch_core erc::controller_params erc::security erc::os erc::cli)
# The programs it starts are its siblings in bin/: built with it.
add_dependencies(erc-launch erc-world erc-agent erc-monitor erc-discovery erc-fault)
