# uuv_bridge tests (label bridge). The Node tests use Foxglove's own client and decoder
# (tests/bridge/node, installed by `make deps`); without node or them they are skipped (77).
# DDS domains 190-193; each test runs in its own network namespace when run as root.
if(TARGET uuv_bridge_server)
  uuv_add_test(test_bridge_protocol SOURCES test_protocol.cpp LIBS uuv_bridge_server LABELS bridge)
  # The client-frame parser as a fuzz target: replayed over its corpus by ctest; with
  # -DUUV_FUZZ=ON also a libFuzzer binary in <build>/fuzz (tests/fuzz/README: how to run one).
  foreach(exe fuzz_replay_bridge_frames fuzz_bridge_frames)
    if(exe STREQUAL fuzz_bridge_frames AND NOT UUV_FUZZ)
      continue()
    endif()
    add_executable(${exe} fuzz_bridge_frames.cpp)
    target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/tests/fuzz)
    target_link_libraries(${exe} PRIVATE uuv_bridge_server)
    target_compile_options(${exe} PRIVATE ${UUV_WARNINGS})
  endforeach()
  target_sources(fuzz_replay_bridge_frames PRIVATE ${PROJECT_SOURCE_DIR}/tests/fuzz/replay_main.cpp)
  add_test(NAME fuzz_replay_bridge_frames
           COMMAND fuzz_replay_bridge_frames ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_corpus)
  set_tests_properties(fuzz_replay_bridge_frames PROPERTIES LABELS "fuzz;bridge" TIMEOUT 300)
  if(UUV_FUZZ)
    target_link_options(fuzz_bridge_frames PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_bridge_frames PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endif()
endif()
find_program(UUV_NODE node)
if(TARGET uuv_bridge AND UUV_NODE)
  add_test(NAME bridge_foxglove_client
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_isolated.sh bridge_fox
            ${CMAKE_CURRENT_SOURCE_DIR}/run_node.sh ${UUV_NODE} bridge_test.mjs
            --bin ${CMAKE_BINARY_DIR}/bin --repo ${PROJECT_SOURCE_DIR} --domain 190
            --work ${CMAKE_CURRENT_BINARY_DIR}/foxglove_client)
  # Each in a network namespace of its own (run_isolated.sh), so they run beside the other
  # cases: a lockstep stack or a browser is CPU-bound (UUV_TEST_CORE slots), a realtime stack
  # takes one slot; without namespaces they share the host network one at a time.
  set_tests_properties(bridge_foxglove_client PROPERTIES LABELS "bridge;dds" TIMEOUT 400
                       SKIP_RETURN_CODE 77 ${UUV_DDS_ISOLATION} ${UUV_TEST_CORE})
  # The same on the realtime stack (the wall clock as stack time).
  add_test(NAME bridge_foxglove_client_realtime
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_isolated.sh bridge_rt
            ${CMAKE_CURRENT_SOURCE_DIR}/run_node.sh ${UUV_NODE} bridge_test.mjs
            --bin ${CMAKE_BINARY_DIR}/bin --repo ${PROJECT_SOURCE_DIR} --domain 192 --clock realtime
            --work ${CMAKE_CURRENT_BINARY_DIR}/foxglove_client_realtime)
  set_tests_properties(bridge_foxglove_client_realtime PROPERTIES LABELS "bridge;dds" TIMEOUT 400
                       SKIP_RETURN_CODE 77 ${UUV_DDS_ISOLATION})
  # Secured (DDS-Security, a fresh keystore): the bridge authenticates as `bridge`, reads
  # everything and publishes goals (configs/security/policy.yaml).
  add_test(NAME bridge_foxglove_client_secure
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_isolated.sh bridge_sec
            ${CMAKE_CURRENT_SOURCE_DIR}/run_node.sh ${UUV_NODE} bridge_test.mjs
            --bin ${CMAKE_BINARY_DIR}/bin --repo ${PROJECT_SOURCE_DIR} --domain 193 --secure
            --stall-seconds 10 --work ${CMAKE_CURRENT_BINARY_DIR}/foxglove_client_secure)
  set_tests_properties(bridge_foxglove_client_secure PROPERTIES LABELS "bridge;dds;security"
                       TIMEOUT 400 SKIP_RETURN_CODE 77 ${UUV_DDS_ISOLATION} ${UUV_TEST_CORE})
  # The console in Debian's chromium (headless, playwright-core); skipped without chromium.
  # Its screenshot: <build>/tests/bridge/console/console.png.
  add_test(NAME bridge_console_browser
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_isolated.sh bridge_con
            ${CMAKE_CURRENT_SOURCE_DIR}/run_node.sh ${UUV_NODE} console_test.mjs
            --bin ${CMAKE_BINARY_DIR}/bin --repo ${PROJECT_SOURCE_DIR} --domain 191
            --work ${CMAKE_CURRENT_BINARY_DIR}/console)
  set_tests_properties(bridge_console_browser PROPERTIES LABELS "bridge;dds" TIMEOUT 400
                       SKIP_RETURN_CODE 77 ${UUV_DDS_ISOLATION} ${UUV_TEST_CORE})
endif()
