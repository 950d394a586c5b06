# erc::core: geometry, scenarios, formations, metrics, run records, the log format. No DDS here.
add_library(erc_core STATIC
  yaml_reader.cpp
  scenario.cpp
  formation.cpp
  metrics.cpp
  run_record.cpp
  dynamics.cpp
  lockstep.cpp
  fault_model.cpp
  process_faults.cpp
  process_signals.cpp
  participant_ids.cpp
  sample_check.cpp
  hosts.cpp
  log.cpp)
add_library(erc::core ALIAS erc_core)
target_include_directories(erc_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(erc_core PUBLIC Eigen3::Eigen yaml-cpp spdlog::spdlog CLI11::CLI11
                      PRIVATE nlohmann_json::nlohmann_json)
# Only in the build tree: an installed program finds its data next to itself (common/dds/dds_node.h).
target_compile_definitions(erc_core PUBLIC $<BUILD_INTERFACE:ERC_SOURCE_DIR="${ERC_SOURCE_DIR}">)

# erc::security: a secure swarm's files and certificates (common/security/).
add_subdirectory(security)
# erc::dds: the DDS edge (common/dds/).
add_subdirectory(dds)
