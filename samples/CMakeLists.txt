# Samples: see issue 6.
add_subdirectory(walk_to_click)  # skips itself (with a message) without GLFW, Dear ImGui or epoxy
