# A second DDS vendor on levyswarm's bus (issue 18): two C programs on Cyclone DDS (Debian's
# cyclonedds-dev, with idlc from cyclonedds-tools), built from our own idl/ as Cyclone's idlc
# compiles it. Without Cyclone nothing is built here and the tests skip (tests/system/
# CMakeLists.txt). Sets LEVYSWARM_CYCLONE_BIN in the parent scope: the programs' folder, or
# empty.
set(LEVYSWARM_CYCLONE_BIN "" PARENT_SCOPE)
find_package(CycloneDDS CONFIG QUIET)
find_program(LEVYSWARM_IDLC idlc)
if(NOT CycloneDDS_FOUND OR NOT LEVYSWARM_IDLC)
  message(STATUS "Cyclone DDS or its idlc not found: the cyclone tests will skip")
  return()
endif()
enable_language(C)

# Our IDL as it is: "case-sensitive" because rosgraph_msgs/Clock has a member "clock" (IDL
# is otherwise case-insensitive and refuses it; ROS 2's own Cyclone binding does the same);
# "final" is what Fast DDS's CDR (XCDR1) of these types is.
list(TRANSFORM LEVYSWARM_IDL PREPEND ${PROJECT_SOURCE_DIR}/idl/ OUTPUT_VARIABLE cyclone_idl)
list(TRANSFORM cyclone_idl APPEND .idl)
idlc_generate(TARGET levyswarm_cyclone_msgs FILES ${cyclone_idl}
              BASE_DIR ${PROJECT_SOURCE_DIR}/idl INCLUDES ${PROJECT_SOURCE_DIR}/idl
              FEATURES case-sensitive DEFAULT_EXTENSIBILITY final)

foreach(program cyclone_reader cyclone_controller)
  add_executable(${program} ${program}.c bus.c)
  target_link_libraries(${program} PRIVATE levyswarm_cyclone_msgs CycloneDDS::ddsc m)
  target_compile_options(${program} PRIVATE -Wall -Wextra)
  set_target_properties(${program} PROPERTIES C_STANDARD 11 RUNTIME_OUTPUT_DIRECTORY
                        ${CMAKE_CURRENT_BINARY_DIR})
endforeach()
set(LEVYSWARM_CYCLONE_BIN ${CMAKE_CURRENT_BINARY_DIR} PARENT_SCOPE)
