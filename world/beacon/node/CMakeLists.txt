# The beacon service: the beacon model on the bus.
add_library(levyswarm_beacon_node STATIC beacon_node.cc)
add_library(levyswarm::beacon_node ALIAS levyswarm_beacon_node)
target_include_directories(levyswarm_beacon_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(levyswarm_beacon_node PUBLIC levyswarm::sim levyswarm::bus)
levyswarm_warnings(levyswarm_beacon_node)

add_executable(levyswarm-beacon beacon_main.cc)
target_link_libraries(levyswarm-beacon PRIVATE levyswarm::beacon_node levyswarm::process)
levyswarm_warnings(levyswarm-beacon)
