# Every shell block of README.md and docs/*.md, run as written against this build tree, with
# the markers in the markdown (tests/docs/doc_test.py). It starts DDS processes on the docs'
# own domains and ports: it holds the lock the other DDS tests hold.
add_test(NAME docs.commands
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/doc_test.py
                 --source ${PROJECT_SOURCE_DIR} --build ${PROJECT_BINARY_DIR})
set_tests_properties(docs.commands PROPERTIES LABELS "system;docs" RESOURCE_LOCK dds TIMEOUT 600)
# The doc-test itself, on a made-up tree: it fails what fails and skips what is marked.
add_test(NAME docs.doc_test_check COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/doc_test_check.py)
set_tests_properties(docs.doc_test_check PROPERTIES LABELS "unit;docs" TIMEOUT 120)
