# The containers under test (tests/docker/compose_test.py, also `make compose-test`): builds the
# image from a clean copy of the source tree, runs the compose profiles sim and hil to mission
# completion, validates the recordings and tears everything down. Label `docker`; skipped
# (exit 77) when no Docker engine is reachable. Alone: real-time stacks + a full build.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME docker_compose_profiles
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compose_test.py --repo ${PROJECT_SOURCE_DIR}
          --domain 212 --json ${CMAKE_CURRENT_BINARY_DIR}/compose_test.json)
set_tests_properties(docker_compose_profiles PROPERTIES LABELS "docker" TIMEOUT 5400 ${UUV_TEST_ALONE}
                     SKIP_RETURN_CODE 77)
