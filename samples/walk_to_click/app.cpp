#include "app.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

// The screenshot writer; static, so no other copy of stb can clash with it.
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <stb/stb_image_write.h>

namespace gait::sample {

bool Overlays::set(const std::string& name, bool on) {
  const bool all = name == "all";
  bool known = all;
  auto one = [&](const char* n, bool* flag) {
    if (all || name == n) {
      *flag = on;
      known = true;
    }
  };
  one("phase", &phase);
  one("locks", &locks);
  one("ik", &ik);
  one("capsules", &capsules);
  one("path", &path);
  one("footprints", &footprints);
  one("params", &params);
  one("quality", &quality);
  one("region", &region);
  one("shadow", &shadow);
  one("skeleton", &skeleton);
  return known;
}

App::~App() { close_window(); }

Status App::open_window() {
  glfwSetErrorCallback([](int code, const char* text) {
    std::fprintf(stderr, "walk_to_click: GLFW error %d: %s\n", code, text);
  });
  if (!glfwInit()) return {StatusCode::kUnsupported, "cannot initialise GLFW (no display?)"};
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SAMPLES, options_.msaa);
  glfwWindowHint(GLFW_STENCIL_BITS, 8);
  window_ = glfwCreateWindow(options_.width, options_.height, "Gait walk_to_click", nullptr, nullptr);
  if (!window_) {
    // Some software stacks refuse multisampling; try without.
    glfwWindowHint(GLFW_SAMPLES, 0);
    window_ = glfwCreateWindow(options_.width, options_.height, "Gait walk_to_click", nullptr,
                               nullptr);
  }
  if (!window_) return {StatusCode::kUnsupported, "cannot create an OpenGL 3.3 core window"};
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(options_.fixed_dt > 0.0f ? 0 : 1);
  glfwSetWindowUserPointer(window_, this);
  // Ours first: the ImGui backend keeps them and calls them after its own.
  glfwSetMouseButtonCallback(window_, on_mouse_button);
  glfwSetCursorPosCallback(window_, on_cursor);
  glfwSetScrollCallback(window_, on_scroll);
  glfwSetKeyCallback(window_, on_key);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the layout is fixed; nothing to remember
  ImGui::StyleColorsDark();
  ImGuiStyle& style = ImGui::GetStyle();
  style.WindowRounding = 4.0f;
  style.FrameRounding = 3.0f;
  style.Colors[ImGuiCol_WindowBg].w = 0.92f;
  ImGui_ImplGlfw_InitForOpenGL(window_, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  imgui_ready_ = true;

  std::fprintf(stderr, "walk_to_click: OpenGL %s, %s\n",
               reinterpret_cast<const char*>(glGetString(GL_VERSION)),
               reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
  return renderer_.init();
}

void App::close_window() {
  if (imgui_ready_) {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    imgui_ready_ = false;
  }
  if (window_) {
    glfwDestroyWindow(window_);
    window_ = nullptr;
    glfwTerminate();
  }
}

void App::begin_load(const LoadRequest& request) {
  if (loader_.start(request)) {
    error_.clear();
    state_dirty_ = true;
  }
}

void App::poll_loader() {
  std::optional<Result<std::shared_ptr<const LoadedCharacter>>> r = loader_.take();
  if (!r) return;
  state_dirty_ = true;
  // Unattended runs (--frames, --script) end when the first load fails;
  // a user at the window can pick another file.
  const bool unattended = options_.frames > 0 || !options_.script.empty();
  if (!r->ok()) {
    error_ = r->status().to_string();
    std::fprintf(stderr, "walk_to_click: %s\n", error_.c_str());
    if (unattended && !session_.ready()) quit_ = true;
    return;
  }
  std::shared_ptr<const LoadedCharacter> loaded = r->value();
  SessionSettings s;
  s.min_quality = min_quality_;
  s.follower.speed = speed_;
  if (fixed_facing_) s.follower.facing = facing_deg_ * kPi / 180.0f;
  if (Status st = session_.start(loaded, s); !st.ok()) {
    error_ = st.to_string();
    std::fprintf(stderr, "walk_to_click: %s\n", error_.c_str());
    if (unattended && !session_.ready()) quit_ = true;
    return;
  }
  const Character& ch = loaded->character;
  Status mesh = renderer_.set_character_mesh(ch.mesh ? &*ch.mesh : nullptr,
                                             ch.skeleton.joint_count());
  if (!mesh.ok()) {
    // Draw the generated body instead, and say why.
    error_ = "mesh not drawn: " + mesh.to_string();
    std::fprintf(stderr, "walk_to_click: %s\n", error_.c_str());
    (void)renderer_.set_character_mesh(nullptr, ch.skeleton.joint_count());
  }
  loaded_ = loaded;
  upload_maps();
  std::fprintf(stderr,
               "walk_to_click: %s ready: %d joints, cycle %d frames at %.1f fps (%.2f m/s), "
               "%d samples (%d valid) baked, loaded in %.1f s\n",
               ch.source.c_str(), ch.skeleton.joint_count(), loaded->analysis.cycle.frame_count,
               loaded->analysis.cycle.fps, loaded->analysis.report.speed_mps,
               loaded->bake_stats.samples, loaded->bake_stats.valid, loaded->load_seconds);
  was_arrived_ = true;
}

void App::upload_maps() {
  if (!map_textures_.empty()) glDeleteTextures(static_cast<GLsizei>(map_textures_.size()),
                                               map_textures_.data());
  map_textures_.assign(loaded_->maps.size(), 0);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  for (size_t i = 0; i < loaded_->maps.size(); ++i) {
    const MapImage& m = loaded_->maps[i];
    glGenTextures(1, &map_textures_[i]);
    glBindTexture(GL_TEXTURE_2D, map_textures_[i]);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, m.width, m.height, 0, GL_RGB, GL_UNSIGNED_BYTE,
                 m.rgb.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  map_choice_ = 0;
}

std::optional<Vec2> App::pick(float x, float y) const {
  int w = 0, h = 0;
  glfwGetWindowSize(window_, &w, &h);
  if (w <= 0 || h <= 0) return std::nullopt;
  return camera_.pick_ground(x, y, static_cast<float>(w), static_cast<float>(h));
}

Status App::click_world(Vec2 ground, bool append) {
  if (!session_.ready()) return {StatusCode::kInvalidArgument, "not ready yet"};
  state_dirty_ = true;
  return session_.click(ground, append, clock_);
}

void App::handle_clicks() {
  const bool over_ui = ImGui::GetIO().WantCaptureMouse;
  for (const PendingClick& c : clicks_) {
    if (over_ui || !session_.ready()) continue;
    if (std::optional<Vec2> g = pick(c.x, c.y)) {
      if (Status st = click_world(*g, c.shift); !st.ok()) error_ = st.to_string();
    }
  }
  clicks_.clear();
}

void App::update_face_target() {
  if (!session_.ready()) return;
  std::optional<Vec2> at = face_point_;
  if (face_mouse_ && !ImGui::GetIO().WantCaptureMouse)
    at = pick(static_cast<float>(cursor_x_), static_cast<float>(cursor_y_));
  if (!at && !facing_overridden_) return;
  PathFollowerSettings f = session_.settings().follower;
  if (at) {
    // Toward the point; near it the direction is undefined, so keep the last.
    const Vec2 d = *at - session_.controller().position();
    if (glm::length(d) > 0.25f) f.facing = std::atan2(d.x, d.y);
    facing_overridden_ = true;
  } else {
    f.facing = fixed_facing_ ? std::optional<float>(facing_deg_ * kPi / 180.0f) : std::nullopt;
    facing_overridden_ = false;
  }
  state_dirty_ = true;
  session_.set_follower(f);
}

void App::run_script() {
  if (!session_.ready()) return;
  while (std::optional<ScriptCommand> c = script_.next_due(clock_)) {
    switch (c->op) {
      case ScriptOp::kClick:
      case ScriptOp::kShiftClick:
        if (Status st = click_world(c->a, c->op == ScriptOp::kShiftClick); !st.ok())
          error_ = st.to_string();
        break;
      case ScriptOp::kClickScreen:
      case ScriptOp::kShiftClickScreen:
        // Through the same picking as a mouse click (the panel does not
        // block scripted clicks).
        if (std::optional<Vec2> g = pick(c->a.x, c->a.y)) {
          if (Status st = click_world(*g, c->op == ScriptOp::kShiftClickScreen); !st.ok())
            error_ = st.to_string();
        } else {
          std::fprintf(stderr, "walk_to_click: script line %d: pixel (%g, %g) is not on the ground\n",
                       c->line, c->a.x, c->a.y);
        }
        break;
      case ScriptOp::kCamera:
        camera_.yaw = c->yaw;
        camera_.pitch = std::clamp(c->pitch, 0.05f, 1.5f);
        camera_.distance = c->distance;
        if (c->has_a) camera_.target = Vec3(c->a.x, camera_.target.y, c->a.y);
        break;
      case ScriptOp::kFollow: follow_camera_ = c->on; break;
      case ScriptOp::kOverlay: overlays_.set(c->name, c->on); break;
      case ScriptOp::kFacing:
        fixed_facing_ = c->on;
        if (c->on) facing_deg_ = c->value * 180.0f / kPi;
        {
          PathFollowerSettings f = session_.settings().follower;
          f.facing = fixed_facing_ ? std::optional<float>(c->value) : std::nullopt;
          session_.set_follower(f);
        }
        break;
      case ScriptOp::kFace:
        face_point_ = c->on ? std::optional<Vec2>(c->a) : std::nullopt;
        break;
      case ScriptOp::kSpeed: {
        speed_ = c->value;
        PathFollowerSettings f = session_.settings().follower;
        f.speed = speed_;
        session_.set_follower(f);
        break;
      }
      case ScriptOp::kScreenshot: screenshot_requests_.push_back(c->name); break;
      case ScriptOp::kQuit: quit_ = true; break;
    }
  }
}

void App::update_camera_follow(float dt) {
  if (!follow_camera_ || !session_.ready()) return;
  const Vec2 p = session_.controller().position();
  const float a = 1.0f - std::exp(-dt / 0.4f);
  camera_.target.x += (p.x - camera_.target.x) * a;
  camera_.target.z += (p.y - camera_.target.z) * a;
}

std::vector<Transform> App::world_joints() const {
  const Controller& c = session_.controller();
  const Transform root = c.root_transform();
  std::vector<Transform> out(c.model_pose().size());
  for (size_t j = 0; j < out.size(); ++j) out[j] = root * c.model_pose()[j];
  return out;
}

Status App::write_screenshot(const std::string& path) {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  if (w <= 0 || h <= 0) return {StatusCode::kInvalidArgument, "screenshot: the window has no size"};
  std::vector<uint8_t> px(static_cast<size_t>(w) * h * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, px.data());
  // GL's first row is the bottom one; PNG's is the top.
  std::vector<uint8_t> flipped(px.size());
  const size_t row = static_cast<size_t>(w) * 3;
  for (int y = 0; y < h; ++y)
    std::copy_n(px.data() + (h - 1 - y) * row, row, flipped.data() + y * row);
  const std::filesystem::path p(path);
  if (p.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(p.parent_path(), ec);
  }
  if (!stbi_write_png(path.c_str(), w, h, 3, flipped.data(), static_cast<int>(row)))
    return {StatusCode::kIoError, path + ": cannot write the screenshot"};
  std::fprintf(stderr, "walk_to_click: wrote %s (%dx%d)\n", path.c_str(), w, h);
  return Status::Ok();
}

void App::write_state(bool force) {
  if (options_.state_out.empty()) return;
  const double now = glfwGetTime();
  const bool due = session_.ready() ? false : now - last_state_write_ >= 1.0;
  if (!force && !due && !state_dirty_) return;
  nlohmann::json j;
  j["time"] = clock_;
  j["sim_time"] = sim_time_;
  j["frame"] = ready_frames_;
  j["ready"] = session_.ready();
  j["loading"] = loader_.busy();
  if (loader_.busy()) {
    j["stage"] = loader_.stage();
    j["progress"] = loader_.progress();
  }
  j["error"] = error_;
  j["paused"] = paused_;
  j["time_scale"] = time_scale_;
  if (session_.ready()) {
    j["source"] = loaded_->character.source;
    j["character"] = session_.state_json();
  }
  int wx = 0, wy = 0, ww = 0, wh = 0, fw = 0, fh = 0;
  glfwGetWindowPos(window_, &wx, &wy);
  glfwGetWindowSize(window_, &ww, &wh);
  glfwGetFramebufferSize(window_, &fw, &fh);
  j["window"] = {{"x", wx}, {"y", wy}, {"width", ww}, {"height", wh},
                 {"framebuffer_width", fw}, {"framebuffer_height", fh}};
  // Column-major, as GL takes it: clip = view_projection * (x, y, z, 1); a
  // window pixel is ((ndc.x + 1) / 2 * width, (1 - ndc.y) / 2 * height).
  const Mat4 vp = camera_.view_projection(static_cast<float>(ww) / std::max(wh, 1));
  nlohmann::json m = nlohmann::json::array();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m.push_back(vp[c][r]);
  const Vec3 eye = camera_.eye();
  j["camera"] = {{"view_projection", m},
                 {"eye", {eye.x, eye.y, eye.z}},
                 {"target", {camera_.target.x, camera_.target.y, camera_.target.z}},
                 {"yaw", camera_.yaw},
                 {"pitch", camera_.pitch},
                 {"distance", camera_.distance}};
  nlohmann::json rects = nlohmann::json::array();
  for (const Vec4& r : ui_rects_) rects.push_back({r.x, r.y, r.z, r.w});
  j["ui_rects"] = rects;
  // Written whole, then renamed: a reader never sees half a file.
  const std::string tmp = options_.state_out + ".tmp";
  {
    std::ofstream f(tmp);
    f << j.dump(1) << "\n";
    if (!f) {
      std::fprintf(stderr, "walk_to_click: cannot write %s\n", tmp.c_str());
      return;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, options_.state_out, ec);
  if (ec) std::fprintf(stderr, "walk_to_click: cannot write %s\n", options_.state_out.c_str());
  last_state_write_ = now;
  state_dirty_ = false;
}

int App::run() {
  overlays_ = options_.overlays;
  min_quality_ = options_.min_quality;
  speed_ = options_.speed;
  fixed_facing_ = options_.facing.has_value();
  facing_deg_ = options_.facing.value_or(0.0f) * 180.0f / kPi;
  time_scale_ = options_.time_scale;
  follow_camera_ = options_.follow_camera;
  if (options_.camera) {
    camera_.yaw = options_.camera->x;
    camera_.pitch = options_.camera->y;
    camera_.distance = options_.camera->z;
  }
  path_field_ = options_.load.path;
  if (!options_.script.empty()) {
    // Read before the window opens, so a bad script fails at once.
    Result<std::vector<ScriptCommand>> cmds = load_script(options_.script);
    if (!cmds.ok()) {
      std::fprintf(stderr, "walk_to_click: %s\n", cmds.status().to_string().c_str());
      return 2;
    }
    script_ = ScriptPlayer(std::move(cmds).value());
  }
  if (Status st = open_window(); !st.ok()) {
    std::fprintf(stderr, "walk_to_click: %s\n", st.to_string().c_str());
    return 2;
  }
  begin_load(options_.load);
  last_wall_ = glfwGetTime();
  int exit_code = 0;
  float last_state_clock = 0.0f;
  while (!glfwWindowShouldClose(window_) && !quit_) {
    glfwPollEvents();
    poll_loader();
    const double wall = glfwGetTime();
    const float wall_dt = static_cast<float>(wall - last_wall_);
    last_wall_ = wall;
    // Never let a stall (a slow frame, a dragged window) jump the walk.
    const float dt = options_.fixed_dt > 0.0f ? options_.fixed_dt : std::clamp(wall_dt, 0.0f, 0.1f);

    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    handle_clicks();
    run_script();
    update_face_target();
    if (session_.ready()) {
      float sim_dt = paused_ ? 0.0f : dt * time_scale_;
      if (paused_ && step_once_) sim_dt = 1.0f / 60.0f;
      step_once_ = false;
      if (Status st = session_.update(sim_dt, clock_ + dt); !st.ok()) error_ = st.to_string();
      sim_time_ += sim_dt;
      const bool arrived = session_.pending().empty();
      if (arrived != was_arrived_) state_dirty_ = true;
      was_arrived_ = arrived;
    }
    update_camera_follow(dt);
    {
      int ww = 0, wh = 0;
      glfwGetWindowSize(window_, &ww, &wh);
      camera_.shift_x = options_.hide_panel ? 0.0f : kPanelRight / std::max(ww, 1);
    }
    draw_scene();
    ui_rects_.clear();
    if (!options_.hide_panel) draw_panel();
    if (session_.ready()) {
      draw_labels();
      if (overlays_.params || overlays_.quality) draw_hud();
      if (overlays_.region) draw_region();
    }
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

    for (const std::string& s : screenshot_requests_)
      if (Status st = write_screenshot(s); !st.ok()) {
        std::fprintf(stderr, "walk_to_click: %s\n", st.to_string().c_str());
        exit_code = 1;
      }
    screenshot_requests_.clear();
    if (session_.ready()) {
      clock_ += dt;
      ready_wall_ += wall_dt;
      ++ready_frames_;
      if (clock_ - last_state_clock >= 1.0f) {
        state_dirty_ = true;
        last_state_clock = clock_;
      }
      if (options_.frames > 0 && ready_frames_ >= options_.frames) quit_ = true;
    }
    const bool last = quit_ || glfwWindowShouldClose(window_);
    if (last && !options_.screenshot.empty())
      if (Status st = write_screenshot(options_.screenshot); !st.ok()) {
        std::fprintf(stderr, "walk_to_click: %s\n", st.to_string().c_str());
        exit_code = 1;
      }
    write_state(last);
    glfwSwapBuffers(window_);
  }
  if (!error_.empty() && !session_.ready()) exit_code = 1;
  if (ready_frames_ > 0)
    std::fprintf(stderr, "walk_to_click: %d frames in %.1f s (%.1f ms a frame)\n", ready_frames_,
                 ready_wall_, 1000.0 * ready_wall_ / ready_frames_);
  close_window();
  return exit_code;
}

// ---------------------------------------------------------------------------
// Input

void App::on_mouse_button(GLFWwindow* w, int button, int action, int mods) {
  App* app = static_cast<App*>(glfwGetWindowUserPointer(w));
  const bool ui = app->imgui_ready_ && ImGui::GetIO().WantCaptureMouse;
  if (button == GLFW_MOUSE_BUTTON_LEFT && action == GLFW_PRESS) {
    // Judged after the next ImGui::NewFrame(), which knows whether the
    // cursor is over the panel at its new position.
    app->clicks_.push_back({static_cast<float>(app->cursor_x_), static_cast<float>(app->cursor_y_),
                            (mods & GLFW_MOD_SHIFT) != 0});
  } else if (button == GLFW_MOUSE_BUTTON_RIGHT) {
    app->orbiting_ = action == GLFW_PRESS && !ui;
  } else if (button == GLFW_MOUSE_BUTTON_MIDDLE) {
    app->panning_ = action == GLFW_PRESS && !ui;
  }
}

void App::on_cursor(GLFWwindow* w, double x, double y) {
  App* app = static_cast<App*>(glfwGetWindowUserPointer(w));
  const float dx = static_cast<float>(x - app->cursor_x_);
  const float dy = static_cast<float>(y - app->cursor_y_);
  app->cursor_x_ = x;
  app->cursor_y_ = y;
  if (app->orbiting_) app->camera_.orbit(-dx * 0.006f, dy * 0.006f);
  if (app->panning_) {
    int ww = 0, wh = 0;
    glfwGetWindowSize(w, &ww, &wh);
    app->camera_.pan(dx, dy, static_cast<float>(wh));
  }
}

void App::on_scroll(GLFWwindow* w, double, double dy) {
  App* app = static_cast<App*>(glfwGetWindowUserPointer(w));
  if (app->imgui_ready_ && ImGui::GetIO().WantCaptureMouse) return;
  app->camera_.zoom(std::pow(0.9f, static_cast<float>(dy)));
}

void App::on_key(GLFWwindow* w, int key, int, int action, int) {
  App* app = static_cast<App*>(glfwGetWindowUserPointer(w));
  // Held, not toggled: the chest faces the mouse while L is down.
  if (key == GLFW_KEY_L && action == GLFW_RELEASE) app->face_mouse_ = false;
  if (action != GLFW_PRESS) return;
  // Keys typed into the panel (the file path) are the panel's.
  if (app->imgui_ready_ && ImGui::GetIO().WantCaptureKeyboard) return;
  if (key == GLFW_KEY_L) app->face_mouse_ = true;
  if (key == GLFW_KEY_ESCAPE) app->quit_ = true;
  if (key == GLFW_KEY_SPACE) app->paused_ = !app->paused_;
  if (key == GLFW_KEY_PERIOD) {
    app->paused_ = true;
    app->step_once_ = true;
  }
  if (key == GLFW_KEY_F) app->follow_camera_ = !app->follow_camera_;
  if (key == GLFW_KEY_C) app->session_.clear_path();
}

}  // namespace gait::sample
