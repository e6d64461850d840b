# Interoperability with a second DDS implementation: Eclipse Cyclone DDS 0.10 (C API).
#
# uuv_cyclone_client is a foreign program: its C types come from the project's idl/ through
# Cyclone's own IDL compiler (idlc) at build time, and it speaks to the stack only through
# the wire (topic names, type names, keys, QoS). ctest: interop_cyclone_goal (label dds;e2e).
# Cyclone is optional: without cyclonedds-dev (CMake package CycloneDDS) and cyclonedds-tools
# (idlc) the target and the test are skipped. test_wire (Fast DDS only) always builds.

# The Fast DDS side, without Cyclone: the stack's endpoints announce no type information.
uuv_add_test(test_wire SOURCES test_wire.cpp LIBS uuv::dds LABELS dds)

find_package(CycloneDDS 0.10 CONFIG QUIET)
find_program(UUV_CYCLONE_IDLC idlc)
if(NOT CycloneDDS_FOUND OR NOT UUV_CYCLONE_IDLC)
  set(missing "")
  if(NOT CycloneDDS_FOUND)
    list(APPEND missing "CMake package CycloneDDS >= 0.10 (Debian cyclonedds-dev)")
  endif()
  if(NOT UUV_CYCLONE_IDLC)
    list(APPEND missing "idlc (Debian cyclonedds-tools)")
  endif()
  list(JOIN missing " and " missing)
  message(STATUS "tests/interop: SKIPPED uuv_cyclone_client and the ctest interop_cyclone_goal: "
                 "no ${missing}. `make deps` installs cyclonedds-dev cyclonedds-tools.")
  return()
endif()
message(STATUS "tests/interop: Cyclone DDS ${CycloneDDS_VERSION} (${UUV_CYCLONE_IDLC}): "
               "building uuv_cyclone_client")
enable_language(C)

# One idlc command per IDL (idlc writes only the file it is given), into the build tree.
set(uuv_interop_idl_dir "${PROJECT_SOURCE_DIR}/idl")
set(uuv_interop_gen_dir "${CMAKE_CURRENT_BINARY_DIR}/cyclone_gen")
set(uuv_interop_idls Common DepthGoal GoalStatus DepthPlan DepthSetpoint VehicleState ThrustCommand
                     ThrusterStatus)
set(uuv_interop_sources "")
foreach(stem IN LISTS uuv_interop_idls)
  set(idl "${uuv_interop_idl_dir}/${stem}.idl")
  set(deps "${idl}")
  if(NOT stem STREQUAL "Common")
    list(APPEND deps "${uuv_interop_idl_dir}/Common.idl")  # every message #includes it
  endif()
  add_custom_command(
    OUTPUT "${uuv_interop_gen_dir}/${stem}.c" "${uuv_interop_gen_dir}/${stem}.h"
    COMMAND "${CMAKE_COMMAND}" -E make_directory "${uuv_interop_gen_dir}"
    COMMAND "${UUV_CYCLONE_IDLC}" -I "${uuv_interop_idl_dir}" -o "${uuv_interop_gen_dir}" "${idl}"
    DEPENDS ${deps}
    COMMENT "idlc (Cyclone DDS): ${stem}.idl"
    VERBATIM)
  list(APPEND uuv_interop_sources "${uuv_interop_gen_dir}/${stem}.c")
endforeach()
add_library(uuv_cyclone_msgs STATIC ${uuv_interop_sources})
target_include_directories(uuv_cyclone_msgs SYSTEM PUBLIC "${uuv_interop_gen_dir}")
target_link_libraries(uuv_cyclone_msgs PUBLIC CycloneDDS::ddsc)

find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
add_executable(uuv_cyclone_client uuv_cyclone_client.cpp)
target_link_libraries(uuv_cyclone_client PRIVATE uuv_cyclone_msgs nlohmann_json::nlohmann_json
                                                 CLI11::CLI11)
target_compile_options(uuv_cyclone_client PRIVATE ${UUV_WARNINGS})
set_target_properties(uuv_cyclone_client PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The stack (generator, controller, simulator, driver) on domain 160 and the Cyclone client
# driving a goal to REACHED (tests/interop/interop.py). Domains 160-179 belong to this file.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME interop_cyclone_goal
         COMMAND ${UUV_NETNS_RUN} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/interop.py cyclone_goal
                 --bin ${CMAKE_BINARY_DIR}/bin --repo ${PROJECT_SOURCE_DIR} --domain 160)
set_tests_properties(interop_cyclone_goal PROPERTIES LABELS "dds;e2e" TIMEOUT 300 ${UUV_DDS_ISOLATION})
