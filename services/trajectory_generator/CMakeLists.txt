# uuv_trajectory_generator — see main.cpp for its options and docs/services.md for the protocol.
add_executable(uuv_trajectory_generator main.cpp)
target_link_libraries(uuv_trajectory_generator PRIVATE uuv::service)
target_compile_options(uuv_trajectory_generator PRIVATE ${UUV_WARNINGS})
