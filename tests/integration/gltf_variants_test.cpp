// glTF as users have it, written with tinygltf from the shared clips: joints
// renamed, samplers switched to STEP and CUBICSPLINE, sparse accessors, and
// transforms above the skeleton (a Z-up, centimetre parent node).
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cstring>
#include <map>

#include "clip_cases.h"
#include "dialects.h"
#include "gait/core/fk.h"
#include "gait/offline/gltf_exporter.h"

namespace gait {
namespace {

namespace fs = std::filesystem;

tinygltf::Model load(const fs::path& p) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model m;
  std::string err, warn;
  const bool ok = loader.LoadBinaryFromFile(&m, &err, &warn, p.string());
  EXPECT_TRUE(ok) << err;
  return m;
}

void save(tinygltf::Model& m, const fs::path& p) {
  tinygltf::TinyGLTF writer;
  ASSERT_TRUE(writer.WriteGltfSceneToFile(&m, p.string(), true, true, false, true));
}

// The floats of a dense accessor (tightly packed floats).
std::vector<float> floats(const tinygltf::Model& m, int accessor) {
  const tinygltf::Accessor& a = m.accessors[accessor];
  const tinygltf::BufferView& v = m.bufferViews[a.bufferView];
  const size_t width = tinygltf::GetNumComponentsInType(a.type);
  const int stride = a.ByteStride(v);
  std::vector<float> out(a.count * width);
  const unsigned char* base = m.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset;
  for (size_t i = 0; i < a.count; ++i) std::memcpy(&out[i * width], base + i * stride, width * 4);
  return out;
}

// Appends floats (or uint32s) to buffer 0 as a new view; returns the view.
int add_view(tinygltf::Model& m, const void* data, size_t bytes) {
  std::vector<unsigned char>& b = m.buffers[0].data;
  while (b.size() % 4) b.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = b.size();
  v.byteLength = bytes;
  b.insert(b.end(), static_cast<const unsigned char*>(data),
           static_cast<const unsigned char*>(data) + bytes);
  m.bufferViews.push_back(v);
  return static_cast<int>(m.bufferViews.size()) - 1;
}

int add_accessor(tinygltf::Model& m, const std::vector<float>& values, int type) {
  tinygltf::Accessor a;
  a.bufferView = add_view(m, values.data(), values.size() * 4);
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = type;
  a.count = values.size() / tinygltf::GetNumComponentsInType(type);
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

Result<Character> import(const fs::path& p, float fps = 30.0f) {
  ImportOptions o;
  o.gltf.sample_fps = fps;
  return import_character(p.string(), o);
}

Result<CycleAnalysis> analyze(const Character& ch) {
  Result<LegMap> legs = detect_leg_map(ch);
  if (!legs.ok()) return legs.status();
  return analyze_cycle(ch, *legs);
}

void expect_same_clip(const Character& a, const Character& b, float tol) {
  ASSERT_EQ(a.clip.frame_count, b.clip.frame_count);
  ASSERT_EQ(a.clip.locals.size(), b.clip.locals.size());
  for (size_t i = 0; i < a.clip.locals.size(); ++i) {
    if (tol == 0.0f) {
      ASSERT_EQ(a.clip.locals[i].translation, b.clip.locals[i].translation) << i;
      ASSERT_EQ(a.clip.locals[i].rotation, b.clip.locals[i].rotation) << i;
      continue;
    }
    ASSERT_NEAR(glm::length(a.clip.locals[i].translation - b.clip.locals[i].translation), 0.0f, tol) << i;
    ASSERT_NEAR(std::abs(glm::dot(a.clip.locals[i].rotation, b.clip.locals[i].rotation)), 1.0f, tol) << i;
  }
}

fs::path cesium(const fs::path& data) { return data / "gltf" / "CesiumMan.glb"; }

TEST(GltfVariants, RenamedCesiumManAnalysesAsTheOriginal) {
  GAIT_REQUIRE_DATA(data);
  Result<Character> original = import(cesium(data));
  ASSERT_TRUE(original.ok());
  Result<LegMap> legs = detect_leg_map(*original);
  ASSERT_TRUE(legs.ok());
  Result<CycleAnalysis> base = analyze_cycle(*original, *legs);
  ASSERT_TRUE(base.ok());
  const fs::path dir = test::temp_dir("gltf_variants");
  const Skeleton& s = original->skeleton;
  for (const test::Dialect& d : test::dialects()) {
    SCOPED_TRACE(d.name);
    std::map<std::string, std::string> rename = test::rename_map(s, *legs, d);
    tinygltf::Model m = load(cesium(data));
    for (tinygltf::Node& n : m.nodes)
      if (rename.count(n.name)) n.name = rename[n.name];
    const fs::path out = dir / (std::string("CesiumMan_") + d.name + ".glb");
    save(m, out);
    Result<Character> ch = import(out);
    ASSERT_TRUE(ch.ok()) << ch.status().to_string();
    Result<LegMap> l2 = detect_leg_map(*ch);
    ASSERT_TRUE(l2.ok()) << l2.status().to_string();
    EXPECT_EQ(l2->hips, legs->hips);
    for (int side = 0; side < kSideCount; ++side) {
      EXPECT_EQ(l2->legs[side].upper, legs->legs[side].upper);
      EXPECT_EQ(l2->legs[side].lower, legs->legs[side].lower);
      EXPECT_EQ(l2->legs[side].foot, legs->legs[side].foot);
      EXPECT_EQ(l2->legs[side].toe, legs->legs[side].toe);
    }
    Result<CycleAnalysis> a = analyze_cycle(*ch, *l2);
    ASSERT_TRUE(a.ok()) << a.status().to_string();
    EXPECT_EQ(cycle_report_json(a->report), cycle_report_json(base->report));
    expect_same_clip(*ch, *original, 0.0f);
    std::printf("[any-walk] CesiumMan  %-9s left %s>%s>%s>%s | %d frames, source %d..%d, stride "
                "%.4f m, %.4f m/s | %s\n",
                d.name, ch->skeleton.names[l2->legs[0].upper].c_str(),
                ch->skeleton.names[l2->legs[0].lower].c_str(),
                ch->skeleton.names[l2->legs[0].foot].c_str(),
                ch->skeleton.names[l2->legs[0].toe].c_str(), a->report.frames,
                a->report.source_first, a->report.source_last, a->report.stride_length_m,
                a->report.speed_mps, HasFailure() ? "DIFFERENT" : "same as the original");
  }
}

TEST(GltfVariants, SparseAccessorsSampleAsDense) {
  GAIT_REQUIRE_DATA(data);
  tinygltf::Model m = load(cesium(data));
  // Every translation output becomes sparse: no bufferView (zeros) with
  // every key given, or the first key repeated with the others given.
  int changed = 0;
  for (tinygltf::Animation& anim : m.animations)
    for (const tinygltf::AnimationChannel& ch : anim.channels) {
      if (ch.target_path != "translation") continue;
      tinygltf::AnimationSampler& smp = anim.samplers[ch.sampler];
      const std::vector<float> v = floats(m, smp.output);
      const size_t keys = v.size() / 3;
      tinygltf::Accessor a = m.accessors[smp.output];
      const bool zeros = changed % 2 == 0;
      if (zeros) {
        a.bufferView = -1;
      } else {
        std::vector<float> first(v.size());
        for (size_t k = 0; k < keys; ++k) std::memcpy(&first[k * 3], v.data(), 12);
        a.bufferView = add_view(m, first.data(), first.size() * 4);
      }
      a.byteOffset = 0;
      std::vector<uint32_t> idx;
      std::vector<float> val;
      for (size_t k = zeros ? 0 : 1; k < keys; ++k) {
        idx.push_back(static_cast<uint32_t>(k));
        val.insert(val.end(), v.begin() + k * 3, v.begin() + k * 3 + 3);
      }
      a.sparse.isSparse = true;
      a.sparse.count = static_cast<int>(idx.size());
      a.sparse.indices.bufferView = add_view(m, idx.data(), idx.size() * 4);
      a.sparse.indices.byteOffset = 0;
      a.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
      a.sparse.values.bufferView = add_view(m, val.data(), val.size() * 4);
      a.sparse.values.byteOffset = 0;
      m.accessors.push_back(a);
      smp.output = static_cast<int>(m.accessors.size()) - 1;
      ++changed;
    }
  ASSERT_GT(changed, 10);
  const fs::path out = test::temp_dir("gltf_variants") / "CesiumMan_sparse.glb";
  save(m, out);
  Result<Character> original = import(cesium(data)), sparse = import(out);
  ASSERT_TRUE(original.ok());
  ASSERT_TRUE(sparse.ok()) << sparse.status().to_string();
  expect_same_clip(*sparse, *original, 0.0f);
  Result<CycleAnalysis> a = analyze(*sparse), b = analyze(*original);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(cycle_report_json(a->report), cycle_report_json(b->report));
}

// CesiumMan's keys are 1/24 s apart: sampled at 48 fps, every odd frame lies
// half way between two keys.
TEST(GltfVariants, StepAndCubicSplineSampleToTheSpec) {
  GAIT_REQUIRE_DATA(data);
  const fs::path dir = test::temp_dir("gltf_variants");
  Result<Character> keys = import(cesium(data), 24.0f), linear48 = import(cesium(data), 48.0f);
  ASSERT_TRUE(keys.ok() && linear48.ok());
  ASSERT_EQ(linear48->clip.frame_count, 2 * keys->clip.frame_count - 1);
  const int knee = keys->skeleton.find("leg_joint_L_2");
  ASSERT_NE(knee, kNoJoint);

  // STEP: half way between keys k and k+1 the value is still key k's.
  tinygltf::Model step = load(cesium(data));
  for (tinygltf::Animation& a : step.animations)
    for (tinygltf::AnimationSampler& s : a.samplers) s.interpolation = "STEP";
  save(step, dir / "CesiumMan_step.glb");
  Result<Character> stepped = import(dir / "CesiumMan_step.glb", 48.0f);
  ASSERT_TRUE(stepped.ok()) << stepped.status().to_string();
  float moved = 0.0f;
  for (int k = 0; k + 1 < keys->clip.frame_count; ++k) {
    const Quat held = stepped->clip.frame(2 * k + 1)[knee].rotation;
    EXPECT_NEAR(std::abs(glm::dot(held, keys->clip.frame(k)[knee].rotation)), 1.0f, 1e-5f) << k;
    moved = std::max(moved, 1.0f - std::abs(glm::dot(linear48->clip.frame(2 * k + 1)[knee].rotation,
                                                     keys->clip.frame(k)[knee].rotation)));
  }
  EXPECT_GT(moved, 1e-4f);  // LINEAR would not hold: the check can fail

  // CUBICSPLINE with Catmull-Rom tangents: half way, the Hermite value
  // 0.5 (v0 + v1) + dt / 8 (b0 - a1), normalized for rotations.
  tinygltf::Model cubic = load(cesium(data));
  std::vector<float> knee_values, knee_tangents;
  const float dt = 1.0f / 24.0f;
  for (tinygltf::Animation& anim : cubic.animations)
    for (const tinygltf::AnimationChannel& ch : anim.channels) {
      tinygltf::AnimationSampler& s = anim.samplers[ch.sampler];
      if (s.interpolation == "CUBICSPLINE") continue;  // shared sampler, done
      const std::vector<float> v = floats(cubic, s.output);
      const int w = tinygltf::GetNumComponentsInType(cubic.accessors[s.output].type);
      const int n = static_cast<int>(v.size()) / w;
      std::vector<float> out;
      std::vector<float> tangent(v.size());
      for (int k = 0; k < n; ++k)
        for (int c = 0; c < w; ++c) {
          const int lo = std::max(0, k - 1), hi = std::min(n - 1, k + 1);
          tangent[k * w + c] = (v[hi * w + c] - v[lo * w + c]) / ((hi - lo) * dt);
        }
      for (int k = 0; k < n; ++k) {
        for (int c = 0; c < w; ++c) out.push_back(tangent[k * w + c]);  // in
        for (int c = 0; c < w; ++c) out.push_back(v[k * w + c]);        // value
        for (int c = 0; c < w; ++c) out.push_back(tangent[k * w + c]);  // out
      }
      if (ch.target_node == 9 && ch.target_path == "rotation") knee_values = v, knee_tangents = tangent;
      s.output = add_accessor(cubic, out, cubic.accessors[s.output].type);
      s.interpolation = "CUBICSPLINE";
    }
  ASSERT_EQ(cubic.nodes[9].name, "leg_joint_L_2");
  ASSERT_FALSE(knee_values.empty());
  save(cubic, dir / "CesiumMan_cubic.glb");
  Result<Character> splined = import(dir / "CesiumMan_cubic.glb", 48.0f);
  ASSERT_TRUE(splined.ok()) << splined.status().to_string();
  for (int k = 0; k + 1 < keys->clip.frame_count; ++k) {
    Vec4 h;
    for (int c = 0; c < 4; ++c)
      h[c] = 0.5f * (knee_values[k * 4 + c] + knee_values[(k + 1) * 4 + c]) +
             dt / 8.0f * (knee_tangents[k * 4 + c] - knee_tangents[(k + 1) * 4 + c]);
    const Quat want = glm::normalize(Quat(h.w, h.x, h.y, h.z));
    EXPECT_NEAR(std::abs(glm::dot(splined->clip.frame(2 * k + 1)[knee].rotation, want)), 1.0f, 1e-5f)
        << k;
    EXPECT_NEAR(std::abs(glm::dot(splined->clip.frame(2 * k)[knee].rotation,
                                  keys->clip.frame(k)[knee].rotation)),
                1.0f, 1e-5f)
        << k;
  }
}

// A CMU walk as glTF under a parent node that turns Z-up centimetres into
// Y-up metres (as CesiumMan's Z_UP node does): the joints' data is rewritten
// into that frame, the analysis is the same.
TEST(GltfVariants, TransformsAboveTheSkeleton) {
  GAIT_REQUIRE_DATA(data);
  Result<Character> walk = import_character((data / "bvh/cmu_02_01_walk.bvh").string());
  ASSERT_TRUE(walk.ok());
  const fs::path dir = test::temp_dir("gltf_variants");
  ASSERT_TRUE(export_glb(*walk, (dir / "cmu_02_01.glb").string()).ok());
  Result<Character> plain = import(dir / "cmu_02_01.glb");
  ASSERT_TRUE(plain.ok());
  Result<CycleAnalysis> base = analyze(*plain);
  ASSERT_TRUE(base.ok());

  tinygltf::Model m = load(dir / "cmu_02_01.glb");
  const Quat to_y_up = glm::angleAxis(-0.5f * kPi, Vec3(1, 0, 0));  // +Z -> +Y
  const Quat to_file = glm::conjugate(to_y_up);
  constexpr float kCentimetres = 100.0f;
  const int root = m.skins[0].joints[0];
  ASSERT_EQ(m.nodes[root].name, walk->skeleton.names[0]);
  std::vector<bool> is_joint(m.nodes.size(), false);
  for (int j : m.skins[0].joints) is_joint[j] = true;
  for (size_t n = 0; n < m.nodes.size(); ++n) {
    if (!is_joint[n]) continue;
    tinygltf::Node& node = m.nodes[n];
    if (node.translation.size() == 3) {
      Vec3 t(node.translation[0], node.translation[1], node.translation[2]);
      t = static_cast<int>(n) == root ? to_file * t * kCentimetres : t * kCentimetres;
      node.translation = {t.x, t.y, t.z};
    }
    if (static_cast<int>(n) == root && node.rotation.size() == 4) {
      const Quat q = to_file * Quat(static_cast<float>(node.rotation[3]), node.rotation[0],
                                    node.rotation[1], node.rotation[2]);
      node.rotation = {q.x, q.y, q.z, q.w};
    }
  }
  for (tinygltf::Animation& anim : m.animations)
    for (const tinygltf::AnimationChannel& ch : anim.channels) {
      if (!is_joint[ch.target_node]) continue;
      tinygltf::AnimationSampler& s = anim.samplers[ch.sampler];
      std::vector<float> v = floats(m, s.output);
      const bool is_root = ch.target_node == root;
      if (ch.target_path == "translation") {
        for (size_t k = 0; k < v.size(); k += 3) {
          Vec3 t(v[k], v[k + 1], v[k + 2]);
          t = is_root ? to_file * t * kCentimetres : t * kCentimetres;
          v[k] = t.x, v[k + 1] = t.y, v[k + 2] = t.z;
        }
      } else if (ch.target_path == "rotation" && is_root) {
        for (size_t k = 0; k < v.size(); k += 4) {
          const Quat q = to_file * Quat(v[k + 3], v[k], v[k + 1], v[k + 2]);
          v[k] = q.x, v[k + 1] = q.y, v[k + 2] = q.z, v[k + 3] = q.w;
        }
      } else {
        continue;
      }
      s.output = add_accessor(m, v, m.accessors[s.output].type);
    }
  // The parent: rotation -90 degrees about X and scale 0.01, above every
  // node of the scene.
  tinygltf::Node up;
  up.name = "Z_UP_cm";
  up.rotation = {to_y_up.x, to_y_up.y, to_y_up.z, to_y_up.w};
  up.scale = {1.0 / kCentimetres, 1.0 / kCentimetres, 1.0 / kCentimetres};
  up.children = m.scenes[0].nodes;
  m.nodes.push_back(up);
  m.scenes[0].nodes = {static_cast<int>(m.nodes.size()) - 1};
  m.skins[0].inverseBindMatrices = -1;  // no mesh: identity, as the spec allows
  save(m, dir / "cmu_02_01_zup_cm.glb");
  Result<Character> folded = import(dir / "cmu_02_01_zup_cm.glb");
  ASSERT_TRUE(folded.ok()) << folded.status().to_string();
  std::vector<Transform> a(folded->skeleton.joint_count()), b(a.size());
  for (int f = 0; f < folded->clip.frame_count; f += 10) {
    ASSERT_TRUE(local_to_model(folded->skeleton, folded->clip.frame(f), a).ok());
    ASSERT_TRUE(local_to_model(plain->skeleton, plain->clip.frame(f), b).ok());
    for (size_t j = 0; j < a.size(); ++j)
      ASSERT_NEAR(glm::length(a[j].translation - b[j].translation), 0.0f, 1e-4f) << f << " " << j;
  }
  Result<CycleAnalysis> got = analyze(*folded);
  ASSERT_TRUE(got.ok()) << got.status().to_string();
  EXPECT_EQ(got->report.source_first, base->report.source_first);
  EXPECT_EQ(got->report.source_last, base->report.source_last);
  EXPECT_NEAR(got->report.stride_length_m, base->report.stride_length_m, 1e-3f);
  EXPECT_NEAR(got->report.leg_length_m, base->report.leg_length_m, 1e-4f);
  for (int side = 0; side < kSideCount; ++side)
    EXPECT_EQ(got->cycle.phases[side], base->cycle.phases[side]);
}

}  // namespace
}  // namespace gait
