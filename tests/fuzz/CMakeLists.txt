# Fuzz targets of every parser that takes outside bytes (README: Fuzzing). One source per
# target defines LLVMFuzzerTestOneInput; it is linked
#  - always: with replay_main.cpp into fuzz_replay_<target> (normal compiler, no clang needed),
#    and ctest replays the committed seed corpus and every past finding through it
#    (tests/fuzz/corpus/<target>, tests/fuzz/regressions/<target>);
#  - with -DUUV_FUZZ=ON (clang, `make fuzz`, build dir build-fuzz): with libFuzzer into
#    fuzz_<target>, the whole tree compiled with -fsanitize=fuzzer-no-link,address,undefined
#    (CMAKE_CXX_FLAGS from the Makefile).
option(UUV_FUZZ "Build the libFuzzer targets (clang; make fuzz)" OFF)

# target -> extra sources / libraries
set(UUV_FUZZ_TARGETS vehicle_yaml mission_yaml launch_yaml driver_config sensor_config line_protocol
    mcap_reader idl_cdr cdr_stack)
foreach(t vehicle_yaml mission_yaml launch_yaml)
  set(_lib_${t} uuv::config uuv::vehicle)
endforeach()
# The parsers of services/thruster_driver and services/depth_sensor (services/CMakeLists.txt).
set(_lib_driver_config uuv_hw_config)
set(_lib_sensor_config uuv_hw_config)
set(_lib_line_protocol uuv::vehicle)
foreach(t mcap_reader idl_cdr cdr_stack)
  set(_lib_${t} uuv::mcap)
endforeach()

function(uuv_fuzz_exe exe t)
  add_executable(${exe} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${t}.cpp ${_src_${t}} ${ARGN})
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${_inc_${t}})
  target_link_libraries(${exe} PRIVATE ${_lib_${t}})
  target_compile_options(${exe} PRIVATE ${UUV_WARNINGS})
  target_compile_definitions(${exe} PRIVATE UUV_IDL_DIR="${PROJECT_SOURCE_DIR}/idl")
endfunction()

foreach(t ${UUV_FUZZ_TARGETS})
  uuv_fuzz_exe(fuzz_replay_${t} ${t} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
  set(_dirs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
    list(APPEND _dirs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
  endif()
  add_test(NAME fuzz_replay_${t} COMMAND fuzz_replay_${t} ${_dirs})
  set_tests_properties(fuzz_replay_${t} PROPERTIES LABELS "fuzz" TIMEOUT 300
                       ENVIRONMENT "TMPDIR=${CMAKE_CURRENT_BINARY_DIR}")
  if(UUV_FUZZ)
    uuv_fuzz_exe(fuzz_${t} ${t})
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endif()
endforeach()
