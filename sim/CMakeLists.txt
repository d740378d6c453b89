# The trial, the lockstep core that advances it and the embedded run, below every process and the
# front door; and, apart, the result every process and the front door share. No DDS.
# A run's result, its JSON and atomic files: what every process and the front door share, without
# the world (a brain's process links this, not levyswarm::sim).
add_library(levyswarm_result STATIC
  src/atomic_file.cc
  src/json_text.cc
  src/result.cc
)
add_library(levyswarm::result ALIAS levyswarm_result)
target_include_directories(levyswarm_result PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(levyswarm_result PUBLIC levyswarm::agents nlohmann_json::nlohmann_json)
levyswarm_warnings(levyswarm_result)

add_library(levyswarm_sim STATIC
  src/embedded_run.cc
  src/lockstep.cc
  src/recording.cc
  src/trial.cc
)
add_library(levyswarm::sim ALIAS levyswarm_sim)
target_include_directories(levyswarm_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(levyswarm_sim
  PUBLIC levyswarm::result levyswarm::agents levyswarm::world levyswarm::config)
levyswarm_warnings(levyswarm_sim)
