levyswarm_add_test(NAME embedded_run_test SOURCES embedded_run_test.cc LIBS levyswarm::sim)
levyswarm_add_test(NAME lockstep_test SOURCES lockstep_test.cc LIBS levyswarm::sim)
levyswarm_add_test(NAME atomic_file_test SOURCES atomic_file_test.cc LIBS levyswarm::sim)
levyswarm_add_test(NAME json_text_test SOURCES json_text_test.cc LIBS levyswarm::sim)
