# erc-experiment: plans of trials, in parallel, resumable; Table 1 (erc::experiment_core: plans,
# presets, tables).
add_library(erc_experiment_core STATIC experiment.cpp)
add_library(erc::experiment_core ALIAS erc_experiment_core)
target_link_libraries(erc_experiment_core PUBLIC erc::controller_params yaml-cpp)

add_executable(erc-experiment erc_experiment.cpp)
target_link_libraries(erc-experiment PRIVATE erc::experiment_core erc::sim erc::os erc::cli)
add_dependencies(erc-experiment erc-launch)
