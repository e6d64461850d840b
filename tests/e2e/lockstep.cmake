# Lockstep determinism (tests/e2e/e2e_lockstep.py): the demo mission in lockstep, quiet and
# with both cores saturated, same samples. Domains 102 and 103. Included by
# tests/e2e/CMakeLists.txt.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME e2e_lockstep_deterministic_under_load
  COMMAND ${UUV_NETNS_RUN} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/e2e_lockstep.py deterministic_under_load
          --bin ${CMAKE_BINARY_DIR}/bin --repo ${PROJECT_SOURCE_DIR} --domain 102)
set_tests_properties(e2e_lockstep_deterministic_under_load PROPERTIES LABELS "dds;e2e" TIMEOUT 700 ${UUV_DDS_ISOLATION} ${UUV_TEST_ALONE})
