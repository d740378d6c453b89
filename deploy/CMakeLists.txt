# Subcommands are small libraries so that tests can call them without spawning a process.
add_library(levyswarm_cli STATIC
  src/discovery_command.cc
  src/foxglove_command.cc
  src/keys_command.cc
  src/launcher.cc
  src/observe_command.cc
  src/picture.cc
  src/playback.cc
  src/run_command.cc
  src/sample_steps.cc
  src/survey_command.cc
)
add_library(levyswarm::cli ALIAS levyswarm_cli)
target_include_directories(levyswarm_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(levyswarm_cli
  PUBLIC levyswarm::sim levyswarm::process levyswarm::bus CLI11::CLI11
         levyswarm::python_brain pybind11::embed  # a Python brain in `run --embedded`
  PRIVATE nlohmann_json::nlohmann_json levyswarm::view levyswarm::foxglove)
target_compile_definitions(levyswarm_cli PRIVATE LEVYSWARM_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
                                              LEVYSWARM_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")
levyswarm_warnings(levyswarm_cli)

# The one front door: `levyswarm <subcommand>`.
add_executable(levyswarm src/main.cc)
target_link_libraries(levyswarm PRIVATE levyswarm::cli)
add_dependencies(levyswarm levyswarm_py_brain levyswarm_py_package)
levyswarm_warnings(levyswarm)

# The experiment runner and `reproduce` drive the launcher (distributed trials), so they stay with
# the front door; the experiment files, statistics, theory and report are experiment/'s.
add_library(levyswarm_experiment_runner STATIC
  src/experiment.cc
  src/reproduce_command.cc
)
add_library(levyswarm::experiment_runner ALIAS levyswarm_experiment_runner)
target_include_directories(levyswarm_experiment_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(levyswarm_experiment_runner
  PUBLIC levyswarm::cli levyswarm::experiment_files
  PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(levyswarm_experiment_runner PRIVATE LEVYSWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
levyswarm_warnings(levyswarm_experiment_runner)
target_link_libraries(levyswarm PRIVATE levyswarm::experiment_runner)
