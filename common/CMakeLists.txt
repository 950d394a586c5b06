# erc::core: the pure model: geometry, scenarios, formations, dynamics, metrics, run records, the
# fault model, hosts files and participant ids, the checks of received samples, the log format.
# No DDS and no OS plumbing here (common/os, common/cli).
add_library(erc_core STATIC
  yaml_reader.cpp
  scenario.cpp
  controller_keys.cpp
  scenario_keys.cpp
  scenario_description.cpp
  scenario_robots.cpp
  scenario_map.cpp
  scenario_faults.cpp
  presets.cpp
  formation.cpp
  metrics.cpp
  run_record.cpp
  dynamics.cpp
  lockstep.cpp
  fault_model.cpp
  process_faults.cpp
  fault_timeline.cpp
  participant_ids.cpp
  sample_check.cpp
  hosts.cpp
  log.cpp)
add_library(erc::core ALIAS erc_core)
target_include_directories(erc_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(erc_core PUBLIC Eigen3::Eigen yaml-cpp spdlog::spdlog
                      PRIVATE nlohmann_json::nlohmann_json)

# erc::os: processes, signals, the commands that reach a host, where programs and data are.
add_subdirectory(os)
# erc::cli: what every program's command line has in common.
add_subdirectory(cli)
# erc::mcap: MCAP recordings.
add_subdirectory(mcap)
# erc::wire: the wire types' conversions (Fast CDR, no DDS).
add_subdirectory(wire)
# erc::recording: run.mcap.
add_subdirectory(recording)
# erc::foxglove: the live view's WebSocket server.
add_subdirectory(foxglove)
# erc::security: a secure swarm's files and certificates.
add_subdirectory(security)
# erc::dds: the DDS edge.
add_subdirectory(dds)
