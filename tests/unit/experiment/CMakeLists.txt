levyswarm_add_test(NAME stats_test SOURCES stats_test.cc LIBS levyswarm::stats)
levyswarm_add_test(NAME comparison_test SOURCES comparison_test.cc LIBS levyswarm::stats)
levyswarm_add_test(NAME experiment_theory_test SOURCES experiment_theory_test.cc LIBS levyswarm::stats)
levyswarm_add_test(NAME experiment_config_test SOURCES experiment_config_test.cc
                   LIBS levyswarm::experiment_runner nlohmann_json::nlohmann_json yaml-cpp)
target_compile_definitions(experiment_config_test PRIVATE LEVYSWARM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
levyswarm_add_test(NAME reproduce_test SOURCES reproduce_test.cc
                   LIBS levyswarm::experiment_runner nlohmann_json::nlohmann_json)
target_compile_definitions(reproduce_test PRIVATE LEVYSWARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
levyswarm_add_test(NAME report_test SOURCES report_test.cc LIBS levyswarm::experiment_runner nlohmann_json::nlohmann_json)
# The survival statistics against statsmodels: a small driver prints the C++ results, a python
# script computes statsmodels' and compares (needs /usr/bin/python3 with statsmodels).
add_executable(survival_dump survival_dump.cc)
target_link_libraries(survival_dump PRIVATE levyswarm::stats nlohmann_json::nlohmann_json)
levyswarm_warnings(survival_dump)
add_test(NAME survival_statsmodels_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/survival_statsmodels_test.py
                 $<TARGET_FILE:survival_dump>)
set_tests_properties(survival_statsmodels_test PROPERTIES LABELS unit TIMEOUT 120)
# The figures' x axes: linear or log from the values, plain-number ticks (matplotlib).
add_test(NAME plot_axes_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_axes_test.py
                 ${PROJECT_SOURCE_DIR}/experiment/scripts)
set_tests_properties(plot_axes_test PROPERTIES LABELS unit TIMEOUT 120)
# The tuning picks behind baselines.yaml, checked (experiment/scripts/tuned_picks.py).
add_test(NAME tuned_picks_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tuned_picks_test.py
                 ${PROJECT_SOURCE_DIR}/experiment/scripts)
set_tests_properties(tuned_picks_test PROPERTIES LABELS unit TIMEOUT 120)
# The comparisons behind the verdicts against scipy and statsmodels (comparison.h).
add_executable(comparison_dump comparison_dump.cc)
target_link_libraries(comparison_dump PRIVATE levyswarm::stats nlohmann_json::nlohmann_json)
levyswarm_warnings(comparison_dump)
add_test(NAME comparison_scipy_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/comparison_scipy_test.py
                 $<TARGET_FILE:comparison_dump>)
set_tests_properties(comparison_scipy_test PROPERTIES LABELS unit TIMEOUT 120)
# The code fingerprint of every trial record, on scratch git repositories (and none: "unknown").
add_test(NAME source_fingerprint_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/source_fingerprint_test.py
                 ${PROJECT_SOURCE_DIR}/experiment/cmake/source_fingerprint.cmake)
set_tests_properties(source_fingerprint_test PROPERTIES LABELS unit TIMEOUT 120)
