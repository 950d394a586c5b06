# Programs that exist for the tests and benchmarks only (never installed).
add_subdirectory(rogue)       # erc-rogue: forged and broken samples into a running swarm
add_subdirectory(fake_swarm)  # erc-fake-swarm: load for observers such as erc-monitor
