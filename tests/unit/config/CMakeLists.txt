levyswarm_add_test(NAME loader_test SOURCES loader_test.cc LIBS levyswarm::config)
target_compile_definitions(loader_test PRIVATE LEVYSWARM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
