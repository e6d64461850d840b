# uuv_goal — see main.cpp for its options and docs/services.md for the protocol.
# uuv_goal_request: how a goal request becomes the goal sent (uuv_goal, uuv_bridge).
add_library(uuv_goal_request STATIC goal_request.cpp)
add_library(uuv::goal_request ALIAS uuv_goal_request)
target_include_directories(uuv_goal_request PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(uuv_goal_request PUBLIC uuv::stack)
target_compile_options(uuv_goal_request PRIVATE ${UUV_WARNINGS})

add_executable(uuv_goal main.cpp)
target_link_libraries(uuv_goal PRIVATE uuv::service uuv::goal_request)
target_compile_options(uuv_goal PRIVATE ${UUV_WARNINGS})
