#include "gait/offline/gltf_exporter.h"

// tinygltf's implementation is in the system libtinygltf.so; images are
// written as the encoded bytes we keep, never re-encoded.
#include <tiny_gltf.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <sstream>
#include <limits>
#include <string>
#include <vector>

#include "gait/core/fk.h"
#include "gait/offline/output_file.h"

namespace gait {
namespace {

Status invalid(const std::string& what) {
  return {StatusCode::kInvalidArgument, "export_glb: " + what};
}

bool finite(const Transform& t) {
  return is_finite(t.translation) && is_finite(t.scale) &&
         std::isfinite(t.rotation.w + t.rotation.x + t.rotation.y + t.rotation.z);
}

Status validate_character(const Character& c, bool with_mesh) {
  const Skeleton& s = c.skeleton;
  if (Status st = s.validate(); !st.ok()) return invalid("skeleton: " + st.message());
  if (static_cast<size_t>(s.joint_count()) > 65535)
    return invalid("more than 65535 joints cannot be skinned with JOINTS_0");
  const Clip& clip = c.clip;
  if (clip.frame_count > 0) {
    if (Status st = clip.validate(); !st.ok()) return invalid("clip: " + st.message());
    if (clip.joint_count != s.joint_count())
      return invalid("clip has " + std::to_string(clip.joint_count) + " joints, skeleton has " +
                     std::to_string(s.joint_count()));
    for (size_t i = 0; i < clip.locals.size(); ++i)
      if (!finite(clip.locals[i]))
        return invalid("clip frame " + std::to_string(i / clip.joint_count) + " joint '" +
                       s.names[i % clip.joint_count] + "' is not finite");
  }
  if (!with_mesh || !c.mesh) return Status::Ok();
  const SkinnedMesh& m = *c.mesh;
  const size_t n = m.positions.size();
  if (n == 0) return invalid("mesh has no vertices");
  if (n > std::numeric_limits<uint32_t>::max()) return invalid("mesh has too many vertices");
  if (!m.normals.empty() && m.normals.size() != n)
    return invalid("mesh has " + std::to_string(m.normals.size()) + " normals for " +
                   std::to_string(n) + " vertices");
  if (!m.uvs.empty() && m.uvs.size() != n)
    return invalid("mesh has " + std::to_string(m.uvs.size()) + " uvs for " + std::to_string(n) +
                   " vertices");
  if (m.joints.size() != n || m.weights.size() != n)
    return invalid("mesh has " + std::to_string(m.joints.size()) + " joint and " +
                   std::to_string(m.weights.size()) + " weight entries for " + std::to_string(n) +
                   " vertices");
  if (m.indices.empty() || m.indices.size() % 3 != 0)
    return invalid("mesh has " + std::to_string(m.indices.size()) +
                   " indices, expected a positive multiple of 3");
  for (size_t i = 0; i < m.indices.size(); ++i)
    if (m.indices[i] >= n)
      return invalid("mesh index " + std::to_string(i) + " = " + std::to_string(m.indices[i]) +
                     " is not below the vertex count " + std::to_string(n));
  if (m.inverse_bind.size() != static_cast<size_t>(s.joint_count()))
    return invalid("mesh has " + std::to_string(m.inverse_bind.size()) +
                   " inverse bind matrices, skeleton has " + std::to_string(s.joint_count()) +
                   " joints");
  for (size_t v = 0; v < n; ++v) {
    if (!is_finite(m.positions[v]) || (!m.normals.empty() && !is_finite(m.normals[v])) ||
        (!m.uvs.empty() && !(std::isfinite(m.uvs[v].x) && std::isfinite(m.uvs[v].y))))
      return invalid("vertex " + std::to_string(v) + " has a non-finite position, normal or uv");
    for (int k = 0; k < 4; ++k) {
      if (!std::isfinite(m.weights[v][k]) || m.weights[v][k] < 0.0f)
        return invalid("vertex " + std::to_string(v) + " has a negative or non-finite weight");
      if (m.weights[v][k] > 0.0f && m.joints[v][k] >= s.joint_count())
        return invalid("vertex " + std::to_string(v) + " uses joint " +
                       std::to_string(m.joints[v][k]) + ", skeleton has " +
                       std::to_string(s.joint_count()));
    }
  }
  for (int k = 0; k < 4; ++k)
    if (!std::isfinite(m.base_color[k])) return invalid("base colour is not finite");
  for (const Mat4& ibm : m.inverse_bind)
    for (int c4 = 0; c4 < 4; ++c4)
      for (int r = 0; r < 4; ++r)
        if (!std::isfinite(ibm[c4][r])) return invalid("an inverse bind matrix is not finite");
  return Status::Ok();
}

// Accumulates the single binary buffer; every view starts 4-byte aligned so
// every accessor (offset 0 in its view) is aligned too.
class BufferBuilder {
 public:
  explicit BufferBuilder(tinygltf::Model& model) : model_(model) {}

  int add_view(const void* data, size_t size, size_t stride, int target) {
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = bytes_.size();
    view.byteLength = size;
    view.byteStride = stride;
    view.target = target;
    const auto* p = static_cast<const uint8_t*>(data);
    bytes_.insert(bytes_.end(), p, p + size);
    while (bytes_.size() % 4) bytes_.push_back(0);
    model_.bufferViews.push_back(view);
    return static_cast<int>(model_.bufferViews.size()) - 1;
  }

  // A float accessor over `values` (count * width floats) in its own view.
  int add_floats(const std::vector<float>& values, int type, int width, int target,
                 bool vertex_attribute, bool with_bounds) {
    const size_t count = values.size() / width;
    const int view = add_view(values.data(), values.size() * sizeof(float),
                              vertex_attribute ? width * sizeof(float) : 0, target);
    tinygltf::Accessor acc;
    acc.bufferView = view;
    acc.byteOffset = 0;
    acc.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    acc.count = count;
    acc.type = type;
    if (with_bounds) {
      acc.minValues.assign(width, std::numeric_limits<double>::infinity());
      acc.maxValues.assign(width, -std::numeric_limits<double>::infinity());
      for (size_t i = 0; i < count; ++i)
        for (int c = 0; c < width; ++c) {
          const double v = values[i * width + c];
          acc.minValues[c] = std::min(acc.minValues[c], v);
          acc.maxValues[c] = std::max(acc.maxValues[c], v);
        }
    }
    model_.accessors.push_back(acc);
    return static_cast<int>(model_.accessors.size()) - 1;
  }

  int add_accessor(int view, int component_type, size_t count, int type) {
    tinygltf::Accessor acc;
    acc.bufferView = view;
    acc.byteOffset = 0;
    acc.componentType = component_type;
    acc.count = count;
    acc.type = type;
    model_.accessors.push_back(acc);
    return static_cast<int>(model_.accessors.size()) - 1;
  }

  void finish() {
    tinygltf::Buffer buffer;
    buffer.data = std::move(bytes_);
    model_.buffers.push_back(std::move(buffer));
  }

 private:
  tinygltf::Model& model_;
  std::vector<uint8_t> bytes_;
};

std::vector<double> vec(const Vec3& v) { return {v.x, v.y, v.z}; }
// glTF stores quaternions as (x, y, z, w).
std::vector<double> vec(const Quat& q) { return {q.x, q.y, q.z, q.w}; }

Quat unit(const Quat& q) {
  const float len = glm::length(q);
  return len > 0.0f ? q / len : Quat(1, 0, 0, 0);
}

void add_animation(const Character& c, BufferBuilder& buf, tinygltf::Model& model) {
  const Clip& clip = c.clip;
  const int n = clip.frame_count;
  const int joints = c.skeleton.joint_count();
  tinygltf::Animation anim;
  anim.name = c.clip_name.empty() ? "clip" : c.clip_name;
  std::vector<float> times(n);
  for (int f = 0; f < n; ++f) times[f] = static_cast<float>(f / static_cast<double>(clip.fps));
  // The spec requires min/max on animation inputs.
  const int input = buf.add_floats(times, TINYGLTF_TYPE_SCALAR, 1, 0, false, true);
  auto add_channel = [&](int node, const char* path, const std::vector<float>& values, int type,
                         int width, const char* interpolation) {
    tinygltf::AnimationSampler s;
    s.input = input;
    s.output = buf.add_floats(values, type, width, 0, false, false);
    s.interpolation = interpolation;
    anim.samplers.push_back(s);
    tinygltf::AnimationChannel ch;
    ch.sampler = static_cast<int>(anim.samplers.size()) - 1;
    ch.target_node = node;
    ch.target_path = path;
    anim.channels.push_back(ch);
  };
  for (int j = 0; j < joints; ++j) {
    std::vector<float> t, r, s;
    t.reserve(3 * n);
    r.reserve(4 * n);
    s.reserve(3 * n);
    Quat prev(1, 0, 0, 0);
    bool constant_scale = true;
    for (int f = 0; f < n; ++f) {
      const Transform& x = clip.frame(f)[j];
      t.insert(t.end(), {x.translation.x, x.translation.y, x.translation.z});
      Quat q = unit(x.rotation);
      // Same hemisphere as the previous key so that LINEAR slerps the short way.
      if (f > 0 && glm::dot(prev, q) < 0.0f) q = -q;
      prev = q;
      r.insert(r.end(), {q.x, q.y, q.z, q.w});
      s.insert(s.end(), {x.scale.x, x.scale.y, x.scale.z});
      constant_scale = constant_scale && x.scale == clip.frame(0)[j].scale;
    }
    add_channel(j, "translation", t, TINYGLTF_TYPE_VEC3, 3, "LINEAR");
    add_channel(j, "rotation", r, TINYGLTF_TYPE_VEC4, 4, "LINEAR");
    add_channel(j, "scale", s, TINYGLTF_TYPE_VEC3, 3, constant_scale ? "STEP" : "LINEAR");
  }
  model.animations.push_back(std::move(anim));
}

// Skin: joints are nodes 0..J-1 (node j = Skeleton joint j). Written even
// without a mesh so that a skeleton-only file still imports (Gait finds the
// skeleton through skins[]); the inverse bind matrices are then the inverse
// rest pose.
void add_skin(const Character& c, const SkinnedMesh* mesh, int skin_root, BufferBuilder& buf,
              tinygltf::Model& model) {
  const int joint_count = c.skeleton.joint_count();
  std::vector<Mat4> inverse_bind;
  if (mesh) {
    inverse_bind = mesh->inverse_bind;
  } else {
    std::vector<Mat4> rest(joint_count);
    (void)local_to_model(c.skeleton, c.skeleton.rest, rest);  // sizes validated
    for (const Mat4& m : rest) inverse_bind.push_back(glm::inverse(m));
  }
  std::vector<float> ibm;
  ibm.reserve(16 * joint_count);
  for (const Mat4& m : inverse_bind)
    for (int col = 0; col < 4; ++col)
      for (int r = 0; r < 4; ++r)
        // The validator wants an affine matrix: last row exactly 0 0 0 1.
        ibm.push_back(r == 3 ? (col == 3 ? 1.0f : 0.0f) : m[col][r]);
  tinygltf::Skin skin;
  skin.name = "skin";
  skin.inverseBindMatrices = buf.add_floats(ibm, TINYGLTF_TYPE_MAT4, 16, 0, false, false);
  skin.skeleton = skin_root;
  for (int j = 0; j < joint_count; ++j) skin.joints.push_back(j);
  model.skins.push_back(std::move(skin));
}

void add_mesh(const SkinnedMesh& mesh, BufferBuilder& buf, tinygltf::Model& model,
              tinygltf::Scene& scene) {
  const size_t n = mesh.positions.size();
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;

  std::vector<float> pos;
  pos.reserve(3 * n);
  for (const Vec3& p : mesh.positions) pos.insert(pos.end(), {p.x, p.y, p.z});
  // POSITION needs min/max (spec 3.7.2.1).
  prim.attributes["POSITION"] =
      buf.add_floats(pos, TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, true, true);

  if (!mesh.normals.empty()) {
    std::vector<float> nrm;
    nrm.reserve(3 * n);
    for (const Vec3& v : mesh.normals) {
      const float len = glm::length(v);
      // The validator requires unit normals.
      const Vec3 u = len > 0.0f && std::isfinite(len) ? v / len : Vec3(0, 1, 0);
      nrm.insert(nrm.end(), {u.x, u.y, u.z});
    }
    prim.attributes["NORMAL"] =
        buf.add_floats(nrm, TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, true, false);
  }
  const bool has_uv = !mesh.uvs.empty();
  if (has_uv) {
    std::vector<float> uv;
    uv.reserve(2 * n);
    for (const Vec2& v : mesh.uvs) uv.insert(uv.end(), {v.x, v.y});
    prim.attributes["TEXCOORD_0"] =
        buf.add_floats(uv, TINYGLTF_TYPE_VEC2, 2, TINYGLTF_TARGET_ARRAY_BUFFER, true, false);
  }

  // Influences: merge repeated joints, give unused slots joint 0 and weight 0,
  // renormalise in float so the sum is 1 to float precision.
  std::vector<uint16_t> jnt(4 * n);
  std::vector<float> wgt(4 * n);
  for (size_t v = 0; v < n; ++v) {
    uint16_t js[4] = {0, 0, 0, 0};
    float ws[4] = {0, 0, 0, 0};
    int used = 0;
    for (int k = 0; k < 4; ++k) {
      const float w = mesh.weights[v][k];
      if (!(w > 0.0f)) continue;
      const uint16_t j = mesh.joints[v][k];
      int slot = 0;
      while (slot < used && js[slot] != j) ++slot;
      if (slot == used) js[used++] = j;
      ws[slot] += w;
    }
    float sum = ws[0] + ws[1] + ws[2] + ws[3];
    if (!(sum > 0.0f)) {
      ws[0] = 1.0f;
      sum = 1.0f;
    }
    for (int k = 0; k < 4; ++k) {
      jnt[4 * v + k] = js[k];
      wgt[4 * v + k] = ws[k] / sum;
    }
  }
  const int jview = buf.add_view(jnt.data(), jnt.size() * sizeof(uint16_t), 4 * sizeof(uint16_t),
                                 TINYGLTF_TARGET_ARRAY_BUFFER);
  prim.attributes["JOINTS_0"] =
      buf.add_accessor(jview, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, n, TINYGLTF_TYPE_VEC4);
  prim.attributes["WEIGHTS_0"] =
      buf.add_floats(wgt, TINYGLTF_TYPE_VEC4, 4, TINYGLTF_TARGET_ARRAY_BUFFER, true, false);

  const int iview = buf.add_view(mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t), 0,
                                 TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  prim.indices = buf.add_accessor(iview, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, mesh.indices.size(),
                                  TINYGLTF_TYPE_SCALAR);

  // Material: base colour factor and, when there are uvs to map it, the image.
  tinygltf::Material material;
  material.name = "base";
  const Vec4& bc = mesh.base_color;
  material.pbrMetallicRoughness.baseColorFactor = {
      std::clamp<double>(bc.r, 0.0, 1.0), std::clamp<double>(bc.g, 0.0, 1.0),
      std::clamp<double>(bc.b, 0.0, 1.0), std::clamp<double>(bc.a, 0.0, 1.0)};
  // A dielectric look; glTF's default metallic = 1 renders black without an
  // environment map.
  material.pbrMetallicRoughness.metallicFactor = 0.0;
  material.pbrMetallicRoughness.roughnessFactor = 1.0;
  const bool known_mime =
      mesh.base_color_mime == "image/png" || mesh.base_color_mime == "image/jpeg";
  if (has_uv && !mesh.base_color_image.empty() && known_mime) {
    tinygltf::Image image;
    image.bufferView =
        buf.add_view(mesh.base_color_image.data(), mesh.base_color_image.size(), 0, 0);
    image.mimeType = mesh.base_color_mime;
    model.images.push_back(image);
    tinygltf::Sampler sampler;
    sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
    model.samplers.push_back(sampler);
    tinygltf::Texture texture;
    texture.source = static_cast<int>(model.images.size()) - 1;
    texture.sampler = static_cast<int>(model.samplers.size()) - 1;
    model.textures.push_back(texture);
    material.pbrMetallicRoughness.baseColorTexture.index =
        static_cast<int>(model.textures.size()) - 1;
  }
  model.materials.push_back(material);
  prim.material = static_cast<int>(model.materials.size()) - 1;

  tinygltf::Mesh gmesh;
  gmesh.name = "mesh";
  gmesh.primitives.push_back(std::move(prim));
  model.meshes.push_back(std::move(gmesh));

  // The skinned mesh node: a scene root without a transform (the validator
  // warns otherwise, and the transform would be ignored anyway).
  tinygltf::Node node;
  node.name = "mesh";
  node.mesh = static_cast<int>(model.meshes.size()) - 1;
  node.skin = 0;
  model.nodes.push_back(std::move(node));
  scene.nodes.push_back(static_cast<int>(model.nodes.size()) - 1);
}

}  // namespace

Result<std::vector<uint8_t>> encode_glb(const Character& character,
                                        const GltfExportOptions& options) {
  const bool with_mesh = options.include_mesh && character.mesh.has_value();
  GAIT_RETURN_IF_ERROR(validate_character(character, with_mesh));
  const Skeleton& s = character.skeleton;
  const int joints = s.joint_count();

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "Gait";
  BufferBuilder buf(model);

  // Joints: node j is Skeleton joint j, with its rest TRS.
  for (int j = 0; j < joints; ++j) {
    tinygltf::Node node;
    node.name = s.names[j];
    node.translation = vec(s.rest[j].translation);
    node.rotation = vec(unit(s.rest[j].rotation));
    node.scale = vec(s.rest[j].scale);
    model.nodes.push_back(std::move(node));
  }
  std::vector<int> roots;
  for (int j = 0; j < joints; ++j) {
    if (s.parents[j] == kNoJoint)
      roots.push_back(j);
    else
      model.nodes[s.parents[j]].children.push_back(j);
  }
  tinygltf::Scene scene;
  scene.name = character.name;
  int skin_root = roots.front();
  if (roots.size() == 1) {
    scene.nodes.push_back(roots.front());
  } else {
    // A skin's joints need a common root (validator SKIN_NO_COMMON_ROOT): an
    // identity node above the skeleton's roots.
    tinygltf::Node top;
    top.name = "Skeleton";
    top.children = roots;
    model.nodes.push_back(std::move(top));
    skin_root = static_cast<int>(model.nodes.size()) - 1;
    scene.nodes.push_back(skin_root);
  }

  if (character.clip.frame_count > 0) add_animation(character, buf, model);
  add_skin(character, with_mesh ? &*character.mesh : nullptr, skin_root, buf, model);
  if (with_mesh) add_mesh(*character.mesh, buf, model, scene);
  buf.finish();
  model.scenes.push_back(std::move(scene));
  model.defaultScene = 0;

  bool ok = false;
  std::ostringstream out;
  try {
    tinygltf::TinyGLTF writer;
    ok = writer.WriteGltfSceneToStream(&model, out, /*prettyPrint=*/false, /*writeBinary=*/true);
  } catch (const std::exception& e) {
    return Status{StatusCode::kInternal, std::string("encoding glTF failed: ") + e.what()};
  }
  const std::string bytes = out.str();
  if (!ok || bytes.size() < 12) return Status{StatusCode::kInternal, "encoding glTF failed"};
  return std::vector<uint8_t>(bytes.begin(), bytes.end());
}

Status export_glb(const Character& character, const std::string& path,
                  const GltfExportOptions& options) {
  Result<std::vector<uint8_t>> bytes = encode_glb(character, options);
  if (!bytes.ok()) return bytes.status();
  return write_file_replacing(path, *bytes);
}

}  // namespace gait
