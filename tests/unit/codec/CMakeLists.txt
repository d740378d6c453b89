levyswarm_add_test(NAME codec_test SOURCES codec_test.cc LIBS levyswarm::codec levyswarm::bus)
