# erc::dds: participants from the XML profiles, typed endpoints, every wire conversion, and the
# fault transport.
add_library(erc_dds STATIC
  dds_node.cpp
  wire.cpp
  fault_transport.cpp
  live_faults.cpp
  rejected_reports.cpp)
add_library(erc::dds ALIAS erc_dds)
target_link_libraries(erc_dds PUBLIC erc::core erc::security erc::msgs fastrtps)
