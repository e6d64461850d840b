# cmake -DFILES="a.cxx;b.cxx" -P UuvIdlRegisterOnce.cmake
#
# Post-processes fastddsgen 2.3 output (-typeobject): every generated default constructor
# calls register<Name>Types(), which re-adds all XTypes TypeObjects of the IDL file to the
# TypeObjectFactory, about 12 us and several heap allocations per message constructed. This
# rewrites each such call into a function-local static (C++11 "magic static": thread safe,
# runs once per process), so constructing a message costs what its members cost. The factory
# content is unchanged: the first construction still registers everything.
# Fails the build if a listed file has no such call (a new fastddsgen would be noticed).
foreach(f IN LISTS FILES)
  file(READ "${f}" text)
  string(REGEX MATCHALL "\n    register[A-Za-z0-9_]+Types\\(\\);" calls "${text}")
  if(NOT calls)
    if(text MATCHES "uuv_types_registered")
      continue()  # already processed (the command re-ran on unchanged output)
    endif()
    message(FATAL_ERROR "UuvIdlRegisterOnce: no register*Types() call in ${f}")
  endif()
  string(REGEX REPLACE
    "\n    (register[A-Za-z0-9_]+Types)\\(\\);"
    "\n    static const bool uuv_types_registered = (\\1(), true);  // once (cmake/UuvIdlRegisterOnce.cmake)\n    (void)uuv_types_registered;"
    text "${text}")
  file(WRITE "${f}" "${text}")
endforeach()
