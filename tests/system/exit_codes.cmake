# Exit codes and one-line errors of every executable, the launcher's domain locks, its keystore
# check and Ctrl-C's "interrupted" (docs/exit-codes.md). Domain base+38 (a run of 30 robots
# stays in it); the dds lock keeps these tests apart.
math(EXPR exit_codes_domain "${LEVYSWARM_TEST_DOMAIN_BASE} + 38")
foreach(t usage_errors_exit_2 explicit_domain_is_locked interrupt_says_interrupted keystore_checked_once)
  add_test(NAME system.exit_codes.${t}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/exit_codes_tests.py ${t}
                   --bin ${PROJECT_BINARY_DIR}/bin --domain ${exit_codes_domain})
  set_tests_properties(system.exit_codes.${t} PROPERTIES LABELS system RESOURCE_LOCK dds TIMEOUT 600)
endforeach()
set_tests_properties(system.exit_codes.interrupt_says_interrupted PROPERTIES RESOURCE_LOCK "dds;quiet")
