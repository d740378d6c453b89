# levyswarm::rng holds the primitives every part shares: seeded streams (the world's generator is
# derived the same way as a robot's) and angle wrapping; a target of its own so that world/ can
# use them without linking the controller.
add_library(levyswarm_rng STATIC
  src/angles.cc
  src/rng.cc
)
add_library(levyswarm::rng ALIAS levyswarm_rng)
target_include_directories(levyswarm_rng PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(levyswarm_rng PUBLIC cxx_std_20)
levyswarm_warnings(levyswarm_rng)

# The body-brain contract (sensor frame, readings, motion command): header only, so that the
# world's sensor models fill the very structs a controller reads (one definition of each).
add_library(levyswarm_sensor_frame INTERFACE)
add_library(levyswarm::sensor_frame ALIAS levyswarm_sensor_frame)
target_include_directories(levyswarm_sensor_frame INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# The pure controller: no DDS, Bullet or yaml-cpp (STYLE.md, item 1).
add_library(levyswarm_agents STATIC
  src/auto_exponent.cc
  src/brain.cc
  src/controller.cc
  src/potential_field.cc
  src/presets.cc
  src/step_length.cc
  src/turning.cc
)
add_library(levyswarm::agents ALIAS levyswarm_agents)
target_include_directories(levyswarm_agents PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(levyswarm_agents PUBLIC levyswarm::rng Eigen3::Eigen)
levyswarm_warnings(levyswarm_agents)
