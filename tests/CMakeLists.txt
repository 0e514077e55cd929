include(GoogleTest)

# Shared test code (tests/test_support): where the real clips are, and the
# fixtures several tests and benchmarks build.
file(GLOB GAIT_TEST_SUPPORT_SOURCES CONFIGURE_DEPENDS test_support/*.cpp)
add_library(gait_test_support STATIC ${GAIT_TEST_SUPPORT_SOURCES})
target_link_libraries(gait_test_support PUBLIC gait_offline)
target_include_directories(gait_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${CMAKE_CURRENT_SOURCE_DIR}/test_support)
target_compile_definitions(gait_test_support PUBLIC
  GAIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GAIT_BINARY_DIR="${PROJECT_BINARY_DIR}"
  GAIT_CLI_PATH="$<TARGET_FILE:gait_cli>" GAIT_EXPECT_VERSION="${PROJECT_VERSION}")

file(GLOB GAIT_UNIT_TESTS CONFIGURE_DEPENDS unit/*.cpp)
add_executable(gait_unit_tests ${GAIT_UNIT_TESTS})
target_link_libraries(gait_unit_tests PRIVATE gait_offline gait_test_support GTest::gtest_main nlohmann_json::nlohmann_json)
gtest_discover_tests(gait_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

file(GLOB GAIT_INTEGRATION_TESTS CONFIGURE_DEPENDS integration/*.cpp)
if(GAIT_INTEGRATION_TESTS)
  add_executable(gait_integration_tests ${GAIT_INTEGRATION_TESTS})
  # tinygltf: the glTF variants tests write their inputs with it.
  target_link_libraries(gait_integration_tests PRIVATE gait_offline gait_test_support GTest::gtest_main nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF)
  add_dependencies(gait_integration_tests gait_cli)
  gtest_discover_tests(gait_integration_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration)
endif()

# Inputs that used to hang or take quadratic time: each test has a 120 s
# timeout, far above what it takes (a second or two), so a hang fails it.
file(GLOB GAIT_BOUNDS_TESTS CONFIGURE_DEPENDS bounds/*.cpp)
add_executable(gait_bounds_tests ${GAIT_BOUNDS_TESTS})
target_link_libraries(gait_bounds_tests PRIVATE gait_offline gait_test_support GTest::gtest_main nlohmann_json::nlohmann_json)
add_dependencies(gait_bounds_tests gait_cli)
gtest_discover_tests(gait_bounds_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS bounds TIMEOUT 120)

add_subdirectory(install)
add_subdirectory(gltf_validator)

if(GAIT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(GAIT_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

find_package(Python3 COMPONENTS Interpreter)
# Every ```c and ```cpp block of the API pages compiles (C99 and C++20).
if(Python3_Interpreter_FOUND)
  add_test(NAME docs.snippets
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_snippets.py
                   ${CMAKE_C_COMPILER} ${CMAKE_CXX_COMPILER}
                   "${PROJECT_SOURCE_DIR}/sdk/include;${PROJECT_SOURCE_DIR}/bindings_c/include"
                   ${PROJECT_BINARY_DIR}/test_tmp/doc_snippets
                   ${PROJECT_SOURCE_DIR}/docs/cpp-api.md ${PROJECT_SOURCE_DIR}/docs/c-api.md
                   ${PROJECT_SOURCE_DIR}/docs/engine-integration.md)
  set_tests_properties(docs.snippets PROPERTIES LABELS docs TIMEOUT 300)
endif()

# README command one's main job, end to end.
if(Python3_Interpreter_FOUND)
  add_test(NAME demo.end_to_end
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/demo/check_demo.py
                   $<TARGET_FILE:gait_cli> ${PROJECT_BINARY_DIR}/test_tmp/demo_out)
  set_tests_properties(demo.end_to_end PROPERTIES LABELS demo TIMEOUT 600)
endif()
