find_package(GTest REQUIRED)
include(GoogleTest)
include(${PROJECT_SOURCE_DIR}/cmake/UuvTestIsolation.cmake)

# uuv_add_test(NAME src... LIBS libs... [LABELS l...])
function(uuv_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${UUV_WARNINGS})
  target_compile_definitions(${name} PRIVATE UUV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" ${UUV_TEST_CORE} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
add_subdirectory(config)
add_subdirectory(stack)
add_subdirectory(mcap)
if(UUV_BUILD_DDS)
  add_subdirectory(dds)
  add_subdirectory(e2e)
  add_subdirectory(deploy)
  add_subdirectory(bag)
  add_subdirectory(interop)
  add_subdirectory(docker)
endif()
add_subdirectory(vehicle)
add_subdirectory(cli)
add_subdirectory(guard)
add_subdirectory(ident)
add_subdirectory(security)
add_subdirectory(fuzz)
add_subdirectory(docs)
add_subdirectory(results)
add_subdirectory(bridge)  # uuv_bridge (label bridge); its tests need the DDS build's targets

# Lint (label lint): the committed .clang-format, and no comma operator (clang's -Wcomma over
# the translation units of compile_commands.json). Both read tools/format_exclude.txt. A
# missing clang-format / clang++ fails the test with a message saying which package to install.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_program(UUV_CLANG_FORMAT NAMES clang-format-14 clang-format)
find_program(UUV_CLANGXX NAMES clang++-14 clang++)
if(NOT UUV_CLANG_FORMAT)
  set(UUV_CLANG_FORMAT clang-format)
endif()
if(NOT UUV_CLANGXX)
  set(UUV_CLANGXX clang++)
endif()
set(uuv_lint_exclude "${PROJECT_SOURCE_DIR}/tools/format_exclude.txt")
add_test(NAME lint_format
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_format.py
                 --source-dir ${PROJECT_SOURCE_DIR} --exclude ${uuv_lint_exclude}
                 --clang-format ${UUV_CLANG_FORMAT})
add_test(NAME lint_comma
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_comma.py
                 --build-dir ${PROJECT_BINARY_DIR} --source-dir ${PROJECT_SOURCE_DIR}
                 --exclude ${uuv_lint_exclude} --clang ${UUV_CLANGXX} -j 2)
set_tests_properties(lint_format PROPERTIES LABELS lint)
# Two clang processes at a time: nothing else runs beside it.
set_tests_properties(lint_comma PROPERTIES LABELS lint ${UUV_TEST_ALONE} TIMEOUT 1200)
