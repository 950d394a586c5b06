cmake_minimum_required(VERSION 3.25)
project(erc_swarm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
# Never -march=native: the packaged FCL was built without it (Eigen alignment mismatch).
add_compile_options(-Wall -Wextra -Wpedantic)

# A second build of the tests (deploy/run-tests.sh makes it in build-sanitize/, with clang): the
# unit tests under AddressSanitizer and UBSan, and the libFuzzer harnesses of tests/fuzz/. vptr
# checks stay off: Fast DDS's classes come from a library built without them.
option(ERC_SANITIZE "build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ERC_FUZZ "build the libFuzzer harnesses of tests/fuzz (needs clang)" OFF)
if(ERC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()
if(ERC_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fcl REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(zstd REQUIRED)

# The build tree is laid out as an installed prefix: every program in bin/, the data they read
# (DDS profiles, presets, scenarios, systemd units, the Foxglove layout) in share/erc/, here links to deploy/. A
# program finds its siblings and its data next to itself (common/os/paths.h), wherever it runs.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/erc)
foreach(item dds presets.yaml scenarios systemd foxglove)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/deploy/${item} ${PROJECT_BINARY_DIR}/share/erc/${item} SYMBOLIC)
endforeach()

# The tests need GoogleTest (deploy/install-deps.sh test); building the programs does not.
set(ERC_TESTS "" CACHE STRING "build the tests: ON, OFF, or empty for: when GoogleTest is found")
if(ERC_TESTS STREQUAL "")
  find_package(GTest QUIET)
  set(ERC_TESTS ${GTest_FOUND})
  if(NOT GTest_FOUND)
    message(STATUS "GoogleTest not found: the tests are not built (deploy/install-deps.sh test installs it)")
  endif()
endif()

enable_testing()
add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(agent)
add_subdirectory(world)
add_subdirectory(tools)
add_subdirectory(tests/programs)  # test-only programs; the benchmarks use them too
if(ERC_TESTS)
  add_subdirectory(tests)
endif()
if(ERC_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
include(deploy/cmake/install.cmake)
