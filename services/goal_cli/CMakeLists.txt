# uuv_goal — see main.cpp for its options and docs/services.md for the protocol.
add_executable(uuv_goal main.cpp)
target_link_libraries(uuv_goal PRIVATE uuv::service)
target_compile_options(uuv_goal PRIVATE ${UUV_WARNINGS})
