# Recordings (issue 10). levyswarm::mcap is pure (MCAP writer, reader, the ros2idl schemas of
# idl/); record/node/ binds it to the bus: a raw-payload recorder and the replay.
set(idl_texts ${CMAKE_CURRENT_BINARY_DIR}/idl_texts.cc)
set(idl_files)
foreach(idl ${LEVYSWARM_IDL})
  list(APPEND idl_files ${idl}.idl)
endforeach()
list(TRANSFORM idl_files PREPEND ${PROJECT_SOURCE_DIR}/idl/ OUTPUT_VARIABLE idl_paths)
add_custom_command(
  OUTPUT ${idl_texts}
  COMMAND ${CMAKE_COMMAND} -DOUT=${idl_texts} -DFUNCTION=levyswarm_idl_text
          -DROOT=${PROJECT_SOURCE_DIR}/idl "-DFILES=${idl_files}"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_texts.cmake
  DEPENDS ${idl_paths} ${PROJECT_SOURCE_DIR}/cmake/embed_texts.cmake
  COMMENT "embedding the IDL texts"
  VERBATIM)

add_library(levyswarm_mcap STATIC
  src/crc32.cc
  src/mcap_reader.cc
  src/mcap_writer.cc
  src/ros_schemas.cc
  ${idl_texts}
)
add_library(levyswarm::mcap ALIAS levyswarm_mcap)
target_include_directories(levyswarm_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
levyswarm_warnings(levyswarm_mcap)

add_library(levyswarm_record_node STATIC
  node/bus_tap.cc
  node/bus_replay.cc
  node/host_domains.cc
  node/raw_type.cc
  node/recording_file.cc
)
add_library(levyswarm::record_node ALIAS levyswarm_record_node)
target_include_directories(levyswarm_record_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node)
target_link_libraries(levyswarm_record_node PUBLIC levyswarm::mcap levyswarm::bus)
levyswarm_warnings(levyswarm_record_node)

add_executable(levyswarm-recorder node/recorder_main.cc)
target_link_libraries(levyswarm-recorder PRIVATE levyswarm::record_node levyswarm::process)
levyswarm_warnings(levyswarm-recorder)
