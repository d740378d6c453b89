# Benchmarks: run by hand, not by ctest (results in RESULTS.md).
add_executable(levyswarm_world_bench world_bench.cc)
target_link_libraries(levyswarm_world_bench PRIVATE levyswarm::world levyswarm::rng)
levyswarm_warnings(levyswarm_world_bench)
