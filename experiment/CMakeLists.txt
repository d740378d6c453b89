# Experiments (issue 5): the statistics and Viswanathan's idealised search are pure; the
# experiment files and the report read experiment YAML and results folders. The runner that
# launches trials is the front door's (deploy/src/experiment.cc).
add_library(levyswarm_stats STATIC
  src/stats.cc
  src/comparison.cc
  src/experiment_theory.cc
)
add_library(levyswarm::stats ALIAS levyswarm_stats)
target_include_directories(levyswarm_stats PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(levyswarm_stats PUBLIC levyswarm::agents)
levyswarm_warnings(levyswarm_stats)

add_library(levyswarm_experiment_files STATIC
  src/experiment_config.cc
  src/report.cc
)
add_library(levyswarm::experiment_files ALIAS levyswarm_experiment_files)
target_include_directories(levyswarm_experiment_files PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# yaml-cpp for the scenario loader's checked reader (levyswarm/config/yaml_section.h), reused so
# that experiment files fail with the same one-line messages as scenario files.
target_link_libraries(levyswarm_experiment_files
  PUBLIC levyswarm::stats levyswarm::sim levyswarm::process
  PRIVATE nlohmann_json::nlohmann_json yaml-cpp)
target_compile_definitions(levyswarm_experiment_files PRIVATE
  LEVYSWARM_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")
levyswarm_warnings(levyswarm_experiment_files)
