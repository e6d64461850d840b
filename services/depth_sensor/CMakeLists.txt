# Built with the DDS services only (services/CMakeLists.txt adds it unconditionally).
if(NOT UUV_BUILD_DDS)
  return()
endif()
# uuv_depth_sensor: the vehicle's VehicleState publisher (pressure sensor -> depth -> Kalman
# filter), replacing the plant simulator's sensor side on the vehicle.
add_executable(uuv_depth_sensor
  main.cpp
  sources.cpp
)
target_link_libraries(uuv_depth_sensor PRIVATE uuv::service uuv::vehicle uuv_serial_port uuv_hw_config)
target_compile_options(uuv_depth_sensor PRIVATE ${UUV_WARNINGS})
