# erc-mcap: run.mcap for a run recorded before recordings had one.
add_executable(erc-mcap erc_mcap.cpp)
target_link_libraries(erc-mcap PRIVATE erc::monitor_core erc::recording erc::cli)
