// The controller's saved state: every state member, listed once in
// visit_state(), written and read by the same visitor walk, so save and load
// cannot disagree on the layout. The blob (docs/c-api.md, "Saved state"):
//
//   offset  size  field
//        0     8  tag "GAITCTRL"
//        8     4  version (kControllerStateVersion)
//       12     4  joint count of the asset
//       16     8  ParamIndex::fingerprint() of the controller's index
//       24     8  payload bytes
//       32     8  FNV-1a 64 of the payload
//       40     -  payload: the members in visit_state() order, each number
//                 little-endian (float: its IEEE 754 bits; int: 32 bits;
//                 bool and enums: one byte)
//
// A member added to Controller must be added to visit_state() (and the
// version raised): the round-trip test ticks a restored controller against
// the original bit for bit and catches a member that was left out.
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <type_traits>

#include "gait/runtime/controller.h"

namespace gait {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the state blob is little-endian; a big-endian port must swap bytes here");

constexpr char kTag[8] = {'G', 'A', 'I', 'T', 'C', 'T', 'R', 'L'};
constexpr size_t kHeaderBytes = 40;

uint64_t fnv1a(const uint8_t* p, size_t n) {
  uint64_t h = 14695981039346656037ull;
  for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

template <class T>
void put(uint8_t* at, T v) {
  std::memcpy(at, &v, sizeof v);
}
template <class T>
T get(const uint8_t* at) {
  T v;
  std::memcpy(&v, at, sizeof v);
  return v;
}

// The enums of the state and how many values each has.
template <class E>
constexpr int kEnumCount = 0;
template <> constexpr int kEnumCount<ControllerMode> = 3;
template <> constexpr int kEnumCount<RootMotion> = 2;
template <> constexpr int kEnumCount<LocomotionState> = 3;
template <> constexpr int kEnumCount<FootPhase> = 4;
template <> constexpr int kEnumCount<FootEventType> = 2;
template <> constexpr int kEnumCount<Side> = 2;
template <> constexpr int kEnumCount<TurnSide> = 3;
template <> constexpr int kEnumCount<FootContact> = 4;

// The structs of the state, field by field (a visitor V has operator() for
// float, int, bool, the enums above, and these).
template <class V> void fields(V& v, Vec2& x) { v(x.x); v(x.y); }
template <class V> void fields(V& v, Vec3& x) { v(x.x); v(x.y); v(x.z); }
template <class V> void fields(V& v, Quat& x) { v(x.x); v(x.y); v(x.z); v(x.w); }
template <class V> void fields(V& v, Transform& x) { v(x.translation); v(x.rotation); v(x.scale); }
template <class V> void fields(V& v, PathState& x) { v(x.position); v(x.heading); }
template <class V> void fields(V& v, DeformParams& x) { v(x.turn); v(x.stride); v(x.facing); v(x.cadence); }
template <class V> void fields(V& v, FootLock& x) { v(x.position); v(x.rotation); v(x.source_rotation); }
template <class V> void fields(V& v, Outcome& x) {
  v(x.speed_along); v(x.speed_across); v(x.turn_rate); v(x.facing_offset);
}
template <class V> void fields(V& v, PhaseState& x) { v(x.phase); v(x.progress); v(x.frames_to_support); v(x.backward); }
template <class V> void fields(V& v, FootState& x) {
  v(x.phase); v(x.locked); v(x.contact_part); v(x.contact); v(x.lock_position);
  v(x.ankle_position); v(x.ik_residual);
}
template <class V> void fields(V& v, RootDelta& x) { v(x.translation); v(x.yaw); }
template <class V> void fields(V& v, FootEvent& x) {
  v(x.side); v(x.type); v(x.time); v(x.position); v(x.speed); v(x.phase); v(x.cycle_frame);
}
template <class V> void fields(V& v, ControllerSettings& x) {
  v(x.mode); v(x.root_motion); v(x.max_speed); v(x.turn_gain); v(x.max_turn_rate);
  v(x.smoothing_time); v(x.stride_rate); v(x.turn_rate); v(x.facing_rate); v(x.cadence_rate);
  v(x.stand_speed); v(x.max_substep); v(x.max_tick); v(x.requery_interval); v(x.leg_clearance);
  v(x.turn_in_place_angle);
}
template <class V> void fields(V& v, ControllerLod& x) { v(x.skip_leg_repair); v(x.tick_interval); }

// Counts the payload bytes.
struct Sizer {
  size_t bytes = 0;
  void operator()(float&) { bytes += 4; }
  void operator()(int&) { bytes += 4; }
  void operator()(bool&) { bytes += 1; }
  template <class E> requires std::is_enum_v<E> void operator()(E&) { bytes += 1; }
  template <class T> requires(!std::is_enum_v<T> && !std::is_arithmetic_v<T>) void operator()(T& x) {
    fields(*this, x);
  }
  void pose(std::pmr::vector<Transform>& p) {
    bytes += 4;
    for (Transform& t : p) (*this)(t);
  }
  void events(FootEvent* e, int& count) {
    (*this)(count);
    for (int i = 0; i < count; ++i) (*this)(e[i]);
  }
};

struct Writer {
  uint8_t* at;
  void operator()(float& x) { put(at, std::bit_cast<uint32_t>(x)); at += 4; }
  void operator()(int& x) { put(at, static_cast<int32_t>(x)); at += 4; }
  void operator()(bool& x) { *at++ = x ? 1 : 0; }
  template <class E> requires std::is_enum_v<E> void operator()(E& x) {
    *at++ = static_cast<uint8_t>(x);
  }
  template <class T> requires(!std::is_enum_v<T> && !std::is_arithmetic_v<T>) void operator()(T& x) {
    fields(*this, x);
  }
  void pose(std::pmr::vector<Transform>& p) {
    int n = static_cast<int>(p.size());
    (*this)(n);
    for (Transform& t : p) (*this)(t);
  }
  void events(FootEvent* e, int& count) {
    (*this)(count);
    for (int i = 0; i < count; ++i) (*this)(e[i]);
  }
};

// Reads the payload. With `assign` false it only checks (every number
// finite, every enum and bool in range, the per-member checks), so that a
// bad blob changes nothing; then a second pass assigns.
struct Reader {
  const uint8_t* begin;
  const uint8_t* at;
  const uint8_t* end;
  bool assign;
  int joints;
  std::string error;  // the first failure

  bool take(size_t n) {
    if (!error.empty()) return false;
    if (static_cast<size_t>(end - at) < n) {
      fail("the payload ends early");
      return false;
    }
    return true;
  }
  void fail(const std::string& what) {
    if (error.empty())
      error = "byte " + std::to_string(kHeaderBytes + static_cast<size_t>(at - begin)) + ": " + what;
  }
  void operator()(float& x) {
    if (!take(4)) return;
    const float v = std::bit_cast<float>(get<uint32_t>(at));
    if (!std::isfinite(v)) fail("a number is not finite");
    if (assign) x = v;
    at += 4;
  }
  void operator()(int& x) {
    if (!take(4)) return;
    const int v = get<int32_t>(at);
    if (assign) x = v;
    at += 4;
  }
  void operator()(bool& x) {
    if (!take(1)) return;
    if (*at > 1) fail("a flag is neither 0 nor 1");
    if (assign) x = *at != 0;
    ++at;
  }
  template <class E> requires std::is_enum_v<E> void operator()(E& x) {
    if (!take(1)) return;
    if (*at >= kEnumCount<E>) fail("an enumeration is out of range");
    if (assign) x = static_cast<E>(*at);
    ++at;
  }
  template <class T> requires(!std::is_enum_v<T> && !std::is_arithmetic_v<T>) void operator()(T& x) {
    fields(*this, x);
  }
  int count() {  // a length: read in both passes
    int n = -1;
    if (take(4)) {
      n = get<int32_t>(at);
      at += 4;
    }
    return n;
  }
  void pose(std::pmr::vector<Transform>& p) {
    const int n = count();
    if (error.empty() && n != joints) fail("the pose has " + std::to_string(n) + " joints, not " +
                                           std::to_string(joints));
    if (!error.empty()) return;
    for (Transform& t : p) {
      Transform scratch = t;
      (*this)(assign ? t : scratch);
    }
  }
  void events(FootEvent* e, int& count) {
    const int n = this->count();
    if (error.empty() && (n < 0 || n > Controller::kMaxFootEvents)) fail("event count out of range");
    if (!error.empty()) return;
    if (assign) count = n;
    for (int i = 0; i < n; ++i) {
      FootEvent scratch = e[i];
      (*this)(assign ? e[i] : scratch);
    }
  }
};

// Runs a visitor over a scratch copy of each value in the checking pass:
// Reader::operator() then never writes the controller.
template <class V>
struct Pass {
  V& v;
  template <class T>
  void operator()(T& x) {
    if constexpr (std::is_same_v<V, Reader>) {
      if (!v.assign) {
        T scratch = x;
        v(scratch);
        return;
      }
    }
    v(x);
  }
  // A member with a condition on its value: `ok(value)`.
  template <class T, class Ok>
  void operator()(T& x, Ok ok, const char* what) {
    if constexpr (std::is_same_v<V, Reader>) {
      // The checking pass reads the value into the scratch (with assign
      // off the Reader would leave the scratch as it was, and the check
      // would judge the controller's own value; the bad one would then be
      // caught only in the assigning pass, after the members before it were
      // written).
      T scratch = x;
      const bool assign = v.assign;
      v.assign = true;
      v(assign ? x : scratch);
      v.assign = assign;
      if (v.error.empty() && !ok(assign ? x : scratch)) v.fail(std::string(what) + " out of range");
      return;
    }
    v(x);
  }
  void pose(std::pmr::vector<Transform>& p) { v.pose(p); }
  void events(FootEvent* e, int& count) { v.events(e, count); }
};

}  // namespace

template <class Visitor>
void Controller::visit_state(Visitor& v) {
  // Which walk it walks, first: load_state() reads it before the rest, and
  // turns round to it (the walks share the frame count; a query's sample
  // is bounded by the larger of their sample counts).
  v(backward_);
  const float n = static_cast<float>(asset_->cycle().frame_count);
  // (While a state is read, its samples are of the walk it says it walks:
  // load_state() sets state_walk_.)
  const int samples = static_cast<int>((state_walk_ ? *state_walk_ : *asset_).samples().size());
  auto frame = [n](float u) { return u >= 0.0f && u < n; };
  auto sample_or_none = [samples](int s) { return s >= -1 && s < samples; };
  // Settings and level of detail.
  v(settings_);
  v(lod_);
  // The index queries' frame-coherence caches.
  for (ParamIndex::Context& q : queries_) {
    for (float& k : q.key) v(k);
    v(q.margin2);
    v(q.sample, sample_or_none, "a query's sample");
  }
  // Motion.
  v(u_, frame, "the cycle frame");
  v(path_);
  v(params_);
  v(target_);
  v(quality_);
  v(state_);
  v(stand_at_, frame, "the stand frame");
  // The feet: which are planted (or held at a stand) and where, their
  // phases at phases_u_, and the push keep_legs_apart() gave them in the
  // last pose.
  for (bool& l : locked_) v(l);
  for (bool& h : held_) v(h);
  for (bool& f : unplanted_) v(f);
  for (FootLock& l : locks_) v(l);
  for (PhaseState& p : phases_) v(p);
  v(phases_u_);
  for (Vec3& p : push_) v(p);
  // The repair of each foot in the last pose, and what a lifted foot
  // carries into the air.
  for (Vec3& o : repair_offset_) v(o);
  for (Vec3& o : air_offset_) v(o);
  for (Vec3& o : landing_offset_) v(o);
  // The last query and the stop.
  v(last_query_);
  v(last_speed_);
  v(stop_target_);
  v(has_stop_target_);
  v(stop_stride_limit_);
  v(pivot_);
  v(pivot_time_);
  v(pivot_failed_);
  v(pivot_failed_heading_);
  v(turn_side_);
  v(twist_);
  v(since_query_);
  v(alpha_h_);
  v(alpha_);
  // Outputs of the last tick.
  v.pose(local_);
  v.pose(model_);
  v(root_);
  for (FootState& f : feet_)
    v(f, [](const FootState& x) { return x.contact >= 0.0f && x.contact <= 1.0f; },
      "a foot's contact weight");
  // Engine integration.
  v(substep_start_);
  v(gathered_);
  v(smooth_);
  v(chord_yaw_);
  v(body_lag_);
  v(out_root_);
  v(last_out_root_);
  v(root_delta_);
  for (bool& g : on_ground_) v(g);
  v.events(events_, event_count_);
  v(events_dropped_);
}

size_t Controller::state_size() const {
  Sizer s;
  Pass<Sizer> p{s};
  const_cast<Controller*>(this)->visit_state(p);  // the sizer reads nothing
  return kHeaderBytes + s.bytes;
}

Status Controller::save_state(std::span<uint8_t> out, size_t* size) const {
  if (!size) return {StatusCode::kInvalidArgument, "save_state: size is null"};
  const size_t need = state_size();
  *size = need;
  if (out.empty()) return Status::Ok();
  if (out.size() < need)
    return {StatusCode::kOutOfRange, "save_state: the buffer holds " + std::to_string(out.size()) +
                                         " bytes; the state needs " + std::to_string(need)};
  Writer w{out.data() + kHeaderBytes};
  Pass<Writer> p{w};
  // The writer reads the members only; visit_state() takes them by reference.
  const_cast<Controller*>(this)->visit_state(p);
  std::memcpy(out.data(), kTag, sizeof kTag);
  put(out.data() + 8, kControllerStateVersion);
  put(out.data() + 12, static_cast<uint32_t>(joint_count()));
  put(out.data() + 16, index().fingerprint());
  put(out.data() + 24, static_cast<uint64_t>(need - kHeaderBytes));
  put(out.data() + 32, fnv1a(out.data() + kHeaderBytes, need - kHeaderBytes));
  return Status::Ok();
}

Status Controller::load_state(std::span<const uint8_t> blob) {
  auto corrupt = [](const std::string& what) {
    return Status{StatusCode::kCorrupt, "load_state: " + what};
  };
  if (blob.size() < kHeaderBytes)
    return corrupt("the blob is " + std::to_string(blob.size()) + " bytes, shorter than its " +
                   std::to_string(kHeaderBytes) + "-byte header");
  if (std::memcmp(blob.data(), kTag, sizeof kTag) != 0)
    return corrupt("not a controller state (the tag is not GAITCTRL)");
  const uint32_t version = get<uint32_t>(blob.data() + 8);
  if (version != kControllerStateVersion)
    return {StatusCode::kUnsupported, "load_state: the state is of version " +
                                          std::to_string(version) + "; this library reads version " +
                                          std::to_string(kControllerStateVersion)};
  const uint32_t joints = get<uint32_t>(blob.data() + 12);
  const uint64_t fingerprint = get<uint64_t>(blob.data() + 16);
  if (joints != static_cast<uint32_t>(joint_count()) || fingerprint != index().fingerprint()) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "load_state: the state belongs to another asset or index (%u joints, fingerprint "
                  "%016llx; this controller's: %d joints, %016llx)",
                  joints, static_cast<unsigned long long>(fingerprint), joint_count(),
                  static_cast<unsigned long long>(index().fingerprint()));
    return {StatusCode::kInvalidArgument, text};
  }
  const uint64_t payload = get<uint64_t>(blob.data() + 24);
  if (payload != blob.size() - kHeaderBytes)
    return corrupt("the header gives " + std::to_string(payload) + " payload bytes; the blob has " +
                   std::to_string(blob.size() - kHeaderBytes));
  if (fnv1a(blob.data() + kHeaderBytes, payload) != get<uint64_t>(blob.data() + 32))
    return corrupt("the payload's checksum does not match (damaged in transit?)");
  const uint8_t* begin = blob.data() + kHeaderBytes;
  // The walk the state walks, its first member: its samples bound the
  // query caches' (the walks' sample counts differ).
  if (payload < 1 || begin[0] > 1) return corrupt("the walk's direction is not 0 or 1");
  const bool back = begin[0] != 0;
  if (back && !backward_ && !other_.index)
    return corrupt("the state walks backward; this controller has no backward walk");
  struct WalkScope {
    const MotionAsset*& at;
    ~WalkScope() { at = nullptr; }
  } scope{state_walk_};
  state_walk_ = back == backward_ ? asset_ : &other_.index->asset();
  for (bool assign : {false, true}) {
    Reader r{begin, begin, begin + payload, assign, joint_count(), {}};
    Pass<Reader> p{r};
    visit_state(p);
    if (r.error.empty() && r.at != r.end) r.fail("bytes left over after the last member");
    if (!r.error.empty()) return corrupt(r.error);  // only in the checking pass
    if (!assign) {

      // The settings as a whole, and the level of detail.
      ControllerSettings s = settings_;
      ControllerLod l = lod_;
      Reader rs{begin, begin, begin + payload, true, joint_count(), {}};
      bool walk = false;  // the first member (visit_state()), read above
      rs(walk);
      fields(rs, s);
      fields(rs, l);
      const Status ok = validate(s);
      if (!ok.ok()) return corrupt(ok.message());
      if (!(l.tick_interval >= 0.0f && l.tick_interval <= 1.0f))
        return corrupt("the level of detail's tick_interval is out of range");
      // The walk it saved, before the members that belong to it are read.
      if (back != backward_) {
        swap_walks();
        backward_ = back;
      }
    }
  }
  return Status::Ok();
}

}  // namespace gait
