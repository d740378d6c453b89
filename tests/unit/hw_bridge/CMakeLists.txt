levyswarm_add_test(NAME aseba_test SOURCES aseba_test.cc LIBS levyswarm::hw_bridge)
levyswarm_add_test(NAME bridge_loop_test SOURCES bridge_loop_test.cc LIBS levyswarm::hw_bridge)
levyswarm_add_test(NAME mavlink_test SOURCES mavlink_test.cc LIBS levyswarm::hw_bridge)
levyswarm_add_test(NAME thymio_test SOURCES thymio_test.cc LIBS levyswarm::hw_bridge)
levyswarm_add_test(NAME bridge_config_test SOURCES bridge_config_test.cc LIBS levyswarm::bridge_node)
target_compile_definitions(bridge_config_test PRIVATE LEVYSWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The failsafe program's bytecode against Debian's Aseba compiler (package aseba ships
# libasebacompiler.a and its headers). The compiler needs the en_US.UTF-8 locale (it builds
# std::locale("en_US.UTF-8") to tokenize): generated here with localedef, pointed to by LOCPATH.
levyswarm_add_test(NAME aseba_failsafe_test SOURCES aseba_failsafe_test.cc LIBS levyswarm::hw_bridge
                   PROPERTIES ENVIRONMENT "LOCPATH=${CMAKE_CURRENT_BINARY_DIR}/locale")
find_path(ASEBA_INCLUDE_DIR compiler/compiler.h PATH_SUFFIXES aseba)
find_library(ASEBA_COMPILER_LIB asebacompiler)
find_library(ASEBA_COMMON_LIB asebacommon)
find_program(LOCALEDEF localedef)
if(ASEBA_INCLUDE_DIR AND ASEBA_COMPILER_LIB AND ASEBA_COMMON_LIB AND LOCALEDEF)
  target_include_directories(aseba_failsafe_test SYSTEM PRIVATE ${ASEBA_INCLUDE_DIR})
  target_link_libraries(aseba_failsafe_test PRIVATE ${ASEBA_COMPILER_LIB} ${ASEBA_COMMON_LIB})
  target_compile_definitions(aseba_failsafe_test PRIVATE LEVYSWARM_HAVE_ASEBA_COMPILER)
  # localedef writes into an existing folder only (a fresh build tree has none).
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/locale)
  execute_process(COMMAND ${LOCALEDEF} -i en_US -f UTF-8 ${CMAKE_CURRENT_BINARY_DIR}/locale/en_US.UTF-8
                  RESULT_VARIABLE localedef_rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT localedef_rc EQUAL 0 AND NOT EXISTS ${CMAKE_CURRENT_BINARY_DIR}/locale/en_US.UTF-8)
    message(WARNING "localedef could not make en_US.UTF-8: aseba_failsafe_test's compiler check will fail")
  endif()
else()
  message(WARNING "Debian's aseba compiler not found (apt-get install aseba locales): "
                  "aseba_failsafe_test checks the failsafe bytecode without it")
endif()
