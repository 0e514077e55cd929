# A project outside Gait that uses an installed Gait the way a customer would:
# find_package(gait) for C++ and C, and pkg-config for C. Configured, built and
# run by the test package.install (../run_install_test.cmake) against a
# temporary install prefix; it must not see Gait's source or build tree.
cmake_minimum_required(VERSION 3.25)
project(gait_install_consumer LANGUAGES C CXX)

option(GAIT_EXPECT_C "The installed Gait must provide the C API" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)

find_package(gait 0.5 REQUIRED CONFIG)
message(STATUS "consumer: gait ${gait_VERSION} from ${gait_DIR}")
foreach(t gait::core gait::runtime gait::offline)
  if(NOT TARGET ${t})
    message(FATAL_ERROR "consumer: the installed gait package has no target ${t}")
  endif()
endforeach()

# C++: analyze the built-in walker (offline) and walk its path (runtime).
add_executable(consumer_cpp consumer.cpp)
target_link_libraries(consumer_cpp PRIVATE gait::offline)

# Every installed public header, all in one translation unit, compiles with
# the exported include directories only: a header that includes one that was
# not installed fails here. (One unit, not one per header, keeps this test
# cheap; whether each header compiles alone is a question for the source tree.)
get_target_property(gait_include_dirs gait::core INTERFACE_INCLUDE_DIRECTORIES)
list(GET gait_include_dirs 0 gait_include_dir)
file(GLOB_RECURSE gait_headers RELATIVE "${gait_include_dir}" "${gait_include_dir}/gait/*.h")
list(LENGTH gait_headers gait_header_count)
if(gait_header_count EQUAL 0)
  message(FATAL_ERROR "consumer: no headers under ${gait_include_dir}/gait")
endif()
message(STATUS "consumer: ${gait_header_count} installed headers under ${gait_include_dir}/gait")
set(all_headers "")
foreach(h IN LISTS gait_headers)
  string(APPEND all_headers "#include <${h}>\n")
endforeach()
file(CONFIGURE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp" CONTENT "${all_headers}" @ONLY)
add_library(consumer_headers OBJECT "${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp")
target_link_libraries(consumer_headers PRIVATE gait::offline)

if(GAIT_EXPECT_C)
  find_package(gait 0.5 REQUIRED CONFIG COMPONENTS c c_static)

  # C against the shared library through the CMake package.
  add_executable(consumer_c consumer.c)
  target_link_libraries(consumer_c PRIVATE gait::c)

  # C against the static library (it brings the C++ runtime and FLANN/tinygltf).
  add_executable(consumer_c_static consumer.c)
  target_link_libraries(consumer_c_static PRIVATE gait::c_static)

  # C through pkg-config only, as a Makefile project would.
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(GAIT_PC REQUIRED IMPORTED_TARGET gait)
  message(STATUS "consumer: pkg-config gait ${GAIT_PC_VERSION}: ${GAIT_PC_LINK_LIBRARIES}")
  add_executable(consumer_c_pkgconfig consumer.c)
  target_link_libraries(consumer_c_pkgconfig PRIVATE PkgConfig::GAIT_PC)
endif()
