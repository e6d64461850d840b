# uuv::config — YAML loading of vehicle, mission and launch files with file:line errors.
find_package(yaml-cpp REQUIRED)
add_library(uuv_config
  src/yaml_util.cpp
  src/vehicle_config.cpp
  src/mission_config.cpp
  src/launch_config.cpp
  src/default_files.cpp
)
add_library(uuv::config ALIAS uuv_config)
target_include_directories(uuv_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# yaml-cpp is PUBLIC: uuv/config/yaml_util.hpp exposes YAML::Node for other loaders.
target_link_libraries(uuv_config PUBLIC uuv::core uuv::stack yaml-cpp)
target_compile_options(uuv_config PRIVATE ${UUV_WARNINGS})
set_target_properties(uuv_config PROPERTIES POSITION_INDEPENDENT_CODE ON)

# uuv::hardware_config — the hardware configuration files with file:line errors: the driver
# config (thruster table, allocation, thrust curve, device defaults) and the depth-sensor
# config (pressure, filter, sources). Read by the thruster driver, the plant simulator, the
# depth sensor and the vehicle emulator alike.
add_library(uuv_hardware_config
  src/driver_config.cpp
  src/sensor_config.cpp
)
add_library(uuv::hardware_config ALIAS uuv_hardware_config)
target_link_libraries(uuv_hardware_config PUBLIC uuv::config uuv::vehicle)
target_compile_options(uuv_hardware_config PRIVATE ${UUV_WARNINGS})
set_target_properties(uuv_hardware_config PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The data files every tool and service finds by default (uuv/config/default_files.hpp):
# configs/ copied to <build>/share/uuv at every build, next to <build>/bin, and installed
# to <prefix>/share/uuv. Executables with such defaults depend on uuv_share.
add_custom_target(uuv_share ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/configs ${CMAKE_BINARY_DIR}/share/uuv
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/idl ${CMAKE_BINARY_DIR}/share/uuv/idl
  COMMENT "configs/ and idl/ -> share/uuv")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs/ DESTINATION share/uuv)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/idl/ DESTINATION share/uuv/idl)
