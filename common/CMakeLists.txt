# erc::core: geometry, scenarios, formations, metrics, run records. No DDS here.
add_library(erc_core STATIC
  scenario.cpp
  formation.cpp
  metrics.cpp
  run_record.cpp
  dynamics.cpp
  fault_model.cpp)
add_library(erc::core ALIAS erc_core)
target_include_directories(erc_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(erc_core PUBLIC Eigen3::Eigen yaml-cpp)
target_compile_definitions(erc_core PUBLIC ERC_SOURCE_DIR="${ERC_SOURCE_DIR}")

# erc::dds: participants from the XML profiles, typed endpoints, message checks.
add_library(erc_dds STATIC
  dds_node.cpp
  wire.cpp)
add_library(erc::dds ALIAS erc_dds)
target_link_libraries(erc_dds PUBLIC erc::core erc::msgs fastrtps)
