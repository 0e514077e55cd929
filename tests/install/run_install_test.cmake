# The test package.install (cmake -P): install Gait's current build tree into
# a temporary prefix, then configure, build and run the consumer project
# (consumer/) against that prefix only.
#
# -D inputs: GAIT_BINARY_DIR (the build tree to install), WORK_DIR (scratch,
# wiped first), CONSUMER_SOURCE_DIR, GENERATOR, C_COMPILER, CXX_COMPILER,
# BUILD_TYPE, EXPECT_C (ON if the C API targets exist), LINKER_FLAGS (e.g. the
# sanitizer flags the static libraries were built with).
cmake_minimum_required(VERSION 3.25)

foreach(var GAIT_BINARY_DIR WORK_DIR CONSUMER_SOURCE_DIR GENERATOR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_install_test.cmake: -D${var}=... is required")
  endif()
endforeach()

# Runs a command, echoing it; stops the test with its output on failure.
function(run step)
  string(JOIN " " shown ${ARGN})
  message(STATUS "[${step}] ${shown}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "[${step}] failed (${rc}):\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix "${WORK_DIR}/prefix")
set(consumer_build "${WORK_DIR}/consumer-build")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

# 1. Install the build tree (which ctest runs after the build) elsewhere.
run(install "${CMAKE_COMMAND}" --install "${GAIT_BINARY_DIR}" --prefix "${prefix}")

# Where the package landed (lib, lib64 or lib/<multiarch>, by GNUInstallDirs).
file(GLOB_RECURSE config_file "${prefix}/*/gaitConfig.cmake")
if(NOT config_file)
  message(FATAL_ERROR "no gaitConfig.cmake under ${prefix}")
endif()
list(GET config_file 0 config_file)
get_filename_component(cmake_dir "${config_file}" DIRECTORY)   # <libdir>/cmake/gait
get_filename_component(libdir "${cmake_dir}/../.." ABSOLUTE)

set(expected
  "${prefix}/include/gait/core/math.h"
  "${prefix}/include/gait/runtime/controller.h"
  "${prefix}/include/gait/offline/quality_report.h"
  "${libdir}/libgait_core.a" "${libdir}/libgait_runtime.a" "${libdir}/libgait_offline.a"
  "${prefix}/bin/gait"
  "${cmake_dir}/gaitConfigVersion.cmake" "${cmake_dir}/gaitTargets.cmake")
if(EXPECT_C)
  list(APPEND expected "${prefix}/include/gait.h" "${libdir}/libgait_c.so" "${libdir}/libgait_c.a"
       "${libdir}/pkgconfig/gait.pc")
endif()
foreach(f IN LISTS expected)
  if(NOT EXISTS "${f}")
    message(FATAL_ERROR "the install did not produce ${f}")
  endif()
endforeach()
list(LENGTH expected n)
message(STATUS "[install] ${n} expected files present under ${prefix}")

# The installed program runs (it links only system shared libraries).
run(gait-help "${prefix}/bin/gait" --help)

# 2. Configure the consumer against the prefix only: no package registry, and
# pkg-config sees the prefix first.
set(ENV{PKG_CONFIG_PATH} "${libdir}/pkgconfig")
set(configure_args
  -S "${CONSUMER_SOURCE_DIR}" -B "${consumer_build}" -G "${GENERATOR}"
  "-DCMAKE_PREFIX_PATH=${prefix}"
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
  -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF
  "-DGAIT_EXPECT_C=${EXPECT_C}")
if(C_COMPILER)
  list(APPEND configure_args "-DCMAKE_C_COMPILER=${C_COMPILER}")
endif()
if(CXX_COMPILER)
  list(APPEND configure_args "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
endif()
if(BUILD_TYPE)
  list(APPEND configure_args "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}")
endif()
if(LINKER_FLAGS)
  list(APPEND configure_args "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}")
endif()
run(configure "${CMAKE_COMMAND}" ${configure_args})
message(STATUS "${run_output}")
# The package must have come from the prefix, not from Gait's build tree.
file(STRINGS "${consumer_build}/CMakeCache.txt" gait_dir_line REGEX "^gait_DIR:")
string(REGEX REPLACE "^gait_DIR:[A-Z]+=" "" gait_dir "${gait_dir_line}")
file(REAL_PATH "${gait_dir}" gait_dir)
file(REAL_PATH "${cmake_dir}" cmake_dir_real)
if(NOT gait_dir STREQUAL cmake_dir_real)
  message(FATAL_ERROR "the consumer found gait in '${gait_dir}', not in the prefix '${cmake_dir_real}'")
endif()

# 3. Build and run it.
run(build "${CMAKE_COMMAND}" --build "${consumer_build}" -j 2)

set(programs consumer_cpp)
if(EXPECT_C)
  list(APPEND programs consumer_c consumer_c_static consumer_c_pkgconfig)
endif()
foreach(p IN LISTS programs)
  run(${p} "${consumer_build}/${p}")
  message(STATUS "${run_output}")
  if(NOT run_output MATCHES "OK\n$")
    message(FATAL_ERROR "[${p}] did not report OK")
  endif()
endforeach()
if(NOT EXPECT_C)
  message(STATUS "the C API is not built (no target gait_c_shared/gait_c_static): C consumers not tested")
endif()
list(LENGTH programs n)
message(STATUS "package.install: ${n} consumer programs built against ${prefix} and passed")
