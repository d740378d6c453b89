# Fuzz targets (issue 9). With -DLEVYSWARM_FUZZ=ON and clang (bench/fuzz.sh) they are libFuzzer
# executables; otherwise each is linked with a replay driver and ctest replays its committed
# corpus, so every input the fuzzer ever kept stays a regression test.
set(levyswarm_fuzz_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
function(levyswarm_add_fuzz name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(LEVYSWARM_FUZZ)
    add_executable(fuzz_${name} ${ARG_SOURCES})
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS})
  elseif(LEVYSWARM_BUILD_TESTS)
    add_executable(fuzz_${name}_replay ${ARG_SOURCES} replay_main.cc)
    target_link_libraries(fuzz_${name}_replay PRIVATE ${ARG_LIBS})
    levyswarm_warnings(fuzz_${name}_replay)
    add_test(NAME fuzz.replay.${name}
             COMMAND fuzz_${name}_replay ${levyswarm_fuzz_corpus}/${name})
    set_tests_properties(fuzz.replay.${name} PROPERTIES LABELS unit)
  endif()
endfunction()

levyswarm_add_fuzz(config_loader SOURCES config_loader_fuzz.cc LIBS levyswarm::config)
levyswarm_add_fuzz(sample_check SOURCES sample_check_fuzz.cc LIBS levyswarm::bus)
levyswarm_add_fuzz(foxglove_session SOURCES foxglove_session_fuzz.cc LIBS levyswarm::foxglove_scene nlohmann_json::nlohmann_json)
