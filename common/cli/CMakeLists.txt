# erc::cli: the options every program's command line shares (CLI11): the log level, the parse,
# and the options that join a swarm.
add_library(erc_cli STATIC command_line.cpp swarm_options.cpp)
add_library(erc::cli ALIAS erc_cli)
target_link_libraries(erc_cli PUBLIC erc::core erc::os CLI11::CLI11)
