# The swarm across three hosts (network namespaces): needs root and iproute2; without them the
# script prints why and exits 77, which ctest reports as skipped.
math(EXPR netns_domain "${LEVYSWARM_TEST_DOMAIN_BASE} + 41")
add_test(NAME system.netns_multi_host
         COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_test.sh
                 --bin ${PROJECT_BINARY_DIR}/bin
                 --scenario ${PROJECT_SOURCE_DIR}/config/paper.yaml --domain ${netns_domain})
set_tests_properties(system.netns_multi_host PROPERTIES
  LABELS system RESOURCE_LOCK quiet COST 900 TIMEOUT 900 SKIP_RETURN_CODE 77)

# The compose files are valid (docker-compose config; needs no Docker engine).
add_test(NAME system.compose_files_are_valid
         COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/compose_test.sh
                 ${PROJECT_SOURCE_DIR}/deploy)
set_tests_properties(system.compose_files_are_valid PROPERTIES
  LABELS system TIMEOUT 300 SKIP_RETURN_CODE 77)

# The link emulator measured from outside (tests/system/link_emulator_test.sh): its own two
# namespaces, no DDS of its own; it holds "dds" and "quiet" so that no swarm loads the machine while
# it measures round trips to the millisecond.
add_test(NAME system.link_emulator_measured
         COMMAND /bin/bash ${CMAKE_CURRENT_SOURCE_DIR}/link_emulator_test.sh --bin ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(system.link_emulator_measured PROPERTIES
  LABELS system RESOURCE_LOCK "dds;quiet" TIMEOUT 300 SKIP_RETURN_CODE 77)
