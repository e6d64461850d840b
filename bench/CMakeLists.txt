find_package(benchmark REQUIRED)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE uuv::core benchmark::benchmark)
target_include_directories(bench_core PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
target_compile_options(bench_core PRIVATE ${UUV_WARNINGS})

if(UUV_BUILD_DDS)
  find_package(CLI11 REQUIRED)
  add_executable(uuv_dds_pingpong dds_pingpong.cpp)
  target_link_libraries(uuv_dds_pingpong PRIVATE uuv::dds uuv::service CLI11::CLI11)
  target_compile_options(uuv_dds_pingpong PRIVATE ${UUV_WARNINGS})
  # The machine's floor for deadline misses (loop_bench.py runs it beside the stack).
  add_executable(bench_timer_jitter timer_jitter.cpp)
  target_link_libraries(bench_timer_jitter PRIVATE uuv::service CLI11::CLI11)
  target_compile_options(bench_timer_jitter PRIVATE ${UUV_WARNINGS})
endif()

# uuv_ident's estimation on a 120 s / 100 Hz recording (target < 1 s; median and p99).
add_executable(bench_ident ident_bench.cpp)
target_link_libraries(bench_ident PRIVATE uuv::ident uuv::config benchmark::benchmark)
target_compile_options(bench_ident PRIVATE ${UUV_WARNINGS})
target_compile_definitions(bench_ident PRIVATE UUV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# BM_IdentCli: the whole uuv_ident command on a 120 s / 100 Hz recording written by the identification
# tests' recording writer (built here as bench_ident_writer).
if(TARGET uuv_ident)
  find_package(GTest REQUIRED)
  add_executable(bench_ident_writer ${PROJECT_SOURCE_DIR}/tests/ident/ident_recording_writer.cpp)
  target_link_libraries(bench_ident_writer PRIVATE uuv::ident uuv::config uuv::mcap GTest::gtest)
  target_compile_definitions(bench_ident_writer PRIVATE UUV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_definitions(bench_ident PRIVATE UUV_IDENT_EXE="$<TARGET_FILE:uuv_ident>"
                                                 UUV_IDENT_WRITER_EXE="$<TARGET_FILE:bench_ident_writer>")
  add_dependencies(bench_ident uuv_ident bench_ident_writer)
endif()
