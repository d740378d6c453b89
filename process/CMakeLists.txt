# What every levyswarm executable shares on its command line: the run's override flags (incl.
# --set), the bus flags, stop signals, one-line usage errors, and run_main's exit codes.
add_library(levyswarm_process STATIC src/process_flags.cc src/run_main.cc)
add_library(levyswarm::process ALIAS levyswarm_process)
target_include_directories(levyswarm_process PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(levyswarm_process PUBLIC levyswarm::config levyswarm::bus CLI11::CLI11)
levyswarm_warnings(levyswarm_process)
