find_package(GTest REQUIRED)
include(GoogleTest)

# One *_test.cpp per header, mirroring the source folders.
file(GLOB_RECURSE UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cpp)
add_executable(unit_tests ${UNIT_TEST_SOURCES})
target_link_libraries(unit_tests PRIVATE erc::runner GTest::gtest_main)
target_compile_definitions(unit_tests PRIVATE ERC_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
gtest_discover_tests(unit_tests DISCOVERY_TIMEOUT 60)
