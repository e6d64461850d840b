# Hardware-in-the-loop e2e cases (tests/e2e/e2e_hil.py): the vehicle side on its serial
# backends against uuv_vehicle_emulator's ptys, domains 210-219. Included by CMakeLists.txt.
set(UUV_E2E_HIL_CASES
  hil_launch_mission:210
  hil_driver_killed:211
)
foreach(entry ${UUV_E2E_HIL_CASES})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 domain)
  add_test(NAME e2e_${name}
    COMMAND ${UUV_NETNS_RUN} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/e2e_hil.py ${name}
            --bin ${CMAKE_BINARY_DIR}/bin --repo ${PROJECT_SOURCE_DIR} --domain ${domain})
  set_tests_properties(e2e_${name} PROPERTIES LABELS "dds;e2e" TIMEOUT 400 ${UUV_DDS_ISOLATION} SKIP_RETURN_CODE 77)
endforeach()
