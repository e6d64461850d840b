# uuv_vehicle_emulator: the vehicle's devices (serial ESC bridge, pressure sensor) on
# pseudo-terminals around the simulator's plant, for hardware-in-the-loop runs of the
# unchanged vehicle side (configs/launch/hil.yaml, docker/compose.yaml profile hil).
# It reads the driver's and the depth sensor's config files with their own parsers.
# uuv_wait_device: starts a service once the emulator's devices exist.
add_executable(uuv_vehicle_emulator
  main.cpp
  pty_device.cpp
)
target_link_libraries(uuv_vehicle_emulator PRIVATE uuv::service uuv::vehicle uuv::ident uuv::config uuv_hw_config)
target_compile_options(uuv_vehicle_emulator PRIVATE ${UUV_WARNINGS})
add_dependencies(uuv_vehicle_emulator uuv_share)  # default --driver-config / --sensor-config

add_executable(uuv_wait_device wait_device.cpp)
target_compile_options(uuv_wait_device PRIVATE ${UUV_WARNINGS})
