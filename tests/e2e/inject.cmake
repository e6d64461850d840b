# The trust boundary: a hostile second writer (tests/inject/uuv_inject) with
# the vehicle's id during a realtime descent. Domains 140-159.
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/inject ${CMAKE_BINARY_DIR}/tests/inject)
set(UUV_E2E_INJECT_CASES
  inject_bad_inputs:140
  inject_sensor_restart:141
)
foreach(entry ${UUV_E2E_INJECT_CASES})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 domain)
  add_test(NAME e2e_${name}
    COMMAND ${UUV_NETNS_RUN} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/e2e_inject.py ${name}
            --bin ${CMAKE_BINARY_DIR}/bin --repo ${PROJECT_SOURCE_DIR} --domain ${domain})
  set_tests_properties(e2e_${name} PROPERTIES LABELS "dds;e2e" TIMEOUT 400 ${UUV_DDS_ISOLATION})
endforeach()
