# erc-mapgen: random narrow-space maps as scenario files, checked passable (erc::mapgen_core).
add_library(erc_mapgen_core STATIC mapgen.cpp)
add_library(erc::mapgen_core ALIAS erc_mapgen_core)
target_link_libraries(erc_mapgen_core PUBLIC erc::core)

add_executable(erc-mapgen erc_mapgen.cpp)
target_link_libraries(erc-mapgen PRIVATE erc::mapgen_core erc::controller_params erc::os erc::cli)
