#include "gait/offline/gltf_importer.h"

// The tinygltf implementation lives in the system libtinygltf.so (Debian
// libtinygltf-dev); it also pulls stb_image from libstb.so. We never decode
// images: a custom loader keeps the encoded bytes.
#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <queue>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "gait/core/fk.h"
#include "gltf_files.h"

namespace gait {
namespace {

namespace fs = std::filesystem;

// Guards against absurd inputs (fuzzer): more frames or accessor elements than
// this is refused rather than allocated.
constexpr int64_t kMaxFrames = 100000;
constexpr int64_t kMaxClipTransforms = int64_t{8} << 20;      // frames x joints
constexpr int64_t kMaxAccessorComponents = int64_t{1} << 24;  // count x components
constexpr size_t kMaxJoints = 65535;                          // JOINTS_0 is stored as u16
constexpr size_t kMaxFoldedNodes = size_t{1} << 20;           // non-joint nodes above joints

std::string idx(const char* array, int i) {
  return std::string(array) + "[" + std::to_string(i) + "]";
}

Status parse_error(const std::string& src, const std::string& what) {
  return {StatusCode::kParseError, src + ": " + what};
}

// ---------------------------------------------------------------------------
// Loading through tinygltf with our own file-system and image callbacks.

// Keeps images encoded. Images in a bufferView are read later by
// image_bytes() with bounds checks (tinygltf hands the callback a pointer
// into the buffer without checking the view against it), so only URI images
// (data: or external file) are copied here.
bool keep_encoded_image(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                        const unsigned char* bytes, int size, void*) {
  if (image->bufferView < 0 && bytes && size > 0) {
    image->image.assign(bytes, bytes + size);
    image->as_is = true;
  }
  return true;
}

std::string trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  return s;
}

Result<tinygltf::Model> load_model(std::span<const uint8_t> bytes, const std::string& src,
                                   const std::string& base_dir, bool allow_external,
                                   const std::function<void(const std::string&)>& on_open = {}) {
  if (bytes.empty()) return parse_error(src, "empty file; expected glTF 2.0");
  if (bytes.size() > std::numeric_limits<uint32_t>::max())
    return Status{StatusCode::kUnsupported, src + ": files of 4 GiB or more are not supported"};
  const bool is_glb = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  // Our own checks first (gltf_files.h): the GLB's lengths, negative
  // unsigned fields, and every external uri against the glTF's folder.
  std::string_view json(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (is_glb) GAIT_RETURN_IF_ERROR(gltf_files::check_glb_layout(bytes, src, &json));
  std::vector<gltf_files::UriField> uris;
  GAIT_RETURN_IF_ERROR(gltf_files::scan_json(json, src, &uris));
  gltf_files::ExternalFiles files(base_dir, allow_external, uris, on_open);
  GAIT_RETURN_IF_ERROR(files.check_uris(src));
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&keep_encoded_image, nullptr);
  loader.SetFsCallbacks(files.callbacks());
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  try {
    const auto size = static_cast<unsigned int>(bytes.size());
    if (is_glb) {
      ok = loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), size, base_dir);
    } else {
      ok = loader.LoadASCIIFromString(&model, &err, &warn,
                                      reinterpret_cast<const char*>(bytes.data()), size, base_dir);
    }
  } catch (const std::exception& e) {
    ok = false;
    err += e.what();
  } catch (...) {
    ok = false;
    err += "unknown exception in tinygltf";
  }
  GAIT_RETURN_IF_ERROR(files.first_error(src, !ok));
  if (!ok)
    return parse_error(src, std::string("not a valid glTF 2.0 ") + (is_glb ? "binary" : "JSON") +
                                " document: " + trim(err.empty() ? warn : err));
  return model;
}

Result<std::vector<uint8_t>> read_file(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return Status{StatusCode::kNotFound, path + ": file not found"};
  if (!fs::is_regular_file(st)) return Status{StatusCode::kIoError, path + ": not a regular file"};
  const uintmax_t size = fs::file_size(path, ec);
  if (ec) return Status{StatusCode::kIoError, path + ": cannot read its size: " + ec.message()};
  if (size > std::numeric_limits<uint32_t>::max())
    return Status{StatusCode::kUnsupported, path + ": files of 4 GiB or more are not supported"};
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status{StatusCode::kIoError, path + ": cannot open for reading"};
  // One read of the known size (a byte-at-a-time iterator took 0.2 s for
  // 22 MB).
  std::vector<uint8_t> bytes(static_cast<size_t>(size));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size));
  if (in.bad() || in.gcount() != static_cast<std::streamsize>(size))
    return Status{StatusCode::kIoError, path + ": read " + std::to_string(in.gcount()) + " of " +
                                            std::to_string(size) + " bytes"};
  return bytes;
}

std::string base_dir_of(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

std::vector<std::string> clip_names(const tinygltf::Model& model) {
  std::vector<std::string> names;
  for (size_t i = 0; i < model.animations.size(); ++i)
    names.push_back(model.animations[i].name.empty() ? "animation_" + std::to_string(i)
                                                     : model.animations[i].name);
  return names;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

// ---------------------------------------------------------------------------
// Accessors.

int component_size(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

const char* component_name(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return "BYTE";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return "UNSIGNED_BYTE";
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return "SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return "UNSIGNED_SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return "UNSIGNED_INT";
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return "FLOAT";
    default:
      return "an unknown component type";
  }
}

int type_width(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    case TINYGLTF_TYPE_MAT4:
      return 16;
    default:
      return 0;  // MAT2/MAT3 have column padding; nothing we read uses them
  }
}

const char* type_name(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT2:
      return "MAT2";
    case TINYGLTF_TYPE_MAT3:
      return "MAT3";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
    default:
      return "an unknown type";
  }
}

// One component as a number; normalized integers map to [0,1] or [-1,1]
// (glTF 2.0 spec, 3.11 "Animations" / "Meshes": round-trip formulas).
double read_component(const uint8_t* p, int component_type, bool normalized) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      uint8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? v / 255.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    default:
      return 0.0;
  }
}

struct AccessorData {
  size_t count = 0;
  int width = 0;
  std::vector<double> values;  // count * width
  const double* at(size_t i) const { return values.data() + i * width; }
};

// The bytes [offset, offset + size) of a bufferView, checked against the
// view and the buffer.
Result<const uint8_t*> view_bytes(const tinygltf::Model& model, int view_index, uint64_t offset,
                                  uint64_t size, const std::string& field, const std::string& src) {
  if (view_index < 0 || static_cast<size_t>(view_index) >= model.bufferViews.size())
    return parse_error(src, field + ".bufferView: index " + std::to_string(view_index) +
                                " out of range (" + std::to_string(model.bufferViews.size()) +
                                " bufferViews)");
  const tinygltf::BufferView& view = model.bufferViews[view_index];
  const std::string vname = idx("bufferViews", view_index);
  if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model.buffers.size())
    return parse_error(src, vname + ".buffer: index " + std::to_string(view.buffer) +
                                " out of range (" + std::to_string(model.buffers.size()) +
                                " buffers)");
  const tinygltf::Buffer& buffer = model.buffers[view.buffer];
  const uint64_t view_end = uint64_t{view.byteOffset} + uint64_t{view.byteLength};
  if (view_end > buffer.data.size() || view_end < view.byteOffset)
    return parse_error(src, vname + ": bytes " + std::to_string(view.byteOffset) + ".." +
                                std::to_string(view_end) + " exceed " +
                                idx("buffers", view.buffer) + " (" +
                                std::to_string(buffer.data.size()) + " bytes)");
  if (offset > view.byteLength || size > view.byteLength - offset)
    return parse_error(src, field + ": needs bytes " + std::to_string(offset) + ".." +
                                std::to_string(offset + size) + " of " + vname + ", which has " +
                                std::to_string(view.byteLength) + " bytes");
  return buffer.data.data() + view.byteOffset + offset;
}

// Reads accessor `index` as numbers, checking type, component type, bounds
// and (for floats) finiteness. `allowed` lists the accepted component types;
// integer components are normalized when the accessor says so or when
// `force_normalized` (for data the spec defines as normalized).
Result<AccessorData> read_accessor(const tinygltf::Model& model, int index,
                                   const std::string& field, int expected_type,
                                   std::initializer_list<int> allowed, const std::string& src,
                                   bool force_normalized = false) {
  if (index < 0 || static_cast<size_t>(index) >= model.accessors.size())
    return parse_error(src, field + ": accessor index " + std::to_string(index) +
                                " out of range (" + std::to_string(model.accessors.size()) +
                                " accessors)");
  const tinygltf::Accessor& acc = model.accessors[index];
  const std::string aname = idx("accessors", index);
  if (acc.type != expected_type)
    return parse_error(src, field + ": " + aname + " has type " + type_name(acc.type) +
                                ", expected " + type_name(expected_type));
  if (std::find(allowed.begin(), allowed.end(), acc.componentType) == allowed.end()) {
    std::string list;
    for (int c : allowed) list += std::string(list.empty() ? "" : " or ") + component_name(c);
    return parse_error(src, field + ": " + aname + " has componentType " +
                                component_name(acc.componentType) + ", expected " + list);
  }
  if (acc.count == 0) return parse_error(src, field + ": " + aname + " has count 0");
  const int width = type_width(acc.type);
  const auto max_count = static_cast<size_t>(kMaxAccessorComponents / width);
  if (acc.count > max_count)
    return Status{StatusCode::kUnsupported,
                  src + ": " + field + ": " + aname + " has " + std::to_string(acc.count) +
                      " elements, more than " + std::to_string(max_count)};
  const int csize = component_size(acc.componentType);
  const bool normalized = acc.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT &&
                          acc.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT &&
                          (acc.normalized || force_normalized);
  const uint64_t elem_size = uint64_t(width) * csize;

  AccessorData out;
  out.count = acc.count;
  out.width = width;
  out.values.assign(acc.count * width, 0.0);  // no bufferView: zeros (spec)
  if (acc.bufferView >= 0) {
    if (acc.bufferView >= static_cast<int>(model.bufferViews.size()))
      return parse_error(src, field + ": " + aname + ".bufferView: index " +
                                  std::to_string(acc.bufferView) + " out of range (" +
                                  std::to_string(model.bufferViews.size()) + " bufferViews)");
    const tinygltf::BufferView& view = model.bufferViews[acc.bufferView];
    const uint64_t stride = view.byteStride ? view.byteStride : elem_size;
    if (view.byteStride > 252)  // the spec's maximum; also keeps `span` from overflowing
      return parse_error(src, field + ": " + idx("bufferViews", acc.bufferView) + ".byteStride " +
                                  std::to_string(view.byteStride) + " exceeds 252");
    if (stride < elem_size)
      return parse_error(src, field + ": " + idx("bufferViews", acc.bufferView) + ".byteStride " +
                                  std::to_string(view.byteStride) +
                                  " is smaller than one element of " + aname + " (" +
                                  std::to_string(elem_size) + " bytes)");
    const uint64_t span = stride * (acc.count - 1) + elem_size;
    auto base = view_bytes(model, acc.bufferView, acc.byteOffset, span, field + ": " + aname, src);
    if (!base.ok()) return base.status();
    for (size_t i = 0; i < acc.count; ++i) {
      const uint8_t* e = *base + i * stride;
      for (int c = 0; c < width; ++c)
        out.values[i * width + c] = read_component(e + c * csize, acc.componentType, normalized);
    }
  } else if (!acc.sparse.isSparse) {
    return parse_error(src, field + ": " + aname + " has neither a bufferView nor sparse data");
  }
  if (acc.sparse.isSparse) {
    const auto& sp = acc.sparse;
    const std::string sname = field + ": " + aname + ".sparse";
    if (sp.count <= 0 || static_cast<size_t>(sp.count) > acc.count)
      return parse_error(src, sname + ".count " + std::to_string(sp.count) + " must be in 1.." +
                                  std::to_string(acc.count));
    const int icsize = component_size(sp.indices.componentType);
    if (sp.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        sp.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        sp.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      return parse_error(src, sname +
                                  ".indices.componentType must be "
                                  "UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
    if (sp.indices.byteOffset < 0 || sp.values.byteOffset < 0)
      return parse_error(src, sname + ": negative byteOffset");
    auto ib = view_bytes(model, sp.indices.bufferView, uint64_t(sp.indices.byteOffset),
                         uint64_t(sp.count) * icsize, sname + ".indices", src);
    if (!ib.ok()) return ib.status();
    auto vb = view_bytes(model, sp.values.bufferView, uint64_t(sp.values.byteOffset),
                         uint64_t(sp.count) * elem_size, sname + ".values", src);
    if (!vb.ok()) return vb.status();
    for (int k = 0; k < sp.count; ++k) {
      const double target =
          read_component(*ib + size_t(k) * icsize, sp.indices.componentType, false);
      if (target >= static_cast<double>(acc.count))
        return parse_error(src, sname + ".indices[" + std::to_string(k) +
                                    "] = " + std::to_string(int64_t(target)) +
                                    " out of range (count " + std::to_string(acc.count) + ")");
      const size_t i = static_cast<size_t>(target);
      for (int c = 0; c < width; ++c)
        out.values[i * width + c] =
            read_component(*vb + size_t(k) * elem_size + c * csize, acc.componentType, normalized);
    }
  }
  for (size_t i = 0; i < out.values.size(); ++i)
    if (!std::isfinite(out.values[i]))
      return parse_error(src, field + ": " + aname + " element " + std::to_string(i / width) +
                                  " holds a non-finite value");
  return out;
}

// The encoded bytes of an image, whether in a bufferView or a URI.
Result<std::vector<uint8_t>> image_bytes(const tinygltf::Model& model, int image,
                                         const std::string& src) {
  const tinygltf::Image& im = model.images[image];
  if (im.bufferView < 0) return std::vector<uint8_t>(im.image.begin(), im.image.end());
  if (static_cast<size_t>(im.bufferView) >= model.bufferViews.size())
    return parse_error(src, idx("images", image) + ".bufferView: index " +
                                std::to_string(im.bufferView) + " out of range");
  const auto& view = model.bufferViews[im.bufferView];
  auto p = view_bytes(model, im.bufferView, 0, view.byteLength, idx("images", image), src);
  if (!p.ok()) return p.status();
  return std::vector<uint8_t>(*p, *p + view.byteLength);
}

std::string sniff_mime(const std::vector<uint8_t>& b) {
  static const uint8_t kPng[] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  if (b.size() >= 8 && std::memcmp(b.data(), kPng, 8) == 0) return "image/png";
  if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) return "image/jpeg";
  return {};
}

// ---------------------------------------------------------------------------
// Transforms.

// TRS of a general affine matrix. A negative determinant becomes a negative
// x scale; shear is dropped (TRS cannot hold it).
Transform decompose(const Mat4& m) {
  Transform t;
  t.translation = Vec3(m[3]);
  Vec3 c0(m[0]), c1(m[1]), c2(m[2]);
  float sx = glm::length(c0), sy = glm::length(c1), sz = glm::length(c2);
  if (glm::dot(glm::cross(c0, c1), c2) < 0.0f) sx = -sx;
  t.scale = Vec3(sx, sy, sz);
  constexpr float kTiny = 1e-30f;
  if (std::abs(sx) > kTiny && std::abs(sy) > kTiny && std::abs(sz) > kTiny) {
    const glm::mat3 r(c0 / sx, c1 / sy, c2 / sz);
    t.rotation = glm::normalize(glm::quat_cast(r));
  }
  return t;
}

Result<Transform> node_rest(const tinygltf::Node& node, int i, const std::string& src) {
  const std::string name = idx("nodes", i);
  auto all_finite = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double d) { return std::isfinite(d); });
  };
  if (!node.matrix.empty()) {
    if (node.matrix.size() != 16)
      return parse_error(
          src, name + ".matrix: " + std::to_string(node.matrix.size()) + " numbers, expected 16");
    if (!all_finite(node.matrix)) return parse_error(src, name + ".matrix: non-finite value");
    Mat4 m;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m[c][r] = static_cast<float>(node.matrix[c * 4 + r]);
    const Transform t = decompose(m);
    if (!is_finite(t.translation) || !is_finite(t.scale))
      return parse_error(src, name + ".matrix: values too large for float");
    return t;
  }
  Transform t;
  if (!node.translation.empty()) {
    if (node.translation.size() != 3 || !all_finite(node.translation))
      return parse_error(src, name + ".translation: expected 3 finite numbers");
    t.translation = Vec3(node.translation[0], node.translation[1], node.translation[2]);
  }
  if (!node.rotation.empty()) {
    if (node.rotation.size() != 4 || !all_finite(node.rotation))
      return parse_error(src, name + ".rotation: expected 4 finite numbers (x, y, z, w)");
    const Quat q(static_cast<float>(node.rotation[3]), static_cast<float>(node.rotation[0]),
                 static_cast<float>(node.rotation[1]), static_cast<float>(node.rotation[2]));
    const float len = glm::length(q);
    if (!(len > 1e-6f) || !std::isfinite(len))
      return parse_error(src, name + ".rotation: zero-length quaternion");
    t.rotation = q / len;
  }
  if (!node.scale.empty()) {
    if (node.scale.size() != 3 || !all_finite(node.scale))
      return parse_error(src, name + ".scale: expected 3 finite numbers");
    t.scale = Vec3(node.scale[0], node.scale[1], node.scale[2]);
  }
  if (!is_finite(t.translation) || !is_finite(t.scale))
    return parse_error(src, name + ": values too large for float");
  return t;
}

bool uniform_scale(const Vec3& s) {
  const float m = std::max({std::abs(s.x), std::abs(s.y), std::abs(s.z)});
  return std::abs(s.x - s.y) <= 1e-6f * m && std::abs(s.x - s.z) <= 1e-6f * m;
}

// The product of a chain of node transforms (top first). Exact TRS
// composition while the outer nodes scale uniformly, else via matrices.
Transform compose_chain(const std::vector<int>& chain, const std::vector<Transform>& node_locals) {
  bool uniform = true;
  for (size_t k = 0; k + 1 < chain.size(); ++k)
    uniform = uniform && uniform_scale(node_locals[chain[k]].scale);
  if (uniform) {
    Transform t = node_locals[chain[0]];
    for (size_t k = 1; k < chain.size(); ++k) t = t * node_locals[chain[k]];
    return t;
  }
  Mat4 m(1.0f);
  for (int n : chain) m = m * to_mat4(node_locals[n]);
  return decompose(m);
}

// ---------------------------------------------------------------------------
// Animation sampling.

enum class Path { kTranslation, kRotation, kScale };
enum class Interp { kStep, kLinear, kCubic };

struct Track {
  int node = -1;
  Path path = Path::kTranslation;
  Interp interp = Interp::kLinear;
  int width = 3;
  std::vector<float> times;
  std::vector<float> values;  // per key width floats; x3 for CUBICSPLINE

  Vec4 key(size_t i, int slot = 1) const {  // slot: 0 in, 1 value, 2 out (cubic)
    const size_t e = interp == Interp::kCubic ? 3 * i + slot : i;
    const float* v = values.data() + e * width;
    return width == 4 ? Vec4(v[0], v[1], v[2], v[3]) : Vec4(v[0], v[1], v[2], 0.0f);
  }
  static Quat as_quat(const Vec4& v) { return Quat(v.w, v.x, v.y, v.z); }

  Vec4 eval(float t) const {
    const size_t n = times.size();
    if (n == 1 || t <= times.front()) return key(0);
    if (t >= times.back()) return key(n - 1);
    const size_t k =
        static_cast<size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
    const float dt = times[k + 1] - times[k];
    const float u = dt > 0.0f ? (t - times[k]) / dt : 1.0f;
    switch (interp) {
      case Interp::kStep:
        return key(k);
      case Interp::kLinear: {
        if (path == Path::kRotation) {
          const Quat q = glm::slerp(as_quat(key(k)), as_quat(key(k + 1)), u);
          return Vec4(q.x, q.y, q.z, q.w);
        }
        return key(k) + (key(k + 1) - key(k)) * u;
      }
      case Interp::kCubic: {
        // Hermite spline (glTF 2.0 spec, Appendix C): tangents scaled by dt.
        const float u2 = u * u, u3 = u2 * u;
        const Vec4 v = (2 * u3 - 3 * u2 + 1) * key(k) + (u3 - 2 * u2 + u) * dt * key(k, 2) +
                       (-2 * u3 + 3 * u2) * key(k + 1) + (u3 - u2) * dt * key(k + 1, 0);
        if (path == Path::kRotation) {
          const float len = glm::length(v);
          return len > 1e-12f ? v / len : key(k);
        }
        return v;
      }
    }
    return key(k);
  }
};

Result<Track> read_track(const tinygltf::Model& model, int anim, int channel,
                         const std::string& src) {
  const tinygltf::Animation& a = model.animations[anim];
  const tinygltf::AnimationChannel& ch = a.channels[channel];
  const std::string cname = idx("animations", anim) + "." + idx("channels", channel);
  Track track;
  track.node = ch.target_node;
  if (ch.target_path == "translation")
    track.path = Path::kTranslation;
  else if (ch.target_path == "rotation")
    track.path = Path::kRotation;
  else
    track.path = Path::kScale;
  if (ch.sampler < 0 || static_cast<size_t>(ch.sampler) >= a.samplers.size())
    return parse_error(src, cname + ".sampler: index " + std::to_string(ch.sampler) +
                                " out of range (" + std::to_string(a.samplers.size()) +
                                " samplers)");
  const tinygltf::AnimationSampler& s = a.samplers[ch.sampler];
  const std::string sname = idx("animations", anim) + "." + idx("samplers", ch.sampler);
  if (s.interpolation == "STEP")
    track.interp = Interp::kStep;
  else if (s.interpolation == "LINEAR" || s.interpolation.empty())
    track.interp = Interp::kLinear;
  else if (s.interpolation == "CUBICSPLINE")
    track.interp = Interp::kCubic;
  else
    return parse_error(src, sname + ".interpolation: '" + s.interpolation +
                                "', expected LINEAR, STEP or CUBICSPLINE");
  auto input = read_accessor(model, s.input, sname + ".input", TINYGLTF_TYPE_SCALAR,
                             {TINYGLTF_COMPONENT_TYPE_FLOAT}, src);
  if (!input.ok()) return input.status();
  track.times.reserve(input->count);
  for (size_t i = 0; i < input->count; ++i) {
    const float t = static_cast<float>(input->values[i]);
    if (i > 0 && t < track.times.back())
      return parse_error(src, sname + ".input: key times decrease at key " + std::to_string(i) +
                                  " (" + std::to_string(track.times.back()) + " then " +
                                  std::to_string(t) + " s)");
    track.times.push_back(t);
  }
  const bool rotation = track.path == Path::kRotation;
  track.width = rotation ? 4 : 3;
  const int type = rotation ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3;
  auto output =
      rotation
          ? read_accessor(model, s.output, sname + ".output", type,
                          {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
                           TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT,
                           TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                          src, /*force_normalized=*/true)
          : read_accessor(model, s.output, sname + ".output", type, {TINYGLTF_COMPONENT_TYPE_FLOAT},
                          src);
  if (!output.ok()) return output.status();
  const size_t per_key = track.interp == Interp::kCubic ? 3 : 1;
  if (output->count != input->count * per_key)
    return parse_error(src, sname + ": output has " + std::to_string(output->count) +
                                " elements, expected " + std::to_string(input->count * per_key) +
                                " (" + std::to_string(input->count) + " keys" +
                                (per_key == 3 ? " x 3 for CUBICSPLINE)" : ")"));
  track.values.assign(output->values.begin(), output->values.end());
  for (float v : track.values)
    if (!std::isfinite(v)) return parse_error(src, sname + ".output: value too large for float");
  if (rotation && track.interp != Interp::kCubic) {
    for (size_t i = 0; i < input->count; ++i) {
      float* q = track.values.data() + 4 * i;
      const float len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      if (!(len > 1e-6f))
        return parse_error(
            src, sname + ".output: key " + std::to_string(i) + " is a zero-length quaternion");
      for (int c = 0; c < 4; ++c) q[c] /= len;
    }
  }
  return track;
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

Result<int> choose_animation(const tinygltf::Model& model, const GltfImportOptions& o,
                             const std::string& src) {
  const std::vector<std::string> names = clip_names(model);
  if (!o.clip_name.empty()) {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == o.clip_name) return static_cast<int>(i);
    return Status{StatusCode::kNotFound,
                  src + ": no animation named '" + o.clip_name + "'; the file has: " + join(names)};
  }
  if (o.clip_index >= 0) {
    if (static_cast<size_t>(o.clip_index) >= names.size())
      return Status{StatusCode::kOutOfRange, src + ": clip_index " + std::to_string(o.clip_index) +
                                                 " out of range; the file has " +
                                                 std::to_string(names.size()) +
                                                 " animations: " + join(names)};
    return o.clip_index;
  }
  for (const char* preferred : {"Walking", "Walk"})
    for (size_t i = 0; i < names.size(); ++i)
      if (iequals(model.animations[i].name, preferred)) return static_cast<int>(i);
  return 0;
}

// ---------------------------------------------------------------------------
// Mesh.

struct SkinInfo {
  std::vector<int> skeleton_of_skin;  // skin joint k -> Skeleton joint
};

// Area-weighted vertex normals for a primitive that has none.
void compute_normals(const std::vector<Vec3>& p, const std::vector<uint32_t>& tri,
                     size_t first_vertex, size_t first_index, std::vector<Vec3>& n) {
  for (size_t i = first_index; i + 2 < tri.size(); i += 3) {
    const Vec3 &a = p[tri[i]], &b = p[tri[i + 1]], &c = p[tri[i + 2]];
    const Vec3 fn = glm::cross(b - a, c - a);
    for (int k = 0; k < 3; ++k) n[tri[i + k]] += fn;
  }
  for (size_t v = first_vertex; v < n.size(); ++v) {
    const float len = glm::length(n[v]);
    n[v] = len > 0.0f ? n[v] / len : Vec3(0, 1, 0);
  }
}

Result<std::optional<SkinnedMesh>> read_mesh(const tinygltf::Model& model, int skin_index,
                                             const SkinInfo& skin_info, const Skeleton& skeleton,
                                             const std::string& src) {
  int mesh_index = -1, node_index = -1;
  for (size_t i = 0; i < model.nodes.size(); ++i)
    if (model.nodes[i].skin == skin_index && model.nodes[i].mesh >= 0) {
      mesh_index = model.nodes[i].mesh;
      node_index = static_cast<int>(i);
      break;
    }
  if (mesh_index < 0) return std::optional<SkinnedMesh>{};
  if (static_cast<size_t>(mesh_index) >= model.meshes.size())
    return parse_error(src, idx("nodes", node_index) + ".mesh: index " +
                                std::to_string(mesh_index) + " out of range (" +
                                std::to_string(model.meshes.size()) + " meshes)");
  const tinygltf::Mesh& mesh = model.meshes[mesh_index];
  const tinygltf::Skin& skin = model.skins[skin_index];
  const size_t skin_joints = skin.joints.size();
  SkinnedMesh out;
  int material = -2;  // -2: no triangle primitive seen yet
  bool any_uv = false;
  std::vector<bool> has_uv;  // per vertex range, to fill missing uvs with 0
  for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
    const tinygltf::Primitive& prim = mesh.primitives[pi];
    if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) continue;
    const std::string pname = idx("meshes", mesh_index) + "." + idx("primitives", int(pi));
    auto attr = [&](const char* name) {
      const auto it = prim.attributes.find(name);
      return it == prim.attributes.end() ? -1 : it->second;
    };
    const int a_pos = attr("POSITION"), a_nrm = attr("NORMAL"), a_uv = attr("TEXCOORD_0"),
              a_jnt = attr("JOINTS_0"), a_wgt = attr("WEIGHTS_0");
    if (a_pos < 0) return parse_error(src, pname + ".attributes: no POSITION");
    if (a_jnt < 0 || a_wgt < 0)
      return parse_error(src, pname +
                                  ".attributes: a skinned mesh needs JOINTS_0 and "
                                  "WEIGHTS_0");
    auto pos = read_accessor(model, a_pos, pname + ".attributes.POSITION", TINYGLTF_TYPE_VEC3,
                             {TINYGLTF_COMPONENT_TYPE_FLOAT}, src);
    if (!pos.ok()) return pos.status();
    const size_t n = pos->count;
    auto check_count = [&](const AccessorData& d, const char* what) -> Status {
      if (d.count != n)
        return parse_error(src, pname + ".attributes." + what + ": " + std::to_string(d.count) +
                                    " elements, POSITION has " + std::to_string(n));
      return Status::Ok();
    };
    auto jnt = read_accessor(
        model, a_jnt, pname + ".attributes.JOINTS_0", TINYGLTF_TYPE_VEC4,
        {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT}, src);
    if (!jnt.ok()) return jnt.status();
    GAIT_RETURN_IF_ERROR(check_count(*jnt, "JOINTS_0"));
    auto wgt = read_accessor(model, a_wgt, pname + ".attributes.WEIGHTS_0", TINYGLTF_TYPE_VEC4,
                             {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                              TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                             src, /*force_normalized=*/true);
    if (!wgt.ok()) return wgt.status();
    GAIT_RETURN_IF_ERROR(check_count(*wgt, "WEIGHTS_0"));
    std::optional<AccessorData> nrm, uv;
    if (a_nrm >= 0) {
      auto r = read_accessor(model, a_nrm, pname + ".attributes.NORMAL", TINYGLTF_TYPE_VEC3,
                             {TINYGLTF_COMPONENT_TYPE_FLOAT}, src);
      if (!r.ok()) return r.status();
      GAIT_RETURN_IF_ERROR(check_count(*r, "NORMAL"));
      nrm = std::move(*r);
    }
    if (a_uv >= 0) {
      auto r = read_accessor(model, a_uv, pname + ".attributes.TEXCOORD_0", TINYGLTF_TYPE_VEC2,
                             {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                              TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                             src, /*force_normalized=*/true);
      if (!r.ok()) return r.status();
      GAIT_RETURN_IF_ERROR(check_count(*r, "TEXCOORD_0"));
      uv = std::move(*r);
      any_uv = true;
    }
    std::vector<uint32_t> tri;
    if (prim.indices >= 0) {
      auto r = read_accessor(
          model, prim.indices, pname + ".indices", TINYGLTF_TYPE_SCALAR,
          {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
           TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
          src);
      if (!r.ok()) return r.status();
      tri.reserve(r->count);
      for (size_t i = 0; i < r->count; ++i) {
        const double v = r->values[i];
        if (v >= static_cast<double>(n))
          return parse_error(src, pname + ".indices: element " + std::to_string(i) + " = " +
                                      std::to_string(int64_t(v)) + ", POSITION has " +
                                      std::to_string(n) + " vertices");
        tri.push_back(static_cast<uint32_t>(v));
      }
    } else {
      tri.resize(n);
      for (size_t i = 0; i < n; ++i) tri[i] = static_cast<uint32_t>(i);
    }
    if (tri.size() % 3 != 0)
      return parse_error(src, pname + ": " + std::to_string(tri.size()) +
                                  " indices is not a whole number of triangles");
    const size_t base = out.positions.size();
    if (base + n > std::numeric_limits<uint32_t>::max())
      return Status{StatusCode::kUnsupported, src + ": " + pname + ": too many vertices"};
    const size_t first_index = out.indices.size();
    for (uint32_t i : tri) out.indices.push_back(static_cast<uint32_t>(base + i));
    for (size_t v = 0; v < n; ++v) {
      const double* p = pos->at(v);
      out.positions.emplace_back(p[0], p[1], p[2]);
      out.normals.push_back(nrm ? Vec3(nrm->at(v)[0], nrm->at(v)[1], nrm->at(v)[2]) : Vec3(0.0f));
      out.uvs.push_back(uv ? Vec2(uv->at(v)[0], uv->at(v)[1]) : Vec2(0.0f));
      const double* j = jnt->at(v);
      const double* w = wgt->at(v);
      glm::u16vec4 joints(0);
      Vec4 weights(0.0f);
      float sum = 0.0f;
      for (int c = 0; c < 4; ++c) {
        const float wc = std::max(0.0f, static_cast<float>(w[c]));
        if (wc == 0.0f) continue;  // unused slot: its index does not matter
        if (j[c] >= static_cast<double>(skin_joints))
          return parse_error(src, pname + ".attributes.JOINTS_0: vertex " + std::to_string(v) +
                                      " uses joint " + std::to_string(int64_t(j[c])) +
                                      ", the skin has " + std::to_string(skin_joints) + " joints");
        joints[c] = static_cast<uint16_t>(skin_info.skeleton_of_skin[size_t(j[c])]);
        weights[c] = wc;
        sum += wc;
      }
      if (sum > 0.0f) {
        weights /= sum;
      } else {
        // No influence at all: bind the vertex to the skeleton's first joint
        // rather than letting it collapse to the origin.
        weights = Vec4(1, 0, 0, 0);
        joints = glm::u16vec4(0);
      }
      out.joints.push_back(joints);
      out.weights.push_back(weights);
    }
    if (!nrm) compute_normals(out.positions, out.indices, base, first_index, out.normals);
    if (material == -2) material = prim.material;
  }
  if (out.positions.empty()) return std::optional<SkinnedMesh>{};
  if (!any_uv) out.uvs.clear();

  // Inverse bind matrices, per Skeleton joint.
  out.inverse_bind.assign(skeleton.joint_count(), Mat4(1.0f));
  if (skin.inverseBindMatrices >= 0) {
    const std::string field = idx("skins", skin_index) + ".inverseBindMatrices";
    auto ibm = read_accessor(model, skin.inverseBindMatrices, field, TINYGLTF_TYPE_MAT4,
                             {TINYGLTF_COMPONENT_TYPE_FLOAT}, src);
    if (!ibm.ok()) return ibm.status();
    if (ibm->count != skin_joints)
      return parse_error(src, field + ": " + std::to_string(ibm->count) +
                                  " matrices, the skin has " + std::to_string(skin_joints) +
                                  " joints");
    for (size_t k = 0; k < skin_joints; ++k) {
      Mat4 m;
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) m[c][r] = static_cast<float>(ibm->at(k)[c * 4 + r]);
      out.inverse_bind[skin_info.skeleton_of_skin[k]] = m;
    }
  }

  // Re-express the bind pose in model space. Vertices are in the space the
  // inverse bind matrices expect, which is not world space when nodes above
  // the skeleton convert axes (CesiumMan's Z_UP). G = M_j * IBM_j maps it to
  // model space; skinning is unchanged because M_j * (IBM_j G^-1) * (G p) =
  // M_j * IBM_j * p. G is taken from the joint with the largest total weight
  // (all joints agree when the rest pose is the bind pose).
  std::vector<Mat4> model_rest(skeleton.joint_count());
  GAIT_RETURN_IF_ERROR(local_to_model(skeleton, skeleton.rest, model_rest));
  std::vector<double> total(skeleton.joint_count(), 0.0);
  for (size_t v = 0; v < out.weights.size(); ++v)
    for (int c = 0; c < 4; ++c) total[out.joints[v][c]] += out.weights[v][c];
  const int ref = static_cast<int>(std::max_element(total.begin(), total.end()) - total.begin());
  const Mat4 g = model_rest[ref] * out.inverse_bind[ref];
  const float det = glm::determinant(glm::mat3(g));
  if (std::isfinite(det) && std::abs(det) > 1e-12f) {
    const Mat4 g_inv = glm::inverse(g);
    const glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(g)));
    for (Vec3& p : out.positions) p = Vec3(g * Vec4(p, 1.0f));
    for (Vec3& nv : out.normals) {
      const Vec3 t = normal_matrix * nv;
      const float len = glm::length(t);
      nv = len > 0.0f ? t / len : Vec3(0, 1, 0);
    }
    for (Mat4& m : out.inverse_bind) {
      m = m * g_inv;
      m[0][3] = m[1][3] = m[2][3] = 0.0f;  // keep it affine despite rounding
      m[3][3] = 1.0f;
    }
    if (det < 0.0f)  // a mirroring G flips the triangles' winding
      for (size_t i = 0; i + 2 < out.indices.size(); i += 3)
        std::swap(out.indices[i + 1], out.indices[i + 2]);
  }
  for (const Vec3& p : out.positions)
    if (!is_finite(p)) return parse_error(src, "mesh vertices overflow in model space");

  // Material: base colour factor and texture of the first triangle primitive.
  if (material >= 0) {
    if (static_cast<size_t>(material) >= model.materials.size())
      return parse_error(src, idx("meshes", mesh_index) + ": material index " +
                                  std::to_string(material) + " out of range (" +
                                  std::to_string(model.materials.size()) + " materials)");
    const auto& pbr = model.materials[material].pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() == 4 &&
        std::all_of(pbr.baseColorFactor.begin(), pbr.baseColorFactor.end(),
                    [](double d) { return std::isfinite(d); }))
      out.base_color = Vec4(pbr.baseColorFactor[0], pbr.baseColorFactor[1], pbr.baseColorFactor[2],
                            pbr.baseColorFactor[3]);
    const int tex = pbr.baseColorTexture.index;
    if (tex >= 0) {
      const std::string tname =
          idx("materials", material) + ".pbrMetallicRoughness.baseColorTexture.index";
      if (static_cast<size_t>(tex) >= model.textures.size())
        return parse_error(src, tname + ": " + std::to_string(tex) + " out of range (" +
                                    std::to_string(model.textures.size()) + " textures)");
      const int image = model.textures[tex].source;
      if (image >= 0) {
        if (static_cast<size_t>(image) >= model.images.size())
          return parse_error(src, idx("textures", tex) + ".source: " + std::to_string(image) +
                                      " out of range (" + std::to_string(model.images.size()) +
                                      " images)");
        auto bytes = image_bytes(model, image, src);
        if (!bytes.ok()) return bytes.status();
        // Only PNG and JPEG are core glTF; anything else is left out.
        const std::string mime = sniff_mime(*bytes);
        if (!mime.empty()) {
          out.base_color_image = std::move(*bytes);
          out.base_color_mime = mime;
        }
      }
    }
  }
  return std::optional<SkinnedMesh>(std::move(out));
}

// ---------------------------------------------------------------------------
// Node hierarchy.

// The parent of each node (-1 for none), checked for range, sharing and
// cycles in time linear in the number of nodes and children.
Result<std::vector<int>> node_parents(const tinygltf::Model& model, const std::string& src) {
  const int node_count = static_cast<int>(model.nodes.size());
  std::vector<int> parent(node_count, -1);
  for (int i = 0; i < node_count; ++i) {
    const auto& children = model.nodes[i].children;
    for (size_t k = 0; k < children.size(); ++k) {
      const int c = children[k];
      const std::string field = idx("nodes", i) + ".children[" + std::to_string(k) + "]";
      if (c < 0 || c >= node_count)
        return parse_error(src, field + ": index " + std::to_string(c) + " out of range (" +
                                    std::to_string(node_count) + " nodes)");
      if (c == i) return parse_error(src, field + ": a node cannot be its own child");
      if (parent[c] != -1)
        return parse_error(src, field + ": " + idx("nodes", c) + " already has the parent " +
                                    idx("nodes", parent[c]));
      parent[c] = i;
    }
  }
  // Each node has at most one parent, so the hierarchy is a set of chains
  // upward; walk each once, marking nodes as in progress (1) or done (2).
  std::vector<uint8_t> state(node_count, 0);
  std::vector<int> walk;
  for (int i = 0; i < node_count; ++i) {
    walk.clear();
    int n = i;
    while (n != -1 && state[n] == 0) {
      state[n] = 1;
      walk.push_back(n);
      n = parent[n];
    }
    if (n != -1 && state[n] == 1)
      return parse_error(src, idx("nodes", n) + ": the node hierarchy has a cycle");
    for (int w : walk) state[w] = 2;
  }
  return parent;
}

// For each node, its nearest proper ancestor that is a joint (-1 if none), in
// linear time (memoized up the chains).
std::vector<int> nearest_joint_above(const std::vector<int>& parent,
                                     const std::vector<int>& skin_of_node) {
  const int n = static_cast<int>(parent.size());
  constexpr int kUnknown = -2;
  std::vector<int> above(n, kUnknown);
  std::vector<int> walk;
  for (int i = 0; i < n; ++i) {
    walk.clear();
    int x = i;
    while (x != -1 && above[x] == kUnknown) {
      walk.push_back(x);
      x = parent[x];
    }
    // x is -1 or a node whose answer is known; fill the walk top-down.
    for (auto it = walk.rbegin(); it != walk.rend(); ++it) {
      const int p = parent[*it];
      above[*it] = p == -1 ? -1 : (skin_of_node[p] != -1 ? p : above[p]);
    }
  }
  return above;
}

// ---------------------------------------------------------------------------

Result<Character> build_character(const tinygltf::Model& model, const std::string& src,
                                  const GltfImportOptions& options) {
  if (!(options.sample_fps > 0.0f) || !std::isfinite(options.sample_fps))
    return Status{StatusCode::kInvalidArgument,
                  src + ": sample_fps must be positive, got " + std::to_string(options.sample_fps)};
  if (model.skins.empty())
    return Status{StatusCode::kUnsupported,
                  src + ": has no skin; Gait needs a skinned skeleton (skins[])"};
  if (options.skin_index < 0 || static_cast<size_t>(options.skin_index) >= model.skins.size())
    return Status{StatusCode::kOutOfRange, src + ": skin_index " +
                                               std::to_string(options.skin_index) +
                                               " out of range; the file has " +
                                               std::to_string(model.skins.size()) + " skins"};
  if (model.animations.empty())
    return Status{StatusCode::kUnsupported,
                  src + ": has no animation; Gait needs a walk clip (animations[])"};
  auto anim_index = choose_animation(model, options, src);
  if (!anim_index.ok()) return anim_index.status();

  // The joint cap first: it bounds the work below.
  if (options.skin_index >= 0 && model.skins[options.skin_index].joints.size() > kMaxJoints)
    return Status{StatusCode::kUnsupported,
                  src + ": " + idx("skins", options.skin_index) + " has " +
                      std::to_string(model.skins[options.skin_index].joints.size()) +
                      " joints, more than 65535"};
  auto parents = node_parents(model, src);
  if (!parents.ok()) return parents.status();
  const int node_count = static_cast<int>(model.nodes.size());
  const std::vector<int>& node_parent = *parents;

  // Skin joints.
  const int skin_index = options.skin_index;
  const tinygltf::Skin& skin = model.skins[skin_index];
  const std::string skname = idx("skins", skin_index);
  if (skin.joints.empty()) return parse_error(src, skname + ".joints: empty");
  const int skin_joints = static_cast<int>(skin.joints.size());
  std::vector<int> skin_of_node(node_count, -1);
  for (int k = 0; k < skin_joints; ++k) {
    const int n = skin.joints[k];
    const std::string field = skname + ".joints[" + std::to_string(k) + "]";
    if (n < 0 || n >= node_count)
      return parse_error(src, field + ": node index " + std::to_string(n) + " out of range (" +
                                  std::to_string(node_count) + " nodes)");
    if (skin_of_node[n] != -1)
      return parse_error(src, field + ": node " + std::to_string(n) + " is listed twice");
    skin_of_node[n] = k;
  }
  // Parent of each skin joint = nearest ancestor node that is a joint.
  const std::vector<int> joint_above = nearest_joint_above(node_parent, skin_of_node);
  std::vector<int> skin_parent(skin_joints, -1);
  for (int k = 0; k < skin_joints; ++k) {
    const int n = joint_above[skin.joints[k]];
    skin_parent[k] = n == -1 ? -1 : skin_of_node[n];
  }
  // Topological order, keeping the skin's order where it allows (Kahn's
  // algorithm taking the lowest skin index first): deterministic.
  std::vector<std::vector<int>> skin_children(skin_joints);
  for (int k = 0; k < skin_joints; ++k)
    if (skin_parent[k] != -1) skin_children[skin_parent[k]].push_back(k);
  std::priority_queue<int, std::vector<int>, std::greater<int>> ready;
  for (int k = 0; k < skin_joints; ++k)
    if (skin_parent[k] == -1) ready.push(k);
  SkinInfo skin_info;
  skin_info.skeleton_of_skin.assign(skin_joints, -1);
  std::vector<int> skin_of_skeleton;
  while (!ready.empty()) {
    const int k = ready.top();
    ready.pop();
    skin_info.skeleton_of_skin[k] = static_cast<int>(skin_of_skeleton.size());
    skin_of_skeleton.push_back(k);
    for (int c : skin_children[k]) ready.push(c);
  }

  Skeleton skeleton;
  const int joint_count = skin_joints;
  skeleton.names.resize(joint_count);
  skeleton.parents.resize(joint_count);
  skeleton.rest.resize(joint_count);
  std::unordered_set<std::string> used;
  std::unordered_map<std::string, int> next_copy;  // base name -> next "#n" to try
  for (int j = 0; j < joint_count; ++j) {
    const int node = skin.joints[skin_of_skeleton[j]];
    const int sp = skin_parent[skin_of_skeleton[j]];
    skeleton.parents[j] = sp == -1 ? kNoJoint : skin_info.skeleton_of_skin[sp];
    std::string base =
        model.nodes[node].name.empty() ? "node_" + std::to_string(node) : model.nodes[node].name;
    std::string name = base;
    if (used.count(name)) {
      int& copy = next_copy.try_emplace(base, 2).first->second;
      do name = base + "#" + std::to_string(copy++);
      while (used.count(name));
    }
    used.insert(name);
    skeleton.names[j] = name;
  }

  // Node chain folded into each joint: from below its parent joint (or the
  // top of the scene) down to the joint's own node.
  std::vector<std::vector<int>> chains(joint_count);
  std::vector<bool> relevant(node_count, false);
  size_t folded = 0;
  for (int j = 0; j < joint_count; ++j) {
    const int node = skin.joints[skin_of_skeleton[j]];
    std::vector<int>& chain = chains[j];
    chain.push_back(node);
    for (int n = node_parent[node]; n != -1 && skin_of_node[n] == -1; n = node_parent[n]) {
      chain.push_back(n);
      // Every frame composes each chain: several root joints under one long
      // chain of nodes would repeat it per joint.
      if (++folded > kMaxFoldedNodes)
        return Status{StatusCode::kUnsupported,
                      src + ": the joints of " + skname + " sit under more than " +
                          std::to_string(kMaxFoldedNodes) + " nodes that are not joints"};
    }
    std::reverse(chain.begin(), chain.end());
    for (int n : chain) relevant[n] = true;
  }
  std::vector<Transform> rest_locals(node_count);
  for (int n = 0; n < node_count; ++n) {
    if (!relevant[n]) continue;
    auto t = node_rest(model.nodes[n], n, src);
    if (!t.ok()) return t.status();
    rest_locals[n] = *t;
  }
  for (int j = 0; j < joint_count; ++j) skeleton.rest[j] = compose_chain(chains[j], rest_locals);
  if (Status s = skeleton.validate(); !s.ok())
    return parse_error(src, "skeleton of " + skname + " is invalid: " + s.message());

  // Animation tracks on the relevant nodes; the clip spans every channel's keys.
  const int anim = *anim_index;
  const tinygltf::Animation& animation = model.animations[anim];
  std::vector<Track> tracks;
  float t_begin = std::numeric_limits<float>::infinity();
  float t_end = -std::numeric_limits<float>::infinity();
  for (size_t c = 0; c < animation.channels.size(); ++c) {
    const auto& ch = animation.channels[c];
    const std::string cname = idx("animations", anim) + "." + idx("channels", int(c));
    if (ch.target_node < -1 || ch.target_node >= node_count)
      return parse_error(src, cname + ".target.node: index " + std::to_string(ch.target_node) +
                                  " out of range (" + std::to_string(node_count) + " nodes)");
    const bool trs = ch.target_path == "translation" || ch.target_path == "rotation" ||
                     ch.target_path == "scale";
    if (!trs) {
      // Morph weights (and unknown paths from extensions) do not move joints;
      // their keys still count towards the clip's time span.
      if (ch.sampler < 0 || static_cast<size_t>(ch.sampler) >= animation.samplers.size())
        return parse_error(src, cname + ".sampler: index " + std::to_string(ch.sampler) +
                                    " out of range (" + std::to_string(animation.samplers.size()) +
                                    " samplers)");
      const auto& s = animation.samplers[ch.sampler];
      auto in = read_accessor(
          model, s.input, idx("animations", anim) + "." + idx("samplers", ch.sampler) + ".input",
          TINYGLTF_TYPE_SCALAR, {TINYGLTF_COMPONENT_TYPE_FLOAT}, src);
      if (!in.ok()) return in.status();
      for (double t : in->values) {
        t_begin = std::min(t_begin, static_cast<float>(t));
        t_end = std::max(t_end, static_cast<float>(t));
      }
      continue;
    }
    auto track = read_track(model, anim, static_cast<int>(c), src);
    if (!track.ok()) return track.status();
    t_begin = std::min(t_begin, track->times.front());
    t_end = std::max(t_end, track->times.back());
    if (ch.target_node >= 0 && relevant[ch.target_node]) tracks.push_back(std::move(*track));
  }
  const std::string aname = clip_names(model)[anim];
  if (tracks.empty())
    return Status{StatusCode::kUnsupported,
                  src + ": animation '" + aname + "' moves none of the joints of " + skname};
  const double duration = static_cast<double>(t_end) - t_begin;
  const double frames = std::floor(duration * options.sample_fps + 1e-4) + 1.0;
  if (!(frames <= static_cast<double>(kMaxFrames)))
    return Status{StatusCode::kOutOfRange,
                  src + ": animation '" + aname + "' lasts " + std::to_string(duration) +
                      " s; at " + std::to_string(options.sample_fps) + " fps that is more than " +
                      std::to_string(kMaxFrames) + " frames"};
  if (frames * joint_count > static_cast<double>(kMaxClipTransforms))
    return Status{StatusCode::kOutOfRange,
                  src + ": clip too large: " + std::to_string(int64_t(frames)) + " frames x " +
                      std::to_string(joint_count) + " joints is more than " +
                      std::to_string(kMaxClipTransforms) + " transforms"};

  Clip clip;
  clip.fps = options.sample_fps;
  clip.frame_count = static_cast<int>(frames);
  clip.joint_count = joint_count;
  clip.locals.resize(static_cast<size_t>(clip.frame_count) * joint_count);
  std::vector<Transform> locals = rest_locals;
  for (int f = 0; f < clip.frame_count; ++f) {
    const float t = static_cast<float>(t_begin + f / static_cast<double>(options.sample_fps));
    for (const Track& tr : tracks) {
      const Vec4 v = tr.eval(t);
      Transform& x = locals[tr.node];
      switch (tr.path) {
        case Path::kTranslation:
          x.translation = Vec3(v);
          break;
        case Path::kRotation:
          x.rotation = Track::as_quat(v);
          break;
        case Path::kScale:
          x.scale = Vec3(v);
          break;
      }
    }
    auto out = clip.frame(f);
    for (int j = 0; j < joint_count; ++j) {
      out[j] = compose_chain(chains[j], locals);
      if (!is_finite(out[j].translation) || !is_finite(out[j].scale))
        return parse_error(src, "animation '" + aname + "' gives joint '" + skeleton.names[j] +
                                    "' a non-finite transform at t = " + std::to_string(t) + " s");
    }
  }
  if (Status s = clip.validate(); !s.ok())
    return Status{StatusCode::kInternal, src + ": resampled clip is invalid: " + s.message()};

  auto mesh = read_mesh(model, skin_index, skin_info, skeleton, src);
  if (!mesh.ok()) return mesh.status();

  Character character;
  character.name = fs::path(src).stem().string();
  character.source = src;
  character.clip_name = aname;
  character.skeleton = std::move(skeleton);
  character.clip = std::move(clip);
  character.mesh = std::move(*mesh);
  return character;
}

}  // namespace

Result<Character> import_gltf(const std::string& path, const GltfImportOptions& options) {
  auto bytes = read_file(path);
  if (!bytes.ok()) return bytes.status();
  auto model =
      load_model(*bytes, path, base_dir_of(path), /*allow_external=*/true, options.on_open);
  if (!model.ok()) return model.status();
  return build_character(*model, path, options);
}

Result<Character> parse_gltf(std::span<const uint8_t> bytes, const std::string& source_name,
                             const GltfImportOptions& options) {
  auto model = load_model(bytes, source_name, "", /*allow_external=*/false);
  if (!model.ok()) return model.status();
  return build_character(*model, source_name, options);
}

Result<std::vector<std::string>> list_gltf_clips(const std::string& path) {
  auto bytes = read_file(path);
  if (!bytes.ok()) return bytes.status();
  auto model = load_model(*bytes, path, base_dir_of(path), /*allow_external=*/true);
  if (!model.ok()) return model.status();
  return clip_names(*model);
}

}  // namespace gait
