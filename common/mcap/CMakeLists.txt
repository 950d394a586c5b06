# erc::mcap: an MCAP writer (recordings the robotics tools open), with zstd for its chunks and
# zlib's CRC-32.
find_package(ZLIB REQUIRED)
add_library(erc_mcap STATIC mcap_writer.cpp)
add_library(erc::mcap ALIAS erc_mcap)
target_include_directories(erc_mcap PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(erc_mcap PRIVATE zstd::libzstd_shared ZLIB::ZLIB)
