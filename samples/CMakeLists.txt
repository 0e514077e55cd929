# Samples: walk_to_click (GLFW + Dear ImGui) and c_embed (the C API).
# walk_to_click skips itself, with a message, without GLFW, Dear ImGui
# or epoxy. The top level calls enable_testing() only after adding samples/, so
# without this line ctest never sees the tests below this folder.
if(GAIT_BUILD_TESTS)
  enable_testing()
endif()
add_subdirectory(walk_to_click)
add_subdirectory(c_embed)
