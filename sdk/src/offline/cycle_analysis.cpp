// Cycle analysis: from an imported clip to one self-concatenating,
// loop-closed Cycle with the four foot phases per foot. This file checks the
// input, runs the steps in order (cycle_steps.h names the file of each) and
// writes the report.
#include "gait/offline/cycle_analysis.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cycle_steps.h"
#include "gait/core/fk.h"
#include "gait/offline/walk_check.h"

namespace gait {
namespace {

float leg_length(const Skeleton& s, const LegMap& legs) {
  std::vector<Transform> model(s.joint_count());
  local_to_model_unchecked(s.parents, s.rest, model);
  float sum = 0.0f;
  for (const LegJoints& l : legs.legs)
    sum += glm::length(model[l.lower].translation - model[l.upper].translation) +
           glm::length(model[l.foot].translation - model[l.lower].translation);
  return sum / kSideCount;
}

}  // namespace

CycleReport summarize_cycle(const Cycle& c) {
  CycleReport r;
  r.frames = c.frame_count;
  r.fps = c.fps;
  r.duration_s = c.duration();
  r.stride_length_m = c.cycle_length();
  r.speed_mps = r.duration_s > 0 ? r.stride_length_m / r.duration_s : 0.0f;
  r.leg_length_m = leg_length(c.skeleton, c.legs);
  const int n = c.frame_count;
  int both = 0;
  for (int f = 0; f < n; ++f) {
    bool all = true;
    for (int s = 0; s < kSideCount; ++s)
      all = all && c.phases[s][f] != FootPhase::kFlying;
    both += all;
  }
  r.double_support_fraction = n ? static_cast<float>(both) / n : 0.0f;
  for (int s = 0; s < kSideCount; ++s) {
    FootReport& fr = r.feet[s];
    int stance = 0;
    for (int f = 0; f < n; ++f) stance += c.phases[s][f] != FootPhase::kFlying;
    fr.stance_fraction = n ? static_cast<float>(stance) / n : 0.0f;
    for (int f = 0; f < n;) {
      int e = f;
      while (e < n && c.phases[s][e] == c.phases[s][f]) ++e;
      fr.phases.push_back({c.phases[s][f], static_cast<float>(f) / n,
                           static_cast<float>(e) / n});
      f = e;
    }
  }
  return r;
}

Result<CycleAnalysis> analyze_cycle(const Character& ch, const LegMap& legs,
                                    const CycleAnalysisOptions& o) {
  const Skeleton& s = ch.skeleton;
  GAIT_RETURN_IF_ERROR(s.validate());
  GAIT_RETURN_IF_ERROR(ch.clip.validate());
  GAIT_RETURN_IF_ERROR(legs.validate(s));
  if (ch.clip.joint_count != s.joint_count())
    return Status{StatusCode::kInvalidArgument, "clip and skeleton joint counts differ"};
  if (!(o.target_fps > 0.0f) || !(o.contact_height > 0.0f) || !(o.contact_speed > 0.0f))
    return Status{StatusCode::kInvalidArgument,
                  "cycle analysis options must be positive"};
  int first = o.first_frame < 0 ? 0 : o.first_frame;
  int last = o.last_frame < 0 ? ch.clip.frame_count - 1 : o.last_frame;
  if (first >= ch.clip.frame_count || last >= ch.clip.frame_count || last < first)
    return Status{StatusCode::kOutOfRange,
                  "frames " + std::to_string(first) + ".." + std::to_string(last) +
                      " are outside the clip's 0.." +
                      std::to_string(ch.clip.frame_count - 1)};
  const int f_count = last - first + 1;
  if (f_count < 8)
    return Status{StatusCode::kUnsupported,
                  "the clip has " + std::to_string(f_count) +
                      " frames; a walk cycle needs at least 8"};
  const float leg = leg_length(s, legs);
  if (!(leg > 0.05f))
    return Status{StatusCode::kUnsupported, "the legs have no length in the rest pose"};

  // The source frames in world space above the floor, with root motion,
  // facing, pose features and contacts.
  const cycle_steps::SourceTake take =
      cycle_steps::read_source_take(ch, legs, first, f_count, leg, o);
  // The window of them that becomes the cycle.
  cycle_steps::CycleWindow window = cycle_steps::choose_cycle_window(take);
  // Root trajectory, the loop closed, the canonical frame, resampled.
  CycleAnalysis out;
  out.cycle = cycle_steps::close_cycle(ch, take, window, o.target_fps);
  Cycle& c = out.cycle;
  // Phases per foot; the cycle starts in the right foot's flight.
  GAIT_RETURN_IF_ERROR(cycle_steps::set_phases(&c, take.feet, leg, o, ch.name));
  GAIT_RETURN_IF_ERROR(c.validate());

  out.report = summarize_cycle(c);
  out.report.seam_error = window.seam_error;
  out.report.source_first = first + window.start;
  out.report.source_last = first + window.start + window.length -
                           (window.mode == cycle_steps::CycleWindow::Mode::kWrap ? 1 : 0);
  out.report.root_motion_derived = take.root_motion_derived;
  out.report.peak_speed_mps = window.peak_speed;
  out.report.selection = window.selection;
  out.report.candidates = std::move(window.candidates);
  GAIT_RETURN_IF_ERROR(check_walk(out.report, ch.name, ch.clip.fps));
  return out;
}

std::string format_cycle_report(const CycleAnalysis& a) {
  const CycleReport& r = a.report;
  std::ostringstream o;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "cycle: %d frames at %.2f fps = %.3f s, stride %.3f m, speed %.3f m/s\n"
                "source frames %d..%d, seam error %.4f m, root motion %s, leg %.3f m\n"
                "double support %.1f %%\n",
                r.frames, r.fps, r.duration_s, r.stride_length_m, r.speed_mps,
                r.source_first, r.source_last, r.seam_error,
                r.root_motion_derived ? "derived from the stance feet" : "from the hips",
                r.leg_length_m, 100.0f * r.double_support_fraction);
  o << buf;
  if (!r.candidates.empty()) {
    std::snprintf(buf, sizeof buf, "chosen from %zu candidate windows (peak walking speed %.3f m/s): ",
                  r.candidates.size(), r.peak_speed_mps);
    o << buf << r.selection << "\n";
  }
  static const char kLetter[] = {'F', 'L', 'S', 'D'};
  for (int side : {static_cast<int>(Side::kRight), static_cast<int>(Side::kLeft)}) {
    std::snprintf(buf, sizeof buf, "%-5s stance %.1f %%  ", side_name(static_cast<Side>(side)),
                  100.0f * r.feet[side].stance_fraction);
    o << buf;
    for (FootPhase p : a.cycle.phases[side]) o << kLetter[static_cast<int>(p)];
    o << "\n";
  }
  o << "(F Flying, L Landing, S Supporting, D Departing; one letter per frame)\n";
  o << "phase        right             left\n";
  for (int side : {static_cast<int>(Side::kRight), static_cast<int>(Side::kLeft)}) {
    o << side_name(static_cast<Side>(side)) << ":";
    for (const PhaseInterval& p : r.feet[side].phases) {
      std::snprintf(buf, sizeof buf, " %s [%.3f, %.3f)", foot_phase_name(p.phase), p.start, p.end);
      o << buf;
    }
    o << "\n";
  }
  return o.str();
}

std::string cycle_report_json(const CycleReport& r, int indent) {
  nlohmann::ordered_json j;
  j["frames"] = r.frames;
  j["fps"] = r.fps;
  j["duration_s"] = r.duration_s;
  j["stride_length_m"] = r.stride_length_m;
  j["speed_mps"] = r.speed_mps;
  j["seam_error"] = r.seam_error;
  j["seam_error_unit"] = "m";
  j["source_frames"] = {r.source_first, r.source_last};
  j["root_motion_derived"] = r.root_motion_derived;
  j["double_support_fraction"] = r.double_support_fraction;
  j["leg_length_m"] = r.leg_length_m;
  for (int side = 0; side < kSideCount; ++side) {
    nlohmann::ordered_json f;
    f["stance_fraction"] = r.feet[side].stance_fraction;
    f["phases"] = nlohmann::json::array();
    for (const PhaseInterval& p : r.feet[side].phases)
      f["phases"].push_back({{"phase", foot_phase_name(p.phase)}, {"start", p.start}, {"end", p.end}});
    j["feet"][side_name(static_cast<Side>(side))] = f;
  }
  j["peak_walking_speed_mps"] = r.peak_speed_mps;
  j["selection"] = r.selection;
  j["candidates"] = nlohmann::json::array();
  for (const CycleCandidate& c : r.candidates) {
    nlohmann::ordered_json o;
    o["source_frames"] = {c.source_first, c.source_last};
    o["speed_mps"] = c.speed_mps;
    o["seam_error"] = c.seam_error;
    o["seam_score"] = c.seam_score;
    o["speed_change"] = c.speed_change;
    o["double_support_fraction"] = c.double_support_fraction;
    o["steady"] = c.steady;
    o["walking"] = c.walking;
    o["chosen"] = c.chosen;
    if (!c.rejected.empty()) o["rejected"] = c.rejected;
    j["candidates"].push_back(o);
  }
  return j.dump(indent);
}

}  // namespace gait