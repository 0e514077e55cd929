# c_embed: the C API embedded in a minimal engine-like C program
# (C99, strict warnings), linked against the shared libgait_c.so.
if(NOT TARGET gait_c_shared)
  message(STATUS "c_embed: skipped, the C API (bindings_c/) is not built")
  return()
endif()
add_executable(c_embed c_embed.c)
set_target_properties(c_embed PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(c_embed PRIVATE -Wall -Wextra -pedantic -Werror)
target_link_libraries(c_embed PRIVATE gait_c_shared m)

if(GAIT_BUILD_TESTS)
  enable_testing()
  # The built-in walker: the program runs its loop to the end without a
  # failed Gait call.
  add_test(NAME c_api.c_embed COMMAND c_embed --seconds 20)
  set_tests_properties(c_api.c_embed PROPERTIES
    LABELS "c_api;samples" TIMEOUT 60
    PASS_REGULAR_EXPRESSION "alice completed [0-9]+ lap.* in [1-9][0-9]* footsteps.*bob restored from a [0-9]+-byte save")
  # A real clip (test data beside the project): both characters finish at
  # least one lap of their square.
  if(DEFINED ENV{GAIT_TEST_DATA})
    set(c_embed_data $ENV{GAIT_TEST_DATA})
  else()
    get_filename_component(c_embed_data ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)
  endif()
  add_test(NAME c_api.c_embed_real_clip
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:c_embed> -DDATA=${c_embed_data}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_with_clip.cmake)
  set_tests_properties(c_api.c_embed_real_clip PROPERTIES
    LABELS "c_api;samples" TIMEOUT 60 SKIP_REGULAR_EXPRESSION "SKIPPED:")
endif()
