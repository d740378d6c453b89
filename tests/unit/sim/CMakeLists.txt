levyswarm_add_test(NAME embedded_run_test SOURCES embedded_run_test.cc LIBS levyswarm::sim)
levyswarm_add_test(NAME process_flags_test SOURCES process_flags_test.cc LIBS levyswarm::process)
target_compile_definitions(process_flags_test PRIVATE LEVYSWARM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
levyswarm_add_test(NAME lockstep_test SOURCES lockstep_test.cc LIBS levyswarm::sim)
