# erc-fake-swarm: the states of N circling robots and a world status, for load tests of
# observers (tools/bench/monitor_cpu_bench.sh).
add_executable(erc-fake-swarm fake_swarm.cpp)
target_link_libraries(erc-fake-swarm PRIVATE erc::dds erc::cli)
