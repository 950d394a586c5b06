# erc::dds: participants from the XML profiles, typed endpoints, and every wire conversion.
add_library(erc_dds STATIC
  dds_node.cpp
  wire.cpp)
add_library(erc::dds ALIAS erc_dds)
target_link_libraries(erc_dds PUBLIC erc::core erc::msgs fastrtps)
