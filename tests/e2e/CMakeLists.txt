# End-to-end tests of the distributed stack: separate processes on their own DDS domains.
# Each case in its own network namespace, several at a time (cmake/UuvTestIsolation.cmake).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(UUV_E2E_CASES
  lockstep_equals_design:61
  demo_mission_realtime:62
  kill_controller:63
  kill_generator:64
  bad_goals:65
  two_vehicles:66
  restart_controller_repeatedly:67
  standby_resume:68
)
foreach(entry ${UUV_E2E_CASES})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 domain)
  add_test(NAME e2e_${name}
    COMMAND ${UUV_NETNS_RUN} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/e2e.py ${name}
            --bin ${CMAKE_BINARY_DIR}/bin --repo ${PROJECT_SOURCE_DIR} --domain ${domain})
  set_tests_properties(e2e_${name} PROPERTIES LABELS "dds;e2e" TIMEOUT 400 ${UUV_DDS_ISOLATION})
endforeach()
include(vehicle.cmake)
include(multihost.cmake)
include(bag.cmake)
include(inject.cmake)
include(arming.cmake)
include(lockstep.cmake)
include(hil.cmake)
include(faults.cmake)
include(skew.cmake)
