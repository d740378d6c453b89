# The live view (issue 10): a model of what is drawn (from raw CDR), a web server, and the
# service that joins them to a bus tap or a recording. The page is embedded at build time.
add_library(levyswarm_view_model STATIC src/view_model.cc)
add_library(levyswarm::view_model ALIAS levyswarm_view_model)
target_include_directories(levyswarm_view_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(levyswarm_view_model PUBLIC levyswarm::msgs PRIVATE nlohmann_json::nlohmann_json)
levyswarm_warnings(levyswarm_view_model)

# websocketpp 0.8.2 (Debian 12) does not compile as C++20: this one file is C++17, behind a
# header that names neither websocketpp nor asio.
add_library(levyswarm_web_server STATIC src/web_server.cc)
add_library(levyswarm::web_server ALIAS levyswarm_web_server)
set_target_properties(levyswarm_web_server PROPERTIES CXX_STANDARD 17)
target_include_directories(levyswarm_web_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(levyswarm_web_server PRIVATE Threads::Threads)
levyswarm_warnings(levyswarm_web_server)

set(view_files ${CMAKE_CURRENT_BINARY_DIR}/view_files.cc)
add_custom_command(
  OUTPUT ${view_files}
  COMMAND ${CMAKE_COMMAND} -DOUT=${view_files} -DFUNCTION=levyswarm_view_file
          -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/web "-DFILES=index.html"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_texts.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html ${PROJECT_SOURCE_DIR}/cmake/embed_texts.cmake
  COMMENT "embedding the view's page"
  VERBATIM)

add_library(levyswarm_view STATIC src/view_service.cc ${view_files})
add_library(levyswarm::view ALIAS levyswarm_view)
target_link_libraries(levyswarm_view PUBLIC levyswarm::view_model levyswarm::web_server levyswarm::record_node)
levyswarm_warnings(levyswarm_view)

# Foxglove (issue 26): the protocol and the 3D scene (pure, no socket, no DDS), the WebSocket
# server (C++17, like web_server.cc), and the service that binds them to a tap or a recording.
add_library(levyswarm_foxglove_scene STATIC src/foxglove_protocol.cc src/foxglove_scene.cc)
add_library(levyswarm::foxglove_scene ALIAS levyswarm_foxglove_scene)
target_include_directories(levyswarm_foxglove_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(levyswarm_foxglove_scene PUBLIC levyswarm::view_model PRIVATE nlohmann_json::nlohmann_json)
levyswarm_warnings(levyswarm_foxglove_scene)

add_library(levyswarm_foxglove_server STATIC src/foxglove_server.cc)
add_library(levyswarm::foxglove_server ALIAS levyswarm_foxglove_server)
set_target_properties(levyswarm_foxglove_server PROPERTIES CXX_STANDARD 17)
target_link_libraries(levyswarm_foxglove_server PUBLIC levyswarm::foxglove_scene PRIVATE Threads::Threads)
levyswarm_warnings(levyswarm_foxglove_server)

add_library(levyswarm_foxglove STATIC src/foxglove_service.cc)
add_library(levyswarm::foxglove ALIAS levyswarm_foxglove)
target_link_libraries(levyswarm_foxglove PUBLIC levyswarm::foxglove_server levyswarm::foxglove_scene levyswarm::record_node)
levyswarm_warnings(levyswarm_foxglove)
