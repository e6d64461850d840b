# uuv_dds (uuv::dds): generated message types (uuv_msgs) + typed Fast DDS helpers +
# msg <-> uuv::stack conversion (convert.hpp).
include(${PROJECT_SOURCE_DIR}/cmake/UuvIdl.cmake)

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(spdlog REQUIRED)
find_package(OpenSSL REQUIRED)  # certificate checks before DDS-Security (security.cpp)

# Message types, generated at build time from idl/ into the build tree.
uuv_generate_idl(
  TARGET uuv_msgs
  IDL_DIR ${PROJECT_SOURCE_DIR}/idl
  IDLS
    Common.idl
    DepthGoal.idl
    GoalStatus.idl
    DepthSetpoint.idl
    DepthPlan.idl
    VehicleState.idl
    ThrustCommand.idl
    ThrusterStatus.idl
)
add_library(uuv::msgs ALIAS uuv_msgs)

add_library(uuv_dds
  src/participant.cpp
  src/qos_events.cpp
  src/security.cpp
  src/signals.cpp
)
add_library(uuv::dds ALIAS uuv_dds)
target_include_directories(uuv_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(uuv_dds PUBLIC uuv_msgs uuv::stack fastrtps fastcdr spdlog::spdlog)
target_link_libraries(uuv_dds PRIVATE OpenSSL::Crypto)
target_compile_options(uuv_dds PRIVATE ${UUV_WARNINGS})
set_target_properties(uuv_dds PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Path of the stack's XML profiles, for services and tests (compile definition + cache var).
set(UUV_DDS_PROFILES_FILE ${PROJECT_SOURCE_DIR}/configs/dds/profiles.xml
    CACHE FILEPATH "Fast DDS XML profiles of the UUV stack")
target_compile_definitions(uuv_dds PUBLIC UUV_DDS_PROFILES_FILE="${UUV_DDS_PROFILES_FILE}")
