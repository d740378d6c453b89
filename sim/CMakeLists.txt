# What every way of running a trial shares, below every process and the front door: a trial from
# a scenario and a seed, the lockstep core that advances it, the result and its JSON line, the
# embedded run, atomic files and a run's recording (trajectory CSV and picture). No DDS.
add_library(levyswarm_sim STATIC
  src/atomic_file.cc
  src/embedded_run.cc
  src/json_text.cc
  src/lockstep.cc
  src/recording.cc
  src/trial.cc
)
add_library(levyswarm::sim ALIAS levyswarm_sim)
target_include_directories(levyswarm_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(levyswarm_sim
  PUBLIC levyswarm::agents levyswarm::world levyswarm::config nlohmann_json::nlohmann_json)
target_compile_definitions(levyswarm_sim PRIVATE
  LEVYSWARM_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")
levyswarm_warnings(levyswarm_sim)

# Flags and signals every process shares (the run's overrides incl. --set, the bus options).
add_library(levyswarm_process STATIC src/process_flags.cc)
add_library(levyswarm::process ALIAS levyswarm_process)
target_include_directories(levyswarm_process PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(levyswarm_process PUBLIC levyswarm::config levyswarm::bus CLI11::CLI11)
levyswarm_warnings(levyswarm_process)
