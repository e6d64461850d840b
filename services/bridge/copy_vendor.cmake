# uPlot from npm (make deps) into the console's vendor/ directory; a missing one is not an
# error (the console then says it has no plot library: run `make deps`).
foreach(f uPlot.iife.min.js uPlot.min.css)
  if(EXISTS ${SRC}/${f})
    file(COPY ${SRC}/${f} DESTINATION ${DST})
  else()
    message(STATUS "uuv_bridge: ${SRC}/${f} missing (run make deps): the console has no plot")
  endif()
endforeach()
