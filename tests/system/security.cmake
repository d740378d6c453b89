# Security, faults and bad input (issue 9; tests/system/security_tests.py), and the intruder
# those tests use. Domains base+16 .. base+23, which some system and observe tests use too: the
# dds lock keeps them apart. Their secure discovery retries and kill-and-rejoin timings are
# wall-clock: they hold "quiet" too.
add_executable(levyswarm-bus-probe probe/bus_probe.cc)
target_link_libraries(levyswarm-bus-probe PRIVATE levyswarm::cli)
levyswarm_warnings(levyswarm-bus-probe)

set(levyswarm_security_tests
  keys_and_least_privilege
  tampered_permissions_refused
  intruder_without_identity
  agent_cannot_command_another_robot
  secure_equals_insecure
  killed_agent_stops_and_rejoins
  killed_beacon_restores_targets
  bad_commands_rejected
)
math(EXPR domain "${LEVYSWARM_TEST_DOMAIN_BASE} + 16")
foreach(t ${levyswarm_security_tests})
  add_test(NAME system.security.${t}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/security_tests.py ${t}
                   --bin ${PROJECT_BINARY_DIR}/bin --domain ${domain})
  set_tests_properties(system.security.${t} PROPERTIES LABELS system RESOURCE_LOCK "dds;quiet" TIMEOUT 600)
  math(EXPR domain "${domain} + 1")
endforeach()
