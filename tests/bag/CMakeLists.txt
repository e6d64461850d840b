# uuv_bag tests: helper executables for tests/e2e/e2e_bag.py (cases in tests/e2e/bag.cmake)
# and the checks of the recording that e2e_bag_lockstep_replay leaves in
# ${UUV_BAG_ARTIFACTS} (fixture uuv_bag_lockstep_recording, set up there).
find_package(CLI11 REQUIRED)
add_executable(bag_burst_pub ${CMAKE_CURRENT_LIST_DIR}/bag_burst_pub.cpp)
target_link_libraries(bag_burst_pub PRIVATE uuv::dds CLI11::CLI11)
target_compile_options(bag_burst_pub PRIVATE ${UUV_WARNINGS})
set_target_properties(bag_burst_pub PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Independent check of a real recording with Foxglove's @mcap/core (indexes, CRCs, summary,
# per-topic counts as uuv_bag recorded them), also of its `uuv_bag recover` copy; and the
# uuv_plot smoke test (one PNG per mission leg). 77 = skipped (no node / npm packages, no
# matplotlib).
find_program(UUV_SH sh)
set(UUV_BAG_ARTIFACTS ${CMAKE_BINARY_DIR}/tests/bag/artifacts)  # as in tests/e2e/bag.cmake
add_test(NAME bag_recording_node_verify
         COMMAND ${UUV_SH} ${CMAKE_CURRENT_SOURCE_DIR}/run_node_verify.sh
                 ${UUV_BAG_ARTIFACTS}/lockstep.mcap ${CMAKE_BINARY_DIR}/bin/uuv_bag)
add_test(NAME bag_plot_smoke
         COMMAND ${UUV_SH} ${CMAKE_CURRENT_SOURCE_DIR}/run_plot_smoke.sh
                 ${CMAKE_BINARY_DIR}/bin/uuv_plot ${UUV_BAG_ARTIFACTS}/lockstep.mcap
                 ${CMAKE_CURRENT_BINARY_DIR}/plot_smoke)
set_tests_properties(bag_recording_node_verify bag_plot_smoke PROPERTIES
                     LABELS "dds;e2e" TIMEOUT 300 SKIP_RETURN_CODE 77
                     FIXTURES_REQUIRED uuv_bag_lockstep_recording)

# The recorder's JSON report with a file name that needs escaping (quote, backslash, tab,
# non-ASCII): valid JSON, every key the tests and bench read. Domain 170 (tests/interop range).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME bag_report_json
         COMMAND ${UUV_NETNS_RUN} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bag_report_json.py
                 ${CMAKE_BINARY_DIR}/bin 170)
set_tests_properties(bag_report_json PROPERTIES LABELS dds TIMEOUT 120)
