# uuv::stack — the services' logic without DDS (goal handling, publish-ahead setpoints,
# controller failsafes, mission sequencing, the wait for armed thrusters).
add_library(uuv_stack src/types.cpp src/goal.cpp src/trajectory_generator.cpp src/controller_core.cpp src/plan.cpp
                      src/mission_sequencer.cpp)
add_library(uuv::stack ALIAS uuv_stack)
target_include_directories(uuv_stack PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(uuv_stack PUBLIC uuv::core)
target_compile_options(uuv_stack PRIVATE ${UUV_WARNINGS})
