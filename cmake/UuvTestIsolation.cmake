# How the DDS / e2e cases are kept apart (included by tests/CMakeLists.txt).
#
# UUV_TEST_NETNS=ON: each case runs through tests/netns_run.py in a network namespace of its
# own (loopback only, created and removed by the wrapper), so cases run in parallel: no case
# sees another's traffic. Needs root and `ip netns`; AUTO (the default) probes for both.
# OFF (or the probe failed): the cases run without a namespace, one at a time (RESOURCE_LOCK
# uuv_host_network), as they share the host's network.
#
# Use: add_test(NAME n COMMAND ${UUV_NETNS_RUN} prog args...) and
#      set_tests_properties(n PROPERTIES ${UUV_DDS_ISOLATION} ...)
#
# Slots (ctest PROCESSORS): `make test` runs ctest with 2 slots per core (-j 2*nproc). A stack
# running in real time takes 1 slot (measured: 0.06-0.18 s of CPU per s of wall for a whole
# e2e case, stack and harness), a CPU-bound test UUV_TEST_CORE = 3 slots, and a test that
# saturates the machine on purpose or builds (the lockstep-under-load case, the docker image,
# the -Wcomma lint) runs alone, UUV_TEST_ALONE (more than -j: ctest gives it all slots). So on
# two cores one CPU-bound test runs beside one real-time stack, or four stacks run at once, and
# never one next to a test that saturates both.
set(UUV_TEST_NETNS AUTO CACHE STRING "Run DDS test cases in their own network namespace (AUTO, ON, OFF)")
set_property(CACHE UUV_TEST_NETNS PROPERTY STRINGS AUTO ON OFF)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(UUV_TEST_CORE PROCESSORS 3)
set(UUV_TEST_ALONE PROCESSORS 1000)

set(_uuv_netns ${UUV_TEST_NETNS})
if(_uuv_netns STREQUAL "AUTO")
  set(_uuv_netns OFF)
  find_program(UUV_IP ip)
  execute_process(COMMAND id -u OUTPUT_VARIABLE _uuv_uid OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(UUV_IP AND _uuv_uid STREQUAL "0")
    string(RANDOM LENGTH 8 ALPHABET 0123456789abcdef _uuv_probe)
    execute_process(COMMAND ${UUV_IP} netns add uuv-probe-${_uuv_probe} RESULT_VARIABLE _uuv_rc
                    OUTPUT_QUIET ERROR_QUIET)
    if(_uuv_rc EQUAL 0)
      execute_process(COMMAND ${UUV_IP} netns del uuv-probe-${_uuv_probe} OUTPUT_QUIET ERROR_QUIET)
      set(_uuv_netns ON)
    endif()
  endif()
endif()

if(_uuv_netns)
  set(UUV_NETNS_RUN ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/netns_run.py --)
  set(UUV_DDS_ISOLATION PROCESSORS 1)
  message(STATUS "DDS test cases: each in its own network namespace (tests/netns_run.py), in parallel")
else()
  set(UUV_NETNS_RUN "")
  set(UUV_DDS_ISOLATION PROCESSORS 1 RESOURCE_LOCK uuv_host_network)
  message(STATUS "DDS test cases: no network namespace (not root or no `ip netns`): one at a time")
endif()
