# The programs a swarm's user runs beside the agents and the world.
add_subdirectory(sim)        # erc-sim: the in-process simulator (no DDS)
add_subdirectory(discovery)  # erc-discovery: a swarm's discovery server
add_subdirectory(fault)      # erc-fault: live faults for a running swarm
add_subdirectory(monitor)    # erc-monitor: the live dashboard and replays
add_subdirectory(mcap)       # erc-mcap: run.mcap for an older recording
add_subdirectory(launch)     # erc-launch: starts and supervises a whole swarm
add_subdirectory(research)   # erc-experiment, erc-mapgen, plots and the results' scripts
add_subdirectory(bench)      # benchmarks (not built by default, not tests)
