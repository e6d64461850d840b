# The docs' runnable shell blocks (README.md, docs/*.md) run as written, with the build's
# programs on PATH (tests/docs/check_doc_blocks.py; convention in docs/developer-guide.md).
# The blocks call the DDS programs, so the test needs them built.
if(NOT UUV_BUILD_DDS)
  return()
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME docs_runnable_blocks
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_blocks.py
                 --bin ${CMAKE_BINARY_DIR}/bin --repo ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_runnable_blocks PROPERTIES LABELS docs TIMEOUT 300)
