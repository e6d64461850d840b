# uuv_generate_idl(TARGET <lib> IDL_DIR <dir> IDLS <file.idl>... [INCLUDE_PREFIX <prefix>])
#
# Generates C++ types from IDL files with fastddsgen at BUILD time and builds them into the
# static library <lib> (linked PUBLIC to fastrtps and fastcdr).
#
#   IDL_DIR         directory holding the IDL files; passed to fastddsgen as -I so that
#                   `#include "Common.idl"` resolves.
#   IDLS            IDL file names, relative to IDL_DIR (or absolute paths inside it). Every IDL
#                   that another one #includes must be listed too: its generated sources have to
#                   be compiled into the same library.
#   INCLUDE_PREFIX  sub-directory the headers are generated into (default: uuv/msg), so users
#                   write `#include <uuv/msg/VehicleStatePubSubTypes.h>`.
#
# Facts about fastddsgen 2.3 this function relies on (checked against 2.3.0):
#  * Output is always flat in the -d directory, whatever the IDL modules are. Module
#    `uuv::msg` does NOT produce uuv/msg/... paths; an IDL `#include "Common.idl"` becomes
#    `#include "Common.h"` in the generated header (the directive is copied verbatim with
#    .idl -> .h). We therefore generate into <build>/<lib>_gen/<prefix>/ and keep the IDL
#    includes flat: the quoted includes resolve next to the including header, and users get
#    the namespaced path through the exported include dir <build>/<lib>_gen.
#  * Processing an IDL regenerates every IDL it includes as well. Separate commands per IDL
#    would race on Common.* under a parallel build, so a SINGLE command generates all the
#    IDLs of the library.
#  * X.h and X.cxx are always written; XPubSubTypes.h/.cxx only if the IDL defines at least
#    one struct (an IDL with only enums/typedefs/consts/unions gets none). The OUTPUT list
#    below follows that rule exactly, so no phantom outputs exist that would make the command
#    re-run on every build.
#  * No -typeobject: Fast DDS 2.9's TypeObject/TypeInformation is not XTypes-1.3 conformant
#    and other vendors (Cyclone DDS) reject endpoints that announce it; without it peers
#    match by type name and key (tests/interop proves it against Cyclone). `@final` and
#    `@key` in the IDL are accepted and need no generator support for plain CDR (XCDR1).
#
# Generated code never lands in the source tree and is compiled without ${UUV_WARNINGS}; its
# include directory is exported as SYSTEM so that our -Werror targets can include it.
include_guard(GLOBAL)

function(uuv_generate_idl)
  cmake_parse_arguments(G "" "TARGET;IDL_DIR;INCLUDE_PREFIX" "IDLS" ${ARGN})
  if(NOT G_TARGET OR NOT G_IDL_DIR OR NOT G_IDLS)
    message(FATAL_ERROR "uuv_generate_idl: TARGET, IDL_DIR and IDLS are required")
  endif()
  if(G_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "uuv_generate_idl: unknown arguments: ${G_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT DEFINED G_INCLUDE_PREFIX)
    set(G_INCLUDE_PREFIX "uuv/msg")
  endif()

  find_program(UUV_FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps REQUIRED)

  get_filename_component(idl_dir "${G_IDL_DIR}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  set(gen_root "${CMAKE_CURRENT_BINARY_DIR}/${G_TARGET}_gen")
  set(gen_dir "${gen_root}/${G_INCLUDE_PREFIX}")

  set(idl_paths "")
  set(outputs "")
  set(sources "")
  set(depends "")
  foreach(idl IN LISTS G_IDLS)
    get_filename_component(idl_path "${idl}" ABSOLUTE BASE_DIR "${idl_dir}")
    if(NOT EXISTS "${idl_path}")
      message(FATAL_ERROR "uuv_generate_idl: ${idl_path} does not exist")
    endif()
    list(APPEND idl_paths "${idl_path}")
  endforeach()

  foreach(idl_path IN LISTS idl_paths)
    get_filename_component(stem "${idl_path}" NAME_WE)
    # Re-run CMake when an IDL changes: its includes and its struct/no-struct status decide
    # the dependency and output lists below.
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${idl_path}")
    list(APPEND depends "${idl_path}")

    file(STRINGS "${idl_path}" include_lines REGEX "^[ \t]*#[ \t]*include[ \t]*[\"<]")
    foreach(line IN LISTS include_lines)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[\"<]([^\">]+)[\">].*$" "\\1" inc "${line}")
      get_filename_component(inc_path "${inc}" ABSOLUTE BASE_DIR "${idl_dir}")
      if(NOT inc_path IN_LIST idl_paths)
        message(FATAL_ERROR "uuv_generate_idl: ${idl_path} includes ${inc}, which is not listed "
                            "in IDLS (${inc_path}); list it so its generated code is compiled")
      endif()
      list(APPEND depends "${inc_path}")
    endforeach()

    set(files "${gen_dir}/${stem}.h" "${gen_dir}/${stem}.cxx")
    file(STRINGS "${idl_path}" struct_lines REGEX "^[ \t]*(@[A-Za-z_]+[ \t]+)*struct[ \t]+[A-Za-z_]")
    if(struct_lines)
      list(APPEND files "${gen_dir}/${stem}PubSubTypes.h" "${gen_dir}/${stem}PubSubTypes.cxx")
    endif()
    list(APPEND outputs ${files})
    foreach(f IN LISTS files)
      if(f MATCHES "\\.cxx$")
        list(APPEND sources "${f}")
      endif()
    endforeach()
  endforeach()
  list(REMOVE_DUPLICATES depends)
  list(JOIN G_IDLS " " idl_names)

  add_custom_command(
    OUTPUT ${outputs}
    COMMAND "${CMAKE_COMMAND}" -E make_directory "${gen_dir}"
    COMMAND "${UUV_FASTDDSGEN_EXECUTABLE}" -replace -cs -d "${gen_dir}" -I "${idl_dir}"
            ${idl_paths}
    DEPENDS ${depends}
    WORKING_DIRECTORY "${idl_dir}"
    COMMENT "fastddsgen: generating ${G_TARGET} from ${idl_names}"
    VERBATIM)

  add_library(${G_TARGET} STATIC ${sources})
  target_include_directories(${G_TARGET} SYSTEM PUBLIC "$<BUILD_INTERFACE:${gen_root}>")
  # The generated .cxx include their own headers flat ("DepthGoal.h").
  target_include_directories(${G_TARGET} PRIVATE "${gen_dir}")
  target_link_libraries(${G_TARGET} PUBLIC fastrtps fastcdr)
  # One translation unit for all the generated sources: each of them parses the same Fast
  # DDS / Fast CDR headers, which is nearly all of its compile time.
  set_target_properties(${G_TARGET} PROPERTIES POSITION_INDEPENDENT_CODE ON UNITY_BUILD ON
                                               UNITY_BUILD_BATCH_SIZE 0)
endfunction()
