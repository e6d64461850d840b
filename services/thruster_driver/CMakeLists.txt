# uuv_thruster_driver: the vehicle's thrust interface (arming, command watchdog, limits,
# ThrusterStatus) over a backend: log | serial ($PWM to an ESC bridge) | pca9685 (I2C).
# uuv_serial_port: raw termios serial port, shared with uuv_depth_sensor's serial backend.
add_library(uuv_serial_port STATIC serial_port.cpp)
target_include_directories(uuv_serial_port PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(uuv_serial_port PRIVATE ${UUV_WARNINGS})

add_executable(uuv_thruster_driver
  main.cpp
  driver_options.cpp
  backend.cpp
  pwm_backends.cpp
)
target_link_libraries(uuv_thruster_driver PRIVATE uuv::service uuv::vehicle uuv_serial_port uuv_hw_config)
target_compile_options(uuv_thruster_driver PRIVATE ${UUV_WARNINGS})
