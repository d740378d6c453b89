levyswarm_add_test(NAME view_model_test SOURCES view_model_test.cc LIBS levyswarm::view_model nlohmann_json::nlohmann_json)
levyswarm_add_test(NAME web_server_test SOURCES web_server_test.cc LIBS levyswarm::web_server)
levyswarm_add_test(NAME foxglove_protocol_test SOURCES foxglove_protocol_test.cc LIBS levyswarm::foxglove_scene nlohmann_json::nlohmann_json)
levyswarm_add_test(NAME foxglove_scene_test SOURCES foxglove_scene_test.cc LIBS levyswarm::foxglove_scene nlohmann_json::nlohmann_json)
