// Writes the seed corpora of the fuzz harnesses into a build directory:
//
//   <out>/bvh/         tiny hand-written BVH files, the shared CMU clips cut
//                      to their first frames, and the shared files themselves
//   <out>/gltf/        small .glb files exported from the built-in walker and
//                      from the shared glTF characters (resampled coarsely,
//                      no mesh), tiny hand-written documents, and the shared
//                      files themselves
//   <out>/gltf_files/  one-joint documents whose buffer or image uri points at
//                      the files of gait_fuzz_gltf_files' fixture folder:
//                      beside, below, through links, outside, encoded
//   <out>/path_json/   path files of gait follow, good and broken
//   <out>/asset/       the frozen tests/data/asset_v2_small.gait and small
//                      bakes (18 samples, 8 fps) of the built-in walker and
//                      of the shared CMU walk
//   <out>/controller/  input sequences for the controller harnesses
//                      (encoding: fuzz_input.h)
//   <out>/controller.gait     the asset the controller harnesses drive
//
// The shared data (../shared/data, or $GAIT_TEST_DATA) is read from where it
// lives and copied only into <out>, never into the repository. Without it the
// generated seeds are still written (and a note says so).
//
// Usage: gait_make_fuzz_seeds OUT_DIR SOURCE_DIR [DATA_DIR]
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_input.h"
#include "gait/offline/asset_writer.h"
#include "gait/offline/bake.h"
#include "gait/offline/builtin_walker.h"
#include "gait/offline/cycle_analysis.h"
#include "gait/offline/gltf_exporter.h"
#include "gait/offline/import.h"
#include "gait/runtime/param_index.h"
#include "gait/offline/leg_map_detect.h"

namespace fs = std::filesystem;

namespace {

int g_failures = 0;

void fail(const std::string& what) {
  std::cerr << "make_fuzz_seeds: " << what << "\n";
  ++g_failures;
}

void write_text(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << s;
  if (!out) fail("cannot write " + p.string());
}

void write_bytes(const fs::path& p, const std::vector<uint8_t>& b) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  if (!out) fail("cannot write " + p.string());
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// ------------------------------------------------------------------ BVH ----

// The unit tests' base file (tests/unit/bvh_importer_test.cpp, good_lines()).
const char kTinyBvh[] =
    "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n"
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "  JOINT Leg\n  {\n    OFFSET 0 -1 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "    End Site\n    {\n      OFFSET 0 -1 0\n    }\n  }\n}\n"
    "MOTION\nFrames: 2\nFrame Time: 0.1\n0 1 0 0 0 0 0 0 0\n0 1 0 0 0 0 10 0 0\n";

// A Z-up biped in centimetres with two legs, CRLF line ends and a BOM: the
// unit detection, the up-axis detection and the reference-pose skip.
std::string zup_biped_bvh() {
  std::string s =
      "\xEF\xBB\xBFHIERARCHY\r\nROOT Hips\r\n{\r\n\tOFFSET 0 0 95\r\n"
      "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\r\n";
  for (const char* side : {"Left", "Right"}) {
    const char* x = side[0] == 'L' ? "10" : "-10";
    s += std::string("\tJOINT ") + side + "UpLeg\r\n\t{\r\n\t\tOFFSET " + x +
         " 0 -5\r\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\r\n"
         "\t\tJOINT " + side + "Leg\r\n\t\t{\r\n\t\t\tOFFSET 0 0 -45\r\n"
         "\t\t\tCHANNELS 3 Zrotation Xrotation Yrotation\r\n"
         "\t\t\tJOINT " + side + "Foot\r\n\t\t\t{\r\n\t\t\t\tOFFSET 0 0 -43\r\n"
         "\t\t\t\tCHANNELS 3 Zrotation Xrotation Yrotation\r\n"
         "\t\t\t\tEnd Site\r\n\t\t\t\t{\r\n\t\t\t\t\tOFFSET 0 12 -5\r\n\t\t\t\t}\r\n"
         "\t\t\t}\r\n\t\t}\r\n\t}\r\n";
  }
  s += "}\r\nMOTION\r\nFrames: 4\r\nFrame Time: 0.0333333\r\n";
  const char* frames[] = {"0 0 95 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0",
                          "0 2 94 1 2 3 20 -5 0 10 0 0 -5 0 0 -15 3 0 5 0 0 0 0 0",
                          "0 4 95 1 2 3 10 -5 0 5 0 0 5 0 0 -5 3 0 10 0 0 0 0 0",
                          "0 6 96 1 2 3 0 -5 0 0 0 0 15 0 0 5 3 0 20 0 0 0 0 0"};
  for (const char* f : frames) s += std::string(f) + "\r\n";
  return s;
}

// A real file cut to its first `keep` frames (hierarchy untouched).
std::string cut_bvh(const std::string& text, int keep) {
  std::istringstream in(text);
  std::string line, out;
  int frames_seen = -1;  // -1 before "Frame Time:"
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (frames_seen >= 0) {
      if (frames_seen++ >= keep) break;
    } else if (line.rfind("Frames:", 0) == 0) {
      line = "Frames: " + std::to_string(keep);
    } else if (line.rfind("Frame Time:", 0) == 0) {
      frames_seen = 0;
    }
    out += line + "\n";
  }
  return out;
}

// ----------------------------------------------------------------- glTF ----

// One joint, key times [0, 1], a scale sampler (the unit tests' one_joint_doc
// with a valid sampler), and a two-joint document with a Z-up root node,
// STEP / LINEAR / CUBICSPLINE samplers (as tests/unit/gltf_test.cpp's).
const char kOneJointGltf[] = R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}],
  "nodes": [{"name": "root"}], "skins": [{"joints": [0]}],
  "buffers": [{"byteLength": 32, "uri": "data:application/octet-stream;base64,AAAAAAAAgD8AAIA/AACAPwAAgD8AAABAAAAAQAAAAEA="}],
  "bufferViews": [{"buffer": 0, "byteLength": 8}, {"buffer": 0, "byteOffset": 8, "byteLength": 24}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
                {"bufferView": 1, "componentType": 5126, "count": 2, "type": "VEC3"}],
  "animations": [{"name": "Grow", "samplers": [{"input": 0, "output": 1, "interpolation": "LINEAR"}],
                  "channels": [{"sampler": 0, "target": {"node": 0, "path": "scale"}}]}]})";

std::string base64(const std::vector<uint8_t>& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const uint32_t v = (in[i] << 16) | (in[i + 1] << 8) | in[i + 2];
    for (int s = 18; s >= 0; s -= 6) out += k[(v >> s) & 63];
  }
  if (i + 1 == in.size()) {
    const uint32_t v = in[i] << 16;
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == in.size()) {
    const uint32_t v = (in[i] << 16) | (in[i + 1] << 8);
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

std::string two_joint_gltf() {
  std::vector<float> f = {
      0, 1,                                                      // times (acc 0)
      0, 0.5f,                                                   // step times (acc 1)
      0, 0, 0, 0, 0, 0, 2, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0,      // cubic VEC3 (acc 2)
      0, 0, 0, 1, 0, 0.70710677f, 0, 0.70710677f,                // rotation VEC4 (acc 3)
      0, 0.5f, 0, 0, 0.7f, 0,                                    // step VEC3 (acc 4)
  };
  std::vector<uint8_t> bin(f.size() * 4);
  std::memcpy(bin.data(), f.data(), bin.size());
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
  "nodes": [{"name": "Top", "rotation": [-0.7071067811865476, 0, 0, 0.7071067811865476], "children": [1]},
            {"name": "Hip", "translation": [0, 0, 1], "children": [2]},
            {"name": "Hip", "translation": [0, 0.5, 0]}],
  "skins": [{"joints": [2, 1]}],
  "buffers": [{"byteLength": )" +
         std::to_string(bin.size()) + R"(, "uri": "data:application/octet-stream;base64,)" +
         base64(bin) + R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 8},
                  {"buffer": 0, "byteOffset": 8, "byteLength": 8},
                  {"buffer": 0, "byteOffset": 16, "byteLength": 72},
                  {"buffer": 0, "byteOffset": 88, "byteLength": 32},
                  {"buffer": 0, "byteOffset": 120, "byteLength": 24}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
                {"bufferView": 1, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [0.5]},
                {"bufferView": 2, "componentType": 5126, "count": 6, "type": "VEC3"},
                {"bufferView": 3, "componentType": 5126, "count": 2, "type": "VEC4"},
                {"bufferView": 4, "componentType": 5126, "count": 2, "type": "VEC3"}],
  "animations": [{"name": "Move",
    "samplers": [{"input": 0, "output": 2, "interpolation": "CUBICSPLINE"},
                 {"input": 0, "output": 3, "interpolation": "LINEAR"},
                 {"input": 1, "output": 4, "interpolation": "STEP"}],
    "channels": [{"sampler": 0, "target": {"node": 1, "path": "translation"}},
                 {"sampler": 1, "target": {"node": 1, "path": "rotation"}},
                 {"sampler": 2, "target": {"node": 2, "path": "translation"}}]}]})";
}

void export_seed(const gait::Character& c, const fs::path& p, bool mesh) {
  gait::GltfExportOptions o;
  o.include_mesh = mesh;
  const gait::Status s = gait::export_glb(c, p.string(), o);
  if (!s.ok()) fail("export " + p.string() + ": " + s.to_string());
}

// One joint whose 32-byte clip is buffers[0].uri (and an image uri when
// given): the fixture of gait_fuzz_gltf_files has clip.bin, sub/clip.bin,
// in.bin (a link inside), out.bin (a link outside), up (a link to ..), fifo.
std::string uri_gltf(const std::string& buffer_uri, const std::string& image_uri = "") {
  std::string doc = R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}],
  "nodes": [{"name": "root"}], "skins": [{"joints": [0]}],
  "buffers": [{"byteLength": 32, "uri": ")" + buffer_uri + R"("}],
  "bufferViews": [{"buffer": 0, "byteLength": 8}, {"buffer": 0, "byteOffset": 8, "byteLength": 24}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
                {"bufferView": 1, "componentType": 5126, "count": 2, "type": "VEC3"}],
  "animations": [{"samplers": [{"input": 0, "output": 1}],
                  "channels": [{"sampler": 0, "target": {"node": 0, "path": "scale"}}]}])";
  if (!image_uri.empty())
    doc += R"(, "images": [{"uri": ")" + image_uri + R"("}], "textures": [{"source": 0}])";
  return doc + "}";
}

void write_gltf_files_seeds(const fs::path& dir) {
  const char* uris[] = {"clip.bin", "sub/clip.bin", "in.bin", "./clip.bin", "sub/../clip.bin",
                        "out.bin", "up/secret.bin", "../secret.bin", "%2e%2e/secret.bin",
                        "sub%2F..%2F..%2Fsecret.bin", "..\\\\secret.bin", "/etc/passwd",
                        "C:/secret.bin", "file:///etc/passwd", "fifo", "sub", "missing.bin",
                        "cl%69p.bin", "clip.bin%00.png"};
  int i = 0;
  for (const char* u : uris) {
    write_text(dir / ("buffer_" + std::to_string(i) + ".gltf"), uri_gltf(u));
    write_text(dir / ("image_" + std::to_string(i) + ".gltf"), uri_gltf("clip.bin", u));
    ++i;
  }
}

// Path files: the README's form, a strafe, many waypoints, and broken ones.
void write_path_json_seeds(const fs::path& dir) {
  write_text(dir / "corner.json", R"({"waypoints": [[0, 5], [5, 5]], "speed": 1.2, "facing": null})");
  write_text(dir / "strafe.json", "{\n  \"waypoints\": [[3, 0]],\n  \"speed\": 0.3,\n  \"facing\": 0\n}\n");
  std::string many = R"({"waypoints": [)";
  for (int k = 0; k < 200; ++k) many += (k ? ", [" : "[") + std::to_string(k * 0.05) + ", 0]";
  write_text(dir / "many.json", many + "]}");
  write_text(dir / "unknown_key.json", R"({"waypoints": [[0, 1]], "sped": 1})");
  write_text(dir / "slow.json", R"({"waypoints": [[0, 1]], "speed": 1e-30})");
  write_text(dir / "broken.json", "{\"waypoints\": [[0, 1],\n  [2, \"x\"]],\n}");
}

// ------------------------------------------------------------ controller ----

class Ops {
 public:
  explicit Ops(uint8_t setup) { b_.push_back(setup); }
  // A float as raw bits (selector 0).
  Ops& f(float v) {
    b_.push_back(0);
    uint32_t u;
    std::memcpy(&u, &v, 4);
    for (int k = 0; k < 4; ++k) b_.push_back(static_cast<uint8_t>(u >> (8 * k)));
    return *this;
  }
  // A special value by its selector (fuzz_input.h).
  Ops& special(gait::fuzz::FloatKind kind, bool negative = false) {
    b_.push_back(static_cast<uint8_t>(static_cast<uint8_t>(kind) | (negative ? 16 : 0)));
    return *this;
  }
  Ops& tick() {
    b_.push_back(static_cast<uint8_t>(gait::fuzz::Op::kTick));
    return *this;
  }
  Ops& tick(float dt, float vx, float vz, float h) { return tick().f(dt).f(vx).f(vz).f(h); }
  Ops& reset() {
    b_.push_back(static_cast<uint8_t>(gait::fuzz::Op::kReset));
    return *this;
  }
  Ops& teleport() {
    b_.push_back(static_cast<uint8_t>(gait::fuzz::Op::kTeleport));
    return *this;
  }
  Ops& teleport(float x, float z, float h) { return teleport().f(x).f(z).f(h); }
  const std::vector<uint8_t>& bytes() const { return b_; }

 private:
  std::vector<uint8_t> b_;
};

void write_controller_seeds(const fs::path& dir) {
  using K = gait::fuzz::FloatKind;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  {
    Ops o(0);  // walk forward, then stop
    for (int i = 0; i < 40; ++i) o.tick(1.0f / 60.0f, 0.0f, 1.3f, 0.0f);
    for (int i = 0; i < 20; ++i) o.tick(1.0f / 60.0f, 0.0f, 0.0f, 0.0f);
    write_bytes(dir / "walk_then_stop", o.bytes());
  }
  {
    Ops o(0);  // curve left, side-step, turn around
    for (int i = 0; i < 20; ++i) o.tick(1.0f / 30.0f, 0.6f, 1.0f, 0.5f);
    for (int i = 0; i < 20; ++i) o.tick(1.0f / 30.0f, 1.0f, 0.0f, 0.0f);
    for (int i = 0; i < 20; ++i) o.tick(1.0f / 30.0f, 0.0f, -1.2f, 3.14159f);
    write_bytes(dir / "curve_sidestep_turn", o.bytes());
  }
  {
    Ops o(0x38);  // coarse substeps (0.25 s) and max_tick 0.1 s
    for (int i = 0; i < 10; ++i) o.tick(0.3f, 0.5f, 1.0f, 0.4f);
    o.tick(0.05f, 0.0f, 0.0f, 0.0f);
    write_bytes(dir / "coarse_substeps", o.bytes());
  }
  for (uint8_t mode : {1, 2, 4 + 0}) {
    Ops o(mode);  // the baselines, and a speed cap
    for (int i = 0; i < 30; ++i) o.tick(0.05f, 0.3f, 2.5f, 0.1f);
    o.tick(0.05f, 0.0f, 0.0f, 0.0f).tick(0.5f, 0.0f, 0.0f, 0.0f);
    write_bytes(dir / ("mode_" + std::to_string(mode)), o.bytes());
  }
  {
    Ops o(0);  // every refused input, between valid ones
    o.tick(0.1f, 0.0f, 1.0f, 0.0f)
        .tick(nan, 0.0f, 1.0f, 0.0f)
        .tick(inf, 0.0f, 1.0f, 0.0f)
        .tick(-0.01f, 0.0f, 1.0f, 0.0f)
        .tick(0.1f, nan, 1.0f, 0.0f)
        .tick(0.1f, 0.0f, -inf, 0.0f)
        .tick(0.1f, 0.0f, 1.0f, nan)
        .teleport(nan, 0.0f, 0.0f)
        .teleport(0.0f, inf, 0.0f)
        .teleport(0.0f, 0.0f, -inf)
        .tick(0.1f, 0.0f, 1.0f, 0.0f);
    write_bytes(dir / "refused_inputs", o.bytes());
  }
  {
    Ops o(0);  // huge but finite values
    o.tick(0.1f, 0.0f, 1.0f, 0.0f)
        .tick(1e30f, 0.0f, 1.0f, 0.0f)
        .tick(FLT_MAX, 0.0f, 1.0f, 0.0f)
        .tick(0.1f, 1e30f, 1e30f, 0.0f)
        .tick(0.1f, -FLT_MAX, FLT_MAX, 1e30f)
        .tick(0.1f, 0.0f, 1.0f, -FLT_MAX)
        .tick(std::numeric_limits<float>::denorm_min(), 0.0f, 1.0f, 0.0f)
        .tick(0.0f, 0.0f, 1.0f, 0.0f);
    write_bytes(dir / "huge_values", o.bytes());
  }
  {
    Ops o(0);  // teleports and resets interleaved with walking
    for (int i = 0; i < 10; ++i) o.tick(0.05f, 0.0f, 1.0f, 0.0f);
    o.teleport(5.0f, -3.0f, 1.0f);
    for (int i = 0; i < 10; ++i) o.tick(0.05f, 1.0f, 0.0f, 1.0f);
    o.reset();
    for (int i = 0; i < 5; ++i) o.tick(0.05f, 0.0f, 1.0f, 0.0f);
    o.teleport(1e6f, 1e6f, 0.0f).tick(0.1f, 0.0f, 1.0f, 0.0f).reset();
    o.teleport(-0.0f, 0.0f, 100.0f).tick(0.1f, 0.0f, 1.0f, 0.0f);
    write_bytes(dir / "teleport_reset", o.bytes());
  }
  {
    Ops o(0);  // the special selectors themselves
    o.tick().special(K::kMilli).f(0.0f).f(1.0f).f(0.0f);
    o.tick().f(0.1f).special(K::kHuge).special(K::kHuge, true).special(K::kFltMax);
    o.tick().special(K::kDenormal).special(K::kZero, true).special(K::kMega).special(K::kInt16);
    o.teleport().special(K::kMega).special(K::kMega, true).special(K::kZero);
    o.tick().special(K::kNan).special(K::kPosInf).special(K::kNegInf).special(K::kZero);
    write_bytes(dir / "selectors", o.bytes());
  }
}

// ---------------------------------------------------------------- asset ----

// A bake of a character's cycle resampled at `fps`, on a small box: `full`
// = 5 x 5 x 3 x 3 = 225 samples (enough for the controller to steer), else
// 3 x 3 x 1 x 2 = 18 (a file small enough to mutate quickly).
gait::Result<std::shared_ptr<const gait::MotionAsset>> bake_small(const gait::Character& ch,
                                                                   float fps, bool full) {
  gait::Result<gait::LegMap> legs = gait::detect_leg_map(ch.skeleton);
  if (!legs.ok()) return legs.status();
  gait::CycleAnalysisOptions ao;
  ao.target_fps = fps;
  gait::Result<gait::CycleAnalysis> a = gait::analyze_cycle(ch, *legs, ao);
  if (!a.ok()) return a.status();
  gait::BakeOptions o;
  const int n = full ? 5 : 3;
  o.box.turn = {-0.8f, 0.8f, n};
  o.box.stride = {0.3f, 1.5f, n};
  o.box.facing = {-0.5f, 0.5f, full ? 3 : 1};
  o.box.cadence = {0.8f, 1.25f, full ? 3 : 2};
  o.box.refine_levels = 0;
  o.threads = 1;
  gait::Result<gait::BakeResult> b = gait::bake(a->cycle, o);
  if (!b.ok()) return b.status();
  return b->asset;
}

// Samples a ParamIndex with the default options would use (valid, quality
// >= its default min_quality), as the harnesses build it.
int qualifying(const gait::MotionAsset& a) {
  const float min_quality = gait::ParamIndexOptions{}.min_quality;
  int n = 0;
  for (const gait::QualitySample& q : a.samples())
    n += q.reason == gait::DiscardReason::kNone && q.quality >= min_quality;
  return n;
}

void write_asset(const gait::MotionAsset& a, const fs::path& p) {
  const gait::Status s = gait::write_motion_asset(a, p.string());
  if (!s.ok()) fail("write " + p.string() + ": " + s.to_string());
}

void copy_into(const fs::path& from, const fs::path& to) {
  // The shared files are read-only; the copy must stay replaceable.
  std::error_code ec;
  fs::remove(to, ec);
  fs::copy_file(from, to, ec);
  if (ec) {
    fail("copy " + from.string() + ": " + ec.message());
    return;
  }
  fs::permissions(to, fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::add, ec);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: gait_make_fuzz_seeds OUT_DIR SOURCE_DIR [DATA_DIR]\n";
    return 2;
  }
  const fs::path out = argv[1];
  const fs::path source = argv[2];
  fs::path data = argc > 3 ? fs::path(argv[3]) : fs::path();
  if (const char* env = std::getenv("GAIT_TEST_DATA"); env && *env) data = env;
  for (const char* d : {"bvh", "gltf", "gltf_files", "path_json", "asset", "controller"})
    fs::create_directories(out / d);

  // BVH.
  write_text(out / "bvh" / "tiny.bvh", kTinyBvh);
  write_text(out / "bvh" / "zup_biped_cm.bvh", zup_biped_bvh());
  // glTF.
  write_text(out / "gltf" / "one_joint.gltf", kOneJointGltf);
  write_text(out / "gltf" / "two_joint.gltf", two_joint_gltf());
  write_gltf_files_seeds(out / "gltf_files");
  write_path_json_seeds(out / "path_json");
  {
    // The built-in walker at its shortest (8 frames), without a mesh and with
    // a one-triangle mesh (the real one is ~400 KB).
    gait::WalkerOptions wo;
    wo.frames = 8;
    gait::Character walker = gait::make_builtin_walker(wo);
    export_seed(walker, out / "gltf" / "builtin_walker_8frames.glb", false);
    gait::SkinnedMesh m;
    m.positions = {gait::Vec3(0.0f, 1.0f, 0.0f), gait::Vec3(0.2f, 1.0f, 0.0f),
                   gait::Vec3(0.0f, 1.2f, 0.0f)};
    m.normals.assign(3, gait::Vec3(0.0f, 0.0f, 1.0f));
    m.joints = {glm::u16vec4(0, 1, 0, 0), glm::u16vec4(0, 0, 0, 0), glm::u16vec4(1, 0, 0, 0)};
    m.weights = {gait::Vec4(0.5f, 0.5f, 0.0f, 0.0f), gait::Vec4(1.0f, 0.0f, 0.0f, 0.0f),
                 gait::Vec4(1.0f, 0.0f, 0.0f, 0.0f)};
    m.indices = {0, 1, 2};
    m.inverse_bind.assign(walker.skeleton.joint_count(), gait::Mat4(1.0f));
    walker.mesh = m;
    export_seed(walker, out / "gltf" / "builtin_walker_8frames_triangle.glb", true);
  }
  // Assets. The controller harnesses drive the one with the most qualifying
  // samples: the CMU walk when the shared data is there, else the built-in
  // walker, else the frozen file.
  copy_into(source / "tests" / "data" / "asset_v2_small.gait", out / "asset" / "asset_v2_small.gait");
  std::shared_ptr<const gait::MotionAsset> drive;
  std::string drive_name = "asset_v2_small.gait";
  int drive_count = 0;
  auto consider = [&](const gait::Result<std::shared_ptr<const gait::MotionAsset>>& a,
                      const std::string& name) {
    if (!a.ok()) {
      fail("bake " + name + ": " + a.status().to_string());
      return;
    }
    if (qualifying(**a) > drive_count) {
      drive = *a;
      drive_name = name;
      drive_count = qualifying(**a);
    }
  };
  // Small files for the asset harness (its inputs are capped at 16 KB).
  auto small = [&](const gait::Character& ch, const std::string& name) {
    auto a = bake_small(ch, 8.0f, false);
    if (a.ok()) write_asset(**a, out / "asset" / name);
    else fail("bake " + name + ": " + a.status().to_string());
  };
  small(gait::builtin_character(), "builtin_8fps_18samples.gait");
  consider(bake_small(gait::builtin_character(), 15.0f, true), "builtin_15fps_225samples.gait");
  const fs::path cmu = data / "bvh" / "cmu_02_01_walk.bvh";
  if (!data.empty() && fs::exists(cmu)) {
    gait::Result<gait::Character> c = gait::import_character(cmu.string());
    if (c.ok()) {
      small(*c, "cmu_02_01_8fps_18samples.gait");
      consider(bake_small(*c, 15.0f, true), "cmu_02_01_15fps_225samples.gait");
    } else {
      fail("import " + cmu.string() + ": " + c.status().to_string());
    }
  }
  if (drive) {
    write_asset(*drive, out / "controller.gait");
  } else {
    copy_into(source / "tests" / "data" / "asset_v2_small.gait", out / "controller.gait");
  }
  std::cout << "controller harness asset: " << drive_name << " (" << drive_count
            << " qualifying samples)\n";
  write_controller_seeds(out / "controller");

  // Shared data: copies, cut-down BVH files, meshless re-exports.
  if (data.empty() || !fs::is_directory(data)) {
    std::cerr << "make_fuzz_seeds: no shared data (../shared/data or GAIT_TEST_DATA); "
                 "only generated seeds written\n";
  } else {
    for (const auto& e : fs::directory_iterator(data / "bvh")) {
      if (e.path().extension() != ".bvh") continue;
      copy_into(e.path(), out / "bvh" / e.path().filename());
      const std::string stem = e.path().stem().string();
      const std::string text = read_text(e.path());
      write_text(out / "bvh" / (stem + "_3frames.bvh"), cut_bvh(text, 3));
    }
    for (const auto& e : fs::directory_iterator(data / "gltf")) {
      const std::string ext = e.path().extension().string();
      if (ext != ".glb" && ext != ".gltf") continue;
      copy_into(e.path(), out / "gltf" / e.path().filename());
      // Resampled coarsely (about 8 frames) and without the mesh: ~10 KB.
      gait::ImportOptions io;
      io.gltf.sample_fps = e.path().stem() == "CesiumMan" ? 4.0f : 8.0f;
      gait::Result<gait::Character> c = gait::import_character(e.path().string(), io);
      if (!c.ok()) {
        fail("import " + e.path().string() + ": " + c.status().to_string());
        continue;
      }
      export_seed(*c, out / "gltf" / (e.path().stem().string() + "_coarse_nomesh.glb"), false);
    }
  }
  if (g_failures) return 1;
  std::cout << "fuzz seeds written to " << out << "\n";
  return 0;
}
