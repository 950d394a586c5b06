find_package(GTest REQUIRED)
include(GoogleTest)

# *_test.cpp files, mirroring the source folders (not every header has one: the DDS edges are
# tested by the integration tests).
file(GLOB_RECURSE UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cpp)
add_executable(unit_tests ${UNIT_TEST_SOURCES})
# A test program, not one of the programs in bin/.
set_target_properties(unit_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(unit_tests PRIVATE erc::sim erc::rogue_core erc::mapgen_core erc::monitor_core erc::experiment_core
                      erc::launch_core erc::fault_core erc::security erc::dds erc::os erc::cli erc::mcap zstd::libzstd_shared
                      GTest::gtest_main)
# The tests read the shipped scenarios, presets and docs from the source tree.
target_compile_definitions(unit_tests PRIVATE ERC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           ERC_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
if(ERC_SANITIZE)
  # Fast DDS 2.9.1 deletes its statistics readers' StatisticsReaderAncillary through a
  # unique_ptr to its base, which has no virtual destructor (src/cpp/statistics/rtps/
  # StatisticsBase.hpp): AddressSanitizer's new-delete-type-mismatch in the library, not here.
  gtest_discover_tests(unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "ASAN_OPTIONS=new_delete_type_mismatch=0")
else()
  gtest_discover_tests(unit_tests DISCOVERY_TIMEOUT 60)
endif()

# Integration tests: real processes over DDS, each on a DDS domain of its own (so they run in
# parallel) and, where the machine allows, in a network namespace with only loopback.
set(ERC_INTEGRATION_DOMAIN 40)
function(erc_integration_test name)
  math(EXPR domain "${ERC_INTEGRATION_DOMAIN} + 1")
  set(ERC_INTEGRATION_DOMAIN ${domain} PARENT_SCOPE)
  add_test(NAME integration.${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/${name}.sh)
  set_tests_properties(integration.${name} PROPERTIES
    ENVIRONMENT "ERC_BUILD=${PROJECT_BINARY_DIR};ERC_TOP=${PROJECT_SOURCE_DIR};ERC_DOMAIN=${domain}"
    TIMEOUT 300)
endfunction()
erc_integration_test(bad_input)
erc_integration_test(reproduce_published)
erc_integration_test(determinism)
erc_integration_test(realtime)
erc_integration_test(agent_loss)
# Realtime at time scale 2, and it asserts that only the killed robot brakes: a command is late
# only when the cores are busy elsewhere (in parallel with lockstep tests, robot 0 braked).
set_tests_properties(integration.agent_loss PROPERTIES RUN_SERIAL TRUE)
erc_integration_test(agent_loss_lockstep)
erc_integration_test(loopback_only)
set_tests_properties(integration.loopback_only PROPERTIES SKIP_RETURN_CODE 77)
# A realtime run needs its deadlines: nothing else may load the two cores meanwhile.
set_tests_properties(integration.realtime PROPERTIES RUN_SERIAL TRUE)
erc_integration_test(monitor_metrics)
erc_integration_test(monitor_dashboard)
set_tests_properties(integration.monitor_dashboard PROPERTIES SKIP_RETURN_CODE 77)
erc_integration_test(experiment)
erc_integration_test(plots)
# run.mcap read by Foxglove's and MCAP's own Node.js libraries (tests/interop).
erc_integration_test(interop_mcap)
# The live view for Foxglove, with Foxglove's own client (a realtime run: the cores' time).
erc_integration_test(interop_foxglove)
set_tests_properties(integration.interop_foxglove PROPERTIES RUN_SERIAL TRUE)
# Installs into a temporary prefix and builds the example controller against it.
erc_integration_test(package)
# The installed programs run on the installed data with the source and build trees hidden (root).
erc_integration_test(installed)
set_tests_properties(integration.installed PROPERTIES SKIP_RETURN_CODE 77)
erc_integration_test(docs_flags)
# Every relative link and anchor of the README, the changelog and the manual resolves.
erc_integration_test(doc_links)
erc_integration_test(failed_start)
erc_integration_test(late_agent)
erc_integration_test(launch_children)
erc_integration_test(closed_output)
erc_integration_test(faults_lockstep)
erc_integration_test(faults_realtime)
set_tests_properties(integration.faults_realtime PROPERTIES RUN_SERIAL TRUE)
# One faulted scenario in simulated time and on real packets at time scale 1: the cores' time.
erc_integration_test(faults_cross_clock)
set_tests_properties(integration.faults_cross_clock PROPERTIES RUN_SERIAL TRUE)
erc_integration_test(agent_rejoin)
erc_integration_test(monitor_replay)
# Real processes with real signals and live faults at time scale 1: they need the cores' time.
erc_integration_test(process_faults_realtime)
set_tests_properties(integration.process_faults_realtime PROPERTIES RUN_SERIAL TRUE)
erc_integration_test(live_faults)
set_tests_properties(integration.live_faults PROPERTIES RUN_SERIAL TRUE)
# Three network namespaces on a bridge of their own: one swarm on three hosts (needs root).
erc_integration_test(hosts_netns)
erc_integration_test(discovery_server)
set_tests_properties(integration.hosts_netns PROPERTIES SKIP_RETURN_CODE 77)
# The systemd unit templates: verified, and their command lines run as a swarm.
erc_integration_test(systemd_units)
set_tests_properties(integration.systemd_units PROPERTIES SKIP_RETURN_CODE 77)
# A host cut off mid-run with nftables in its namespace (needs root and nft), realtime: serial.
erc_integration_test(hosts_cut)
set_tests_properties(integration.hosts_cut PROPERTIES SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
erc_integration_test(hosts_cut_scheduled)
set_tests_properties(integration.hosts_cut_scheduled PROPERTIES SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
# 26 processes on the machine's cores: alone.
erc_integration_test(scale_25)
set_tests_properties(integration.scale_25 PROPERTIES RUN_SERIAL TRUE)
# Two rogue participants against a paced lockstep swarm (about 20 s, light on the cores).
erc_integration_test(rogue)
# A secure paced lockstep swarm, an outsider, an insider with robot 2's certificate, a monitor.
erc_integration_test(secure)
# A disk that fills up while recording: a 48 KB tmpfs in a mount namespace (needs root).
erc_integration_test(full_disk)
set_tests_properties(integration.full_disk PROPERTIES SKIP_RETURN_CODE 77)
# The realtime world stopped three times mid-run (SIGSTOP): realtime, time scale 2, serial.
erc_integration_test(world_stall)
set_tests_properties(integration.world_stall PROPERTIES RUN_SERIAL TRUE)
# One host reached through a real ssh server (dropbear in its namespace): needs root.
erc_integration_test(ssh_host)
set_tests_properties(integration.ssh_host PROPERTIES SKIP_RETURN_CODE 77)
# Every scenario of deploy/scenarios/ started with erc-launch and no option but a short time
# limit (the 100-robot one too: serial).
erc_integration_test(shipped_scenarios)
set_tests_properties(integration.shipped_scenarios PROPERTIES RUN_SERIAL TRUE)
