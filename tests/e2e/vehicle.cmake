# e2e cases of the vehicle side (tests/e2e/e2e_vehicle.py): depth sensor and thruster driver
# hardware backends through pseudo-terminals, domains 70-79. Included by CMakeLists.txt.
set(UUV_E2E_VEHICLE_CASES
  serial_driver_pty:70
  depth_sensor_file:71
  depth_sensor_serial_pty:72
  file_sensor_mission:73
  pca9685_no_bus:74
  depth_sensor_start_stop:75
)
foreach(entry ${UUV_E2E_VEHICLE_CASES})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 domain)
  add_test(NAME e2e_vehicle_${name}
    COMMAND ${UUV_NETNS_RUN} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/e2e_vehicle.py ${name}
            --bin ${CMAKE_BINARY_DIR}/bin --repo ${PROJECT_SOURCE_DIR} --domain ${domain})
  set_tests_properties(e2e_vehicle_${name} PROPERTIES LABELS "dds;e2e" TIMEOUT 300 ${UUV_DDS_ISOLATION})
endforeach()
