# Subcommands are small libraries so that tests can call them without spawning a process.
add_library(levyswarm_cli STATIC
  src/atomic_file.cc
  src/embedded_run.cc
  src/run_command.cc
  src/sample_steps.cc
)
add_library(levyswarm::cli ALIAS levyswarm_cli)
target_include_directories(levyswarm_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(levyswarm_cli
  PUBLIC levyswarm::agents levyswarm::world levyswarm::config CLI11::CLI11
  PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(levyswarm_cli PRIVATE
  LEVYSWARM_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")
levyswarm_warnings(levyswarm_cli)

# The one front door: `levyswarm <subcommand>`.
add_executable(levyswarm src/main.cc)
target_link_libraries(levyswarm PRIVATE levyswarm::cli)
levyswarm_warnings(levyswarm)
