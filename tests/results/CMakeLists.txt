# The results page's rendering from a fixture (tools/results, no measurement): stamps, marker
# blocks, missing sections reported.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME results_render
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_results_render.py --repo ${PROJECT_SOURCE_DIR})
set_tests_properties(results_render PROPERTIES LABELS "results" TIMEOUT 60)
