# erc::security: a secure swarm's files and the identities of its certificates (OpenSSL). No DDS.
find_package(OpenSSL REQUIRED)
add_library(erc_security STATIC security.cpp)
add_library(erc::security ALIAS erc_security)
target_link_libraries(erc_security PUBLIC erc::core PRIVATE OpenSSL::Crypto)
