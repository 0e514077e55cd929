// The drawing half of App: the 3D scene and overlays, and the ImGui panel,
// motion read-out and valid-region slice.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "app.h"

namespace gait::sample {
namespace {

constexpr float kRadToDeg = 180.0f / kPi;

Vec4 phase_color(FootPhase p) {
  switch (p) {
    case FootPhase::kFlying: return {0.25f, 0.55f, 0.98f, 1.0f};
    case FootPhase::kLanding: return {0.98f, 0.80f, 0.15f, 1.0f};
    case FootPhase::kSupporting: return {0.18f, 0.78f, 0.32f, 1.0f};
    case FootPhase::kDeparting: return {0.98f, 0.45f, 0.12f, 1.0f};
  }
  return Vec4(1.0f);
}

ImU32 to_imgui(const Vec4& c) {
  return IM_COL32(static_cast<int>(c.x * 255), static_cast<int>(c.y * 255),
                  static_cast<int>(c.z * 255), static_cast<int>(c.w * 255));
}
ImVec4 to_imvec(const Vec4& c) { return ImVec4(c.x, c.y, c.z, c.w); }

// The bake maps' colours (quality_report.cpp): valid cells light to dark
// green by quality, discards by reason.
Vec4 cell_color(const QualitySample& s, float min_quality) {
  if (s.valid()) {
    const Vec3 lo(204 / 255.0f, 236 / 255.0f, 196 / 255.0f), hi(0.0f, 90 / 255.0f, 30 / 255.0f);
    const Vec3 c = lo + (hi - lo) * std::clamp(s.quality, 0.0f, 1.0f);
    // Valid but below the chosen minimum quality: greyed, the controller
    // will not use it.
    if (s.quality < min_quality) return Vec4(glm::mix(c, Vec3(0.55f), 0.7f), 1.0f);
    return Vec4(c, 1.0f);
  }
  switch (s.reason) {
    case DiscardReason::kIk: return {215 / 255.0f, 40 / 255.0f, 40 / 255.0f, 1.0f};
    case DiscardReason::kContinuity: return {180 / 255.0f, 50 / 255.0f, 190 / 255.0f, 1.0f};
    case DiscardReason::kCollision: return {40 / 255.0f, 90 / 255.0f, 220 / 255.0f, 1.0f};
    default: return {0.6f, 0.6f, 0.6f, 1.0f};
  }
}

int nearest_index(const ParamAxis& a, float v) {
  if (a.count <= 1 || a.max == a.min) return 0;
  const float t = (v - a.min) / (a.max - a.min) * (a.count - 1);
  return std::clamp(static_cast<int>(std::lround(t)), 0, a.count - 1);
}

const char* state_label(LocomotionState s) {
  switch (s) {
    case LocomotionState::kWalking: return "walking";
    case LocomotionState::kStopping: return "stopping";
    case LocomotionState::kStanding: return "standing";
  }
  return "?";
}

}  // namespace

void App::draw_scene() {
  int fw = 0, fh = 0, ww = 0, wh = 0;
  glfwGetFramebufferSize(window_, &fw, &fh);
  glfwGetWindowSize(window_, &ww, &wh);
  const float aspect = static_cast<float>(ww) / std::max(wh, 1);
  renderer_.begin_frame(fw, fh, camera_.view_projection(aspect), camera_.eye());
  renderer_.draw_ground();
  if (!session_.ready()) return;
  if (overlays_.shadow) {
    renderer_.begin_shadows();
    draw_character();
    renderer_.end_shadows();
  }
  draw_character();
  draw_overlays_3d();
}

void App::draw_character() {
  const std::vector<Transform> w = world_joints();
  const Character& ch = loaded_->character;
  if (renderer_.has_character_mesh()) {
    std::vector<Mat4> skin(w.size());
    for (size_t j = 0; j < w.size(); ++j) skin[j] = to_mat4(w[j]) * ch.mesh->inverse_bind[j];
    renderer_.draw_character(skin);
    return;
  }
  // No mesh (BVH): a capsule per bone, sized by the leg length.
  const float leg = loaded_->analysis.report.leg_length_m > 0.0f
                        ? loaded_->analysis.report.leg_length_m
                        : 0.9f;
  const float r = 0.045f * leg / 0.9f;
  const Vec4 body(0.78f, 0.74f, 0.68f, 1.0f);
  const std::vector<int>& parents = ch.skeleton.parents;
  for (size_t j = 0; j < w.size(); ++j) {
    const int p = parents[j];
    if (p == kNoJoint) continue;
    const Vec3 a = w[p].translation, b = w[j].translation;
    if (glm::length(b - a) < 0.01f * leg) continue;
    renderer_.draw_capsule(a, b, r, body);
  }
}

void App::draw_overlays_3d() {
  const Controller& c = session_.controller();
  const MotionAsset& asset = c.asset();
  const Cycle& cycle = asset.cycle();
  const std::vector<Transform> w = world_joints();
  const float leg = std::max(0.3f, loaded_->analysis.report.leg_length_m);
  const float s = leg / 0.9f;  // overlay sizes follow the character's size

  renderer_.begin_translucent();
  if (overlays_.path) {
    std::vector<Vec3> trail;
    for (Vec2 p : session_.trail()) trail.emplace_back(p.x, 0.004f, p.y);
    trail.emplace_back(c.position().x, 0.004f, c.position().y);
    renderer_.draw_ribbon(trail, 0.03f * s, Vec4(0.25f, 0.25f, 0.3f, 0.45f));
    const std::vector<Vec2> ahead = session_.pending();
    std::vector<Vec3> path{Vec3(c.position().x, 0.007f, c.position().y)};
    for (Vec2 p : ahead) path.emplace_back(p.x, 0.007f, p.y);
    renderer_.draw_ribbon(path, 0.05f * s, Vec4(1.0f, 0.55f, 0.1f, 0.8f));
    for (const TargetRecord& t : session_.targets()) {
      if (t.replaced) continue;
      const Vec3 at(t.position.x, 0.009f, t.position.y);
      if (t.reached_at >= 0.0f)
        renderer_.draw_ring(at, 0.10f * s, 0.13f * s, Vec4(0.3f, 0.3f, 0.35f, 0.5f));
    }
    for (size_t i = 0; i < ahead.size(); ++i) {
      const Vec3 at(ahead[i].x, 0.010f, ahead[i].y);
      const bool last = i + 1 == ahead.size();
      renderer_.draw_ring(at, (last ? 0.22f : 0.14f) * s, (last ? 0.30f : 0.20f) * s,
                          last ? Vec4(0.9f, 0.15f, 0.1f, 0.9f) : Vec4(1.0f, 0.55f, 0.1f, 0.9f));
      if (last) renderer_.draw_ring(at, 0.0f, 0.06f * s, Vec4(0.9f, 0.15f, 0.1f, 0.9f));
    }
  }
  if (overlays_.footprints) {
    // A heel and a ball of the foot ahead of it, along the body's facing at
    // the plant; the older, the fainter. Left blue, right red (as the
    // leg capsules).
    const std::vector<Footprint>& prints = session_.footprints();
    for (size_t i = 0; i < prints.size(); ++i) {
      const Footprint& f = prints[i];
      const float age = static_cast<float>(prints.size() - 1 - i) / WalkSession::kMaxFootprints;
      const float alpha = 0.85f - 0.6f * age;
      const Vec4 col = f.side == Side::kLeft ? Vec4(0.15f, 0.45f, 1.0f, alpha)
                                             : Vec4(1.0f, 0.25f, 0.2f, alpha);
      const Vec3 ahead(std::sin(f.heading), 0.0f, std::cos(f.heading));
      const Vec3 heel(f.position.x, 0.005f, f.position.z);
      renderer_.draw_ring(heel, 0.0f, 0.045f * s, col);
      renderer_.draw_ring(heel + 0.1f * s * ahead, 0.0f, 0.06f * s, col);
    }
  }
  for (int side = 0; side < kSideCount; ++side) {
    const FootState& f = c.foot(static_cast<Side>(side));
    if (overlays_.phase)
      renderer_.draw_ring(Vec3(f.ankle_position.x, 0.012f, f.ankle_position.z), 0.09f * s,
                          0.13f * s, phase_color(f.phase));
    if (overlays_.locks && f.locked)
      renderer_.draw_ring(Vec3(f.lock_position.x, 0.014f, f.lock_position.z), 0.0f, 0.05f * s,
                          Vec4(1.0f, 0.92f, 0.3f, 0.95f));
  }
  renderer_.end_translucent();

  // Leg capsules lie inside the legs: drawn over the body in their own depth
  // layer (a depth-only pass first, so only their nearest surface blends).
  if (overlays_.capsules) {
    auto capsules = [&] {
      for (int side = 0; side < kSideCount; ++side) {
        const LegJoints& l = cycle.legs.legs[side];
        const LegGeometry& g = asset.leg(static_cast<Side>(side));
        const Vec3 hip = w[l.upper].translation, knee = w[l.lower].translation,
                   ankle = w[l.foot].translation;
        const Vec3 tip = g.tip != kNoJoint ? w[g.tip].translation : ankle;
        const Vec4 col =
            side == 0 ? Vec4(0.2f, 0.6f, 1.0f, 0.45f) : Vec4(1.0f, 0.35f, 0.3f, 0.45f);
        renderer_.draw_capsule(hip, knee, g.thigh_radius, col);
        renderer_.draw_capsule(knee, ankle, g.shin_radius, col);
        renderer_.draw_capsule(ankle, tip, g.foot_radius, col);
      }
    };
    renderer_.clear_depth();
    renderer_.set_color_write(false);
    capsules();
    renderer_.set_color_write(true);
    renderer_.begin_translucent();
    capsules();
    renderer_.end_translucent();
  }

  // Through the body: bones, lock pins, IK goals.
  renderer_.set_xray(true);
  if (overlays_.skeleton) {
    for (size_t j = 0; j < w.size(); ++j) {
      const int p = cycle.skeleton.parents[j];
      if (p == kNoJoint) continue;
      renderer_.draw_capsule(w[p].translation, w[j].translation, 0.008f * s,
                             Vec4(0.95f, 0.85f, 0.35f, 1.0f));
    }
  }
  for (int side = 0; side < kSideCount; ++side) {
    const FootState& f = c.foot(static_cast<Side>(side));
    // The pin stands on the contact point, up to the ankle that holds it
    // (the whole foot) or a toe's height (the toe).
    if (overlays_.locks && f.locked)
      renderer_.draw_capsule(f.lock_position,
                             f.contact_part == FootContact::kFoot
                                 ? f.ankle_position
                                 : f.lock_position + Vec3(0.0f, 0.05f * s, 0.0f),
                             0.01f * s, Vec4(1.0f, 0.92f, 0.3f, 1.0f));
    if (overlays_.ik) renderer_.draw_sphere(f.ankle_position, 0.035f * s, phase_color(f.phase));
  }
  renderer_.set_xray(false);
}

void App::draw_labels() {
  int ww = 0, wh = 0;
  glfwGetWindowSize(window_, &ww, &wh);
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  auto label = [&](const Vec3& p, const char* text, ImU32 color) {
    if (std::optional<Vec2> px = camera_.project(p, static_cast<float>(ww), static_cast<float>(wh))) {
      const ImVec2 at(px->x + 8, px->y - 8);
      dl->AddText(ImVec2(at.x + 1, at.y + 1), IM_COL32(0, 0, 0, 160), text);
      dl->AddText(at, color, text);
    }
  };
  const Controller& c = session_.controller();
  if (overlays_.path) {
    const std::vector<Vec2> ahead = session_.pending();
    for (size_t i = 0; i < ahead.size(); ++i) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%zu", i + 1);
      label(Vec3(ahead[i].x, 0.0f, ahead[i].y), buf, IM_COL32(255, 240, 220, 255));
    }
  }
  if (overlays_.phase) {
    for (int side = 0; side < kSideCount; ++side) {
      const FootState& f = c.foot(static_cast<Side>(side));
      char buf[48];
      std::snprintf(buf, sizeof buf, "%c %s", side == 0 ? 'L' : 'R', foot_phase_name(f.phase));
      label(f.ankle_position, buf, to_imgui(phase_color(f.phase)));
    }
  }
}

void App::draw_panel() {
  int ww = 0, wh = 0;
  glfwGetWindowSize(window_, &ww, &wh);
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(kPanelRight - 8, static_cast<float>(wh) - 16), ImGuiCond_Always);
  ImGui::Begin("Gait: walk to click", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  const ImVec2 pos = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
  ui_rects_.emplace_back(pos.x, pos.y, pos.x + size.x, pos.y + size.y);
  ImGui::TextWrapped(
      "Click the ground: walk there. Shift-click: add a waypoint. Right-drag: orbit, "
      "middle-drag: pan, wheel: zoom. Space: pause, '.': step, F: follow, C: clear, hold L: face the mouse, Esc: quit.");
  ImGui::Separator();

  if (ImGui::CollapsingHeader("Character", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::SetNextItemWidth(-1);
    ImGui::InputTextWithHint("##path", "glTF (.gltf/.glb) or BVH file", &path_field_);
    const bool busy = loader_.busy();
    if (busy) ImGui::BeginDisabled();
    if (ImGui::Button("Load")) {
      LoadRequest r = options_.load;
      r.path = path_field_;
      r.clip.clear();
      r.legs.clear();
      begin_load(r);
    }
    ImGui::SameLine();
    if (ImGui::Button("Built-in walker")) {
      LoadRequest r = options_.load;
      r.path.clear();
      r.clip.clear();
      r.legs.clear();
      path_field_.clear();
      begin_load(r);
    }
    if (busy) ImGui::EndDisabled();
    if (busy) {
      ImGui::Text("%s...", loader_.stage().c_str());
      ImGui::ProgressBar(loader_.progress(), ImVec2(-1, 0));
    }
    if (loaded_) {
      const LoadedCharacter& l = *loaded_;
      ImGui::Text("%s", l.character.source.c_str());
      ImGui::TextDisabled("%d joints, %s, clip '%s'", l.character.skeleton.joint_count(),
                          l.character.mesh ? "skinned mesh" : "no mesh (capsule body)",
                          l.character.clip_name.c_str());
      ImGui::TextDisabled("cycle: %d frames at %.0f fps, %.2f m/s,", l.analysis.cycle.frame_count,
                          l.analysis.cycle.fps, l.analysis.report.speed_mps);
      ImGui::TextDisabled("  stride %.2f m, double support %.0f %%", l.analysis.report.stride_length_m,
                          100.0f * l.analysis.report.double_support_fraction);
      ImGui::TextDisabled("bake: %d samples, %d valid, %.1f s", l.bake_stats.samples,
                          l.bake_stats.valid, l.bake_stats.seconds);
    }
    if (!error_.empty()) {
      ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.4f, 1.0f));
      ImGui::TextWrapped("%s", error_.c_str());
      ImGui::PopStyleColor();
    }
  }

  if (ImGui::CollapsingHeader("Walking", ImGuiTreeNodeFlags_DefaultOpen) && session_.ready()) {
    ImGui::SliderFloat("min quality", &min_quality_, 0.0f, 1.0f, "%.2f");
    if (ImGui::IsItemDeactivatedAfterEdit()) {
      if (Status st = session_.set_min_quality(min_quality_); !st.ok()) {
        error_ = st.to_string();
        min_quality_ = session_.settings().min_quality;
      } else {
        error_.clear();
      }
      state_dirty_ = true;
    }
    ImGui::TextDisabled("  %d of %d samples qualify", session_.index()->size(),
                        static_cast<int>(session_.controller().asset().samples().size()));
    bool follower_changed = ImGui::SliderFloat("max speed", &speed_, 0.2f, 2.5f, "%.2f m/s");
    ImGui::TextUnformatted("facing");
    ImGui::SameLine();
    if (ImGui::RadioButton("along the path", !fixed_facing_)) {
      fixed_facing_ = false;
      follower_changed = true;
    }
    ImGui::SameLine();
    if (ImGui::RadioButton("fixed", fixed_facing_)) {
      fixed_facing_ = true;
      follower_changed = true;
    }
    if (fixed_facing_)
      follower_changed |= ImGui::SliderFloat("facing yaw", &facing_deg_, -180.0f, 180.0f, "%.0f deg");
    if (follower_changed) {
      PathFollowerSettings f = session_.settings().follower;
      f.speed = speed_;
      f.facing = fixed_facing_ ? std::optional<float>(facing_deg_ / kRadToDeg) : std::nullopt;
      session_.set_follower(f);
    }
    ImGui::SliderFloat("time scale", &time_scale_, 0.1f, 3.0f, "%.2fx");
    ImGui::Checkbox("pause", &paused_);
    ImGui::SameLine();
    if (ImGui::Button("step")) {
      paused_ = true;
      step_once_ = true;
    }
    ImGui::SameLine();
    if (ImGui::Button("clear path")) session_.clear_path();
    ImGui::Checkbox("camera follows", &follow_camera_);
    ImGui::SameLine();
    if (ImGui::Button("reset camera")) camera_ = OrbitCamera();
  }

  if (ImGui::CollapsingHeader("Overlays", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (ImGui::BeginTable("overlays", 2)) {
      auto box = [](const char* name, bool* v) {
        ImGui::TableNextColumn();
        ImGui::Checkbox(name, v);
      };
      box("foot phase", &overlays_.phase);
      box("lock points", &overlays_.locks);
      box("IK goals", &overlays_.ik);
      box("leg capsules", &overlays_.capsules);
      box("path", &overlays_.path);
      box("footprints", &overlays_.footprints);
      box("parameters", &overlays_.params);
      box("quality", &overlays_.quality);
      box("valid region", &overlays_.region);
      box("shadow", &overlays_.shadow);
      box("skeleton", &overlays_.skeleton);
      ImGui::EndTable();
    }
    ImGui::TextUnformatted("phase:");
    for (int p = 0; p < kFootPhaseCount; ++p) {
      ImGui::SameLine();
      ImGui::TextColored(to_imvec(phase_color(static_cast<FootPhase>(p))), "%s",
                         foot_phase_name(static_cast<FootPhase>(p)));
    }
  }

  if (session_.ready() && ImGui::CollapsingHeader("State", ImGuiTreeNodeFlags_DefaultOpen)) {
    const Controller& c = session_.controller();
    ImGui::Text("position (%.2f, %.2f) m, facing %.0f deg", c.position().x, c.position().y,
                yaw_of(c.root_transform().rotation) * kRadToDeg);
    const std::vector<Vec2> ahead = session_.pending();
    if (ahead.empty())
      ImGui::TextDisabled("no target: click the ground");
    else
      ImGui::Text("target (%.2f, %.2f), %zu waypoint(s), %.1f m left", ahead.back().x,
                  ahead.back().y, ahead.size(), session_.last_command().remaining);
    ImGui::Text("clock %.1f s, character time %.1f s", clock_, sim_time_);
  }
  ImGui::End();
}

void App::draw_hud() {
  int ww = 0, wh = 0;
  glfwGetWindowSize(window_, &ww, &wh);
  const Controller& c = session_.controller();
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(ww) - 8, 8), ImGuiCond_Always, ImVec2(1, 0));
  ImGui::SetNextWindowSize(ImVec2(300, 0), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.82f);
  ImGui::Begin("Motion", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoSavedSettings);
  const ImVec2 pos = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
  ui_rects_.emplace_back(pos.x, pos.y, pos.x + size.x, pos.y + size.y);
  ImGui::Text("%s at %.2f m/s", state_label(c.state()), c.speed());
  if (overlays_.params) {
    const DeformParams& p = c.params();
    if (ImGui::BeginTable("params", 2, ImGuiTableFlags_SizingStretchProp)) {
      auto row = [](const char* name, const char* fmt, float v) {
        ImGui::TableNextColumn();
        ImGui::TextDisabled("%s", name);
        ImGui::TableNextColumn();
        ImGui::Text(fmt, v);
      };
      row("turn per cycle", "%.1f deg", p.turn * kRadToDeg);
      row("stride scale", "%.2f", p.stride);
      row("facing offset", "%.1f deg", p.facing * kRadToDeg);
      row("cadence", "%.2f", p.cadence);
      ImGui::EndTable();
    }
    for (int side = 0; side < kSideCount; ++side) {
      const FootState& f = c.foot(static_cast<Side>(side));
      ImGui::TextDisabled("%s foot", side_name(static_cast<Side>(side)));
      ImGui::SameLine(90);
      ImGui::TextColored(to_imvec(phase_color(f.phase)), "%s, %s %.2f%s", foot_phase_name(f.phase),
                         foot_contact_name(f.contact_part), f.contact,
                         f.locked ? " (locked)" : "");
    }
  }
  if (overlays_.quality) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "quality %.2f (min %.2f)", c.quality(),
                  session_.settings().min_quality);
    const float q = std::clamp(c.quality(), 0.0f, 1.0f);
    const Vec3 col = glm::mix(Vec3(0.85f, 0.25f, 0.2f), Vec3(0.15f, 0.65f, 0.3f), q);
    ImGui::PushStyleColor(ImGuiCol_PlotHistogram, ImVec4(col.x, col.y, col.z, 1.0f));
    ImGui::ProgressBar(q, ImVec2(-1, 0), buf);
    ImGui::PopStyleColor();
  }
  ImGui::End();
}

void App::draw_region() {
  int ww = 0, wh = 0;
  glfwGetWindowSize(window_, &ww, &wh);
  const Controller& c = session_.controller();
  const MotionAsset& asset = c.asset();
  const ParamBox& box = asset.box();
  const auto samples = asset.samples();
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(ww) - 8, static_cast<float>(wh) - 8),
                          ImGuiCond_Always, ImVec2(1, 1));
  ImGui::SetNextWindowSize(ImVec2(360, 0), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.88f);
  ImGui::Begin("Valid region", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                   ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoSavedSettings);
  const ImVec2 pos = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
  ui_rects_.emplace_back(pos.x, pos.y, pos.x + size.x, pos.y + size.y);
  if (static_cast<int>(samples.size()) < box.grid_count()) {
    ImGui::TextWrapped("The asset has no full grid to draw.");
    ImGui::End();
    return;
  }
  const DeformParams& p = c.params();
  const int ifc = nearest_index(box.facing, p.facing);
  const int ic = nearest_index(box.cadence, p.cadence);
  ImGui::Text("turn x stride at facing %.0f deg, cadence %.2f", box.facing.value(ifc) * kRadToDeg,
              box.cadence.value(ic));
  // The cell block, with room for the axis labels.
  const float label_w = 34.0f, label_h = 18.0f;
  const float avail = ImGui::GetContentRegionAvail().x;
  const int cols = box.turn.count, rows = box.stride.count;
  const float cell = std::floor(std::min((avail - label_w) / cols, 200.0f / rows));
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 grid0(origin.x + label_w, origin.y + 4);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float minq = session_.settings().min_quality;
  for (int it = 0; it < cols; ++it)
    for (int is = 0; is < rows; ++is) {
      const QualitySample& s = samples[static_cast<size_t>(box.grid_index(it, is, ifc, ic))];
      const ImVec2 a(grid0.x + it * cell, grid0.y + (rows - 1 - is) * cell);
      dl->AddRectFilled(a, ImVec2(a.x + cell - 1, a.y + cell - 1), to_imgui(cell_color(s, minq)));
    }
  const float gw = cols * cell, gh = rows * cell;
  dl->AddRect(ImVec2(grid0.x - 1, grid0.y - 1), ImVec2(grid0.x + gw, grid0.y + gh),
              IM_COL32(200, 200, 200, 255));
  // Axis ticks: turn (deg per cycle) below, stride (scale) on the left.
  auto x_of = [&](float turn) {
    const float t = box.turn.max > box.turn.min ? (turn - box.turn.min) / (box.turn.max - box.turn.min) : 0.5f;
    return grid0.x + (0.5f + t * (cols - 1)) * cell;
  };
  auto y_of = [&](float stride) {
    const float t = box.stride.max > box.stride.min
                        ? (stride - box.stride.min) / (box.stride.max - box.stride.min)
                        : 0.5f;
    return grid0.y + (rows - 0.5f - t * (rows - 1)) * cell;
  };
  const ImU32 text = IM_COL32(210, 210, 210, 255);
  for (float t : {box.turn.min, 0.0f, box.turn.max}) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%.0f", t * kRadToDeg);
    const float x = x_of(t);
    dl->AddLine(ImVec2(x, grid0.y + gh), ImVec2(x, grid0.y + gh + 4), text);
    dl->AddText(ImVec2(x - ImGui::CalcTextSize(buf).x * 0.5f, grid0.y + gh + 4), text, buf);
  }
  for (float s : {box.stride.min, 1.0f, box.stride.max}) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%.1f", s);
    const float y = y_of(s);
    dl->AddLine(ImVec2(grid0.x - 4, y), ImVec2(grid0.x, y), text);
    dl->AddText(ImVec2(grid0.x - 6 - ImGui::CalcTextSize(buf).x, y - 7), text, buf);
  }
  // The current point (clamped into the box), a ring with a cross.
  const float cx = x_of(std::clamp(p.turn, box.turn.min, box.turn.max));
  const float cy = y_of(std::clamp(p.stride, box.stride.min, box.stride.max));
  dl->AddCircle(ImVec2(cx, cy), 7.0f, IM_COL32(0, 0, 0, 255), 20, 4.0f);
  dl->AddCircle(ImVec2(cx, cy), 7.0f, IM_COL32(255, 255, 255, 255), 20, 2.0f);
  dl->AddLine(ImVec2(cx - 11, cy), ImVec2(cx + 11, cy), IM_COL32(255, 255, 255, 255), 1.5f);
  dl->AddLine(ImVec2(cx, cy - 11), ImVec2(cx, cy + 11), IM_COL32(255, 255, 255, 255), 1.5f);
  ImGui::Dummy(ImVec2(label_w + gw, gh + label_h + 6));
  ImGui::TextDisabled("x: turn per cycle (deg)   y: stride scale");
  // Legend.
  struct Entry {
    const char* name;
    Vec4 color;
  };
  QualitySample good, low;
  good.quality = 1.0f;
  low.quality = 0.0f;
  const Entry legend[] = {{"q=1", cell_color(good, 0.0f)},
                          {"q=0", cell_color(low, 0.0f)},
                          {"< min q", Vec4(glm::mix(Vec3(0.4f, 0.6f, 0.4f), Vec3(0.55f), 0.7f), 1.0f)},
                          {"IK", {215 / 255.0f, 40 / 255.0f, 40 / 255.0f, 1.0f}},
                          {"continuity", {180 / 255.0f, 50 / 255.0f, 190 / 255.0f, 1.0f}},
                          {"collision", {40 / 255.0f, 90 / 255.0f, 220 / 255.0f, 1.0f}}};
  for (size_t i = 0; i < std::size(legend); ++i) {
    if (i % 3 != 0) ImGui::SameLine();
    const ImVec2 at = ImGui::GetCursorScreenPos();
    dl->AddRectFilled(ImVec2(at.x, at.y + 3), ImVec2(at.x + 10, at.y + 13), to_imgui(legend[i].color));
    ImGui::Dummy(ImVec2(12, 14));
    ImGui::SameLine();
    ImGui::TextUnformatted(legend[i].name);
  }
  if (!map_textures_.empty() && ImGui::CollapsingHeader("Baked maps (neutral slices)")) {
    const auto& maps = loaded_->maps;
    map_choice_ = std::clamp(map_choice_, 0, static_cast<int>(maps.size()) - 1);
    if (ImGui::BeginCombo("map", maps[map_choice_].name.c_str())) {
      for (int i = 0; i < static_cast<int>(maps.size()); ++i)
        if (ImGui::Selectable(maps[i].name.c_str(), i == map_choice_)) map_choice_ = i;
      ImGui::EndCombo();
    }
    const MapImage& m = maps[map_choice_];
    const float wdt = ImGui::GetContentRegionAvail().x;
    ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(map_textures_[map_choice_])),
                 ImVec2(wdt, wdt * m.height / std::max(1, m.width)));
  }
  ImGui::End();
}

}  // namespace gait::sample
