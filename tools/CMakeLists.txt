# erc::runner: world and controllers stepped in one process (the reference, and batch work).
add_library(erc_runner STATIC runner/inprocess_runner.cpp)
add_library(erc::runner ALIAS erc_runner)
target_link_libraries(erc_runner PUBLIC erc::world_core erc::agent_core)

add_executable(erc-sim runner/erc_sim.cpp)
target_link_libraries(erc-sim PRIVATE erc::runner CLI11::CLI11)

# erc-discovery: a swarm's discovery server or its backup (--discovery server).
add_executable(erc-discovery discovery/erc_discovery.cpp)
target_link_libraries(erc-discovery PRIVATE erc::dds CLI11::CLI11)

# erc::launch_core: what the launcher's flags become for its children (tested alone).
add_library(erc_launch_core STATIC launch/launch_args.cpp launch/host_faults.cpp)
add_library(erc::launch_core ALIAS erc_launch_core)
target_link_libraries(erc_launch_core PUBLIC erc::core)
add_executable(erc-launch launch/erc_launch.cpp)
target_link_libraries(erc-launch PRIVATE erc::launch_core erc::security CLI11::CLI11)
target_compile_definitions(erc-launch PRIVATE
  ERC_WORLD_BIN="$<TARGET_FILE:erc-world>" ERC_AGENT_BIN="$<TARGET_FILE:erc-agent>"
  ERC_MONITOR_BIN="$<TARGET_FILE:erc-monitor>" ERC_DISCOVERY_BIN="$<TARGET_FILE:erc-discovery>"
  ERC_FAULT_BIN="$<TARGET_FILE:erc-fault>")
add_dependencies(erc-launch erc-world erc-agent erc-monitor erc-discovery erc-fault)

# erc-monitor: the live dashboard (pure model + ncurses view + DDS edge).
find_package(Curses REQUIRED)
add_library(erc_monitor_core STATIC monitor/monitor_model.cpp monitor/network_view.cpp monitor/replay.cpp)
add_library(erc::monitor_core ALIAS erc_monitor_core)
target_link_libraries(erc_monitor_core PUBLIC erc::core)
add_executable(erc-monitor monitor/erc_monitor.cpp monitor/dashboard.cpp)
target_include_directories(erc-monitor PRIVATE ${CURSES_INCLUDE_DIRS})
target_link_libraries(erc-monitor PRIVATE erc::monitor_core erc::world_core erc::dds CLI11::CLI11 ${CURSES_LIBRARIES})

# Load generator for observer benchmarks (tools/bench/monitor_cpu_bench.sh).
add_executable(erc-fake-swarm bench/fake_swarm.cpp)
target_link_libraries(erc-fake-swarm PRIVATE erc::dds CLI11::CLI11)

# erc-experiment: plans of trials, in parallel, resumable; Table 1.
add_library(erc_experiment_core STATIC experiment/experiment.cpp)
add_library(erc::experiment_core ALIAS erc_experiment_core)
target_link_libraries(erc_experiment_core PUBLIC erc::core yaml-cpp)
add_executable(erc-experiment experiment/erc_experiment.cpp)
target_link_libraries(erc-experiment PRIVATE erc::experiment_core erc::runner CLI11::CLI11)
target_compile_definitions(erc-experiment PRIVATE ERC_LAUNCH_BIN="$<TARGET_FILE:erc-launch>"
  ERC_WORLD_BIN="$<TARGET_FILE:erc-world>" ERC_AGENT_BIN="$<TARGET_FILE:erc-agent>")
add_dependencies(erc-experiment erc-launch)

# Cost of the obstacle scene's queries (google-benchmark; not built by default, not a test):
#   cmake --build build --target erc-obstacle-scene-bench
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(erc-obstacle-scene-bench EXCLUDE_FROM_ALL bench/obstacle_scene_bench.cpp)
  target_link_libraries(erc-obstacle-scene-bench PRIVATE erc::world_core benchmark::benchmark)
endif()

# erc-fault: live faults for a running realtime swarm (pure edits + DDS edge).
add_library(erc_fault_core STATIC fault/live_edit.cpp)
add_library(erc::fault_core ALIAS erc_fault_core)
target_link_libraries(erc_fault_core PUBLIC erc::core)
add_executable(erc-fault fault/erc_fault.cpp)
target_link_libraries(erc-fault PRIVATE erc::fault_core erc::dds CLI11::CLI11)

# erc-rogue: forged and broken samples into a running swarm, for the receivers' checks (a test tool).
add_library(erc_rogue_core STATIC rogue/attacks.cpp)
add_library(erc::rogue_core ALIAS erc_rogue_core)
target_link_libraries(erc_rogue_core PUBLIC erc::core)
add_executable(erc-rogue rogue/erc_rogue.cpp)
target_link_libraries(erc-rogue PRIVATE erc::rogue_core erc::dds CLI11::CLI11)

# erc-mapgen: random narrow-space maps as scenario files, checked passable (tools/mapgen/).
add_library(erc_mapgen_core STATIC mapgen/mapgen.cpp)
add_library(erc::mapgen_core ALIAS erc_mapgen_core)
target_link_libraries(erc_mapgen_core PUBLIC erc::core)
add_executable(erc-mapgen mapgen/erc_mapgen.cpp)
target_link_libraries(erc-mapgen PRIVATE erc::mapgen_core CLI11::CLI11)
