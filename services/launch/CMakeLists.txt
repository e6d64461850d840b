find_package(CLI11 REQUIRED)
add_executable(uuv_launch main.cpp keystore.cpp)
target_link_libraries(uuv_launch PRIVATE uuv::config CLI11::CLI11)
target_compile_options(uuv_launch PRIVATE ${UUV_WARNINGS})
