# e2e cases of the simulator behind the thruster contract (tests/e2e/e2e_arming.py),
# domains 120-139. Included by tests/e2e/CMakeLists.txt.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(UUV_E2E_ARMING_CASES
  arming_realtime:120
  arming_lockstep:121
)
foreach(entry ${UUV_E2E_ARMING_CASES})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 domain)
  add_test(NAME e2e_${name}
    COMMAND ${UUV_NETNS_RUN} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/e2e_arming.py ${name}
            --bin ${CMAKE_BINARY_DIR}/bin --repo ${PROJECT_SOURCE_DIR} --domain ${domain})
  set_tests_properties(e2e_${name} PROPERTIES LABELS "dds;e2e" TIMEOUT 300 ${UUV_DDS_ISOLATION})
endforeach()
