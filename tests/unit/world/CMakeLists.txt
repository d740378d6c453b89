levyswarm_add_test(NAME world_beacon_test SOURCES beacon_test.cc LIBS levyswarm::beacon)
levyswarm_add_test(NAME world_scenario_test SOURCES scenario_test.cc LIBS levyswarm::world)
levyswarm_add_test(NAME world_physics_test SOURCES physics_test.cc LIBS levyswarm::world)
levyswarm_add_test(NAME world_sensors_test SOURCES sensors_test.cc LIBS levyswarm::world levyswarm_test_support)
levyswarm_add_test(NAME world_geometry_test SOURCES geometry_test.cc LIBS levyswarm::world)
# The geometry test checks internals, so it sees world/src.
target_include_directories(world_geometry_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../../world/src)
levyswarm_add_test(NAME world_underwater_test SOURCES underwater_test.cc LIBS levyswarm::world)
levyswarm_add_test(NAME world_underwater_world_test SOURCES underwater_world_test.cc LIBS levyswarm::world)
levyswarm_add_test(NAME world_line_of_sight_test SOURCES line_of_sight_test.cc
                   LIBS levyswarm::world levyswarm::beacon levyswarm_test_support)
# Brute force over internal geometry (world/src), as the geometry test.
target_include_directories(world_line_of_sight_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../../world/src)
# The world process's lockstep inbox: deadlines, resends, held robots (no DDS in the loop).
levyswarm_add_test(NAME world_lockstep_inbox_test SOURCES lockstep_inbox_test.cc LIBS levyswarm::world_node)
# The world process's lines about peers that never deliver or never match.
levyswarm_add_test(NAME world_peer_notice_test SOURCES peer_notice_test.cc LIBS levyswarm::world_node)
levyswarm_add_test(NAME world_survey_test SOURCES survey_test.cc LIBS levyswarm::world)
# The occupancy grid is internal (world/src).
levyswarm_add_test(NAME world_placement_test SOURCES placement_test.cc LIBS levyswarm::world)
target_include_directories(world_placement_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../../world/src)
