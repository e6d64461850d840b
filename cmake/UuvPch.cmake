# Precompiled headers for the heavy third-party headers (included by the top CMakeLists.txt
# after every target exists). Most executables of the stack are one or two translation units
# that each parse the Fast DDS, spdlog/fmt, nlohmann/json and CLI11 headers; one precompiled
# header, compiled once for uuv_service, is reused by every non-PIC target that links
# uuv::dds or uuv::service directly (REUSE_FROM: same compiler flags, so the
# same .gch).
#
# Off by default: with GCC 12 at -O2 -g the cost of these headers is mostly code generation
# (CLI11's namespace-scope validator objects are compiled in every translation unit that sees
# them), which a precompiled header does not save; forced into every user, the header makes
# the translation units that never included CLI11 or nlohmann several times slower (measured:
# tests/dds/test_signals.cpp 2.3 -> 14 s of CPU). -DUUV_PCH=ON builds with it (the sources
# include everything they use: the code never depends on the precompiled header).
option(UUV_PCH "Precompile the Fast DDS / spdlog / nlohmann / CLI11 headers" OFF)

set(UUV_PCH_DDS_HEADERS
  <algorithm> <array> <chrono> <cmath> <cstdint> <functional> <map> <memory> <mutex>
  <optional> <set> <string> <string_view> <thread> <utility> <vector>
  <fastdds/dds/core/policy/QosPolicies.hpp>
  <fastdds/dds/core/status/StatusMask.hpp>
  <fastdds/dds/domain/DomainParticipant.hpp>
  <fastdds/dds/domain/DomainParticipantFactory.hpp>
  <fastdds/dds/domain/DomainParticipantListener.hpp>
  <fastdds/dds/publisher/DataWriter.hpp>
  <fastdds/dds/publisher/DataWriterListener.hpp>
  <fastdds/dds/publisher/Publisher.hpp>
  <fastdds/dds/publisher/qos/DataWriterQos.hpp>
  <fastdds/dds/subscriber/DataReader.hpp>
  <fastdds/dds/subscriber/DataReaderListener.hpp>
  <fastdds/dds/subscriber/SampleInfo.hpp>
  <fastdds/dds/subscriber/Subscriber.hpp>
  <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
  <fastdds/dds/topic/Topic.hpp>
  <fastdds/dds/topic/TypeSupport.hpp>
  <fastdds/rtps/common/Time_t.h>
  <spdlog/spdlog.h>
  <spdlog/logger.h>
)
set(UUV_PCH_SERVICE_HEADERS <nlohmann/json.hpp> <CLI/CLI.hpp>)

# The targets of `dir` and of every directory below it.
function(uuv_pch_collect_targets dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    uuv_pch_collect_targets(${sub} sub_targets)
    list(APPEND targets ${sub_targets})
  endforeach()
  set(${out} ${targets} PARENT_SCOPE)
endfunction()

function(uuv_apply_pch)
  if(NOT UUV_PCH OR NOT TARGET uuv_service)
    return()
  endif()
  # uuv_service compiles the header (its own three sources use it); every other user reuses
  # that .gch. A separate holder target would cost one more compile of the same headers: their
  # inline code (CLI11's validators above all) is generated in every translation unit anyway.
  target_precompile_headers(uuv_service PRIVATE ${UUV_PCH_DDS_HEADERS} ${UUV_PCH_SERVICE_HEADERS})
  uuv_pch_collect_targets(${PROJECT_SOURCE_DIR} targets)
  set(users "")
  foreach(t IN LISTS targets)
    if(t STREQUAL "uuv_service")
      continue()
    endif()
    get_target_property(type ${t} TYPE)
    if(NOT type STREQUAL "EXECUTABLE" AND NOT type STREQUAL "STATIC_LIBRARY")
      continue()
    endif()
    get_target_property(pic ${t} POSITION_INDEPENDENT_CODE)
    get_target_property(own ${t} PRECOMPILE_HEADERS)
    get_target_property(links ${t} LINK_LIBRARIES)
    if(pic OR own OR NOT links)
      continue()
    endif()
    set(uses_dds FALSE)
    foreach(l IN LISTS links)
      if(l MATCHES "^(uuv::dds|uuv_dds|uuv::service|uuv_service)$")
        set(uses_dds TRUE)
      endif()
    endforeach()
    if(uses_dds)
      target_precompile_headers(${t} REUSE_FROM uuv_service)
      list(APPEND users ${t})
    endif()
  endforeach()
  list(LENGTH users n)
  message(STATUS "Precompiled headers (UUV_PCH): uuv_service's, reused by ${n} targets")
endfunction()
