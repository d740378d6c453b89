# Scenario files into plain structs; the only target that includes yaml-cpp.
add_library(levyswarm_config STATIC
  src/loader.cc
  src/overrides.cc
  src/yaml_section.cc
)
add_library(levyswarm::config ALIAS levyswarm_config)
target_include_directories(levyswarm_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(levyswarm_config PUBLIC levyswarm::agents levyswarm::model
                                       PRIVATE yaml-cpp)
levyswarm_warnings(levyswarm_config)
