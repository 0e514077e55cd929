// glTF importer and .glb exporter: real files (CesiumMan, RobotExpressive),
// hand-written documents for sampling and folding, malformed input, round trip.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gait/core/fk.h"
#include "gait/core/math.h"
#include "gait/offline/gltf_exporter.h"
#include "gait/offline/gltf_importer.h"
#include "test_support.h"

namespace gait {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::span<const uint8_t> as_bytes(const std::string& s) {
  return {reinterpret_cast<const uint8_t*>(s.data()), s.size()};
}

std::vector<uint8_t> read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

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

std::vector<Vec3> model_positions(const Skeleton& s, std::span<const Transform> local) {
  std::vector<Transform> model(s.joint_count());
  EXPECT_TRUE(local_to_model(s, local, model).ok());
  std::vector<Vec3> out;
  for (const Transform& t : model) out.push_back(t.translation);
  return out;
}

fs::path cesium(const fs::path& data) { return data / "gltf" / "CesiumMan.glb"; }
fs::path robot(const fs::path& data) { return data / "gltf" / "RobotExpressive.glb"; }

// ---------------------------------------------------------------------------
// Real data.

TEST(GltfCesiumMan, SkeletonAndClip) {
  GAIT_REQUIRE_DATA(data);
  auto c = import_gltf(cesium(data).string());
  ASSERT_TRUE(c.ok()) << c.status().to_string();
  EXPECT_EQ(c->skeleton.joint_count(), 19);
  EXPECT_TRUE(c->skeleton.validate().ok());
  EXPECT_EQ(c->name, "CesiumMan");
  EXPECT_EQ(c->clip_name, "animation_0");  // the only clip has no name
  // Keys from 0.0417 s to 2.0 s (data README): 1.958 s at 30 fps.
  EXPECT_FLOAT_EQ(c->clip.fps, 30.0f);
  EXPECT_EQ(c->clip.frame_count, static_cast<int>(std::floor((2.0 - 0.04166662) * 30 + 1e-4)) + 1);
  EXPECT_NEAR(c->clip.duration(), 1.958f, 1.0f / 30);
  EXPECT_EQ(c->clip.joint_count, 19);
  EXPECT_TRUE(c->clip.validate().ok());
  // The skin's order is kept where it is already topological.
  EXPECT_EQ(c->skeleton.names[0], "Skeleton_torso_joint_1");
  EXPECT_EQ(c->skeleton.parents[0], kNoJoint);
  const int knee = c->skeleton.find("leg_joint_L_2");
  ASSERT_NE(knee, kNoJoint);
  EXPECT_EQ(c->skeleton.names[c->skeleton.parents[knee]], "leg_joint_L_1");
}

TEST(GltfCesiumMan, ModelSpaceIsYUpMetres) {
  GAIT_REQUIRE_DATA(data);
  auto c = import_gltf(cesium(data).string());
  ASSERT_TRUE(c.ok()) << c.status().to_string();
  const Skeleton& s = c->skeleton;
  const int head = s.find("Skeleton_neck_joint_2");
  const int foot_l = s.find("leg_joint_L_3"), foot_r = s.find("leg_joint_R_3");
  ASSERT_NE(head, kNoJoint);
  ASSERT_NE(foot_l, kNoJoint);
  ASSERT_NE(foot_r, kNoJoint);
  // The Z_UP node's conversion is folded in: Y is up. At rest the toes touch
  // the ground (y = 0) and the top joint (the neck; the head has none) is
  // ~1.2 m up; while walking the swing foot lifts by < 0.4 m.
  const int toe_l = s.find("leg_joint_L_5");
  ASSERT_NE(toe_l, kNoJoint);
  const auto rest = model_positions(s, s.rest);
  EXPECT_NEAR(rest[toe_l].y, 0.0f, 0.05f);
  EXPECT_NEAR(rest[head].y - rest[toe_l].y, 1.17f, 0.05f);
  EXPECT_NEAR(rest[foot_l].x, -rest[foot_r].x, 0.02f);  // left/right mirror in x
  for (int f = 0; f < c->clip.frame_count; ++f) {
    const auto p = model_positions(s, c->clip.frame(f));
    EXPECT_GT(p[head].y, p[foot_l].y + 0.6f) << "frame " << f;
    EXPECT_GT(p[head].y, p[foot_r].y + 0.6f) << "frame " << f;
    EXPECT_GT(p[head].y, 1.0f) << "frame " << f;
  }
  // The mesh is ~1.51 m tall (data README) and, re-expressed in model space,
  // stands on Y.
  ASSERT_TRUE(c->mesh.has_value());
  float lo = 1e9f, hi = -1e9f, lo_x = 1e9f, hi_x = -1e9f;
  for (const Vec3& p : c->mesh->positions) {
    lo = std::min(lo, p.y);
    hi = std::max(hi, p.y);
    lo_x = std::min(lo_x, p.x);
    hi_x = std::max(hi_x, p.x);
  }
  EXPECT_NEAR(hi - lo, 1.51f, 0.05f);
  EXPECT_LT(hi_x - lo_x, hi - lo);  // T-pose arms span less than the height
}

TEST(GltfCesiumMan, MeshIsSkinnedToTheSkeleton) {
  GAIT_REQUIRE_DATA(data);
  auto c = import_gltf(cesium(data).string());
  ASSERT_TRUE(c.ok()) << c.status().to_string();
  ASSERT_TRUE(c->mesh.has_value());
  const SkinnedMesh& m = *c->mesh;
  const size_t n = m.positions.size();
  EXPECT_GT(n, 1000u);
  EXPECT_EQ(m.normals.size(), n);
  EXPECT_EQ(m.uvs.size(), n);
  ASSERT_EQ(m.joints.size(), n);
  ASSERT_EQ(m.weights.size(), n);
  EXPECT_EQ(m.indices.size() % 3, 0u);
  for (uint32_t i : m.indices) ASSERT_LT(i, n);
  for (size_t v = 0; v < n; ++v) {
    EXPECT_NEAR(m.weights[v].x + m.weights[v].y + m.weights[v].z + m.weights[v].w, 1.0f, 1e-5f);
    for (int k = 0; k < 4; ++k) ASSERT_LT(m.joints[v][k], 19);
  }
  ASSERT_EQ(m.inverse_bind.size(), 19u);
  EXPECT_EQ(m.base_color_mime, "image/jpeg");
  EXPECT_GT(m.base_color_image.size(), 1000u);
  EXPECT_EQ(m.base_color_image[0], 0xFF);  // still encoded: a JPEG SOI marker
  EXPECT_EQ(m.base_color_image[1], 0xD8);
  // Remapped inverse bind matrices undo the rest pose: skinning the bind mesh
  // with the rest skeleton gives back the bind positions.
  std::vector<Mat4> rest(19);
  ASSERT_TRUE(local_to_model(c->skeleton, c->skeleton.rest, rest).ok());
  float worst = 0.0f;
  for (size_t v = 0; v < n; v += 7) {
    Vec4 p(0.0f);
    for (int k = 0; k < 4; ++k)
      p += m.weights[v][k] *
           (rest[m.joints[v][k]] * m.inverse_bind[m.joints[v][k]] * Vec4(m.positions[v], 1.0f));
    worst = std::max(worst, glm::length(Vec3(p) - m.positions[v]));
  }
  EXPECT_LT(worst, 1e-3f);
}

TEST(GltfCesiumMan, ClipChoiceByIndexAndErrors) {
  GAIT_REQUIRE_DATA(data);
  GltfImportOptions o;
  o.clip_index = 0;
  o.sample_fps = 60.0f;
  auto c = import_gltf(cesium(data).string(), o);
  ASSERT_TRUE(c.ok()) << c.status().to_string();
  EXPECT_EQ(c->clip.frame_count, static_cast<int>(std::floor((2.0 - 0.04166662) * 60 + 1e-4)) + 1);
  o.clip_index = 1;
  auto bad = import_gltf(cesium(data).string(), o);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kOutOfRange);
  o = {};
  o.skin_index = 3;
  bad = import_gltf(cesium(data).string(), o);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kOutOfRange);
  EXPECT_NE(bad.status().message().find("skin_index 3"), std::string::npos);
  o = {};
  o.sample_fps = 0.0f;
  bad = import_gltf(cesium(data).string(), o);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
}

TEST(GltfRobotExpressive, ListsFourteenClips) {
  GAIT_REQUIRE_DATA(data);
  auto names = list_gltf_clips(robot(data).string());
  ASSERT_TRUE(names.ok()) << names.status().to_string();
  EXPECT_EQ(names->size(), 14u);
  EXPECT_NE(std::find(names->begin(), names->end(), "Walking"), names->end());
  EXPECT_NE(std::find(names->begin(), names->end(), "Dance"), names->end());
}

TEST(GltfRobotExpressive, ImportsWalking) {
  GAIT_REQUIRE_DATA(data);
  GltfImportOptions o;
  o.clip_name = "Walking";
  auto c = import_gltf(robot(data).string(), o);
  ASSERT_TRUE(c.ok()) << c.status().to_string();
  EXPECT_EQ(c->clip_name, "Walking");
  EXPECT_EQ(c->skeleton.joint_count(), 43);
  EXPECT_TRUE(c->skeleton.validate().ok()) << c->skeleton.validate().to_string();
  // Walking is 0.96 s (24 keys at 25 fps): 0.958 s -> 29 frames at 30 fps.
  EXPECT_NEAR(c->clip.duration(), 0.96f, 1.0f / 30);
  for (const char* name : {"Foot.L", "Foot.R", "UpperLeg.L", "LowerLeg.L", "Body"})
    EXPECT_NE(c->skeleton.find(name), kNoJoint) << name;
  // With no name given, "Walking" is preferred over the first clip (Dance).
  auto d = import_gltf(robot(data).string());
  ASSERT_TRUE(d.ok()) << d.status().to_string();
  EXPECT_EQ(d->clip_name, "Walking");
  // The skinned mesh (Hand.R, skin 0) comes with weights remapped to joints.
  ASSERT_TRUE(d->mesh.has_value());
  for (const auto& j : d->mesh->joints)
    for (int k = 0; k < 4; ++k) ASSERT_LT(j[k], 43);
}

TEST(GltfRobotExpressive, UnknownClipIsNotFoundAndListsNames) {
  GAIT_REQUIRE_DATA(data);
  GltfImportOptions o;
  o.clip_name = "Nope";
  auto c = import_gltf(robot(data).string(), o);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), StatusCode::kNotFound);
  const std::string& msg = c.status().message();
  EXPECT_NE(msg.find("'Nope'"), std::string::npos) << msg;
  for (const char* name : {"Walking", "Dance", "Yes", "WalkJump"})
    EXPECT_NE(msg.find(name), std::string::npos) << msg;
}

TEST(GltfRoundTrip, CesiumManExportReimport) {
  GAIT_REQUIRE_DATA(data);
  auto a = import_gltf(cesium(data).string());
  ASSERT_TRUE(a.ok()) << a.status().to_string();
  const fs::path out = test::temp_dir("gltf") / "cesium_roundtrip.glb";
  ASSERT_TRUE(export_glb(*a, out.string()).ok());
  auto b = import_gltf(out.string());
  ASSERT_TRUE(b.ok()) << b.status().to_string();
  EXPECT_EQ(b->skeleton.names, a->skeleton.names);
  EXPECT_EQ(b->skeleton.parents, a->skeleton.parents);
  EXPECT_EQ(b->clip_name, a->clip_name);
  ASSERT_EQ(b->clip.frame_count, a->clip.frame_count);
  float worst = 0.0f;
  const auto ra = model_positions(a->skeleton, a->skeleton.rest);
  const auto rb = model_positions(b->skeleton, b->skeleton.rest);
  for (size_t j = 0; j < ra.size(); ++j) worst = std::max(worst, glm::length(ra[j] - rb[j]));
  for (int f = 0; f < a->clip.frame_count; ++f) {
    const auto pa = model_positions(a->skeleton, a->clip.frame(f));
    const auto pb = model_positions(b->skeleton, b->clip.frame(f));
    for (size_t j = 0; j < pa.size(); ++j) worst = std::max(worst, glm::length(pa[j] - pb[j]));
  }
  EXPECT_LT(worst, 1e-4f);
  ASSERT_TRUE(b->mesh.has_value());
  EXPECT_EQ(b->mesh->positions.size(), a->mesh->positions.size());
  EXPECT_EQ(b->mesh->indices, a->mesh->indices);
  float worst_vertex = 0.0f;
  for (size_t v = 0; v < a->mesh->positions.size(); ++v)
    worst_vertex =
        std::max(worst_vertex, glm::length(a->mesh->positions[v] - b->mesh->positions[v]));
  EXPECT_LT(worst_vertex, 1e-4f);
  EXPECT_EQ(b->mesh->base_color_image, a->mesh->base_color_image);
  EXPECT_EQ(b->mesh->base_color_mime, a->mesh->base_color_mime);
  // Without the mesh the file still round-trips the skeleton.
  GltfExportOptions no_mesh;
  no_mesh.include_mesh = false;
  const fs::path out2 = test::temp_dir("gltf") / "cesium_skeleton_only.glb";
  ASSERT_TRUE(export_glb(*a, out2.string(), no_mesh).ok());
  auto s = import_gltf(out2.string());
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  EXPECT_FALSE(s->mesh.has_value());
  EXPECT_EQ(s->skeleton.names, a->skeleton.names);
  EXPECT_LT(std::filesystem::file_size(out2), std::filesystem::file_size(out) / 4);
}

TEST(GltfCorrupt, TruncatedAndFlippedCesiumManNeverCrash) {
  GAIT_REQUIRE_DATA(data);
  const std::vector<uint8_t> bytes = read_all(cesium(data));
  ASSERT_GT(bytes.size(), 1000u);
  uint32_t seed = 12345;
  auto next = [&seed] { return seed = seed * 1664525u + 1013904223u; };
  for (int i = 0; i < 60; ++i) {
    std::vector<uint8_t> b = bytes;
    const bool truncate = i % 3 == 0;
    if (truncate) {
      b.resize(next() % b.size());
    } else {
      // Flip a few bits, mostly in the JSON chunk where the indices live.
      for (int k = 0; k < 4; ++k) {
        const size_t at = (i % 3 == 1) ? 20 + next() % 9000 : next() % b.size();
        b[at] = static_cast<uint8_t>(b[at] ^ (1u << (next() >> 29)));
      }
    }
    auto c = parse_gltf(b, "corrupt.glb");
    if (truncate) EXPECT_FALSE(c.ok()) << "truncated to " << b.size() << " bytes";
    if (!c.ok()) {
      EXPECT_FALSE(c.status().message().empty());
    } else {
      EXPECT_TRUE(c->skeleton.validate().ok());
      EXPECT_TRUE(c->clip.validate().ok());
    }
  }
}

// ---------------------------------------------------------------------------
// Hand-written documents.

// Two joints under a non-joint "Top" node that turns Z-up into Y-up, listed
// child-first in the skin, with the same name; one clip with a CUBICSPLINE
// translation and a LINEAR rotation on the root joint, a STEP translation on
// the child.
struct Synthetic {
  json doc;
  std::vector<uint8_t> bin;

  int add_view(const void* data, size_t size) {
    while (bin.size() % 4) bin.push_back(0);
    const size_t offset = bin.size();
    bin.resize(offset + size);
    std::memcpy(bin.data() + offset, data, size);
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", size}});
    return static_cast<int>(doc["bufferViews"].size()) - 1;
  }

  int add_floats(const std::vector<float>& v, const char* type, bool bounds = false) {
    const int width = std::string(type) == "SCALAR" ? 1 : std::string(type) == "VEC3" ? 3 : 4;
    json acc = {{"bufferView", add_view(v.data(), v.size() * 4)},
                {"componentType", 5126},
                {"count", v.size() / width},
                {"type", type}};
    if (bounds) {
      acc["min"] = {*std::min_element(v.begin(), v.end())};
      acc["max"] = {*std::max_element(v.begin(), v.end())};
    }
    doc["accessors"].push_back(acc);
    return static_cast<int>(doc["accessors"].size()) - 1;
  }

  std::string text() {
    json d = doc;
    d["buffers"] = json::array({{{"byteLength", bin.size()},
                                 {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
    return d.dump();
  }
};

const float kS = std::sqrt(0.5f);

Synthetic two_joint_doc() {
  Synthetic s;
  s.doc = json::parse(R"({
    "asset": {"version": "2.0"},
    "scene": 0, "scenes": [{"nodes": [0]}],
    "nodes": [
      {"name": "Top", "rotation": [-0.7071067811865476, 0, 0, 0.7071067811865476], "children": [1]},
      {"name": "Hip", "translation": [0, 0, 1], "children": [2]},
      {"name": "Hip", "translation": [0, 0.5, 0]}
    ],
    "skins": [{"joints": [2, 1]}],
    "accessors": [], "bufferViews": []
  })");
  const int t2 = s.add_floats({0.0f, 1.0f}, "SCALAR", true);
  const int t_step = s.add_floats({0.0f, 0.5f}, "SCALAR", true);
  // CUBICSPLINE: (in, value, out) per key; value 0 -> 1 along x, out-tangent 2 at key 0.
  const int cubic =
      s.add_floats({0, 0, 0, 0, 0, 0, 2, 0, 0, /* key 1 */ 0, 0, 0, 1, 0, 0, 0, 0, 0}, "VEC3");
  const int rot = s.add_floats({0, 0, 0, 1, 0, kS, 0, kS}, "VEC4");  // identity -> 90 deg about y
  const int step = s.add_floats({0, 0.5f, 0, 0, 0.7f, 0}, "VEC3");
  s.doc["animations"] = json::array(
      {{{"name", "Move"},
        {"samplers",
         json::array({{{"input", t2}, {"output", cubic}, {"interpolation", "CUBICSPLINE"}},
                      {{"input", t2}, {"output", rot}, {"interpolation", "LINEAR"}},
                      {{"input", t_step}, {"output", step}, {"interpolation", "STEP"}}})},
        {"channels",
         json::array({{{"sampler", 0}, {"target", {{"node", 1}, {"path", "translation"}}}},
                      {{"sampler", 1}, {"target", {{"node", 1}, {"path", "rotation"}}}},
                      {{"sampler", 2}, {"target", {{"node", 2}, {"path", "translation"}}}}})}}});
  return s;
}

TEST(GltfSynthetic, FoldsAncestorsReordersAndRenames) {
  Synthetic s = two_joint_doc();
  GltfImportOptions o;
  o.sample_fps = 4.0f;
  auto c = parse_gltf(as_bytes(s.text()), "mini.gltf", o);
  ASSERT_TRUE(c.ok()) << c.status().to_string();
  const Skeleton& k = c->skeleton;
  ASSERT_EQ(k.joint_count(), 2);
  EXPECT_EQ(k.names[0], "Hip");    // node 1, the parent, comes first
  EXPECT_EQ(k.names[1], "Hip#2");  // node 2, renamed
  EXPECT_EQ(k.parents[0], kNoJoint);
  EXPECT_EQ(k.parents[1], 0);
  // Top (-90 deg about x) takes +Z to +Y: the root joint sits 1 m up.
  const auto p = model_positions(k, k.rest);
  EXPECT_NEAR(p[0].y, 1.0f, 1e-6f);
  EXPECT_NEAR(p[0].z, 0.0f, 1e-6f);
  // Its child's +Y offset becomes -Z.
  EXPECT_NEAR(p[1].z, -0.5f, 1e-6f);
  EXPECT_NEAR(p[1].y, 1.0f, 1e-6f);
  EXPECT_EQ(c->clip_name, "Move");
}

TEST(GltfSynthetic, SamplesStepLinearAndCubicSpline) {
  Synthetic s = two_joint_doc();
  GltfImportOptions o;
  o.sample_fps = 4.0f;  // t = 0, 0.25, 0.5, 0.75, 1
  auto c = parse_gltf(as_bytes(s.text()), "mini.gltf", o);
  ASSERT_TRUE(c.ok()) << c.status().to_string();
  ASSERT_EQ(c->clip.frame_count, 5);
  const Quat top(kS, -kS, 0, 0);
  for (int f = 0; f < 5; ++f) {
    const float u = f * 0.25f;
    // Root local = Top * joint: compare the unfolded joint, top^-1 * local.
    const Transform& root = c->clip.frame(f)[0];
    const Vec3 t = glm::conjugate(top) * root.translation;
    const float hermite = (-2 * u * u * u + 3 * u * u) + (u * u * u - 2 * u * u + u) * 2.0f;
    EXPECT_NEAR(t.x, hermite, 1e-5f) << "frame " << f;
    const Quat r = glm::conjugate(top) * root.rotation;
    const Quat expected = glm::angleAxis(u * kPi / 2, Vec3(0, 1, 0));  // slerp = constant rate
    EXPECT_NEAR(std::abs(glm::dot(r, expected)), 1.0f, 1e-6f) << "frame " << f;
    // STEP holds 0.5 until t = 0.5, then 0.7.
    EXPECT_NEAR(c->clip.frame(f)[1].translation.y, u < 0.5f ? 0.5f : 0.7f, 1e-6f) << "frame " << f;
  }
  // Cubic at u = 0.25, by hand: 0.15625 + 0.140625 * 2 (not linear's 0.25).
  EXPECT_NEAR((glm::conjugate(top) * c->clip.frame(1)[0].translation).x, 0.4375f, 1e-5f);
}

// ---------------------------------------------------------------------------
// Malformed input: each its own error.

TEST(GltfMalformed, MissingFileIsNotFound) {
  auto c = import_gltf("/nonexistent/dir/nothing.glb");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), StatusCode::kNotFound);
  EXPECT_NE(c.status().message().find("nothing.glb"), std::string::npos);
  auto names = list_gltf_clips("/nonexistent/dir/nothing.glb");
  ASSERT_FALSE(names.ok());
  EXPECT_EQ(names.status().code(), StatusCode::kNotFound);
}

TEST(GltfMalformed, GarbageBytesAreParseErrors) {
  const std::string garbage = "this is not a glTF file \x01\x02\x03";
  auto c = parse_gltf(as_bytes(garbage), "garbage.bin");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), StatusCode::kParseError);
  EXPECT_NE(c.status().message().find("garbage.bin"), std::string::npos);
  // A GLB header with nonsense lengths.
  static const char kGlb[] = "glTF\x02\0\0\0\xff\xff\0\0\x10\0\0\0JSON{}";
  const std::string glb(kGlb, sizeof kGlb - 1);
  c = parse_gltf(as_bytes(glb), "bad.glb");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), StatusCode::kParseError);
  c = parse_gltf({}, "empty.glb");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), StatusCode::kParseError);
}

TEST(GltfMalformed, NoSkinIsUnsupported) {
  const std::string doc = R"({"asset": {"version": "2.0"},
    "scenes": [{"nodes": [0]}], "nodes": [{"name": "lonely"}]})";
  auto c = parse_gltf(as_bytes(doc), "noskin.gltf");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), StatusCode::kUnsupported);
  EXPECT_NE(c.status().message().find("has no skin"), std::string::npos) << c.status().message();
}

TEST(GltfMalformed, SkinWithoutAnimationIsUnsupported) {
  const std::string doc = R"({"asset": {"version": "2.0"},
    "scenes": [{"nodes": [0]}],
    "nodes": [{"name": "root", "children": [1]}, {"name": "leaf", "translation": [0, 1, 0]}],
    "skins": [{"joints": [0, 1]}]})";
  auto c = parse_gltf(as_bytes(doc), "noanim.gltf");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), StatusCode::kUnsupported);
  EXPECT_NE(c.status().message().find("animation"), std::string::npos) << c.status().message();
}

// One joint, one accessor of key times [0, 1] ("AAAAAAAAgD8=" is two floats).
std::string one_joint_doc(const std::string& samplers, const std::string& channels,
                          const std::string& times_b64 = "AAAAAAAAgD8=") {
  return R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}],
    "nodes": [{"name": "root"}], "skins": [{"joints": [0]}],
    "buffers": [{"byteLength": 8, "uri": "data:application/octet-stream;base64,)" +
         times_b64 + R"("}],
    "bufferViews": [{"buffer": 0, "byteLength": 8}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR",
                   "min": [0], "max": [1]}],
    "animations": [{"samplers": )" +
         samplers + R"(, "channels": )" + channels + "}]}";
}

TEST(GltfMalformed, AccessorIndexOutOfRangeIsParseError) {
  const std::string doc =
      one_joint_doc(R"([{"input": 0, "output": 7}])",
                    R"([{"sampler": 0, "target": {"node": 0, "path": "rotation"}}])");
  auto c = parse_gltf(as_bytes(doc), "badaccessor.gltf");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), StatusCode::kParseError);
  EXPECT_NE(c.status().message().find("animations[0].samplers[0].output"), std::string::npos)
      << c.status().message();
  EXPECT_NE(c.status().message().find("7"), std::string::npos);
}

TEST(GltfMalformed, SamplerIndexOutOfRangeIsParseError) {
  const std::string doc =
      one_joint_doc(R"([{"input": 0, "output": 0}])",
                    R"([{"sampler": 99, "target": {"node": 0, "path": "scale"}}])");
  auto c = parse_gltf(as_bytes(doc), "badsampler.gltf");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), StatusCode::kParseError);
  EXPECT_NE(c.status().message().find("animations[0].channels[0].sampler: index 99 out of range"),
            std::string::npos)
      << c.status().message();
}

TEST(GltfMalformed, WrongAccessorTypeIsParseError) {
  // The output is the SCALAR time accessor, but a rotation needs VEC4.
  const std::string doc =
      one_joint_doc(R"([{"input": 0, "output": 0}])",
                    R"([{"sampler": 0, "target": {"node": 0, "path": "rotation"}}])");
  auto c = parse_gltf(as_bytes(doc), "badtype.gltf");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), StatusCode::kParseError);
  EXPECT_NE(c.status().message().find("expected VEC4"), std::string::npos) << c.status().message();
}

TEST(GltfMalformed, NonFiniteKeyTimeIsParseError) {
  // Times [0, +inf]: bytes 00 00 00 00 00 00 80 7f (0x7f800000 is +inf).
  const std::string doc =
      one_joint_doc(R"([{"input": 0, "output": 0}])",
                    R"([{"sampler": 0, "target": {"node": 0, "path": "scale"}}])", "AAAAAAAAgH8=");
  auto c = parse_gltf(as_bytes(doc), "inf.gltf");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), StatusCode::kParseError);
  EXPECT_NE(c.status().message().find("non-finite"), std::string::npos) << c.status().message();
}

TEST(GltfMalformed, AccessorPastItsBufferViewIsParseError) {
  Synthetic s = two_joint_doc();
  s.doc["accessors"][0]["count"] = 50;  // 200 bytes from an 8-byte view
  auto c = parse_gltf(as_bytes(s.text()), "overrun.gltf");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), StatusCode::kParseError);
  EXPECT_NE(c.status().message().find("accessors[0]"), std::string::npos) << c.status().message();
}

TEST(GltfMalformed, OutputCountMismatchIsParseError) {
  Synthetic s = two_joint_doc();
  s.doc["animations"][0]["samplers"][0]["interpolation"] = "LINEAR";  // 6 outputs for 2 keys
  auto c = parse_gltf(as_bytes(s.text()), "count.gltf");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), StatusCode::kParseError);
  EXPECT_NE(c.status().message().find("animations[0].samplers[0]"), std::string::npos)
      << c.status().message();
}

TEST(GltfMalformed, JointIndexBeyondSkinIsParseError) {
  Synthetic s = two_joint_doc();
  const int pos = s.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
  const int wgt = s.add_floats({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, "VEC4");
  // JOINTS_0 as unsigned bytes: vertex 2 uses joint 5 of a 2-joint skin.
  const uint8_t joints[12] = {0, 0, 0, 0, 1, 0, 0, 0, 5, 0, 0, 0};
  const int jview = s.add_view(joints, sizeof joints);
  s.doc["accessors"].push_back(
      {{"bufferView", jview}, {"componentType", 5121}, {"count", 3}, {"type", "VEC4"}});
  const int jview_acc = static_cast<int>(s.doc["accessors"].size()) - 1;
  s.doc["meshes"] = json::array(
      {{{"primitives",
         json::array({{{"attributes",
                        {{"POSITION", pos}, {"WEIGHTS_0", wgt}, {"JOINTS_0", jview_acc}}}}})}}});
  s.doc["nodes"].push_back({{"name", "body"}, {"mesh", 0}, {"skin", 0}});
  s.doc["scenes"][0]["nodes"].push_back(3);
  auto c = parse_gltf(as_bytes(s.text()), "joints.gltf");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), StatusCode::kParseError);
  EXPECT_NE(c.status().message().find("JOINTS_0: vertex 2 uses joint 5"), std::string::npos)
      << c.status().message();
  // The same mesh with joint 1 imports, with joints in Skeleton order: skin
  // joint 1 is node 1, the root, which is Skeleton joint 0.
  const uint8_t ok_joints[12] = {0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
  const size_t off = s.doc["bufferViews"][jview]["byteOffset"].get<size_t>();
  std::memcpy(s.bin.data() + off, ok_joints, 12);
  c = parse_gltf(as_bytes(s.text()), "joints.gltf");
  ASSERT_TRUE(c.ok()) << c.status().to_string();
  ASSERT_TRUE(c->mesh.has_value());
  EXPECT_EQ(c->mesh->joints[0].x, 1);  // skin joint 0 = node 2 = Skeleton joint 1
  EXPECT_EQ(c->mesh->joints[1].x, 0);
  EXPECT_EQ(c->mesh->indices, (std::vector<uint32_t>{0, 1, 2}));  // generated
  EXPECT_EQ(c->mesh->normals.size(), 3u);                         // computed
}

TEST(GltfMalformed, ExternalUriInMemoryIsUnsupported) {
  const std::string doc = R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}],
    "nodes": [{"name": "root"}], "skins": [{"joints": [0]}],
    "buffers": [{"byteLength": 8, "uri": "times.bin"}]})";
  auto c = parse_gltf(as_bytes(doc), "external.gltf");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), StatusCode::kUnsupported);
  EXPECT_NE(c.status().message().find("times.bin"), std::string::npos) << c.status().message();
}

TEST(GltfMalformed, NodeCycleIsParseError) {
  Synthetic s = two_joint_doc();
  s.doc["nodes"][2]["children"] = {0};  // Top -> Hip -> Hip -> Top
  auto c = parse_gltf(as_bytes(s.text()), "cycle.gltf");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), StatusCode::kParseError);
}

// ---------------------------------------------------------------------------
// Exporter errors.

TEST(GltfExport, RejectsInconsistentCharacter) {
  Synthetic s = two_joint_doc();
  auto c = parse_gltf(as_bytes(s.text()), "mini.gltf");
  ASSERT_TRUE(c.ok()) << c.status().to_string();
  Character bad = *c;
  bad.clip.joint_count = 3;
  const fs::path out = test::temp_dir("gltf") / "bad.glb";
  Status st = export_glb(bad, out.string());
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  bad = *c;
  bad.mesh = SkinnedMesh{};
  bad.mesh->positions = {Vec3(0), Vec3(1), Vec3(2)};
  bad.mesh->joints.assign(3, glm::u16vec4(0));
  bad.mesh->weights.assign(3, Vec4(1, 0, 0, 0));
  bad.mesh->indices = {0, 1, 3};  // 3 is not a vertex
  bad.mesh->inverse_bind.assign(2, Mat4(1.0f));
  st = export_glb(bad, out.string());
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("index"), std::string::npos) << st.message();
}

TEST(GltfExport, UnwritablePathIsIoError) {
  Synthetic s = two_joint_doc();
  auto c = parse_gltf(as_bytes(s.text()), "mini.gltf");
  ASSERT_TRUE(c.ok()) << c.status().to_string();
  Status st = export_glb(*c, "/nonexistent/dir/out.glb");
  EXPECT_EQ(st.code(), StatusCode::kIoError);
}

TEST(GltfExport, SyntheticRoundTripKeepsMotion) {
  Synthetic s = two_joint_doc();
  GltfImportOptions o;
  o.sample_fps = 8.0f;
  auto a = parse_gltf(as_bytes(s.text()), "mini.gltf", o);
  ASSERT_TRUE(a.ok()) << a.status().to_string();
  const fs::path out = test::temp_dir("gltf") / "mini.glb";
  ASSERT_TRUE(export_glb(*a, out.string()).ok());
  auto b = import_gltf(out.string(), o);
  ASSERT_TRUE(b.ok()) << b.status().to_string();
  EXPECT_EQ(b->skeleton.names, a->skeleton.names);
  EXPECT_EQ(b->clip_name, "Move");
  ASSERT_EQ(b->clip.frame_count, a->clip.frame_count);
  for (int f = 0; f < a->clip.frame_count; ++f) {
    const auto pa = model_positions(a->skeleton, a->clip.frame(f));
    const auto pb = model_positions(b->skeleton, b->clip.frame(f));
    for (size_t j = 0; j < pa.size(); ++j)
      EXPECT_LT(glm::length(pa[j] - pb[j]), 1e-5f) << "frame " << f << " joint " << j;
  }
}

}  // namespace
}  // namespace gait
