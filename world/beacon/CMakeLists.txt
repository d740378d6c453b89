# The beacon model: pure (no Bullet, no DDS), so the beacon service can link it alone.
add_library(levyswarm_beacon STATIC
  src/beacon.cc
)
add_library(levyswarm::beacon ALIAS levyswarm_beacon)
target_include_directories(levyswarm_beacon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(levyswarm_beacon PUBLIC cxx_std_20)
levyswarm_warnings(levyswarm_beacon)
