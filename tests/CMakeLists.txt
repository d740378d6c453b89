include(GoogleTest)

# One call adds one GoogleTest executable (STYLE.md, item 11).
#   levyswarm_add_test(NAME foo_test SOURCES foo_test.cc LIBS levyswarm::agents [LABELS unit]
#                      [PROPERTIES ctest properties...])
function(levyswarm_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS;LABELS;PROPERTIES" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  levyswarm_warnings(${ARG_NAME})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "${ARG_LABELS}" ${ARG_PROPERTIES})
endfunction()

# Independent numerical oracles shared by several tests.
add_library(levyswarm_test_support STATIC
  support/stable_cdf.cc
)
target_include_directories(levyswarm_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
levyswarm_warnings(levyswarm_test_support)

# The link emulator of the multi-host tests: delay, jitter, loss, reordering and a rate limit per
# direction without sch_netem, on iptables' NFQUEUE target (Debian's libnetfilter-queue-dev; without
# it the emulator is not built and its test is skipped).
add_library(levyswarm_link_model STATIC support/link_emulator/link_model.cc)
target_include_directories(levyswarm_link_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support/link_emulator)
target_compile_features(levyswarm_link_model PUBLIC cxx_std_20)
levyswarm_warnings(levyswarm_link_model)
pkg_check_modules(NETFILTER_QUEUE IMPORTED_TARGET libnetfilter_queue)
if(NETFILTER_QUEUE_FOUND)
  add_executable(levyswarm-link-emulator support/link_emulator/link_emulator_main.cc)
  target_link_libraries(levyswarm-link-emulator PRIVATE levyswarm_link_model PkgConfig::NETFILTER_QUEUE CLI11::CLI11)
  levyswarm_warnings(levyswarm-link-emulator)
endif()

add_subdirectory(unit/agents)
add_subdirectory(unit/codec)
add_subdirectory(unit/config)
add_subdirectory(unit/world)
add_subdirectory(unit/sim)
add_subdirectory(unit/process)
add_subdirectory(unit/deploy)
add_subdirectory(unit/experiment)
add_subdirectory(unit/record)
add_subdirectory(unit/view)
add_subdirectory(unit/hw_bridge)
add_subdirectory(unit/support)
add_subdirectory(system)
add_subdirectory(docs)

# The levyswarm Python module and Python brains embedded (issue 27), with Debian's pytest.
add_test(NAME python.module
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(python.module PROPERTIES LABELS unit TIMEOUT 900
                     ENVIRONMENT "PYTHONPATH=${LEVYSWARM_PYTHON_DIR};LEVYSWARM_BIN=${PROJECT_BINARY_DIR}/bin")

# Dependencies point down only, and no folder reaches into another's src/ (DESIGN.md).
add_test(NAME layering_check
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layering_check.py ${PROJECT_SOURCE_DIR})
set_tests_properties(layering_check PROPERTIES LABELS unit)
# A brain carries no physics engine (DESIGN.md): the built levyswarm-agent loads no Bullet library
# (layering_check follows the CMake links; this checks the binary).
add_test(NAME agent_links_no_bullet
         COMMAND /bin/sh -c "ldd \"$1\" > /dev/null && ! ldd \"$1\" | grep -i bullet" sh $<TARGET_FILE:levyswarm-agent>)
set_tests_properties(agent_links_no_bullet PROPERTIES LABELS unit)
