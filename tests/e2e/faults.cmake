# Robustness (domains 30-59): the reduced fault matrix (bench/faults.py, one
# seeded trial per process and fault kind; checks that each shows the promised failsafe,
# recovers and ends its leg/mission as promised — no timing bound) and the recorder on a disk
# that fills during a dive (tests/faults/disk_full.py; needs root, else skipped).
add_test(NAME e2e_fault_matrix
  COMMAND ${UUV_NETNS_RUN} ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/faults.py --bin ${CMAKE_BINARY_DIR}/bin
          --repo ${PROJECT_SOURCE_DIR} --trials 1 --seed 13 --domain 33 --check)
set_tests_properties(e2e_fault_matrix PROPERTIES LABELS "dds;e2e;faults" TIMEOUT 900 ${UUV_DDS_ISOLATION})
add_test(NAME e2e_recorder_disk_full
  COMMAND ${UUV_NETNS_RUN} ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/faults/disk_full.py --bin ${CMAKE_BINARY_DIR}/bin
          --repo ${PROJECT_SOURCE_DIR} --domain 34)
set_tests_properties(e2e_recorder_disk_full PROPERTIES LABELS "dds;e2e;faults" TIMEOUT 400 ${UUV_DDS_ISOLATION}
                     SKIP_RETURN_CODE 77)
