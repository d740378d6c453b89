# The agent process: the controller on the bus.
add_library(levyswarm_agent_node STATIC agent_node.cc)
add_library(levyswarm::agent_node ALIAS levyswarm_agent_node)
target_include_directories(levyswarm_agent_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(levyswarm_agent_node PUBLIC levyswarm::agents levyswarm::bus PRIVATE levyswarm::codec)
levyswarm_warnings(levyswarm_agent_node)

add_executable(levyswarm-agent agent_main.cc)
target_link_libraries(levyswarm-agent PRIVATE levyswarm::agent_node levyswarm::result levyswarm::process
                                              levyswarm::python_brain pybind11::embed)
# A Python brain imports levyswarm._brain from the build's python folder.
add_dependencies(levyswarm-agent levyswarm_py_brain levyswarm_py_package)
levyswarm_warnings(levyswarm-agent)
