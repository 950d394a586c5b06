# erc-discovery: a swarm's discovery server or its backup (--discovery server).
add_executable(erc-discovery erc_discovery.cpp)
target_link_libraries(erc-discovery PRIVATE erc::dds erc::cli)
