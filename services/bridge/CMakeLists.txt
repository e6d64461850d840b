# uuv_bridge — Foxglove WebSocket server + browser console (docs/bridge.md).
# Boost.Beast / Asio: header-only (Debian libboost-dev).
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(spdlog REQUIRED)

# The protocol and the server without DDS (unit tests, fuzz target).
add_library(uuv_bridge_server STATIC protocol.cpp server.cpp)
target_include_directories(uuv_bridge_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(uuv_bridge_server PUBLIC Boost::boost nlohmann_json::nlohmann_json spdlog::spdlog
                                               Threads::Threads)
target_compile_options(uuv_bridge_server PRIVATE ${UUV_WARNINGS})

add_executable(uuv_bridge main.cpp)
target_link_libraries(uuv_bridge PRIVATE uuv_bridge_server uuv::service uuv::goal_request uuv::mcap)
target_compile_options(uuv_bridge PRIVATE ${UUV_WARNINGS})
add_dependencies(uuv_bridge uuv_share uuv_bridge_www)  # share/uuv/idl: the channel schemas

# The console (www/) and its npm libraries (uPlot, installed by `make deps` into
# services/bridge/www/node_modules) -> <build>/share/uuv/bridge/www, installed alike.
set(_www ${CMAKE_CURRENT_SOURCE_DIR}/www)
set(_uplot ${CMAKE_CURRENT_SOURCE_DIR}/www/node_modules/uplot/dist)
add_custom_target(uuv_bridge_www
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/share/uuv/bridge/www/vendor
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${_www}/index.html ${_www}/cdr.js ${_www}/console.js
          ${_www}/console.css ${CMAKE_BINARY_DIR}/share/uuv/bridge/www
  COMMAND ${CMAKE_COMMAND} -DSRC=${_uplot} -DDST=${CMAKE_BINARY_DIR}/share/uuv/bridge/www/vendor
          -P ${CMAKE_CURRENT_SOURCE_DIR}/copy_vendor.cmake
  COMMENT "console -> share/uuv/bridge/www")
install(FILES ${_www}/index.html ${_www}/cdr.js ${_www}/console.js ${_www}/console.css DESTINATION share/uuv/bridge/www)
install(FILES ${_uplot}/uPlot.iife.min.js ${_uplot}/uPlot.min.css DESTINATION share/uuv/bridge/www/vendor
        OPTIONAL)
install(TARGETS uuv_bridge RUNTIME DESTINATION bin)
