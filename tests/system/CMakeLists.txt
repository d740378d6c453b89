# System tests: the executables as a user runs them. DDS tests on this host's network hold the
# "dds" lock: they reuse domains and ports, and their checks of /dev/shm and of leftover
# processes are by domain. The two tests whose swarms live in their own network namespaces (the
# netns hosts, the compose rigs) hold only "quiet", on unique domains, and run beside the others;
# the tests whose checks are of wall-clock time (real robots' failsafes, deadlines, retries,
# browsers) hold "quiet" too, so that those two never load the machine under them.
set(levyswarm_system_tests
  embedded_determinism
  distributed_equals_embedded
  distributed_levers
  discovery_barrier_names_the_missing
  interrupt_stops_everything
  missed_deadline_holds_the_robot
  cli_errors_are_one_line
  picture_and_trajectory
  discovery_barrier_waits_while_robots_join
  golden_hash
  silent_peer_is_not_waited_for
  barrier_names_an_agent_of_another_configuration
  another_runs_commands_are_never_used
  two_runs_on_one_domain_never_mix_silently
  barrier_waits_for_every_agents_claims
)
# Two build trees testing at once on one host give each its own base (cmake
# -DLEVYSWARM_TEST_DOMAIN_BASE=...); domains base .. base+58 are used (base+49 .. base+52:
# foxglove.cmake; base+53 .. base+55: python_brain.cmake; base+56: the actuation delay;
# base+57, base+58: robots sharing topics).
set(LEVYSWARM_TEST_DOMAIN_BASE 150 CACHE STRING "First DDS domain id of the system tests")
set(domain ${LEVYSWARM_TEST_DOMAIN_BASE})
foreach(t ${levyswarm_system_tests})
  add_test(NAME system.${t}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/system_tests.py ${t}
                   --bin ${PROJECT_BINARY_DIR}/bin --domain ${domain})
  set_tests_properties(system.${t} PROPERTIES LABELS system RESOURCE_LOCK dds TIMEOUT 600)
  math(EXPR domain "${domain} + 2")
endforeach()
set_tests_properties(system.interrupt_stops_everything system.missed_deadline_holds_the_robot
                     system.discovery_barrier_waits_while_robots_join system.silent_peer_is_not_waited_for
                     PROPERTIES RESOURCE_LOCK "dds;quiet")
# lockstep.actuation_delay_steps: distributed equals embedded for d = 0, 1, 3 (its own domain).
math(EXPR delay_domain "${LEVYSWARM_TEST_DOMAIN_BASE} + 56")
add_test(NAME system.actuation_delay_keeps_the_equality
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/system_tests.py actuation_delay_keeps_the_equality
                 --bin ${PROJECT_BINARY_DIR}/bin --domain ${delay_domain})
set_tests_properties(system.actuation_delay_keeps_the_equality PROPERTIES LABELS system RESOURCE_LOCK dds TIMEOUT 600)
# lockstep.robots_per_topic: groups of robots on shared topics keep the equality (its own domain).
math(EXPR groups_domain "${LEVYSWARM_TEST_DOMAIN_BASE} + 57")
add_test(NAME system.robots_share_topics
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/system_tests.py robots_share_topics
                 --bin ${PROJECT_BINARY_DIR}/bin --domain ${groups_domain})
set_tests_properties(system.robots_share_topics PROPERTIES LABELS system RESOURCE_LOCK dds TIMEOUT 600)
# A bad sender on a group's command topic (base+58).
math(EXPR bad_groups_domain "${LEVYSWARM_TEST_DOMAIN_BASE} + 58")
add_test(NAME system.bad_group_samples_are_refused
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/system_tests.py bad_group_samples_are_refused
                 --bin ${PROJECT_BINARY_DIR}/bin --domain ${bad_groups_domain})
set_tests_properties(system.bad_group_samples_are_refused PROPERTIES LABELS system RESOURCE_LOCK dds TIMEOUT 600)
include(netns.cmake)
include(experiment.cmake)
include(observe.cmake)
include(foxglove.cmake)
include(security.cmake)
include(exit_codes.cmake)
include(python_brain.cmake)
# Real robots on the bus (hw_bridge): asebaplayground's Thymios, and a MAVLink vehicle emulator
# checked with node-mavlink, a mixed swarm, and a killed world. Domains base+20, +22, +24, +26
# (the dds lock keeps them from running with the other tests that use these).
set(domain_offset 20)
foreach(t thymio_playground mavlink_emulator mixed_swarm killed_world_stops_bridges)
  math(EXPR domain "${LEVYSWARM_TEST_DOMAIN_BASE} + ${domain_offset}")
  math(EXPR domain_offset "${domain_offset} + 2")
  add_test(NAME system.${t}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/hw_bridge_tests.py ${t}
                   --bin ${PROJECT_BINARY_DIR}/bin --domain ${domain})
  set_tests_properties(system.${t} PROPERTIES LABELS system RESOURCE_LOCK "dds;quiet" TIMEOUT 300)
endforeach()
# What stops a real robot (issue 16): the playground's calibration by its true poses, agent and
# bridge deaths and SIGTERMs behind a shared asebaswitch, and the vehicle's own failsafes. They
# reuse the domains above (base+20, +22, +24), which the dds lock keeps apart.
set(domain_offset 20)
foreach(t thymio_calibration thymio_stops mavlink_failsafe)
  math(EXPR domain "${LEVYSWARM_TEST_DOMAIN_BASE} + ${domain_offset}")
  math(EXPR domain_offset "${domain_offset} + 2")
  add_test(NAME system.${t}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/hw_bridge_tests.py ${t}
                   --bin ${PROJECT_BINARY_DIR}/bin --domain ${domain})
  set_tests_properties(system.${t} PROPERTIES LABELS system RESOURCE_LOCK "dds;quiet" TIMEOUT 600)
endforeach()
# The agent and the beacon started against peers that never stop sending, in one process
# (domain base + 28).
math(EXPR node_start_domain "${LEVYSWARM_TEST_DOMAIN_BASE} + 28")
levyswarm_add_test(NAME node_start_test SOURCES node_start_test.cc
                   LIBS levyswarm::agent_node levyswarm::beacon_node
                   LABELS system PROPERTIES RESOURCE_LOCK "dds;quiet" TIMEOUT 300)
target_compile_definitions(node_start_test PRIVATE LEVYSWARM_TEST_DOMAIN=${node_start_domain})
# A second DDS vendor (issue 18): Cyclone DDS programs read every topic of a run, and drive
# robot 0 as its brain (tests/system/cyclone/), and read a `levyswarm run --observers 1`.
# Domains base+32, base+34 and base+36. Without Cyclone
# they skip (exit 77) with one line.
add_subdirectory(cyclone)
set(domain_offset 32)
foreach(t reader_decodes_every_topic controller_drives_robot_0 reader_joins_levyswarm_run)
  math(EXPR domain "${LEVYSWARM_TEST_DOMAIN_BASE} + ${domain_offset}")
  math(EXPR domain_offset "${domain_offset} + 2")
  add_test(NAME system.cyclone.${t}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cyclone/cyclone_tests.py ${t}
                   --bin ${PROJECT_BINARY_DIR}/bin --domain ${domain}
                   --cyclone-bin "${LEVYSWARM_CYCLONE_BIN}")
  set_tests_properties(system.cyclone.${t} PROPERTIES LABELS system RESOURCE_LOCK dds TIMEOUT 600
                       SKIP_RETURN_CODE 77)
endforeach()
# The compose rigs as containers (issue 18): deploy/docker-compose.yml and the Discovery Server
# variant run on a Docker engine (started here if none runs) and equal the embedded run; a
# killed agent container and a beacon off the network. The containers have their own network and
# /dev/shm: domain base+48, which no other test uses, so only "quiet" is held, and it starts first
# (COST) beside the others. Without a Docker engine it skips (exit 77) with one line. A missing
# base image takes minutes more once.
math(EXPR docker_domain "${LEVYSWARM_TEST_DOMAIN_BASE} + 48")
add_test(NAME system.docker_compose_rigs
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docker_rig_test.py
                 --bin ${PROJECT_BINARY_DIR}/bin --domain ${docker_domain})
set_tests_properties(system.docker_compose_rigs PROPERTIES
  LABELS system RESOURCE_LOCK quiet COST 1000 TIMEOUT 1200 SKIP_RETURN_CODE 77)
