# uuv_service: the shell every service shares (options, config, logging, clock, shutdown).
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
add_library(uuv_service src/service.cpp src/realtime.cpp)
add_library(uuv::service ALIAS uuv_service)
target_include_directories(uuv_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(uuv_service PUBLIC uuv::stack uuv::config uuv::dds CLI11::CLI11 spdlog::spdlog)
target_compile_options(uuv_service PRIVATE ${UUV_WARNINGS})
target_compile_definitions(uuv_service PRIVATE UUV_DEFAULT_VEHICLE="${PROJECT_SOURCE_DIR}/configs/vehicles/seamor.yaml")
