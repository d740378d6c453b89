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

# The fingerprint of the code that makes trials (issue 24), taken at every build: the git tree
# hashes of these paths (what a trial's result depends on; not the report, the docs or the
# scenario files, which the trial records hash on their own). "|" separates them on the command.
set(fingerprint_paths agents world sim idl bus process config/include config/src config/CMakeLists.txt
    experiment/include/levyswarm/experiment/experiment_config.h
    experiment/include/levyswarm/experiment/experiment_theory.h
    experiment/src/experiment_config.cc experiment/src/experiment_theory.cc
    deploy/src/experiment.cc deploy/src/experiment.h deploy/src/launcher.cc deploy/src/launcher.h
    CMakeLists.txt cmake)
string(REPLACE ";" "|" fingerprint_paths "${fingerprint_paths}")
set(fingerprint_cc ${CMAKE_CURRENT_BINARY_DIR}/gen/source_fingerprint.cc)
add_custom_target(levyswarm_fingerprint_source
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DOUT=${fingerprint_cc}
          -DPATHS=${fingerprint_paths}
          "-DBUILD_INFO=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_BUILD_TYPE}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/source_fingerprint.cmake
  BYPRODUCTS ${fingerprint_cc}
  VERBATIM)
add_library(levyswarm_fingerprint STATIC ${fingerprint_cc})
add_library(levyswarm::fingerprint ALIAS levyswarm_fingerprint)
add_dependencies(levyswarm_fingerprint levyswarm_fingerprint_source)
target_include_directories(levyswarm_fingerprint PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)

add_library(levyswarm_experiment_files STATIC
  src/experiment_config.cc
  src/report.cc
)
add_library(levyswarm::experiment_files ALIAS levyswarm_experiment_files)
target_include_directories(levyswarm_experiment_files PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# yaml-cpp for the scenario loader's checked reader (levyswarm/config/yaml_section.h), reused so
# that experiment files fail with the same one-line messages as scenario files.
target_link_libraries(levyswarm_experiment_files
  PUBLIC levyswarm::stats levyswarm::sim levyswarm::process levyswarm::fingerprint
  PRIVATE nlohmann_json::nlohmann_json yaml-cpp)
target_compile_definitions(levyswarm_experiment_files PRIVATE
  LEVYSWARM_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")
levyswarm_warnings(levyswarm_experiment_files)
