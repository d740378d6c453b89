# `levyswarm foxglove` (issue 26), checked by a Foxglove client in Node (tests/js/foxglove_check.js).
# Domains base+49, +50, +51 and +52, one per test.
set(levyswarm_foxglove_tests
  foxglove_serves_a_live_run
  foxglove_serves_a_recording
  foxglove_underwater_scene
  foxglove_errors_are_one_line
)
math(EXPR foxglove_domain "${LEVYSWARM_TEST_DOMAIN_BASE} + 49")
foreach(t ${levyswarm_foxglove_tests})
  add_test(NAME system.${t}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/foxglove_tests.py ${t}
                   --bin ${PROJECT_BINARY_DIR}/bin --domain ${foxglove_domain})
  set_tests_properties(system.${t} PROPERTIES LABELS system RESOURCE_LOCK dds TIMEOUT 900)
  math(EXPR foxglove_domain "${foxglove_domain} + 1")
endforeach()
# A client that must keep up with a paced run, and one that must fall behind: beside nothing heavy.
set_tests_properties(system.foxglove_serves_a_live_run PROPERTIES RESOURCE_LOCK "dds;quiet")
