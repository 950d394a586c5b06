# erc::dds: participants from the XML profiles, typed endpoints, the fault transport and the
# start gate.
add_library(erc_dds STATIC
  dds_node.cpp
  fault_transport.cpp
  start_gate.cpp
  live_faults.cpp
  rejected_reports.cpp
  thread_id_cache.cpp)
add_library(erc::dds ALIAS erc_dds)
target_link_libraries(erc_dds PUBLIC erc::core erc::os erc::security erc::wire erc::msgs fastrtps ${CMAKE_DL_LIBS})
# thread_id_cache.cpp defines syscall() for Fast DDS's calls, which no object of a program
# refers to: the linker takes it from the archive only when told it is wanted.
target_link_options(erc_dds INTERFACE "LINKER:--undefined=syscall")
