# erc::os: what touches the operating system: process faults carried out with real signals,
# programs run to their end, the commands that run a program on a host (local, network
# namespace, ssh) or cut it off (nftables), and where the project's programs and data are.
add_library(erc_os STATIC
  process_signals.cpp
  host_commands.cpp
  paths.cpp)
add_library(erc::os ALIAS erc_os)
target_link_libraries(erc_os PUBLIC erc::core)
