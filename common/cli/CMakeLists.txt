# erc::cli: the options every program's command line shares (CLI11).
add_library(erc_cli STATIC command_line.cpp)
add_library(erc::cli ALIAS erc_cli)
target_link_libraries(erc_cli PUBLIC erc::core CLI11::CLI11)
