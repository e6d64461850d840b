# Tests of uuv::vehicle (pure) and of the vehicle configuration loaders; the DDS build also
# gets uuv_thrust_source, the e2e tests' ThrustCommand source (tests/e2e/e2e_vehicle.py).
uuv_add_test(test_vehicle
  SOURCES test_depth_filter.cpp test_thrusters.cpp test_line_protocol.cpp
          test_thruster_contract.cpp test_depth_estimator.cpp test_stepping.cpp
          test_depth_model_filter.cpp
  LIBS uuv::vehicle
  LABELS vehicle)
uuv_add_test(test_vehicle_configs
  SOURCES test_vehicle_configs.cpp
  LIBS uuv::vehicle uuv::config uuv_hw_config
  LABELS vehicle)

if(UUV_BUILD_DDS)
  add_executable(uuv_thrust_source thrust_source.cpp)
  target_link_libraries(uuv_thrust_source PRIVATE uuv::service)
  target_compile_options(uuv_thrust_source PRIVATE ${UUV_WARNINGS})
  set_target_properties(uuv_thrust_source PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()
uuv_add_test(test_surface
  SOURCES test_surface.cpp
  LIBS uuv::core uuv::config
  LABELS vehicle)
uuv_add_test(test_launch_swap
  SOURCES test_launch_swap.cpp
  LIBS uuv::config
  LABELS vehicle config)
uuv_add_test(test_sim_sensor
  SOURCES test_sensor_model.cpp
  LIBS uuv::vehicle
  LABELS vehicle ident)
uuv_add_test(test_esc_bridge_emulation
  SOURCES test_esc_bridge_emulation.cpp
  LIBS uuv::vehicle
  LABELS vehicle)
