// Any humanoid walk: legs found by structure whatever the joint names, the
// cycle taken from the steady walking part of a real take, BVH units and up
// axes. Every input here is written by the test from the shared clips.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "clip_cases.h"
#include "dialects.h"
#include "gait/core/fk.h"
#include "gait/offline/gltf_exporter.h"

namespace gait {
namespace {

namespace fs = std::filesystem;
using test::Dialect;
using test::dialects;
using test::rename_map;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

// Renames the ROOT and JOINT names of a BVH text.
std::string rename_bvh(const std::string& text, const std::map<std::string, std::string>& names) {
  std::istringstream in(text);
  std::ostringstream out;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string key, name;
    words >> key >> name;
    if ((key == "ROOT" || key == "JOINT") && names.count(name)) {
      const size_t at = line.find(name, line.find(key) + key.size());
      line.replace(at, name.size(), names.at(name));
    }
    out << line << "\n";
  }
  return out.str();
}

std::string leg_text(const Skeleton& s, const LegMap& m) {
  auto n = [&](int j) { return j == kNoJoint ? std::string("-") : s.names[j]; };
  std::string t = "hips " + n(m.hips);
  for (int side = 0; side < kSideCount; ++side) {
    const LegJoints& l = m.legs[side];
    t += std::string(", ") + side_name(static_cast<Side>(side)) + " " + n(l.upper) + ">" +
         n(l.lower) + ">" + n(l.foot) + ">" + n(l.toe);
  }
  return t;
}

void expect_same_legs(const LegMap& a, const LegMap& b) {
  EXPECT_EQ(a.hips, b.hips);
  for (int side = 0; side < kSideCount; ++side) {
    EXPECT_EQ(a.legs[side].upper, b.legs[side].upper) << side;
    EXPECT_EQ(a.legs[side].lower, b.legs[side].lower) << side;
    EXPECT_EQ(a.legs[side].foot, b.legs[side].foot) << side;
    EXPECT_EQ(a.legs[side].toe, b.legs[side].toe) << side;
  }
}

// The whole analysis: the report's JSON and every number of the cycle.
void expect_same_analysis(const CycleAnalysis& a, const CycleAnalysis& b) {
  EXPECT_EQ(cycle_report_json(a.report), cycle_report_json(b.report));
  ASSERT_EQ(a.cycle.locals.size(), b.cycle.locals.size());
  for (size_t i = 0; i < a.cycle.locals.size(); ++i) {
    ASSERT_EQ(a.cycle.locals[i].translation, b.cycle.locals[i].translation) << i;
    ASSERT_EQ(a.cycle.locals[i].rotation, b.cycle.locals[i].rotation) << i;
  }
  ASSERT_EQ(a.cycle.root.size(), b.cycle.root.size());
  for (size_t i = 0; i < a.cycle.root.size(); ++i) {
    EXPECT_EQ(a.cycle.root[i].x, b.cycle.root[i].x);
    EXPECT_EQ(a.cycle.root[i].z, b.cycle.root[i].z);
    EXPECT_EQ(a.cycle.root[i].yaw, b.cycle.root[i].yaw);
  }
  for (int side = 0; side < kSideCount; ++side) EXPECT_EQ(a.cycle.phases[side], b.cycle.phases[side]);
}

Result<CycleAnalysis> analyze(const Character& ch, LegMap* legs_out = nullptr) {
  Result<LegMap> legs = detect_leg_map(ch);
  if (!legs.ok()) return legs.status();
  if (legs_out) *legs_out = *legs;
  return analyze_cycle(ch, *legs);
}

void print_row(const std::string& clip, const std::string& variant, const Skeleton& s,
               const LegMap& legs, const CycleReport& r, bool same) {
  std::printf("[any-walk] %-10s %-9s %s | %d frames, source %d..%d, stride %.4f m, %.4f m/s, "
              "seam %.4f m | %s\n",
              clip.c_str(), variant.c_str(), leg_text(s, legs).c_str(), r.frames, r.source_first,
              r.source_last, r.stride_length_m, r.speed_mps, r.seam_error,
              same ? "same as the original" : "DIFFERENT");
}

// ---------------------------------------------------------------------------
// Legs by structure: every shared clip, renamed into every dialect.

TEST(LegsByStructure, SharedClipsFindTheKnownChains) {
  GAIT_REQUIRE_DATA(data);
  struct Known {
    const char* file;
    const char* hips;
    const char* left[4];
    const char* right[4];
  };
  const Known known[] = {
      {"bvh/cmu_02_01_walk.bvh", "Hips", {"LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase"},
       {"RightUpLeg", "RightLeg", "RightFoot", "RightToeBase"}},
      // The Daz foot has only an End Site after it: a tip, no toe joint.
      {"bvh/cmu_16_15_walk.bvh", "hip", {"lThigh", "lShin", "lFoot", nullptr},
       {"rThigh", "rShin", "rFoot", nullptr}},
      {"gltf/CesiumMan.glb", "Skeleton_torso_joint_1",
       {"leg_joint_L_1", "leg_joint_L_2", "leg_joint_L_3", "leg_joint_L_5"},
       {"leg_joint_R_1", "leg_joint_R_2", "leg_joint_R_3", "leg_joint_R_5"}},
  };
  for (const Known& k : known) {
    SCOPED_TRACE(k.file);
    Result<Character> ch = import_character((data / k.file).string());
    ASSERT_TRUE(ch.ok()) << ch.status().to_string();
    Result<LegMap> legs = detect_leg_map(*ch);
    ASSERT_TRUE(legs.ok()) << legs.status().to_string();
    const Skeleton& s = ch->skeleton;
    EXPECT_EQ(legs->hips, s.find(k.hips));
    for (int side = 0; side < kSideCount; ++side) {
      const char* const* want = side == 0 ? k.left : k.right;
      const LegJoints& l = legs->legs[side];
      EXPECT_EQ(l.upper, s.find(want[0]));
      EXPECT_EQ(l.lower, s.find(want[1]));
      EXPECT_EQ(l.foot, s.find(want[2]));
      EXPECT_EQ(l.toe, want[3] ? s.find(want[3]) : kNoJoint);
    }
  }
  const Character walker = builtin_character();
  Result<LegMap> legs = detect_leg_map(walker);
  ASSERT_TRUE(legs.ok()) << legs.status().to_string();
  EXPECT_EQ(legs->legs[0].upper, walker.skeleton.find("LeftUpLeg"));
  EXPECT_EQ(legs->legs[1].toe, walker.skeleton.find("RightToeBase"));
}

TEST(LegsByStructure, RenamedBvhClipsAnalyseAsTheOriginals) {
  GAIT_REQUIRE_DATA(data);
  const fs::path dir = test::temp_dir("any_walk_renamed");
  for (const char* file : {"bvh/cmu_02_01_walk.bvh", "bvh/cmu_16_15_walk.bvh"}) {
    Result<Character> original = import_character((data / file).string());
    ASSERT_TRUE(original.ok()) << original.status().to_string();
    LegMap legs;
    Result<CycleAnalysis> base = analyze(*original, &legs);
    ASSERT_TRUE(base.ok()) << base.status().to_string();
    const std::string text = read_text(data / file);
    const std::string stem = fs::path(file).stem().string();
    for (const Dialect& d : dialects()) {
      SCOPED_TRACE(std::string(file) + " as " + d.name);
      const fs::path out = dir / (stem + "_" + d.name + ".bvh");
      write_text(out, rename_bvh(text, rename_map(original->skeleton, legs, d)));
      Result<Character> renamed = import_character(out.string());
      ASSERT_TRUE(renamed.ok()) << renamed.status().to_string();
      ASSERT_NE(renamed->skeleton.names, original->skeleton.names);
      LegMap renamed_legs;
      Result<CycleAnalysis> a = analyze(*renamed, &renamed_legs);
      ASSERT_TRUE(a.ok()) << a.status().to_string();
      expect_same_legs(renamed_legs, legs);
      expect_same_analysis(*a, *base);
      print_row(stem.substr(0, 9), d.name, renamed->skeleton, renamed_legs, a->report,
                !testing::Test::HasFailure());
    }
  }
}

TEST(LegsByStructure, RenamedBuiltinWalkerAnalysesAsTheOriginal) {
  const Character original = builtin_character();
  LegMap legs;
  Result<CycleAnalysis> base = analyze(original, &legs);
  ASSERT_TRUE(base.ok()) << base.status().to_string();
  for (const Dialect& d : dialects()) {
    SCOPED_TRACE(d.name);
    Character renamed = original;
    const auto names = rename_map(original.skeleton, legs, d);
    for (std::string& n : renamed.skeleton.names) n = names.at(n);
    LegMap renamed_legs;
    Result<CycleAnalysis> a = analyze(renamed, &renamed_legs);
    ASSERT_TRUE(a.ok()) << a.status().to_string();
    expect_same_legs(renamed_legs, legs);
    expect_same_analysis(*a, *base);
    print_row("builtin", d.name, renamed.skeleton, renamed_legs, a->report,
              !testing::Test::HasFailure());
  }
}

TEST(LegsByStructure, NoTwoLegsNamesWhatWasFound) {
  // A one-legged figure: hips, a spine and one leg.
  Skeleton s;
  auto add = [&](const char* name, int parent, Vec3 t) {
    s.names.push_back(name);
    s.parents.push_back(parent);
    Transform x;
    x.translation = t;
    s.rest.push_back(x);
    return static_cast<int>(s.names.size()) - 1;
  };
  const int hips = add("pelvis", kNoJoint, {0, 1, 0});
  add("chest", hips, {0, 0.4f, 0});
  const int a = add("a", hips, {0.1f, -0.05f, 0});
  const int b = add("b", a, {0, -0.45f, 0});
  const int c = add("c", b, {0, -0.45f, 0});
  add("d", c, {0, -0.05f, 0.12f});
  Result<LegMap> legs = detect_leg_map(s);
  ASSERT_FALSE(legs.ok());
  EXPECT_EQ(legs.status().code(), StatusCode::kNotFound);
  const std::string m = legs.status().message();
  EXPECT_NE(m.find("found no two legs"), std::string::npos) << m;
  EXPECT_NE(m.find("'d'"), std::string::npos) << m;  // the lowest joint
  EXPECT_NE(m.find("--legs"), std::string::npos) << m;
  EXPECT_NE(m.find("ASF/AMC"), std::string::npos) << m;  // the schemes are listed
}

// ---------------------------------------------------------------------------
// Real takes: a standing start, the walk, a slow stop, a standing end.

struct Take {
  Character character;
  int walk_first = 0;  // the frames played at full speed
  int walk_last = 0;
};

// Holds the walk's first pose `hold_s`, plays the walk, slows it to a stop
// over `slow_s` (the playback rate falls linearly from 1 to 0), holds the last
// pose. With `turn_deg`, the walk turns that much over one second from the
// middle of the full-speed part (its root steps rotated, not the path bent
// after the fact).
Take build_take(const Character& walk, float turn_deg, float hold_s = 2.0f, float slow_s = 1.2f) {
  const Clip& src = walk.clip;
  const float fps = src.fps;
  const float walk_s = src.duration();
  const float full_s = walk_s - 0.5f * slow_s;  // the slow part plays slow_s / 2 of the walk
  std::vector<float> times;  // source time of each take frame
  const int hold = static_cast<int>(std::lround(hold_s * fps));
  for (int k = 0; k < hold; ++k) times.push_back(0.0f);
  Take take;
  take.walk_first = static_cast<int>(times.size());
  for (int i = 0; i / fps <= full_s; ++i) times.push_back(i / fps);
  take.walk_last = static_cast<int>(times.size()) - 1;
  const float slow_from = times.back();
  const int slow = static_cast<int>(std::lround(slow_s * fps));
  for (int m = 1; m <= slow; ++m) {
    const float tau = m / fps;
    times.push_back(std::min(walk_s, slow_from + tau - tau * tau / (2.0f * slow_s)));
  }
  for (int k = 0; k < hold; ++k) times.push_back(walk_s);

  Character& ch = take.character;
  ch = walk;
  ch.name = walk.name + "_take";
  ch.clip.frame_count = static_cast<int>(times.size());
  ch.clip.locals.assign(times.size() * src.joint_count, Transform{});
  for (size_t f = 0; f < times.size(); ++f)
    EXPECT_TRUE(src.sample(times[f], ch.clip.frame(static_cast<int>(f))).ok());
  if (turn_deg != 0.0f) {
    const int turn_from = (take.walk_first + take.walk_last) / 2;
    for (int j = 0; j < ch.skeleton.joint_count(); ++j) {
      if (ch.skeleton.parents[j] != kNoJoint) continue;
      Vec3 prev_src = ch.clip.frame(0)[j].translation, prev_out = prev_src;
      for (int f = 1; f < ch.clip.frame_count; ++f) {
        Transform& t = ch.clip.frame(f)[j];
        const float u = std::clamp((f - turn_from) / fps, 0.0f, 1.0f);
        const Quat yaw = glm::angleAxis(u * turn_deg * kPi / 180.0f, Vec3(0, 1, 0));
        const Vec3 step = t.translation - prev_src;
        prev_src = t.translation;
        const Vec3 flat = yaw * Vec3(step.x, 0.0f, step.z);
        t.translation = Vec3(prev_out.x + flat.x, t.translation.y, prev_out.z + flat.z);
        t.rotation = glm::normalize(yaw * t.rotation);
        prev_out = t.translation;
      }
    }
  }
  return take;
}

TEST(RealTakes, CycleComesFromTheSteadyWalk) {
  GAIT_REQUIRE_DATA(data);
  const fs::path dir = test::temp_dir("any_walk_takes");
  for (const char* file : {"bvh/cmu_02_01_walk.bvh", "bvh/cmu_16_15_walk.bvh"}) {
    Result<Character> walk = import_character((data / file).string());
    ASSERT_TRUE(walk.ok()) << walk.status().to_string();
    Result<CycleAnalysis> plain = analyze(*walk);
    ASSERT_TRUE(plain.ok()) << plain.status().to_string();
    for (float turn : {0.0f, 40.0f}) {
      const Take take = build_take(*walk, turn);
      SCOPED_TRACE(std::string(file) + (turn != 0.0f ? " with a turn" : ""));
      Result<CycleAnalysis> a = analyze(take.character);
      ASSERT_TRUE(a.ok()) << a.status().to_string();
      const CycleReport& r = a->report;
      std::printf("[any-walk] take %s%s: %d frames, walk %d..%d, chosen %d..%d at %.3f m/s "
                  "(the clip alone: %.3f m/s), seam %.4f m, %zu candidates: %s\n",
                  fs::path(file).stem().c_str(), turn != 0.0f ? " turning 40 deg" : "",
                  take.character.clip.frame_count, take.walk_first, take.walk_last,
                  r.source_first, r.source_last, r.speed_mps, plain->report.speed_mps,
                  r.seam_error, r.candidates.size(), r.selection.c_str());
      for (const CycleCandidate& c : r.candidates)
        std::printf("[any-walk]   candidate %d..%d %.3f m/s seam %.4f m%s%s\n", c.source_first,
                    c.source_last, c.speed_mps, c.seam_error, c.chosen ? " CHOSEN" : "",
                    c.rejected.empty() ? "" : (" rejected: " + c.rejected).c_str());
      EXPECT_GE(r.source_first, take.walk_first);
      EXPECT_LE(r.source_last, take.walk_last);
      EXPECT_GE(r.speed_mps, 0.8f * plain->report.speed_mps);
      EXPECT_GT(r.double_support_fraction, 0.0f);
      // The standing and stopping windows were seen and turned down.
      int slow = 0;
      for (const CycleCandidate& c : r.candidates) slow += !c.steady;
      EXPECT_GT(slow, 0);
      // The same take through a file: the .glb export, resampled at 30 fps.
      const fs::path glb = dir / (fs::path(file).stem().string() + (turn != 0.0f ? "_turn" : "") +
                                  "_take.glb");
      ASSERT_TRUE(export_glb(take.character, glb.string()).ok());
      Result<Character> back = import_character(glb.string());
      ASSERT_TRUE(back.ok()) << back.status().to_string();
      Result<CycleAnalysis> b = analyze(*back);
      ASSERT_TRUE(b.ok()) << b.status().to_string();
      const float to_30 = back->clip.fps / take.character.clip.fps;
      EXPECT_GE(b->report.source_first, take.walk_first * to_30 - 1.0f);
      EXPECT_LE(b->report.source_last, take.walk_last * to_30 + 1.0f);
    }
  }
}

TEST(RealTakes, FramesChooseTheRangeByHand) {
  GAIT_REQUIRE_DATA(data);
  Result<Character> walk = import_character((data / "bvh/cmu_02_01_walk.bvh").string());
  ASSERT_TRUE(walk.ok());
  const Take take = build_take(*walk, 0.0f);
  Result<LegMap> legs = detect_leg_map(take.character);
  ASSERT_TRUE(legs.ok());
  CycleAnalysisOptions o;
  o.first_frame = take.walk_first + 20;
  o.last_frame = take.walk_last - 20;
  Result<CycleAnalysis> a = analyze_cycle(take.character, *legs, o);
  ASSERT_TRUE(a.ok()) << a.status().to_string();
  EXPECT_GE(a->report.source_first, o.first_frame);
  EXPECT_LE(a->report.source_last, o.last_frame);
  for (const CycleCandidate& c : a->report.candidates) {
    EXPECT_GE(c.source_first, o.first_frame);
    EXPECT_LE(c.source_last, o.last_frame);
  }
  o.last_frame = take.character.clip.frame_count;  // one past the end
  Result<CycleAnalysis> bad = analyze_cycle(take.character, *legs, o);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kOutOfRange);
}

// ---------------------------------------------------------------------------
// Units and axes: the same take written in metres, centimetres, inches, and
// Z-up (a basis change of +90 degrees about X: y -> z, z -> -y).

// Rewrites a BVH text: lengths (offsets, position channels) times `scale`;
// with `z_up`, every vector and rotation axis goes through the basis change
// (an X axis stays, a Y axis becomes Z, a Z axis becomes -Y).
std::string rewrite_bvh(const std::string& text, double scale, bool z_up) {
  std::istringstream in(text);
  std::ostringstream out;
  out.precision(9);
  std::string line;
  std::vector<std::string> channels;  // every channel in file order
  bool motion = false, values = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (values) {
      std::vector<double> v;
      std::istringstream all(line);
      for (double x; all >> x;) v.push_back(x);
      std::vector<double> o = v;
      for (size_t c = 0; c < channels.size() && c < v.size(); ++c) {
        const bool pos = channels[c].find("position") != std::string::npos;
        if (pos) o[c] = v[c] * scale;
        if (z_up && channels[c][0] == 'Z') o[c] = -o[c];
      }
      for (size_t c = 0; c < o.size(); ++c) out << (c ? " " : "") << o[c];
      out << "\n";
      continue;
    }
    if (key == "OFFSET") {
      double x, y, z;
      words >> x >> y >> z;
      x *= scale, y *= scale, z *= scale;
      const size_t at = line.find("OFFSET");
      out << line.substr(0, at) << "OFFSET ";
      if (z_up)
        out << x << " " << -z << " " << y << "\n";
      else
        out << x << " " << y << " " << z << "\n";
      continue;
    }
    if (key == "CHANNELS") {
      int n = 0;
      words >> n;
      const size_t at = line.find("CHANNELS");
      out << line.substr(0, at) << "CHANNELS " << n;
      for (int i = 0; i < n; ++i) {
        std::string c;
        words >> c;
        channels.push_back(c);
        // The value of a Z channel moves to Y negated, a Y channel to Z.
        if (z_up && (c[0] == 'Y' || c[0] == 'Z')) c[0] = c[0] == 'Y' ? 'Z' : 'Y';
        out << " " << c;
      }
      out << "\n";
      continue;
    }
    if (key == "MOTION") motion = true;
    if (motion && key == "Frame") values = true;  // "Frame Time:" ends the header
    out << line << "\n";
  }
  return out.str();
}

void expect_close_analysis(const CycleAnalysis& a, const CycleAnalysis& b, float tol) {
  const CycleReport &x = a.report, &y = b.report;
  EXPECT_EQ(x.frames, y.frames);
  EXPECT_EQ(x.source_first, y.source_first);
  EXPECT_EQ(x.source_last, y.source_last);
  EXPECT_NEAR(x.stride_length_m, y.stride_length_m, tol);
  EXPECT_NEAR(x.speed_mps, y.speed_mps, tol);
  EXPECT_NEAR(x.seam_error, y.seam_error, tol);
  EXPECT_NEAR(x.leg_length_m, y.leg_length_m, tol);
  EXPECT_EQ(x.double_support_fraction, y.double_support_fraction);
  for (int side = 0; side < kSideCount; ++side) EXPECT_EQ(a.cycle.phases[side], b.cycle.phases[side]);
}

TEST(BvhUnits, MetresCentimetresInchesAndZUpAnalyseAlike) {
  GAIT_REQUIRE_DATA(data);
  const fs::path dir = test::temp_dir("any_walk_units");
  struct File {
    const char* path;
    double metres_per_unit;  // of the shared file
  };
  for (const File f : {File{"bvh/cmu_02_01_walk.bvh", 0.056444}, File{"bvh/cmu_16_15_walk.bvh", 0.01}}) {
    Result<Character> original = import_character((data / f.path).string());
    ASSERT_TRUE(original.ok());
    Result<CycleAnalysis> base = analyze(*original);
    ASSERT_TRUE(base.ok());
    const std::string text = read_text(data / f.path);
    struct Unit {
      const char* name;
      double metres;
    };
    for (const Unit u : {Unit{"m", 1.0}, Unit{"cm", 0.01}, Unit{"in", 0.0254}}) {
      for (const bool z_up : {false, true}) {
        const std::string tag = std::string(u.name) + (z_up ? "_zup" : "_yup");
        SCOPED_TRACE(std::string(f.path) + " in " + tag);
        const fs::path out = dir / (fs::path(f.path).stem().string() + "_" + tag + ".bvh");
        write_text(out, rewrite_bvh(text, f.metres_per_unit / u.metres, z_up));
        Result<Character> ch = import_character(out.string());
        ASSERT_TRUE(ch.ok()) << ch.status().to_string();
        // The unit is detected exactly, the body stands up +Y.
        BvhImportOptions raw;
        raw.scale = 1.0f;
        raw.up = UpAxis::kY;
        Result<Character> as_read = import_character(out.string(), ImportOptions{{}, raw});
        ASSERT_TRUE(as_read.ok());
        EXPECT_FLOAT_EQ(detect_bvh_scale(as_read->skeleton), static_cast<float>(u.metres));
        std::vector<Transform> m0(ch->skeleton.joint_count()), m1(m0.size());
        ASSERT_TRUE(local_to_model(ch->skeleton, ch->clip.frame(0), m0).ok());
        ASSERT_TRUE(local_to_model(original->skeleton, original->clip.frame(0), m1).ok());
        for (size_t j = 0; j < m0.size(); ++j)
          ASSERT_NEAR(glm::length(m0[j].translation - m1[j].translation), 0.0f, 1e-4f) << j;
        Result<CycleAnalysis> a = analyze(*ch);
        ASSERT_TRUE(a.ok()) << a.status().to_string();
        expect_close_analysis(*a, *base, 1e-3f);
        std::printf("[any-walk] units %-14s %-6s: scale %.6g, stride %.4f m (original %.4f), "
                    "source %d..%d\n",
                    fs::path(f.path).stem().c_str(), tag.c_str(),
                    detect_bvh_scale(as_read->skeleton), a->report.stride_length_m,
                    base->report.stride_length_m, a->report.source_first, a->report.source_last);
      }
    }
    // Z-up with meaningless names: the up axis and the legs from structure alone.
    LegMap legs;
    ASSERT_TRUE(analyze(*original, &legs).ok());
    const fs::path out = dir / (fs::path(f.path).stem().string() + "_numbered_zup.bvh");
    write_text(out, rewrite_bvh(rename_bvh(text, rename_map(original->skeleton, legs,
                                                            dialects().back())),
                                1.0, true));
    Result<Character> ch = import_character(out.string());
    ASSERT_TRUE(ch.ok()) << ch.status().to_string();
    Result<CycleAnalysis> a = analyze(*ch);
    ASSERT_TRUE(a.ok()) << a.status().to_string();
    expect_close_analysis(*a, *base, 1e-3f);
  }
}

}  // namespace
}  // namespace gait
