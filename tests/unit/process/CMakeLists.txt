levyswarm_add_test(NAME process_flags_test SOURCES process_flags_test.cc LIBS levyswarm::process)
target_compile_definitions(process_flags_test PRIVATE LEVYSWARM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
levyswarm_add_test(NAME run_main_test SOURCES run_main_test.cc LIBS levyswarm::process)
