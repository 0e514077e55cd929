# Three layers; offline links runtime, runtime links core, never the reverse.
set(GAIT_WARNINGS -Wall -Wextra -Wno-missing-field-initializers)

file(GLOB GAIT_CORE_SOURCES CONFIGURE_DEPENDS src/core/*.cpp)
add_library(gait_core STATIC ${GAIT_CORE_SOURCES})
add_library(gait::core ALIAS gait_core)
target_include_directories(gait_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(gait_core PUBLIC glm::glm)
target_compile_features(gait_core PUBLIC cxx_std_20)
target_compile_options(gait_core PRIVATE ${GAIT_WARNINGS})

file(GLOB GAIT_RUNTIME_SOURCES CONFIGURE_DEPENDS src/runtime/*.cpp)
add_library(gait_runtime STATIC ${GAIT_RUNTIME_SOURCES})
add_library(gait::runtime ALIAS gait_runtime)
target_link_libraries(gait_runtime PUBLIC gait_core PRIVATE flann::flann_cpp Threads::Threads)
target_compile_options(gait_runtime PRIVATE ${GAIT_WARNINGS})

file(GLOB GAIT_OFFLINE_SOURCES CONFIGURE_DEPENDS src/offline/*.cpp)
add_library(gait_offline STATIC ${GAIT_OFFLINE_SOURCES})
add_library(gait::offline ALIAS gait_offline)
target_link_libraries(gait_offline PUBLIC gait_runtime
  PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json Threads::Threads)
target_compile_options(gait_offline PRIVATE ${GAIT_WARNINGS})

add_subdirectory(tools)
