# The C API: include/gait.h over the C++ SDK, built two ways:
#   gait_c_shared  libgait_c.so  exports only the gait_* functions (version
#                  script + --exclude-libs: the static SDK libraries inside it
#                  stay hidden);
#   gait_c_static  libgait_c.a   self-contained: the C layer and the objects
#                  of the SDK libraries in one archive; a program links it
#                  with -lflann_cpp -ltinygltf -lstdc++ -lm -lpthread.
set(GAIT_C_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include)
set(GAIT_C_CXX_WARNINGS -Wall -Wextra -Wno-missing-field-initializers)

# The C layer, compiled once for both libraries. Hidden by default: only
# what gait.h marks GAIT_API is visible.
add_library(gait_c_objects OBJECT src/gait_c.cpp)
target_include_directories(gait_c_objects PUBLIC $<BUILD_INTERFACE:${GAIT_C_INCLUDE_DIR}>)
target_link_libraries(gait_c_objects PRIVATE gait_offline)
target_compile_definitions(gait_c_objects PRIVATE GAIT_C_BUILDING_SHARED)
target_compile_options(gait_c_objects PRIVATE ${GAIT_C_CXX_WARNINGS})
set_target_properties(gait_c_objects PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  POSITION_INDEPENDENT_CODE ON)

# ---- libgait_c.so -------------------------------------------------------
set(GAIT_C_VERSION_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/gait_c.map)
add_library(gait_c_shared SHARED $<TARGET_OBJECTS:gait_c_objects>)
add_library(gait::c ALIAS gait_c_shared)
target_include_directories(gait_c_shared PUBLIC $<BUILD_INTERFACE:${GAIT_C_INCLUDE_DIR}>)
target_link_libraries(gait_c_shared PRIVATE gait_offline)
target_link_options(gait_c_shared PRIVATE
  "LINKER:--version-script=${GAIT_C_VERSION_SCRIPT}"
  "LINKER:--exclude-libs,ALL"
  "LINKER:--no-undefined")
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(GAIT_C_SOVERSION "0.${PROJECT_VERSION_MINOR}")
else()
  set(GAIT_C_SOVERSION "${PROJECT_VERSION_MAJOR}")
endif()
set_target_properties(gait_c_shared PROPERTIES
  OUTPUT_NAME gait_c
  VERSION ${PROJECT_VERSION}
  # While the major version is 0 a minor version may change a struct's
  # layout (gait_sample grew in 0.4, gait_foot_state in 0.5), so the
  # soname carries it: a program built against 0.4 does not load 0.5 and
  # read past its buffers.
  SOVERSION ${GAIT_C_SOVERSION}
  LINK_DEPENDS ${GAIT_C_VERSION_SCRIPT}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

# ---- libgait_c.a --------------------------------------------------------
# One archive with the C layer and the objects of the SDK libraries, so an
# engine needs only this file and gait.h (plus -lflann_cpp -ltinygltf
# -lstdc++ -lm -lpthread).
add_library(gait_c_static STATIC
  $<TARGET_OBJECTS:gait_c_objects>
  $<TARGET_OBJECTS:gait_offline>
  $<TARGET_OBJECTS:gait_runtime>
  $<TARGET_OBJECTS:gait_core>)
add_library(gait::c_static ALIAS gait_c_static)
target_include_directories(gait_c_static PUBLIC $<BUILD_INTERFACE:${GAIT_C_INCLUDE_DIR}>)
# What the SDK objects inside need; the archive holds C++, so C programs
# that link it are linked by the C++ driver.
target_link_libraries(gait_c_static PUBLIC flann::flann_cpp TinyGLTF::TinyGLTF Threads::Threads)
set_target_properties(gait_c_static PROPERTIES OUTPUT_NAME gait_c LINKER_LANGUAGE CXX)

# ---- tests ----------------------------------------------------------------
if(GAIT_BUILD_TESTS)
  enable_testing()
  # The C tests are C99 and strict: what an engine's C code would compile.
  set(GAIT_C_STRICT -Wall -Wextra -pedantic -Werror)
  function(gait_c_strict target)
    set_target_properties(${target} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
    target_compile_options(${target} PRIVATE ${GAIT_C_STRICT})
  endfunction()

  # Test data beside the project (GAIT_TEST_DATA overrides); the suite skips
  # the glTF/BVH bakes without it, except under CI=true.
  if(DEFINED ENV{GAIT_TEST_DATA})
    set(GAIT_C_TEST_DATA $ENV{GAIT_TEST_DATA})
  else()
    get_filename_component(GAIT_C_TEST_DATA ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)
  endif()
  set(GAIT_C_TEST_TMP ${CMAKE_CURRENT_BINARY_DIR}/test_tmp)
  file(MAKE_DIRECTORY ${GAIT_C_TEST_TMP})

  # A C test program against the shared library, with the shared harness
  # (tests/c_test_support.c), the test data path and a scratch folder of its
  # own under test_tmp/ (the programs run in parallel).
  function(gait_c_test_program target source)
    add_executable(${target} ${source} tests/c_test_support.c)
    gait_c_strict(${target})
    target_link_libraries(${target} PRIVATE gait_c_shared m)
    file(MAKE_DIRECTORY ${GAIT_C_TEST_TMP}/${target})
    target_compile_definitions(${target} PRIVATE
      GAIT_C_TEST_TMP="${GAIT_C_TEST_TMP}/${target}"
      GAIT_C_TEST_DATA="${GAIT_C_TEST_DATA}"
      GAIT_C_FROZEN_ASSET="${PROJECT_SOURCE_DIR}/tests/data/asset_v2_small.gait"
      GAIT_C_EXPECT_MAJOR=${PROJECT_VERSION_MAJOR}
      GAIT_C_EXPECT_MINOR=${PROJECT_VERSION_MINOR}
      GAIT_C_EXPECT_PATCH=${PROJECT_VERSION_PATCH})
  endfunction()

  # The whole flow and every error path, one program per area, each on the
  # built-in walker baked once: c_api.suite.asset, .envelope, .controller,
  # .path_follower, .errors, .engine (root motion, events, state, memory, batches).
  set(GAIT_C_SUITE_TESTS "")
  foreach(area asset envelope controller path_follower errors engine)
    gait_c_test_program(gait_c_api_${area}_tests tests/c_api_${area}_test.c)
    add_test(NAME c_api.suite.${area} COMMAND gait_c_api_${area}_tests)
    list(APPEND GAIT_C_SUITE_TESTS c_api.suite.${area})
  endforeach()

  # One asset, controllers ticked on several threads at once (pthreads).
  gait_c_test_program(gait_c_api_threads_test tests/c_api_threads_test.c)
  target_link_libraries(gait_c_api_threads_test PRIVATE Threads::Threads)
  add_test(NAME c_api.threads COMMAND gait_c_api_threads_test)

  # gait.h compiles as C++ (C++11, pedantic) too.
  add_executable(gait_c_api_cxx_header_test tests/cxx_header_test.cpp)
  set_target_properties(gait_c_api_cxx_header_test PROPERTIES CXX_STANDARD 11 CXX_EXTENSIONS OFF)
  target_compile_options(gait_c_api_cxx_header_test PRIVATE -Wall -Wextra -pedantic -Werror)
  target_link_libraries(gait_c_api_cxx_header_test PRIVATE gait_c_shared)
  add_test(NAME c_api.cxx_header COMMAND gait_c_api_cxx_header_test)

  # libgait_c.so exports the gait_* functions of gait.h and nothing else.
  add_test(NAME c_api.exports
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIB=$<TARGET_FILE:gait_c_shared>
            -DHEADER=${GAIT_C_INCLUDE_DIR}/gait.h -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_exports.cmake)

  # A second real client: Python's ctypes on the shared library (system
  # python3, standard library only).
  find_program(GAIT_C_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT GAIT_C_PYTHON3)
    find_program(GAIT_C_PYTHON3 NAMES python3)
  endif()
  if(GAIT_C_PYTHON3)
    add_test(NAME c_api.python_ctypes
      COMMAND ${GAIT_C_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_ctypes.py
              $<TARGET_FILE:gait_c_shared>)
    if(GAIT_SANITIZE)
      # An instrumented library in an uninstrumented python: the sanitizer
      # runtime has to come first; python's own allocations are not ours.
      execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libasan.so
                      OUTPUT_VARIABLE GAIT_C_LIBASAN OUTPUT_STRIP_TRAILING_WHITESPACE)
      set_tests_properties(c_api.python_ctypes PROPERTIES ENVIRONMENT
        "LD_PRELOAD=${GAIT_C_LIBASAN};ASAN_OPTIONS=detect_leaks=0")
    endif()
  else()
    message(WARNING "python3 not found: the ctypes test of the C API is not registered")
  endif()

  # docs/c-api.md's example is examples/doc_example.c verbatim; it builds
  # against libgait_c.a and runs.
  add_executable(gait_c_doc_example examples/doc_example.c)
  gait_c_strict(gait_c_doc_example)
  target_link_libraries(gait_c_doc_example PRIVATE gait_c_static)
  add_test(NAME c_api.doc_example COMMAND gait_c_doc_example)
  add_test(NAME c_api.doc_matches_example
    COMMAND ${CMAKE_COMMAND} -DDOC=${PROJECT_SOURCE_DIR}/docs/c-api.md
            -DEXAMPLE=${CMAKE_CURRENT_SOURCE_DIR}/examples/doc_example.c
            -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_doc_example.cmake)
  # The link line the doc gives for libgait_c.a works as written, outside
  # CMake.
  set(GAIT_C_EXTRA_LINK_FLAGS "")
  if(GAIT_SANITIZE)
    set(GAIT_C_EXTRA_LINK_FLAGS "-fsanitize=address,undefined")
  endif()
  add_test(NAME c_api.static_link_line
    COMMAND ${CMAKE_COMMAND} -DCC=${CMAKE_C_COMPILER} -DINCLUDE=${GAIT_C_INCLUDE_DIR}
            "-DEXTRA_FLAGS=${GAIT_C_EXTRA_LINK_FLAGS}"
            -DARCHIVE=$<TARGET_FILE:gait_c_static>
            -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/examples/doc_example.c
            -DOUT=${GAIT_C_TEST_TMP}/doc_example_cmdline
            -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_static_link.cmake)

  set_tests_properties(${GAIT_C_SUITE_TESTS} c_api.threads c_api.cxx_header c_api.exports
                       c_api.doc_example c_api.doc_matches_example c_api.static_link_line
                       PROPERTIES LABELS c_api TIMEOUT 120)
  if(GAIT_C_PYTHON3)
    set_tests_properties(c_api.python_ctypes PROPERTIES LABELS c_api TIMEOUT 120)
  endif()
endif()
