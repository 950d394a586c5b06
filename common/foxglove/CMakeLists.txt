# erc::foxglove: a Foxglove WebSocket protocol server (the live view's transport), on
# websocketpp and standalone asio (Debian's libwebsocketpp-dev, libasio-dev). websocketpp 0.8.2's
# headers do not compile as C++20 (constructors declared with template-ids), so this one target is
# C++17; its header is plain C++17 and the rest of the project uses it as it is. No DDS.
find_package(Threads REQUIRED)
add_library(erc_foxglove STATIC foxglove_server.cpp)
add_library(erc::foxglove ALIAS erc_foxglove)
set_target_properties(erc_foxglove PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_include_directories(erc_foxglove PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(erc_foxglove PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
