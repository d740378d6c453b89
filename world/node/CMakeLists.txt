# The world process: world/ on the bus.
add_library(levyswarm_world_node STATIC lockstep_inbox.cc peer_notice.cc world_node.cc)
add_library(levyswarm::world_node ALIAS levyswarm_world_node)
target_include_directories(levyswarm_world_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(levyswarm_world_node PUBLIC levyswarm::sim levyswarm::bus PRIVATE levyswarm::codec)
levyswarm_warnings(levyswarm_world_node)

add_executable(levyswarm-world world_main.cc)
target_link_libraries(levyswarm-world PRIVATE levyswarm::world_node levyswarm::process)
levyswarm_warnings(levyswarm-world)
