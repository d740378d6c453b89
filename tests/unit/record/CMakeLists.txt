levyswarm_add_test(NAME mcap_test SOURCES mcap_test.cc LIBS levyswarm::mcap)
levyswarm_add_test(NAME ros_schemas_test SOURCES ros_schemas_test.cc LIBS levyswarm::mcap)
levyswarm_add_test(NAME recording_file_test SOURCES recording_file_test.cc LIBS levyswarm::record_node)
levyswarm_add_test(NAME host_domains_test SOURCES host_domains_test.cc LIBS levyswarm::record_node)
