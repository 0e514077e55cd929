#include "walk_session.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "gait/offline/bake.h"
#include "gait/offline/import.h"
#include "gait/offline/leg_map_detect.h"

namespace gait::sample {
namespace {

const char* state_name(LocomotionState s) {
  switch (s) {
    case LocomotionState::kWalking: return "walking";
    case LocomotionState::kStopping: return "stopping";
    case LocomotionState::kStanding: return "standing";
  }
  return "?";
}

nlohmann::json xz(Vec2 v) { return nlohmann::json::array({v.x, v.y}); }

}  // namespace

// ---------------------------------------------------------------------------
// BackgroundLoader

BackgroundLoader::~BackgroundLoader() {
  if (worker_.joinable()) worker_.join();
}

bool BackgroundLoader::start(const LoadRequest& request) {
  if (busy_.exchange(true)) return false;
  if (worker_.joinable()) worker_.join();
  done_ = 0;
  total_ = 1;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    result_.reset();
    stage_ = "importing";
  }
  worker_ = std::thread([this, request] { run(request); });
  return true;
}

float BackgroundLoader::progress() const {
  return static_cast<float>(done_.load()) / static_cast<float>(std::max(1, total_.load()));
}

std::string BackgroundLoader::stage() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stage_;
}

std::optional<Result<std::shared_ptr<const LoadedCharacter>>> BackgroundLoader::take() {
  if (busy_.load()) return std::nullopt;
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<Result<std::shared_ptr<const LoadedCharacter>>> r = std::move(result_);
  result_.reset();
  return r;
}

void BackgroundLoader::run(LoadRequest request) {
  const auto t0 = std::chrono::steady_clock::now();
  auto set_stage = [this](const char* s) {
    std::lock_guard<std::mutex> lock(mutex_);
    stage_ = s;
  };
  auto finish = [this](Result<std::shared_ptr<const LoadedCharacter>> r) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      result_ = std::move(r);
    }
    busy_ = false;
  };
  auto out = std::make_shared<LoadedCharacter>();
  set_stage("importing and analysing the cycle");
  CycleSource src;
  src.path = request.path;
  src.import.gltf.clip_name = request.clip;
  src.legs = request.legs;
  Result<LoadedCycle> loaded = import_and_analyze(src);
  if (!loaded.ok()) return finish(loaded.status());
  out->character = std::move(loaded->character);
  out->analysis = std::move(loaded->analysis);

  set_stage("baking the quality space");
  BakeOptions bo;
  bo.box = request.box;
  bo.progress = [this](int done, int total) {
    total_ = std::max(1, total);
    done_ = done;
  };
  Result<BakeResult> baked = bake(out->analysis.cycle, bo);
  if (!baked.ok()) return finish(baked.status());
  out->asset = baked->asset;
  out->bake_stats = baked->stats;
  set_stage("drawing the maps");
  out->maps = render_quality_maps(out->asset->box(), out->asset->samples());
  out->load_seconds =
      std::chrono::duration<float>(std::chrono::steady_clock::now() - t0).count();
  finish(std::shared_ptr<const LoadedCharacter>(std::move(out)));
}

// ---------------------------------------------------------------------------
// WalkSession

Status WalkSession::start(std::shared_ptr<const LoadedCharacter> loaded,
                          const SessionSettings& settings) {
  if (!loaded || !loaded->asset)
    return {StatusCode::kInvalidArgument, "walk session: nothing was loaded"};
  ParamIndexOptions io;
  io.min_quality = settings.min_quality;
  Result<std::shared_ptr<const ParamIndex>> index = ParamIndex::build(loaded->asset, io);
  if (!index.ok()) return index.status();
  Result<std::unique_ptr<Controller>> c = Controller::create(*index);
  if (!c.ok()) return c.status();
  loaded_ = std::move(loaded);
  settings_ = settings;
  index_ = *index;
  controller_ = std::move(c).value();
  follower_ = PathFollower(settings.follower);
  command_ = {};
  targets_.clear();
  path_targets_.clear();
  to_end_.clear();
  trail_.assign(1, controller_->position());
  return Status::Ok();
}

Status WalkSession::set_min_quality(float q) {
  if (!ready()) return {StatusCode::kInvalidArgument, "walk session: not started"};
  if (!(q >= 0.0f && q <= 1.0f))
    return {StatusCode::kOutOfRange, "minimum quality must be in [0, 1], got " + std::to_string(q)};
  ParamIndexOptions io = index_->options();
  io.min_quality = q;
  Result<std::shared_ptr<const ParamIndex>> index = ParamIndex::build(loaded_->asset, io);
  if (!index.ok()) return index.status();
  Result<std::unique_ptr<Controller>> c = Controller::create(*index);
  if (!c.ok()) return c.status();
  // The Controller has no way to swap its index, so the character moves to
  // a new controller where it stands now, facing the same way.
  const Vec2 at = controller_->position();
  const float facing = yaw_of(controller_->root_transform().rotation);
  GAIT_RETURN_IF_ERROR((*c)->teleport(at, facing));
  index_ = *index;
  controller_ = std::move(c).value();
  settings_.min_quality = q;
  if (!pending().empty()) return replan(at);
  return Status::Ok();
}

void WalkSession::set_follower(const PathFollowerSettings& s) {
  settings_.follower = s;
  follower_.set_settings(s);
}

std::vector<Vec2> WalkSession::pending() const {
  std::vector<Vec2> out;
  for (int t : path_targets_)
    if (targets_[t].reached_at < 0.0f) out.push_back(targets_[t].position);
  return out;
}

Status WalkSession::replan(Vec2 from) {
  std::vector<int> keep;
  std::vector<Vec2> pts;
  for (int t : path_targets_)
    if (targets_[t].reached_at < 0.0f) {
      keep.push_back(t);
      pts.push_back(targets_[t].position);
    }
  path_targets_ = keep;
  to_end_.assign(pts.size(), 0.0f);
  if (pts.empty()) {
    follower_ = PathFollower(settings_.follower);
    return Status::Ok();
  }
  for (int i = static_cast<int>(pts.size()) - 2; i >= 0; --i)
    to_end_[i] = to_end_[i + 1] + glm::length(pts[i + 1] - pts[i]);
  return follower_.set_path(from, pts);
}

Status WalkSession::click(Vec2 ground, bool append, float now) {
  if (!ready()) return {StatusCode::kInvalidArgument, "walk session: not started"};
  if (!std::isfinite(ground.x) || !std::isfinite(ground.y))
    return {StatusCode::kInvalidArgument, "click: the ground point is not finite"};
  if (!append) {
    for (int t : path_targets_)
      if (targets_[t].reached_at < 0.0f) targets_[t].replaced = true;
    path_targets_.clear();
  }
  TargetRecord r;
  r.position = ground;
  r.waypoint = append;
  r.clicked_at = now;
  r.closest = glm::length(controller_->position() - ground);
  targets_.push_back(r);
  path_targets_.push_back(static_cast<int>(targets_.size()) - 1);
  return replan(controller_->position());
}

void WalkSession::clear_path() {
  for (int t : path_targets_)
    if (targets_[t].reached_at < 0.0f) targets_[t].replaced = true;
  path_targets_.clear();
  to_end_.clear();
  follower_ = PathFollower(settings_.follower);
}

Status WalkSession::update(float dt, float now) {
  if (!ready()) return {StatusCode::kInvalidArgument, "walk session: not started"};
  if (!(dt >= 0.0f) || !std::isfinite(dt))
    return {StatusCode::kInvalidArgument, "walk session: dt must be finite and >= 0"};
  // Steps of at most 1/60 s, whatever the frame rate: the follower re-aims
  // each step (as in the path-following tests) and the closest approach to
  // each target is measured every 2 cm or so, not once per slow frame.
  const int steps = std::max(1, static_cast<int>(std::ceil(dt * 60.0f - 1e-4f)));
  const float h = dt / steps;
  for (int k = 0; k < steps; ++k) {
    if (follower_.has_path()) {
      GAIT_RETURN_IF_ERROR(follower_.step(*controller_, h, &command_));
    } else {
      // No path: stand (or finish the step) facing where the chest faces
      // (its root's yaw differs after a strafe, and a standing character
      // asked to face elsewhere turns in place), or as the facing asks.
      command_ = {};
      command_.arrived = true;
      command_.heading = settings_.follower.facing ? *settings_.follower.facing
                                                   : controller_->chest_heading();
      GAIT_RETURN_IF_ERROR(controller_->tick(h, Vec2(0.0f), command_.heading));
    }
    for (const FootEvent& e : controller_->events()) {
      if (e.type != FootEventType::kPlant) continue;
      if (footprints_.size() == kMaxFootprints) footprints_.erase(footprints_.begin());
      footprints_.push_back({e.side, e.position, yaw_of(controller_->root_transform().rotation),
                             now - dt + h * static_cast<float>(k) + e.time});
      ++footprints_total_;
    }
    const Vec2 p = controller_->position();
    // Progress along the path: a waypoint is passed once the arc length
    // left is below its own distance to the end; all are on arrival.
    for (size_t i = 0; i < path_targets_.size(); ++i) {
      TargetRecord& t = targets_[path_targets_[i]];
      t.closest = std::min(t.closest, glm::length(p - t.position));
      if (t.reached_at < 0.0f && follower_.has_path() &&
          (command_.arrived || command_.remaining < to_end_[i]))
        t.reached_at = now;
    }
    if (glm::length(p - trail_.back()) > 0.05f) {
      trail_.push_back(p);
      if (trail_.size() > 6000) trail_.erase(trail_.begin(), trail_.begin() + 1000);
    }
  }
  return Status::Ok();
}

nlohmann::json WalkSession::state_json() const {
  nlohmann::json j;
  if (!ready()) return j;
  const Controller& c = *controller_;
  j["position"] = xz(c.position());
  j["facing"] = yaw_of(c.root_transform().rotation);
  j["chest_heading"] = c.chest_heading();
  j["asked_facing"] = settings_.follower.facing ? nlohmann::json(*settings_.follower.facing)
                                                : nlohmann::json(nullptr);
  j["state"] = state_name(c.state());
  j["speed"] = c.speed();
  j["quality"] = c.quality();
  j["min_quality"] = settings_.min_quality;
  const DeformParams& p = c.params();
  j["params"] = {{"turn", p.turn}, {"stride", p.stride}, {"facing", p.facing},
                 {"cadence", p.cadence}};
  const std::vector<Vec2> ahead = pending();
  if (!path_targets_.empty())
    j["target"] = xz(targets_[path_targets_.back()].position);
  else
    j["target"] = nullptr;
  j["arrived"] = ahead.empty();
  nlohmann::json feet = nlohmann::json::array();
  for (int s = 0; s < kSideCount; ++s) {
    const FootState& f = c.foot(static_cast<Side>(s));
    feet.push_back({{"side", side_name(static_cast<Side>(s))},
                    {"phase", foot_phase_name(f.phase)},
                    {"locked", f.locked},
                    {"contact_part", foot_contact_name(f.contact_part)},
                    {"contact", f.contact},
                    {"lock", {f.lock_position.x, f.lock_position.y, f.lock_position.z}},
                    {"ankle", {f.ankle_position.x, f.ankle_position.y, f.ankle_position.z}}});
  }
  j["feet"] = feet;
  nlohmann::json targets = nlohmann::json::array();
  for (const TargetRecord& t : targets_)
    targets.push_back({{"position", xz(t.position)},
                       {"waypoint", t.waypoint},
                       {"clicked_at", t.clicked_at},
                       {"closest", t.closest},
                       {"reached", t.reached_at >= 0.0f},
                       {"reached_at", t.reached_at},
                       {"replaced", t.replaced}});
  j["targets"] = targets;
  nlohmann::json prints = nlohmann::json::array();
  for (const Footprint& f : footprints_)
    prints.push_back({{"side", side_name(f.side)},
                      {"position", {f.position.x, f.position.y, f.position.z}},
                      {"heading", f.heading},
                      {"time", f.time}});
  j["footprints"] = prints;
  nlohmann::json trail = nlohmann::json::array();
  for (Vec2 p : trail_) trail.push_back(xz(p));
  j["trail"] = trail;
  j["footprints_total"] = footprints_total_;
  return j;
}

}  // namespace gait::sample
