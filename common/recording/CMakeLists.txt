# erc::recording: run.mcap, a run's recording for the robotics tools (the swarm's messages as
# their DDS topics carry them, Foxglove's scene, frames and log). No DDS: Fast CDR only.
add_library(erc_recording STATIC mcap_recording.cpp run_recording.cpp swarm_channels.cpp)
add_library(erc::recording ALIAS erc_recording)
target_link_libraries(erc_recording PUBLIC erc::core erc::wire erc::mcap PRIVATE nlohmann_json::nlohmann_json)
