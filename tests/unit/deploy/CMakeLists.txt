levyswarm_add_test(NAME keys_command_test SOURCES keys_command_test.cc LIBS levyswarm::cli)
levyswarm_add_test(NAME sample_check_test SOURCES sample_check_test.cc LIBS levyswarm::bus)
