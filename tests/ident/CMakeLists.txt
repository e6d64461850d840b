# uuv::ident (commissioning: identification of a, b, N) — pure, no DDS. Label ident.
uuv_add_test(test_ident
  SOURCES test_sensor.cpp test_estimator.cpp test_mission.cpp
  LIBS uuv::ident uuv::config
  LABELS ident)

# Synthetic recordings for the uuv_ident CLI cases (and by hand).
add_executable(ident_recording_writer ident_recording_writer.cpp)
target_link_libraries(ident_recording_writer PRIVATE uuv::ident uuv::config uuv::mcap GTest::gtest)
target_compile_options(ident_recording_writer PRIVATE ${UUV_WARNINGS})
target_compile_definitions(ident_recording_writer PRIVATE UUV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

find_package(Python3 COMPONENTS Interpreter REQUIRED)
foreach(case identify_seamor identify_bluerov2 identify_bluerov2_heavy hold_only other_vehicle truncated
             commands_only bad_arguments)
  add_test(NAME ident_cli_${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.py ${case}
                   --ident $<TARGET_FILE:uuv_ident> --writer $<TARGET_FILE:ident_recording_writer>
                   --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/cli_work)
  set_tests_properties(ident_cli_${case} PROPERTIES LABELS ident TIMEOUT 300)
endforeach()

# Commissioning end to end (tests/ident/e2e_commission.py): lockstep stack, the simulator flies
# the true vehicle with the sensor model, the others a wrong guess; identify; re-fly the 8 m
# descent with the identified file. Domains 200-203 (one per case, flights in sequence).
if(UUV_BUILD_DDS)
  set(_ident_e2e_domain 200)
  foreach(case commission_seamor commission_bluerov2 commission_bluerov2_heavy refuse_hold)
    add_test(NAME ident_e2e_${case}
             COMMAND ${UUV_NETNS_RUN} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/e2e_commission.py ${case}
                     --bin ${CMAKE_BINARY_DIR}/bin --repo ${PROJECT_SOURCE_DIR} --domain ${_ident_e2e_domain})
    set_tests_properties(ident_e2e_${case} PROPERTIES LABELS "ident;e2e" TIMEOUT 900 ${UUV_DDS_ISOLATION})
    math(EXPR _ident_e2e_domain "${_ident_e2e_domain} + 1")
  endforeach()
endif()
