# walk_to_click: the click-to-walk sample. Needs GLFW 3.3, Dear
# ImGui (Debian's libimgui-dev, which has the GLFW and OpenGL 3 backends
# compiled into libimgui.a), libepoxy and stb; without them it is skipped and
# the rest of the project still configures.
find_package(glfw3 3.3 QUIET)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(GAIT_IMGUI QUIET IMPORTED_TARGET imgui)
  pkg_check_modules(GAIT_EPOXY QUIET IMPORTED_TARGET epoxy)
endif()
if(NOT TARGET glfw OR NOT TARGET PkgConfig::GAIT_IMGUI OR NOT TARGET PkgConfig::GAIT_EPOXY)
  message(STATUS "walk_to_click: skipped (needs GLFW 3.3, Dear ImGui and libepoxy; "
                 "scripts/install-deps.sh installs them)")
  return()
endif()

# sdk/'s GAIT_WARNINGS is not visible from here.
set(WALK_TO_CLICK_WARNINGS -Wall -Wextra -Wno-missing-field-initializers)

# The script parser stands alone so it can be tested without a window.
add_library(walk_to_click_script STATIC script.cpp)
target_include_directories(walk_to_click_script PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(walk_to_click_script PUBLIC gait_core)
target_compile_options(walk_to_click_script PRIVATE ${WALK_TO_CLICK_WARNINGS})

add_executable(walk_to_click main.cpp app.cpp app_ui.cpp renderer.cpp walk_session.cpp)
set_target_properties(walk_to_click PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(walk_to_click PRIVATE
  walk_to_click_script gait_offline nlohmann_json::nlohmann_json CLI11::CLI11
  PkgConfig::GAIT_IMGUI glfw PkgConfig::GAIT_EPOXY ${CMAKE_DL_LIBS} Threads::Threads)
target_compile_options(walk_to_click PRIVATE ${WALK_TO_CLICK_WARNINGS})

# Tests (label "sample").
if(GAIT_BUILD_TESTS)
  find_package(Python3 COMPONENTS Interpreter QUIET)
  if(Python3_Interpreter_FOUND)
    # Starts the sample under a private Xvfb, clicks the ground with xdotool
    # and checks from --state-out that the character reached every target.
    # Exit 77 = skipped (no X server could be started, outside CI). With the
    # sample's default character, the built-in walker.
    add_test(NAME walk_to_click_xvfb
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/click_test.py
                     --exe $<TARGET_FILE:walk_to_click>
                     --out ${CMAKE_CURRENT_BINARY_DIR}/click_test)
    set_tests_properties(walk_to_click_xvfb PROPERTIES
      LABELS sample SKIP_RETURN_CODE 77 TIMEOUT 150 RUN_SERIAL TRUE)
    # The same with a skinned, textured glTF character from the test data
    # (skipped without ../shared/data, failed without it under CI=true).
    add_test(NAME walk_to_click_xvfb_gltf
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/click_test.py
                     --exe $<TARGET_FILE:walk_to_click>
                     --out ${CMAKE_CURRENT_BINARY_DIR}/click_test_gltf
                     --data-file gltf/CesiumMan.glb --source-dir ${PROJECT_SOURCE_DIR})
    set_tests_properties(walk_to_click_xvfb_gltf PROPERTIES
      LABELS sample SKIP_RETURN_CODE 77 TIMEOUT 150 RUN_SERIAL TRUE)
  endif()
  find_package(GTest QUIET)
  if(TARGET GTest::gtest_main)
    add_executable(walk_to_click_script_test script_test.cpp)
    target_link_libraries(walk_to_click_script_test PRIVATE walk_to_click_script GTest::gtest_main)
    add_test(NAME walk_to_click_script COMMAND walk_to_click_script_test)
    set_tests_properties(walk_to_click_script PROPERTIES LABELS sample)
    # The Load box's loader (walk_session.cpp needs no window).
    add_executable(walk_to_click_loader_test loader_test.cpp walk_session.cpp)
    target_link_libraries(walk_to_click_loader_test PRIVATE gait_offline nlohmann_json::nlohmann_json
                          Threads::Threads GTest::gtest_main)
    target_include_directories(walk_to_click_loader_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(walk_to_click_loader_test PRIVATE
      WALK_TO_CLICK_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/test_tmp")
    add_test(NAME walk_to_click_load_box COMMAND walk_to_click_loader_test)
    set_tests_properties(walk_to_click_load_box PROPERTIES LABELS sample)
  endif()
endif()
