# An agent with a controller of its own, built against an installed erc package:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<erc prefix> && cmake --build build
cmake_minimum_required(VERSION 3.25)
project(erc_example_controller LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(erc REQUIRED)

add_executable(example-agent example_agent.cpp)
target_link_libraries(example-agent PRIVATE erc::agent_node)
