add_subdirectory(beacon)

# The scenario model: the plain config structs every process reads (no Bullet, no world state).
add_library(levyswarm_model STATIC model/src/scenario_config.cc)
add_library(levyswarm::model ALIAS levyswarm_model)
target_include_directories(levyswarm_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/model/include)
target_compile_features(levyswarm_model PUBLIC cxx_std_20)
levyswarm_warnings(levyswarm_model)

# Planar and underwater physics, scenario generation and sensor models: Bullet, but no DDS or yaml-cpp
# (STYLE.md, item 1).
add_library(levyswarm_world STATIC
  src/geometry.cc
  src/physics.cc
  src/placement.cc
  src/scenario.cc
  src/sensors.cc
  src/underwater.cc
  src/underwater_world.cc
  src/survey.cc
)
add_library(levyswarm::world ALIAS levyswarm_world)
target_include_directories(levyswarm_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(levyswarm_world
  PUBLIC levyswarm::model levyswarm::rng levyswarm::sensor_frame levyswarm::beacon
  PRIVATE PkgConfig::BULLET Threads::Threads)
levyswarm_warnings(levyswarm_world)
