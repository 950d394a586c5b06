# erc::wire: every conversion between the wire types and the cores' values; Fast CDR only (no
# DDS), so that the in-process runner can record the bytes the swarm's DDS topics carry.
add_library(erc_wire STATIC wire.cpp)
add_library(erc::wire ALIAS erc_wire)
target_link_libraries(erc_wire PUBLIC erc::core erc::msgs_types)
