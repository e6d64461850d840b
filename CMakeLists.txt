cmake_minimum_required(VERSION 3.25)
project(uuv_depth_control VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(UUV_BUILD_TESTS "Build the GoogleTest suites" ON)
option(UUV_BUILD_BENCH "Build the Google Benchmark targets" OFF)
option(UUV_BUILD_DDS "Build the Fast DDS services (needs libfastrtps-dev, fastddsgen)" ON)

# Warnings as errors on our own targets only (generated code is exempt).
set(UUV_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(common)
add_subdirectory(services)

# Installation (`cmake --install build --prefix P`): the programs in P/bin, the data files in
# P/share/uuv, where every program looks for its defaults (uuv/config/default_files.hpp;
# the build tree has the same layout: build/bin + build/share/uuv, target uuv_share).
# Every program a shipped launch file starts (configs/launch/*.yaml: hil.yaml runs the
# emulator and uuv_wait_device) is installed.
set(UUV_PROGRAMS uuv_design uuv_launch uuv_goal uuv_mission_planner uuv_trajectory_generator
    uuv_controller uuv_thruster_driver uuv_plant_simulator uuv_depth_sensor uuv_bag
    uuv_vehicle_emulator uuv_wait_device uuv_ident)
foreach(t ${UUV_PROGRAMS})
  if(TARGET ${t})
    install(TARGETS ${t} RUNTIME DESTINATION bin)
  endif()
endforeach()
if(TARGET uuv_bag)
  install(PROGRAMS ${CMAKE_BINARY_DIR}/bin/uuv_plot DESTINATION bin)
endif()
# The services' shell resolves --vehicle / --profiles defaults in share/uuv: keep it current.
if(TARGET uuv_service)
  add_dependencies(uuv_service uuv_share)
endif()

if(UUV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(UUV_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(${PROJECT_SOURCE_DIR}/cmake/UuvPch.cmake)
uuv_apply_pch()
