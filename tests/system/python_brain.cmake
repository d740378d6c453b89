# Python brains on the bus (issue 27): one interpreter per agent process, the same JSON as
# embedded, and a brain that misbehaves held and counted. Domains base+53, base+54 and base+55.
set(levyswarm_python_brain_tests
  python_brain_distributed_equals_embedded
  python_brain_faults_distributed
  python_brain_drives_a_bridged_robot
)
math(EXPR python_brain_domain "${LEVYSWARM_TEST_DOMAIN_BASE} + 53")
foreach(t ${levyswarm_python_brain_tests})
  add_test(NAME system.${t}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_brain_tests.py ${t}
                   --bin ${PROJECT_BINARY_DIR}/bin --domain ${python_brain_domain})
  set_tests_properties(system.${t} PROPERTIES LABELS system RESOURCE_LOCK dds TIMEOUT 900)
  math(EXPR python_brain_domain "${python_brain_domain} + 1")
endforeach()
# The watchdog's deadline is wall-clock time.
set_tests_properties(system.python_brain_faults_distributed system.python_brain_drives_a_bridged_robot
                     PROPERTIES RESOURCE_LOCK "dds;quiet")
