# uuv_mission_planner — see main.cpp for its options and docs/services.md for the protocol.
add_executable(uuv_mission_planner main.cpp)
target_link_libraries(uuv_mission_planner PRIVATE uuv::service)
target_compile_options(uuv_mission_planner PRIVATE ${UUV_WARNINGS})
