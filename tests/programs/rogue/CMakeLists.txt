# erc-rogue: forged and broken samples into a running swarm, for the receivers' checks.
add_library(erc_rogue_core STATIC attacks.cpp)
add_library(erc::rogue_core ALIAS erc_rogue_core)
target_link_libraries(erc_rogue_core PUBLIC erc::core)

add_executable(erc-rogue erc_rogue.cpp)
target_link_libraries(erc-rogue PRIVATE erc::rogue_core erc::controller_params erc::dds erc::cli)
