# libFuzzer harnesses (clang, -DERC_FUZZ=ON; deploy/run-tests.sh builds them in build-sanitize/
# with ASan and UBSan). Each is a ctest test that fuzzes for a bounded time from the corpus in
# tests/fuzz/corpus/<name> (and the shipped scenarios for the scenario harness); the longer run
# is tests/fuzz/fuzz.sh.
set(ERC_FUZZ_SECONDS 20 CACHE STRING "seconds each harness fuzzes in the test suite")
function(erc_fuzz_target name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  # The corpus the run adds to is a copy: the checked-in seeds stay as they are.
  add_test(NAME fuzz.${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:fuzz_${name}> ${ERC_FUZZ_SECONDS}
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${PROJECT_SOURCE_DIR}/deploy/scenarios)
  set_tests_properties(fuzz.${name} PROPERTIES TIMEOUT 300)
endfunction()
erc_fuzz_target(scenario erc::controller_params)
erc_fuzz_target(override erc::core)
erc_fuzz_target(hosts erc::core)
erc_fuzz_target(faults erc::core)
erc_fuzz_target(wire erc::wire erc::msgs)
