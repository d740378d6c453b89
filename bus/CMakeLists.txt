# The DDS layer every process shares: participant, profiles, discovery, the session a process
# joins a run through, topic and participant names, sample checks, exit codes.
add_library(levyswarm_bus STATIC
  src/participant.cc
  src/peer_events.cc
  src/run_status.cc
  src/sample_check.cc
  src/security.cc
  src/session.cc
  src/topics.cc
)
add_library(levyswarm::bus ALIAS levyswarm_bus)
target_include_directories(levyswarm_bus PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(levyswarm_bus PUBLIC levyswarm::msgs fastrtps PRIVATE OpenSSL::Crypto)
target_compile_definitions(levyswarm_bus PRIVATE
  LEVYSWARM_DEFAULT_DDS_PROFILES="${PROJECT_SOURCE_DIR}/config/dds_profiles.xml")
levyswarm_warnings(levyswarm_bus)
