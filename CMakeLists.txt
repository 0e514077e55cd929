cmake_minimum_required(VERSION 3.25)
project(gait VERSION 0.5.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(GAIT_BUILD_TESTS "Build the tests" ON)
option(GAIT_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(GAIT_BUILD_SAMPLES "Build the samples (the window sample needs GLFW and Dear ImGui)" ON)
option(GAIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GAIT_BUILD_FUZZERS "Build the fuzz harnesses (libFuzzer with clang, corpus replay otherwise) and the error catalogue" OFF)

if(GAIT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(glm REQUIRED)
find_package(flann REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(sdk)
add_subdirectory(bindings_c)

if(GAIT_BUILD_SAMPLES)
  add_subdirectory(samples)
endif()

if(GAIT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# Install rules and the find_package(gait) / pkg-config packages.
include(cmake/GaitInstall.cmake)
