# cmake -DCC=cc -DINCLUDE=bindings_c/include -DARCHIVE=libgait_c.a -DSOURCE=x.c -DOUT=x -P check_static_link.cmake
# Builds SOURCE against libgait_c.a with the plain compiler and the link
# line docs/c-api.md gives, outside CMake: the archive is self-contained
# apart from the system libraries named there. EXTRA_FLAGS (optional) adds
# the sanitizer flags of a GAIT_SANITIZE build.
cmake_minimum_required(VERSION 3.25)
foreach(var CC INCLUDE ARCHIVE SOURCE OUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "check_static_link.cmake: -D${var}=... is required")
  endif()
endforeach()
execute_process(
  COMMAND "${CC}" -std=c99 -Wall -Wextra -pedantic -Werror "-I${INCLUDE}" "${SOURCE}" "${ARCHIVE}"
          -lflann_cpp -ltinygltf -lstdc++ -lm -lpthread ${EXTRA_FLAGS} -o "${OUT}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "linking ${SOURCE} against ${ARCHIVE} failed (${rc}):\n${out}${err}")
endif()
if(NOT EXISTS "${OUT}")
  message(FATAL_ERROR "${OUT} was not written")
endif()
message(STATUS "${SOURCE} links against ${ARCHIVE} with the documented flags")
