// The walk_to_click window: GLFW + OpenGL 3.3 core + Dear ImGui around a
// WalkSession. Input, the main loop, the panel and the overlays.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "camera.h"
#include "renderer.h"
#include "script.h"
#include "walk_session.h"

namespace gait::sample {

struct Overlays {
  bool phase = true;      // each foot's phase, as a coloured ring under it
  bool locks = true;      // lock points of planted feet
  bool ik = true;         // IK goals: the ankle positions after repair
  bool capsules = false;  // leg collision capsules
  bool path = true;       // the path, the waypoints and the trail
  bool footprints = true; // the last footsteps (plant events), per side
  bool params = true;     // the chosen deformation parameters
  bool quality = true;    // the current quality
  bool region = true;     // the valid-region slice with the current point
  bool shadow = true;     // planar shadows
  bool skeleton = false;  // bones, through the body
  // Sets one by its script/CLI name ("all" sets every one); false if unknown.
  bool set(const std::string& name, bool on);
};

struct AppOptions {
  LoadRequest load;             // the first character
  float min_quality = 0.0f;     // every valid sample (ParamIndexOptions' default)
  float speed = 1.2f;           // m/s, the follower's cruise (maximum) speed
  std::optional<float> facing;  // rad; fixed facing, or along the path
  float time_scale = 1.0f;
  std::string script;           // click script file
  std::string screenshot;       // PNG written at exit
  int frames = 0;               // quit after this many frames once ready; 0 = never
  std::string state_out;        // JSON written each second and at exit
  float fixed_dt = 0.0f;        // s per frame; 0 = the wall clock
  int width = 1280, height = 720;
  Overlays overlays;
  std::optional<Vec3> camera;   // yaw, pitch (rad), distance (m)
  bool follow_camera = false;
  bool hide_panel = false;
  int msaa = 4;                 // multisample count of the window (0 = off)
};

// Right edge of the control panel (window pixels).
inline constexpr float kPanelRight = 338.0f;

class App {
 public:
  explicit App(AppOptions options) : options_(std::move(options)) {}
  ~App();
  // Opens the window, runs until it closes (or --frames, or a script's
  // quit), writes the final screenshot and state. Returns the exit code.
  int run();

 private:
  struct PendingClick {
    float x, y;  // window pixels
    bool shift;
  };
  Status open_window();
  void close_window();
  void begin_load(const LoadRequest& request);
  void poll_loader();
  void handle_clicks();
  void run_script();
  void update_camera_follow(float dt);
  void draw_scene();
  void draw_character();
  void draw_overlays_3d();
  void draw_labels();
  void draw_panel();
  void draw_hud();
  void draw_region();
  Status write_screenshot(const std::string& path);
  void write_state(bool force);
  Status click_world(Vec2 ground, bool append);
  std::optional<Vec2> pick(float x, float y) const;
  void upload_maps();
  std::vector<Transform> world_joints() const;
  // Window callbacks (the ImGui backend chains to these).
  static void on_mouse_button(GLFWwindow* w, int button, int action, int mods);
  static void on_cursor(GLFWwindow* w, double x, double y);
  static void on_scroll(GLFWwindow* w, double dx, double dy);
  static void on_key(GLFWwindow* w, int key, int scancode, int action, int mods);

  AppOptions options_;
  GLFWwindow* window_ = nullptr;
  bool imgui_ready_ = false;
  Renderer renderer_;
  OrbitCamera camera_;
  Overlays overlays_;
  BackgroundLoader loader_;
  WalkSession session_;
  std::shared_ptr<const LoadedCharacter> loaded_;
  ScriptPlayer script_;
  std::vector<PendingClick> clicks_;
  std::vector<std::string> screenshot_requests_;
  // Input state.
  double cursor_x_ = 0.0, cursor_y_ = 0.0;
  bool orbiting_ = false, panning_ = false;
  // Clock: seconds since the character became ready, advanced by each
  // frame's dt (unscaled, also when paused); script times use it.
  float clock_ = 0.0f;
  float sim_time_ = 0.0f;  // the character's own time (scaled, paused)
  int ready_frames_ = 0;
  double ready_wall_ = 0.0;  // wall seconds of those frames
  double last_wall_ = 0.0;
  double last_state_write_ = -1e9;
  bool state_dirty_ = true;
  bool quit_ = false;
  // Panel state.
  std::string path_field_;
  std::string error_;
  float min_quality_ = 0.0f;
  float speed_ = 1.2f;
  bool fixed_facing_ = false;
  float facing_deg_ = 0.0f;
  // Facing a point while walking: the ground under the mouse while L is
  // held, or a script's `face` point. The follower's facing is set toward
  // it each frame, and given back to the panel's choice when it ends.
  bool face_mouse_ = false;
  std::optional<Vec2> face_point_;
  bool facing_overridden_ = false;
  void update_face_target();
  float time_scale_ = 1.0f;
  bool paused_ = false;
  bool step_once_ = false;
  bool follow_camera_ = false;
  int map_choice_ = 0;
  std::vector<GLuint> map_textures_;
  // Window rectangles of the ImGui windows this frame (x0, y0, x1, y1), so
  // tools can avoid clicking on them.
  std::vector<Vec4> ui_rects_;
  bool was_arrived_ = true;
};

}  // namespace gait::sample
