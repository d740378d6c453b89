# Recordings and the live view (issue 10), checked by independent readers in Node and a headless
# Chromium. Each DDS test takes two domains from base + 20.
set(levyswarm_observe_tests
  run_records_the_bus
  recorder_joins_a_running_swarm
  replay_republishes_a_recording
  view_in_a_browser
  observe_errors_are_one_line
  view_says_a_run_finished
  truncated_recording_is_refused
  observers_find_the_swarm
  robot_groups_are_recorded
)
math(EXPR observe_domain "${LEVYSWARM_TEST_DOMAIN_BASE} + 20")
foreach(t ${levyswarm_observe_tests})
  add_test(NAME system.${t}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/observe_tests.py ${t}
                   --bin ${PROJECT_BINARY_DIR}/bin --domain ${observe_domain})
  set_tests_properties(system.${t} PROPERTIES LABELS system RESOURCE_LOCK dds TIMEOUT 900)
  math(EXPR observe_domain "${observe_domain} + 2")
endforeach()
# Chromium's CPU and the pages' waits: beside nothing but unit tests.
set_tests_properties(system.view_in_a_browser system.view_says_a_run_finished PROPERTIES RESOURCE_LOCK "dds;quiet")
