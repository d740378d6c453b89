levyswarm_add_test(NAME stats_test SOURCES stats_test.cc LIBS levyswarm::stats)
levyswarm_add_test(NAME experiment_theory_test SOURCES experiment_theory_test.cc LIBS levyswarm::stats)
levyswarm_add_test(NAME experiment_config_test SOURCES experiment_config_test.cc
                   LIBS levyswarm::experiment nlohmann_json::nlohmann_json yaml-cpp)
target_compile_definitions(experiment_config_test PRIVATE LEVYSWARM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
levyswarm_add_test(NAME report_test SOURCES report_test.cc LIBS levyswarm::experiment nlohmann_json::nlohmann_json)
