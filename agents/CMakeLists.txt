# levyswarm::rng is the seeded-stream primitive every part shares (the world's generator is
# derived the same way as a robot's); it is a target of its own so that world/ can use it
# without linking the controller.
add_library(levyswarm_rng STATIC
  src/rng.cc
)
add_library(levyswarm::rng ALIAS levyswarm_rng)
target_include_directories(levyswarm_rng PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(levyswarm_rng PUBLIC cxx_std_20)
levyswarm_warnings(levyswarm_rng)

# The pure controller: no DDS, Bullet or yaml-cpp (STYLE.md, item 1).
add_library(levyswarm_agents STATIC
  src/auto_exponent.cc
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
