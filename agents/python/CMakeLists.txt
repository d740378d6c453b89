# A brain written in Python, hosted behind agents::Brain (brain_host), and levyswarm._brain, the
# types it sees (module/). The host links only Python's headers: an executable adds the
# interpreter (pybind11::embed), the levyswarm module runs inside python3's own.
add_library(levyswarm_python_brain STATIC src/brain_host.cc)
add_library(levyswarm::python_brain ALIAS levyswarm_python_brain)
target_include_directories(levyswarm_python_brain PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(levyswarm_python_brain PUBLIC levyswarm::agents PRIVATE levyswarm::config pybind11::pybind11)
levyswarm_warnings(levyswarm_python_brain)

pybind11_add_module(levyswarm_py_brain MODULE NO_EXTRAS module/brain_module.cc)
set_target_properties(levyswarm_py_brain PROPERTIES OUTPUT_NAME _brain
                      LIBRARY_OUTPUT_DIRECTORY ${LEVYSWARM_PYTHON_DIR}/levyswarm)
target_link_libraries(levyswarm_py_brain PRIVATE levyswarm::agents)
levyswarm_warnings(levyswarm_py_brain)
