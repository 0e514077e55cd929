// What an engine needs around the tick: the reported root (pelvis or path)
// and its motion, the body following set_position() without a jump, the
// footstep events, the level of detail, and the controller's memory.
#include <algorithm>
#include <cmath>
#include <new>

#include "gait/runtime/controller.h"

namespace gait {
namespace {

// The path root is drawn toward the pelvis root by this fraction of the
// gap per metre walked over this distance: the sway, one period per cycle
// (~1.3 m), is filtered to under a tenth, and a drift cannot build up. It
// does not move while the character stands.
constexpr float kPathPullMetres = 2.5f;

// The header that operator new puts before a Controller: where it came from
// and how big the block is, for operator delete.
struct alignas(alignof(std::max_align_t)) BlockHeader {
  std::pmr::memory_resource* memory;
  size_t size;
};

Vec3 on_ground(Vec3 p) { return {p.x, 0.0f, p.z}; }

}  // namespace

const char* foot_event_name(FootEventType t) {
  switch (t) {
    case FootEventType::kPlant: return "plant";
    case FootEventType::kLift: return "lift";
  }
  return "unknown";
}

const char* foot_contact_name(FootContact c) {
  switch (c) {
    case FootContact::kNone: return "none";
    case FootContact::kHeel: return "heel";
    case FootContact::kFoot: return "foot";
    case FootContact::kToe: return "toe";
  }
  return "unknown";
}

// ---- memory ------------------------------------------------------------------

Controller::Controller(std::pmr::memory_resource* memory)
    : local_(memory), model_(memory), fk_scratch_(memory), resource_(memory) {}

void* Controller::operator new(size_t size, std::pmr::memory_resource* memory) {
  const size_t total = sizeof(BlockHeader) + size;
  void* p = memory->allocate(total, alignof(std::max_align_t));  // throws on failure
  auto* h = static_cast<BlockHeader*>(p);
  h->memory = memory;
  h->size = total;
  return h + 1;
}

void Controller::operator delete(void* p, std::pmr::memory_resource* memory) {
  // A constructor threw: give the block back.
  BlockHeader* h = static_cast<BlockHeader*>(p) - 1;
  memory->deallocate(h, h->size, alignof(std::max_align_t));
}

void Controller::operator delete(void* p) {
  if (!p) return;
  BlockHeader* h = static_cast<BlockHeader*>(p) - 1;
  h->memory->deallocate(h, h->size, alignof(std::max_align_t));
}

size_t Controller::memory_size() const {
  // What create() took: the object and its header, the two pose arrays,
  // the scratch of a large skeleton and the layout with its shared_ptr
  // control block (allocate_shared makes one block of both; its size is
  // the library's, bounded here by the object plus two pointers and two
  // counters).
  const size_t layout_block = sizeof(PoseLayout) + 2 * sizeof(void*) + 2 * sizeof(long);
  return sizeof(BlockHeader) + sizeof(Controller) + local_.capacity() * sizeof(Transform) +
         model_.capacity() * sizeof(Transform) + fk_scratch_.capacity() * sizeof(float) +
         layout_block + static_cast<size_t>(layout_->joint_count()) * sizeof(uint8_t);
}

Result<std::unique_ptr<Controller>> Controller::clone(std::pmr::memory_resource* memory) const {
  if (!memory) memory = resource_;
  std::unique_ptr<Controller> c(new (memory) Controller(memory));
  // operator= keeps each array's resource (polymorphic_allocator does not
  // propagate on assignment), so only what names a resource is redone.
  *c = *this;
  c->resource_ = memory;
  c->layout_ = std::allocate_shared<const PoseLayout>(
      std::pmr::polymorphic_allocator<PoseLayout>(memory), *asset_, memory);
  return c;
}

// ---- the reported root -------------------------------------------------------

Transform Controller::body_root() const {
  Transform t = ::gait::root_transform(asset_->cycle(), params_, path_, u_);
  t.translation.x += body_lag_.x;
  t.translation.z += body_lag_.y;
  return t;
}

Transform Controller::pelvis_root() const {
  return ::gait::root_transform(asset_->cycle(), params_, path_, u_);
}

Transform Controller::path_root() const {
  Transform t;
  t.translation = Vec3(smooth_.position.x, 0.0f, smooth_.position.y);
  t.rotation = yaw_rotation(path_.heading + chord_yaw_ + params_.facing);
  return t;
}

Status Controller::set_position(Vec2 position) {
  if (!std::isfinite(position.x) || !std::isfinite(position.y))
    return {StatusCode::kInvalidArgument, "set_position: the position must be finite"};
  const Vec2 reported(out_root_.translation.x, out_root_.translation.z);
  const Vec2 e = position - reported;
  // The path (and so every root) goes there; the body stays where it is
  // and follows over kFollowSeconds (after_step()). The locks are in the
  // world and stay; a Landing foot's goal lives relative to the body.
  path_.position += e;
  smooth_.position += e;
  body_lag_ -= e;
  compute_pose();
  finish_tick();
  last_out_root_ = out_root_;
  root_delta_ = {};
  return Status::Ok();
}

void Controller::finish_tick() {
  out_root_ = settings_.root_motion == RootMotion::kPath ? path_root() : pelvis_root();
  root_delta_.translation = Vec2(out_root_.translation.x - last_out_root_.translation.x,
                                 out_root_.translation.z - last_out_root_.translation.z);
  root_delta_.yaw = wrap_angle(yaw_of(out_root_.rotation) - yaw_of(last_out_root_.rotation));
  last_out_root_ = out_root_;
  // The pose was made relative to root_ (the body's root); give it relative
  // to the reported one: model' = inverse(reported) * root_ * model.
  if (out_root_.translation == root_.translation && out_root_.rotation == root_.rotation) return;
  const Transform d = inverse(out_root_) * root_;
  const std::vector<int>& parents = asset_->cycle().skeleton.parents;
  for (size_t i = 0; i < model_.size(); ++i) {
    model_[i] = d * model_[i];
    if (parents[i] == kNoJoint) local_[i] = d * local_[i];
  }
}

void Controller::reset_engine_state() {
  smooth_ = path_;
  gathered_ = 0.0f;
  event_count_ = 0;
  events_dropped_ = 0;
  for (int s = 0; s < kSideCount; ++s) on_ground_[s] = phases_[s].phase != FootPhase::kFlying;
  last_out_root_ = settings_.root_motion == RootMotion::kPath ? path_root() : pelvis_root();
  finish_tick();
}

// ---- the tick ------------------------------------------------------------------

Status Controller::set_lod(const ControllerLod& lod) {
  if (!(lod.tick_interval >= 0.0f && lod.tick_interval <= 1.0f))
    return {StatusCode::kInvalidArgument, "set_lod: tick_interval must be 0..1 s"};
  lod_ = lod;
  return Status::Ok();
}

bool Controller::begin_tick(float* dt) {
  event_count_ = 0;
  events_dropped_ = 0;
  root_delta_ = {};
  if (lod_.tick_interval > 0.0f) {
    gathered_ += *dt;
    if (gathered_ < lod_.tick_interval) return false;
    *dt = gathered_;
    gathered_ = 0.0f;
  }
  return true;
}

void Controller::after_step(float h, const PathState& before, float u_before, float du) {
  const Cycle& c = asset_->cycle();
  const float n = static_cast<float>(c.frame_count);
  // The path root: the chord of the deformed cycle over these frames, then
  // drawn toward the pelvis root by the distance walked.
  if (du > 0.0f) {
    const Vec2 chord(c.root[c.frame_count].x - c.root[0].x, c.root[c.frame_count].z - c.root[0].z);
    const float mid = before.heading + 0.5f * wrap_angle(path_.heading - before.heading);
    const Vec2 d = params_.stride * rotate_xz(chord * (du / n), mid);
    smooth_.position += d;
    const float walked = glm::length(path_.position - before.position);
    const float w = 1.0f - std::exp(-walked / kPathPullMetres);
    smooth_.position += (path_.position - smooth_.position) * w;
  }
  // Events: each foot's contact after this step against the last. A foot
  // is on the ground from the start of Landing to the end of Departing.
  for (int s = 0; s < kSideCount; ++s) {
    const bool down = phases_[s].phase != FootPhase::kFlying;
    if (down == on_ground_[s]) continue;
    on_ground_[s] = down;
    // When in this step: where the crossed phase starts, else its end.
    const Side side = static_cast<Side>(s);
    const FootTimeline& t = asset_->timeline(side);
    const float at = static_cast<float>(down ? t.stance_start : t.flight_start);
    const float into = circular_span(u_before, at, n);
    const float frac = du > 0.0f && into > 0.0f && into <= du ? into / du : 1.0f;
    const float u = du > 0.0f ? fmod_frames(u_before + frac * du, n) : u_;
    FootEvent* ev =
        add_event(s, down ? FootEventType::kPlant : FootEventType::kLift, substep_start_ + frac * h, u);
    if (!ev) continue;  // more than kMaxFootEvents in one tick
    FootEvent& e = *ev;
    // Where the body was then (the path, plus its lag behind set_position()).
    PathState p = before;
    advance_path(c, params_, u_before, u_before + frac * du, &p);
    p.position += body_lag_;
    if (!down) {
      // The posed toe as the tick began: held where it was planted through
      // Departing, it leaves the ground there (the repair it carries then
      // decays in the air). Backward the heel leaves last: the ankle.
      const LegGeometry& g = asset_->leg(side);
      const int toe = g.tip != kNoJoint && !c.backward ? g.tip : c.legs.leg(side).foot;
      e.position = on_ground(transform_point(root_, model_[toe].translation));
    } else if (settings_.mode == ControllerMode::kGait) {
      // The goal the Landing foot settles to (compute_pose()); backward, the
      // toe it comes down on.
      const float ahead = circular_span(u, static_cast<float>(t.support_start), n);
      const FootLock lock = landing_lock(side, p, u, ahead);
      e.position = on_ground(c.backward ? toe_at(side, lock, u + ahead) : lock.position);
    } else {
      e.position = on_ground(fk_lock_at(side, p, params_, u).position);
    }
    // The animated ankle's speed: a central difference over half a frame
    // each way, at the cycle's rate now.
    const float rate = params_.cadence * c.fps;  // frames per second
    if (du > 0.0f && rate > 0.0f) {
      const float ua = std::max(frac * du - 0.5f, 0.0f), ub = frac * du + 0.5f;
      PathState pa = before, pb = before;
      advance_path(c, params_, u_before, u_before + ua, &pa);
      advance_path(c, params_, u_before, u_before + ub, &pb);
      const Vec3 a = fk_lock_at(side, pa, params_, u_before + ua).position;
      const Vec3 b = fk_lock_at(side, pb, params_, u_before + ub).position;
      e.speed = glm::length(b - a) / (ub - ua) * rate;
    }
  }
  // The body's lag behind set_position() closes over kFollowSeconds. The
  // locks are in the world and stay where they are.
  if (body_lag_ != Vec2(0.0f)) {
    const Vec2 lag = body_lag_ * std::exp(-h / (kFollowSeconds / 3.0f));
    body_lag_ = glm::length(lag) < 1e-5f ? Vec2(0.0f) : lag;
  }
}

FootEvent* Controller::add_event(int s, FootEventType type, float time, float u) {
  if (event_count_ >= kMaxFootEvents) {
    ++events_dropped_;
    return nullptr;
  }
  FootEvent& e = events_[event_count_++];
  e = {};
  e.side = static_cast<Side>(s);
  e.type = type;
  e.time = time;
  e.phase = type == FootEventType::kPlant ? FootPhase::kLanding : FootPhase::kFlying;
  e.cycle_frame = u;
  return &e;
}

}  // namespace gait
