# The research pipeline: experiment plans and tables (erc-experiment), random narrow-space maps
# (erc-mapgen); plots (plot/) and the scripts that make the documented results (results/).
add_subdirectory(experiment)
add_subdirectory(mapgen)
