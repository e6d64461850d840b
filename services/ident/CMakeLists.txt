# uuv_ident — commissioning: identify a, b, N (+ the controller's bounds) from a recording of
# uuv_bag and write a vehicle file the stack can fly. No DDS (reads MCAP with uuv::mcap).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
add_library(uuv_ident_io STATIC recording.cpp vehicle_yaml.cpp)
target_include_directories(uuv_ident_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(uuv_ident_io PUBLIC uuv::ident uuv::mcap uuv::config)
target_compile_options(uuv_ident_io PRIVATE ${UUV_WARNINGS})
add_executable(uuv_ident main.cpp)
target_link_libraries(uuv_ident PRIVATE uuv_ident_io CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(uuv_ident PRIVATE ${UUV_WARNINGS})
# The figure script (python3-matplotlib), installed next to uuv_ident, which calls it for --plot.
configure_file(${PROJECT_SOURCE_DIR}/tools/ident/uuv_ident_plot.py ${CMAKE_BINARY_DIR}/bin/uuv_ident_plot
               COPYONLY FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ
               GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
install(PROGRAMS ${CMAKE_BINARY_DIR}/bin/uuv_ident_plot DESTINATION bin)
