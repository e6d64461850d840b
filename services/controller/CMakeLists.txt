# uuv_controller — see main.cpp for its options and docs/services.md for the protocol.
add_executable(uuv_controller main.cpp)
target_link_libraries(uuv_controller PRIVATE uuv::service)
target_compile_options(uuv_controller PRIVATE ${UUV_WARNINGS})
