# DDS-Security, exclusive ownership, hot standby. Keystores are generated at test
# time into the build tree (never committed). DDS tests use domains 220-232.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# uuv_keys CLI: layout, two CAs, signatures, key modes, grants, bad input (no DDS).
add_test(NAME security_keys
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_keys.py
                 --keys ${CMAKE_BINARY_DIR}/bin/uuv_keys
                 --policy ${PROJECT_SOURCE_DIR}/configs/security/policy.yaml
                 --work ${CMAKE_CURRENT_BINARY_DIR}/keys_test)
set_tests_properties(security_keys PROPERTIES LABELS "security" TIMEOUT 120)

# uuv_launch and the launch file's `security:` (stub services, no DDS): the vehicle launches
# as shipped start secured, making / checking the keystore; a keystore that cannot be made or
# fails its check starts nothing; the open-domain opt-out warns; bad values are named.
foreach(_case secured_default refuses opt_out bad_values)
  add_test(NAME security_launch_${_case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/launch_security.py ${_case}
                   --bin ${CMAKE_BINARY_DIR}/bin --repo ${PROJECT_SOURCE_DIR}
                   --work ${CMAKE_CURRENT_BINARY_DIR}/launch_${_case})
  set_tests_properties(security_launch_${_case} PROPERTIES LABELS "security;launch" TIMEOUT 300
                       SKIP_RETURN_CODE 77)
endforeach()
if(UUV_BUILD_DDS)
  add_test(NAME security_launch_service_open
           COMMAND ${UUV_NETNS_RUN} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/launch_security.py service_open
                   --bin ${CMAKE_BINARY_DIR}/bin --repo ${PROJECT_SOURCE_DIR}
                   --work ${CMAKE_CURRENT_BINARY_DIR}/launch_service_open --domain 226)
  set_tests_properties(security_launch_service_open PROPERTIES LABELS "security;launch;dds" TIMEOUT 120
                       SKIP_RETURN_CODE 77)
endif()

if(UUV_BUILD_DDS)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json REQUIRED)
  # A foreign thrust command writer (plausible commands, configurable security / strength).
  add_executable(uuv_rogue uuv_rogue.cpp)
  target_link_libraries(uuv_rogue PRIVATE uuv::dds CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_options(uuv_rogue PRIVATE ${UUV_WARNINGS})
  set_target_properties(uuv_rogue PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

# The stack flies a short dive (uuv_launch of sim.yaml / sim_standby.yaml, keystore made at
# test time) while a rogue participant (uuv_rogue, strength 1000 > the controller's 100) tries
# to command the thrusters; assertions on the simulator's commands_by_writer report.
# Controls that make the checks able to fail: open_control (the same rogue against the open
# stack reaches the simulator), ownership (a stronger writer is obeyed), capture (the open
# run shows the vehicle id and the goal depth in clear).
if(UUV_BUILD_DDS)
  set(_uuv_sec_cases rogue_other_ca 221 rogue_no_grant 222 rogue_self_signed 223 rogue_open 224
      open_control 225 ownership 227 capture 228 standby 229 cert_errors 230)
  while(_uuv_sec_cases)
    list(POP_FRONT _uuv_sec_cases _case _domain)
    add_test(NAME security_${_case}
             COMMAND ${UUV_NETNS_RUN} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/e2e_secure.py ${_case}
                     --bin ${CMAKE_BINARY_DIR}/bin --repo ${PROJECT_SOURCE_DIR}
                     --work ${CMAKE_CURRENT_BINARY_DIR}/${_case} --domain ${_domain})
    set_tests_properties(security_${_case} PROPERTIES LABELS "security;dds;e2e" TIMEOUT 600
                         ${UUV_DDS_ISOLATION} SKIP_RETURN_CODE 77)
  endwhile()
endif()

# Hot standby vs the command watchdog (pure model of the EXCLUSIVE handover on the thruster
# contract; seeded random phases): no handover through neutral with the default watchdog.
uuv_add_test(test_handover
  SOURCES test_handover.cpp
  LIBS uuv::vehicle
  LABELS "security;vehicle")
