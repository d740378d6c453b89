# The levyswarm Python package in build/python/levyswarm: its pure Python files, copied at build
# time, and levyswarm._core (an embedded trial) beside agents/python's levyswarm._brain.
set(package_files __init__.py experiments.py)
set(package_outputs)
foreach(f IN LISTS package_files)
  add_custom_command(OUTPUT ${LEVYSWARM_PYTHON_DIR}/levyswarm/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/levyswarm/${f}
                             ${LEVYSWARM_PYTHON_DIR}/levyswarm/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/levyswarm/${f})
  list(APPEND package_outputs ${LEVYSWARM_PYTHON_DIR}/levyswarm/${f})
endforeach()
add_custom_target(levyswarm_py_package ALL DEPENDS ${package_outputs})

pybind11_add_module(levyswarm_py_core MODULE NO_EXTRAS core_module.cc)
set_target_properties(levyswarm_py_core PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${LEVYSWARM_PYTHON_DIR}/levyswarm)
target_link_libraries(levyswarm_py_core PRIVATE levyswarm::sim levyswarm::config levyswarm::python_brain)
add_dependencies(levyswarm_py_core levyswarm_py_brain levyswarm_py_package)
levyswarm_warnings(levyswarm_py_core)
