# `cmake --install build --prefix P`: the libraries with their headers, the erc-* programs, the
# DDS profiles, presets, scenarios and systemd units (P/share/erc), and a package config for find_package(erc).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(ERC_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/erc)
set(ERC_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/erc)
set(ERC_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/erc)

set(erc_libraries erc_core erc_os erc_cli erc_security erc_controller_params erc_agent_core erc_world_core erc_msgs_types erc_msgs erc_wire erc_dds erc_agent_node)
foreach(lib ${erc_libraries})
  string(REGEX REPLACE "^erc_" "" export_name ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${export_name})
  target_include_directories(${lib} INTERFACE $<INSTALL_INTERFACE:${ERC_INSTALL_INCLUDEDIR}>)
endforeach()
install(TARGETS ${erc_libraries} EXPORT ercTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS erc-agent erc-world erc-launch erc-monitor erc-fault erc-discovery erc-sim erc-experiment erc-mapgen erc-mcap
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

foreach(dir common agent world)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${ERC_INSTALL_INCLUDEDIR}/${dir}
          FILES_MATCHING PATTERN "*.h")
endforeach()
install(FILES ${PROJECT_BINARY_DIR}/idl/generated/idl/erc_msgs.h
              ${PROJECT_BINARY_DIR}/idl/generated/idl/erc_msgsPubSubTypes.h
              ${PROJECT_SOURCE_DIR}/idl/idl_text.h
        DESTINATION ${ERC_INSTALL_INCLUDEDIR}/idl)

# The same layout as the build tree's share/erc (CMakeLists.txt): the programs find it beside them.
install(FILES ${PROJECT_SOURCE_DIR}/deploy/dds/erc_profiles.xml DESTINATION ${ERC_INSTALL_DATADIR}/dds)
install(FILES ${PROJECT_SOURCE_DIR}/deploy/presets.yaml DESTINATION ${ERC_INSTALL_DATADIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/scenarios/ DESTINATION ${ERC_INSTALL_DATADIR}/scenarios)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/systemd/ DESTINATION ${ERC_INSTALL_DATADIR}/systemd)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/foxglove/ DESTINATION ${ERC_INSTALL_DATADIR}/foxglove)

install(EXPORT ercTargets NAMESPACE erc:: DESTINATION ${ERC_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/ercConfig.cmake.in
  ${PROJECT_BINARY_DIR}/ercConfig.cmake
  INSTALL_DESTINATION ${ERC_INSTALL_CMAKEDIR}
  PATH_VARS ERC_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ercConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ercConfig.cmake ${PROJECT_BINARY_DIR}/ercConfigVersion.cmake
        DESTINATION ${ERC_INSTALL_CMAKEDIR})
