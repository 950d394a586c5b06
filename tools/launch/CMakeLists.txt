# erc-launch: one scenario as a whole swarm. erc::launch_core is what can be decided without
# touching a process (tested alone): what the launcher's flags and planned host faults become for
# its children, their command lines, the checks' rules, and what the reaping loop makes of an
# exit. The executable adds the checks that look things up (preflight), the supervisor and the run.
add_library(erc_launch_core STATIC launch_args.cpp host_faults.cpp swarm_processes.cpp run_watch.cpp launch_checks.cpp
            host_link.cpp)
add_library(erc::launch_core ALIAS erc_launch_core)
target_link_libraries(erc_launch_core PUBLIC erc::core erc::os erc::security)

add_executable(erc-launch erc_launch.cpp preflight.cpp supervisor.cpp host_part.cpp swarm_run.cpp)
target_link_libraries(erc-launch PRIVATE erc::launch_core erc::controller_params erc::security erc::os erc::cli erc::foxglove)
# The programs it starts are its siblings in bin/: built with it.
add_dependencies(erc-launch erc-world erc-agent erc-monitor erc-discovery erc-fault)
