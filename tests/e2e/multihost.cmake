# Multi-host e2e cases (tests/e2e/e2e_multihost.py): vehicle and topside in two network
# namespaces joined by a veth pair, UDP only, link cut and restored. Root + `ip netns` only:
# exit 77 (skipped) otherwise. Domains 95-96. Included by tests/e2e/CMakeLists.txt.
set(UUV_E2E_MULTIHOST_CASES
  multicast:95
  discovery_server:96
)
foreach(entry ${UUV_E2E_MULTIHOST_CASES})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 domain)
  add_test(NAME e2e_multihost_${name}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/e2e_multihost.py ${name}
            --bin ${CMAKE_BINARY_DIR}/bin --repo ${PROJECT_SOURCE_DIR} --domain ${domain})
  set_tests_properties(e2e_multihost_${name} PROPERTIES LABELS "dds;e2e;multihost"
                       TIMEOUT 400 PROCESSORS 1 SKIP_RETURN_CODE 77)
endforeach()
