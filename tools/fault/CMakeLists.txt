# erc-fault: live faults for a running realtime swarm (pure edits, erc::fault_core, and a DDS edge).
add_library(erc_fault_core STATIC live_edit.cpp)
add_library(erc::fault_core ALIAS erc_fault_core)
target_link_libraries(erc_fault_core PUBLIC erc::core)

add_executable(erc-fault erc_fault.cpp)
target_link_libraries(erc-fault PRIVATE erc::fault_core erc::controller_params erc::dds erc::os erc::cli)
