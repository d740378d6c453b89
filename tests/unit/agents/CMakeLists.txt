levyswarm_add_test(NAME rng_test SOURCES rng_test.cc LIBS levyswarm::rng)
levyswarm_add_test(NAME step_length_test SOURCES step_length_test.cc
                   LIBS levyswarm::agents levyswarm_test_support)
levyswarm_add_test(NAME potential_field_test SOURCES potential_field_test.cc LIBS levyswarm::agents)
levyswarm_add_test(NAME controller_test SOURCES controller_test.cc LIBS levyswarm::agents)
levyswarm_add_test(NAME auto_exponent_test SOURCES auto_exponent_test.cc LIBS levyswarm::agents)
levyswarm_add_test(NAME controller_3d_test SOURCES controller_3d_test.cc LIBS levyswarm::agents)
levyswarm_add_test(NAME controller_geometry_test SOURCES controller_geometry_test.cc
                   LIBS levyswarm::agents)
levyswarm_add_test(NAME angles_test SOURCES angles_test.cc LIBS levyswarm::rng)
