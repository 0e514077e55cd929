# Benchmarks are separate from tests: run `cmake --build --preset default --target bench`
# (results go to build/<preset>/bench/*.json).
find_package(benchmark REQUIRED)
file(GLOB GAIT_BENCH_SOURCES CONFIGURE_DEPENDS *.cpp)
if(GAIT_BENCH_SOURCES)
  add_executable(gait_bench ${GAIT_BENCH_SOURCES})
  target_link_libraries(gait_bench PRIVATE gait_offline benchmark::benchmark gait_test_support)
  target_include_directories(gait_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  add_custom_target(bench
    COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/bench
    COMMAND $<TARGET_FILE:gait_bench> --benchmark_out=${PROJECT_BINARY_DIR}/bench/gait_bench.json --benchmark_out_format=json
    DEPENDS gait_bench USES_TERMINAL)
endif()
