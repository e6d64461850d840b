# Skewed clocks across hosts (tests/e2e/e2e_skew.py): the topside's wall clock
# offset by +0.5 s / -0.5 s (libfaketime) in the two-namespace setup: the stack refuses the
# skewed samples, says so, holds depth and fails the mission; `synced` is the control case.
# Root + `ip netns` + faketime only: exit 77 (skipped) otherwise. Domains 35-37.
foreach(entry ahead:35 behind:36 synced:37)
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 domain)
  add_test(NAME e2e_skew_${name}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/e2e_skew.py ${name}
            --bin ${CMAKE_BINARY_DIR}/bin --repo ${PROJECT_SOURCE_DIR} --domain ${domain})
  set_tests_properties(e2e_skew_${name} PROPERTIES LABELS "dds;e2e;multihost;skew"
                       TIMEOUT 300 PROCESSORS 1 SKIP_RETURN_CODE 77)
endforeach()
