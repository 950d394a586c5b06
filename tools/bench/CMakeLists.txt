# Cost of the obstacle scene's queries (google-benchmark; not built by default, not a test):
#   cmake --build build --target erc-obstacle-scene-bench
# The other benchmarks are the scripts of this folder.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(erc-obstacle-scene-bench EXCLUDE_FROM_ALL obstacle_scene_bench.cpp)
  target_link_libraries(erc-obstacle-scene-bench PRIVATE erc::world_core benchmark::benchmark)
endif()
