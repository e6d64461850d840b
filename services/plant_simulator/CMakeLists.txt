# uuv_plant_simulator: the simulated vehicle (depth-plane or 6-DOF plant) behind the
# thruster driver's command interface; publishes VehicleState, realtime or lockstep.
add_executable(uuv_plant_simulator
  main.cpp
)
target_link_libraries(uuv_plant_simulator PRIVATE uuv::service uuv::vehicle uuv::hardware_config)
target_compile_options(uuv_plant_simulator PRIVATE ${UUV_WARNINGS})
