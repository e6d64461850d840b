# Deployment checks (tests/deploy/check_deploy.py): compose files, Dockerfile, UDP profiles,
# the split launch files. Label `deploy`; exit 77 = skipped (no docker-compose / dpkg here).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(UUV_DEPLOY_CASES compose:0 dockerfile:0 profiles_udp:97 launch_vehicle:97 launch_split:98)
foreach(entry ${UUV_DEPLOY_CASES})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 domain)
  add_test(NAME deploy_${name}
    COMMAND ${UUV_NETNS_RUN} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_deploy.py ${name}
            --bin ${CMAKE_BINARY_DIR}/bin --repo ${PROJECT_SOURCE_DIR} --domain ${domain})
  set_tests_properties(deploy_${name} PROPERTIES LABELS "deploy" TIMEOUT 400 SKIP_RETURN_CODE 77)
endforeach()
# compose and dockerfile are CPU-bound (docker-compose config, ldd and dpkg -S over every
# program): a core each.
set_tests_properties(deploy_compose deploy_dockerfile PROPERTIES ${UUV_TEST_CORE})
# The cases that run services are real time: each in its own network namespace.
set_tests_properties(deploy_launch_vehicle deploy_launch_split PROPERTIES ${UUV_DDS_ISOLATION} LABELS "deploy;dds")
# `cmake --install` to a temporary prefix; the programs run from it with the source and build
# trees hidden (tests/deploy/install_test.py). Runs after the build, reads nothing of it but
# what `cmake --install` copies.
add_test(NAME deploy_install
  COMMAND ${UUV_NETNS_RUN} ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/install_test.py
          --build ${CMAKE_BINARY_DIR} --repo ${PROJECT_SOURCE_DIR} --domain 99)
set_tests_properties(deploy_install PROPERTIES LABELS "deploy;dds" TIMEOUT 400 SKIP_RETURN_CODE 77
                     ${UUV_DDS_ISOLATION})
