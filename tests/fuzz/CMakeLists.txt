# Fuzz harnesses, their seed corpora and the catalogue of malformed inputs.
#
# With clang the harnesses are libFuzzer binaries (-fsanitize=fuzzer, plus
# address,undefined unless GAIT_SANITIZE already adds them). For coverage to
# guide the fuzzer through the SDK, the SDK itself must be compiled with
# -fsanitize=fuzzer-no-link: scripts/fuzz.sh and scripts/sanitizers.sh
# configure that (CMAKE_CXX_FLAGS). With any other compiler each harness is
# built with a replay main (replay_main.cpp) that runs the seed corpus once.
#
# Targets:
#   gait_fuzz_bvh, gait_fuzz_gltf, gait_fuzz_gltf_files (import_gltf from a
#   folder, with the file-access oracle), gait_fuzz_path_json (the path file
#   of gait follow), gait_fuzz_asset, gait_fuzz_controller (C API),
#   gait_fuzz_controller_cpp (the same inputs through the C++ Controller)
#   gait_make_fuzz_seeds / gait_fuzz_seeds  writes seeds/ in this build dir
#   gait_error_catalogue                    prints docs/fuzz-findings.md
# Tests (label "fuzz"): each harness replays its seeds; docs/fuzz-findings.md is
# what gait_error_catalogue prints.

set(GAIT_FUZZ_SEED_DIR ${CMAKE_CURRENT_BINARY_DIR}/seeds)
set(GAIT_FUZZ_DATA_DIR ${PROJECT_SOURCE_DIR}/../shared/data)
if(DEFINED ENV{GAIT_TEST_DATA})
  set(GAIT_FUZZ_DATA_DIR $ENV{GAIT_TEST_DATA})
endif()

if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(GAIT_FUZZ_ENGINE libfuzzer)
  if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
    message(WARNING "GAIT_BUILD_FUZZERS: the SDK is not compiled with -fsanitize=fuzzer-no-link, "
                    "so the fuzzers only see coverage of the harnesses; use scripts/fuzz.sh")
  endif()
else()
  set(GAIT_FUZZ_ENGINE replay)
endif()
message(STATUS "Gait fuzz harnesses: ${GAIT_FUZZ_ENGINE}")

# ---- seeds ----------------------------------------------------------------
add_executable(gait_make_fuzz_seeds make_fuzz_seeds.cpp)
target_link_libraries(gait_make_fuzz_seeds PRIVATE gait_offline)
add_custom_command(
  OUTPUT ${GAIT_FUZZ_SEED_DIR}/controller.gait
  COMMAND gait_make_fuzz_seeds ${GAIT_FUZZ_SEED_DIR} ${PROJECT_SOURCE_DIR} ${GAIT_FUZZ_DATA_DIR}
  DEPENDS gait_make_fuzz_seeds ${PROJECT_SOURCE_DIR}/tests/data/asset_v2_small.gait
  COMMENT "Writing the fuzz seed corpora to ${GAIT_FUZZ_SEED_DIR}")
add_custom_target(gait_fuzz_seeds ALL DEPENDS ${GAIT_FUZZ_SEED_DIR}/controller.gait)

# ---- harnesses --------------------------------------------------------------
# gait_add_fuzzer(<target> <seed kind> <library> <sources>...)
function(gait_add_fuzzer name seeds lib)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${lib})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/sdk/include)
  target_compile_definitions(${name} PRIVATE
    GAIT_FUZZ_DEFAULT_ASSET="${GAIT_FUZZ_SEED_DIR}/controller.gait")
  if(GAIT_FUZZ_ENGINE STREQUAL "libfuzzer")
    set(flags -fsanitize=fuzzer)
    if(NOT GAIT_SANITIZE)
      list(APPEND flags -fsanitize=address,undefined -fno-sanitize-recover=undefined)
    endif()
    target_compile_options(${name} PRIVATE ${flags})
    target_link_options(${name} PRIVATE ${flags})
    # -runs=0: execute every seed once, then stop.
    add_test(NAME ${name}_seeds COMMAND ${name} -runs=0 ${GAIT_FUZZ_SEED_DIR}/${seeds})
  else()
    target_sources(${name} PRIVATE replay_main.cpp)
    add_test(NAME ${name}_seeds COMMAND ${name} ${GAIT_FUZZ_SEED_DIR}/${seeds})
  endif()
  add_dependencies(${name} gait_fuzz_seeds)
  set_tests_properties(${name}_seeds PROPERTIES LABELS fuzz TIMEOUT 600)
endfunction()

gait_add_fuzzer(gait_fuzz_bvh bvh gait_offline fuzz_bvh.cpp)
gait_add_fuzzer(gait_fuzz_gltf gltf gait_offline fuzz_gltf.cpp)
# import_gltf() from a fixture folder: the file-access oracle.
gait_add_fuzzer(gait_fuzz_gltf_files gltf_files gait_offline fuzz_gltf_files.cpp)
gait_add_fuzzer(gait_fuzz_path_json path_json gait_offline fuzz_path_json.cpp)
gait_add_fuzzer(gait_fuzz_asset asset gait_offline fuzz_asset.cpp)
# The controller through the C API (bindings_c, the static library, which
# holds the SDK objects too); the same inputs through the C++ API.
gait_add_fuzzer(gait_fuzz_controller controller gait_c_static fuzz_controller_c.cpp)
gait_add_fuzzer(gait_fuzz_controller_cpp controller gait_offline fuzz_controller_cpp.cpp)

# ---- error catalogue --------------------------------------------------------
add_executable(gait_error_catalogue error_catalogue.cpp)
target_link_libraries(gait_error_catalogue PRIVATE gait_offline nlohmann_json::nlohmann_json)
target_compile_definitions(gait_error_catalogue PRIVATE GAIT_CATALOGUE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME gait_error_catalogue_is_current
  COMMAND ${CMAKE_COMMAND} -DCATALOGUE=$<TARGET_FILE:gait_error_catalogue>
          -DDOC=${PROJECT_SOURCE_DIR}/docs/fuzz-findings.md -DOUT=${CMAKE_CURRENT_BINARY_DIR}/fuzz-findings.md
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_catalogue.cmake)
set_tests_properties(gait_error_catalogue_is_current PROPERTIES LABELS fuzz)
