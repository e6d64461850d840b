# e2e cases of uuv_bag / uuv_plot (tests/e2e/e2e_bag.py), domains 80-89. Included by
# tests/e2e/CMakeLists.txt. A case may also use its domain + 1 (the replay of
# lockstep_replay), hence the even domains.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(UUV_BAG_ARTIFACTS ${CMAKE_BINARY_DIR}/tests/bag/artifacts)
set(UUV_E2E_BAG_CASES
  lockstep_replay:86
  burst_10k:82
  kill9_recover:84
)
foreach(entry ${UUV_E2E_BAG_CASES})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 domain)
  add_test(NAME e2e_bag_${name}
    COMMAND ${UUV_NETNS_RUN} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/e2e_bag.py ${name}
            --bin ${CMAKE_BINARY_DIR}/bin --repo ${PROJECT_SOURCE_DIR} --domain ${domain}
            --artifacts ${UUV_BAG_ARTIFACTS})
  set_tests_properties(e2e_bag_${name} PROPERTIES LABELS "dds;e2e" TIMEOUT 400 ${UUV_DDS_ISOLATION})
endforeach()
# lockstep_replay leaves its recording in ${UUV_BAG_ARTIFACTS} (lockstep.mcap + .expect):
# the @mcap/core check and the plot smoke test (tests/bag/CMakeLists.txt) read it, so they
# require this fixture (ctest runs the setup first, and skips them if it fails).
set_tests_properties(e2e_bag_lockstep_replay PROPERTIES FIXTURES_SETUP uuv_bag_lockstep_recording)
