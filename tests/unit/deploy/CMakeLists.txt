levyswarm_add_test(NAME keys_command_test SOURCES keys_command_test.cc LIBS levyswarm::cli)
levyswarm_add_test(NAME sample_check_test SOURCES sample_check_test.cc LIBS levyswarm::bus)
levyswarm_add_test(NAME experiment_runner_test SOURCES experiment_runner_test.cc
                   LIBS levyswarm::experiment_runner nlohmann_json::nlohmann_json)
target_compile_definitions(experiment_runner_test PRIVATE LEVYSWARM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
