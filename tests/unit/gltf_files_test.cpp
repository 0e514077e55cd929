// glTF external files: buffer and image uris are read from the glTF's own
// folder and below only; the GLB container's lengths and negative unsigned
// fields get messages that say which value is wrong.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gait/offline/gltf_importer.h"
#include "gait/offline/import.h"
#include "test_support.h"

namespace gait {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// 32 bytes: key times [0, 1] (floats), then two scale keys (1, 1, 1).
std::vector<uint8_t> clip_bytes() {
  const float v[8] = {0.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f};
  std::vector<uint8_t> b(sizeof v);
  std::memcpy(b.data(), v, sizeof v);
  return b;
}

// One joint with a scale clip whose 32 bytes come from buffers[0].uri; an
// image with `image_uri` when it is not empty.
json one_joint_doc(const std::string& buffer_uri, const std::string& image_uri = "") {
  json d = json::parse(R"({
    "asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}],
    "nodes": [{"name": "root"}], "skins": [{"joints": [0]}],
    "bufferViews": [{"buffer": 0, "byteLength": 8}, {"buffer": 0, "byteOffset": 8, "byteLength": 24}],
    "accessors": [
      {"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
      {"bufferView": 1, "componentType": 5126, "count": 2, "type": "VEC3"}],
    "animations": [{"samplers": [{"input": 0, "output": 1}],
                    "channels": [{"sampler": 0, "target": {"node": 0, "path": "scale"}}]}]})");
  d["buffers"] = json::array({{{"byteLength", 32}, {"uri", buffer_uri}}});
  if (!image_uri.empty()) d["images"] = json::array({{{"uri", image_uri}}});
  return d;
}

void write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

void write_bytes(const fs::path& p, const std::vector<uint8_t>& b) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()),
                                            static_cast<std::streamsize>(b.size()));
}

// A folder "model" holding the glTF, with "secret.bin" (4,321 bytes of a
// marker) beside the folder, outside it.
struct Fixture {
  fs::path root, folder, secret;
  explicit Fixture(const std::string& name) {
    root = test::temp_dir(name);
    fs::remove_all(root);
    folder = root / "model";
    fs::create_directories(folder / "sub");
    secret = root / "secret.bin";
    write_file(secret, std::string(4321, 'S'));
  }
  Result<Character> import(const json& doc, const GltfImportOptions& o = {}) const {
    write_file(folder / "m.gltf", doc.dump());
    return import_gltf((folder / "m.gltf").string(), o);
  }
};

TEST(GltfFiles, UrisThatLeaveTheFolderAreRefusedAndTellNothingAboutTheTarget) {
  Fixture fx("gltf_files_outside");
  fs::create_symlink("../secret.bin", fx.folder / "link.bin");
  fs::create_symlink("..", fx.folder / "up");
  struct Case {
    std::string uri, why;
  };
  const std::vector<Case> cases = {
      {"../secret.bin", "it has a '..' segment"},
      {"%2e%2e/secret.bin", "it has a '..' segment"},
      {"%2E%2E%2Fsecret.bin", "it has a '..' segment"},
      {"sub/../../secret.bin", "it has a '..' segment"},
      {"..\\secret.bin", "it has a '..' segment"},
      {fx.secret.string(), "it is an absolute path"},
      {"%2F" + fx.secret.string().substr(1), "it is an absolute path"},
      {"C:/secret.bin", "it starts with a drive letter"},
      {"file://" + fx.secret.string(), "it has a URI scheme ('file:')"},
      {"link.bin", "its real path (through a symbolic link) lies outside the glTF's folder"},
      {"up/secret.bin", "its real path (through a symbolic link) lies outside the glTF's folder"},
      {"sub", "it is not a regular file"},
  };
  for (const Case& c : cases) {
    for (const bool image : {false, true}) {
      const json doc = image ? one_joint_doc(
                                   "data:application/octet-stream;base64,"
                                   "AAAAAAAAgD8AAIA/AACAPwAAgD8AAIA/AACAPwAAgD8=",
                                   c.uri)
                             : one_joint_doc(c.uri);
      Result<Character> r = fx.import(doc);
      ASSERT_FALSE(r.ok()) << c.uri;
      const std::string& m = r.status().message();
      EXPECT_EQ(r.status().code(), StatusCode::kUnsupported) << m;
      const std::string field = image ? "images[0].uri" : "buffers[0].uri";
      EXPECT_NE(m.find(field + " '" + c.uri + "' is refused: " + c.why), std::string::npos) << m;
      // Nothing about the file it points at: not its size, not its bytes.
      EXPECT_EQ(m.find("4321"), std::string::npos) << m;
      EXPECT_EQ(m.find("SSSS"), std::string::npos) << m;
    }
  }
}

TEST(GltfFiles, TheCurrentDirectoryIsNotSearched) {
  Fixture fx("gltf_files_cwd");
  write_bytes(fx.root / "anim.bin", clip_bytes());  // beside the folder, not in it
  const fs::path old = fs::current_path();
  fs::current_path(fx.root);
  write_file(fx.folder / "m.gltf", one_joint_doc("anim.bin").dump());
  Result<Character> r = import_gltf("model/m.gltf");
  fs::current_path(old);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound) << r.status().message();
  EXPECT_EQ(r.status().message(),
            "model/m.gltf: buffers[0].uri 'anim.bin': no such file in the glTF's folder");
}

TEST(GltfFiles, FilesInTheFolderAndBelowAndDataUrisLoad) {
  Fixture fx("gltf_files_inside");
  write_bytes(fx.folder / "sub" / "anim clip.bin", clip_bytes());
  std::vector<std::string> opened;
  GltfImportOptions o;
  o.on_open = [&](const std::string& p) { opened.push_back(p); };
  // Percent-encoded space, a "." segment and a symbolic link that stays in
  // the folder are all fine.
  fs::create_symlink("sub/anim clip.bin", fx.folder / "inner.bin");
  for (const std::string uri : {"sub/anim%20clip.bin", "./sub/anim clip.bin", "inner.bin"}) {
    opened.clear();
    Result<Character> r = fx.import(one_joint_doc(uri), o);
    ASSERT_TRUE(r.ok()) << uri << ": " << r.status().to_string();
    EXPECT_EQ(r->skeleton.joint_count(), 1);
    EXPECT_EQ(r->clip.frame_count, 31);
    ASSERT_EQ(opened.size(), 1u) << uri;
    EXPECT_EQ(opened[0], fs::canonical(fx.folder / "sub" / "anim clip.bin").string());
  }
  // The same clip from a data: URI opens nothing.
  opened.clear();
  Result<Character> r = fx.import(
      one_joint_doc("data:application/octet-stream;base64,"
                    "AAAAAAAAgD8AAIA/AACAPwAAgD8AAIA/AACAPwAAgD8="),
      o);
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_TRUE(opened.empty());
  // Through the extension dispatch too (the CLI, the C API and the sample
  // all import this way).
  Result<Character> via = import_character((fx.folder / "m.gltf").string());
  EXPECT_TRUE(via.ok()) << via.status().to_string();
}

TEST(GltfFiles, AMissingBufferFileIsNotFound) {
  Fixture fx("gltf_files_missing");
  Result<Character> r = fx.import(one_joint_doc("nothing.bin"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_NE(r.status().message().find("buffers[0].uri 'nothing.bin': no such file in the "
                                      "glTF's folder"),
            std::string::npos)
      << r.status().message();
}

// ---------------------------------------------------------------------------
// Values tinygltf would take silently.

std::span<const uint8_t> as_bytes(const std::string& s) {
  return {reinterpret_cast<const uint8_t*>(s.data()), s.size()};
}

TEST(GltfFiles, NegativeUnsignedFieldsAreRefused) {
  const std::string data =
      "data:application/octet-stream;base64,AAAAAAAAgD8AAIA/AACAPwAAgD8AAIA/AACAPwAAgD8=";
  struct Case {
    const char* array;
    int index;
    const char* key;
    json value;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"accessors", 1, "byteOffset", -4,
       "neg.gltf: accessors[1].byteOffset: -4 is negative; expected an integer of 0 or more"},
      {"bufferViews", 1, "byteOffset", -8,
       "neg.gltf: bufferViews[1].byteOffset: -8 is negative; expected an integer of 0 or more"},
      {"bufferViews", 0, "byteStride", -4,
       "neg.gltf: bufferViews[0].byteStride: -4 is negative; expected an integer of 0 or more"},
      {"accessors", 0, "byteOffset", 2.5,
       "neg.gltf: accessors[0].byteOffset: 2.5 is not an integer; expected an integer of 0 or "
       "more"},
  };
  for (const Case& c : cases) {
    json doc = one_joint_doc(data);
    doc[c.array][c.index][c.key] = c.value;
    Result<Character> r = parse_gltf(as_bytes(doc.dump()), "neg.gltf");
    ASSERT_FALSE(r.ok()) << c.message;
    EXPECT_EQ(r.status().code(), StatusCode::kParseError);
    EXPECT_EQ(r.status().message(), c.message);
  }
  // The document itself imports.
  EXPECT_TRUE(parse_gltf(as_bytes(one_joint_doc(data).dump()), "neg.gltf").ok());
}

// A GLB of the one-joint document with its 32 bytes in the BIN chunk.
std::vector<uint8_t> glb() {
  json doc = one_joint_doc("");
  doc["buffers"] = json::array({{{"byteLength", 32}}});
  std::string j = doc.dump();
  while (j.size() % 4) j += ' ';
  const std::vector<uint8_t> bin = clip_bytes();
  std::vector<uint8_t> out(12);
  auto put = [&](uint32_t v) {
    const size_t at = out.size();
    out.resize(at + 4);
    std::memcpy(out.data() + at, &v, 4);
  };
  put(static_cast<uint32_t>(j.size()));
  put(0x4E4F534A);
  out.insert(out.end(), j.begin(), j.end());
  put(static_cast<uint32_t>(bin.size()));
  put(0x004E4942);
  out.insert(out.end(), bin.begin(), bin.end());
  std::memcpy(out.data(), "glTF", 4);
  const uint32_t version = 2, length = static_cast<uint32_t>(out.size());
  std::memcpy(out.data() + 4, &version, 4);
  std::memcpy(out.data() + 8, &length, 4);
  return out;
}

void put_u32(std::vector<uint8_t>& b, size_t at, uint32_t v) { std::memcpy(b.data() + at, &v, 4); }

TEST(GltfFiles, EachWrongGlbLengthIsNamed) {
  const std::vector<uint8_t> good = glb();
  ASSERT_TRUE(parse_gltf(good, "t.glb").ok());
  const size_t json_length = good[12] | (good[13] << 8);
  const size_t bin_at = 20 + json_length;
  const std::string n = std::to_string(good.size());
  struct Case {
    std::vector<uint8_t> bytes;
    std::string message;
  };
  std::vector<Case> cases;
  {
    std::vector<uint8_t> b = good;
    b.resize(good.size() - 10);  // truncated: the header still says the full size
    cases.push_back({b, "t.glb: not a valid GLB: the header says the file has " + n +
                            " bytes, it has " + std::to_string(b.size()) + " (truncated?)"});
  }
  {
    std::vector<uint8_t> b = good;
    put_u32(b, 12, static_cast<uint32_t>(good.size()));  // JSON chunk longer than the file
    cases.push_back({b, "t.glb: not a valid GLB: the JSON chunk's length " + n +
                            " runs past the GLB length: it ends at byte " +
                            std::to_string(20 + good.size()) + ", the header says the file has " +
                            n});
  }
  {
    std::vector<uint8_t> b = good;
    put_u32(b, bin_at, 64);  // BIN chunk says 64 bytes, 32 follow
    cases.push_back({b, "t.glb: not a valid GLB: the BIN chunk's length 64 runs past the GLB "
                        "length: it ends at byte " +
                            std::to_string(bin_at + 8 + 64) + ", the header says the file has " +
                            n});
  }
  {
    std::vector<uint8_t> b = good;
    put_u32(b, 16, 0x4E4F534B);
    cases.push_back(
        {b, "t.glb: not a valid GLB: the first chunk has type 0x4e4f534b ('KSON'), expected JSON"});
  }
  {
    std::vector<uint8_t> b = good;
    b.resize(16);
    cases.push_back({b, "t.glb: not a valid GLB: truncated: 16 bytes, the header and the JSON "
                        "chunk header need 20"});
  }
  {
    std::vector<uint8_t> b = good;
    put_u32(b, bin_at, 30);
    cases.push_back(
        {b, "t.glb: not a valid GLB: the BIN chunk's length 30 is not a positive multiple of 4"});
  }
  for (const Case& c : cases) {
    Result<Character> r = parse_gltf(c.bytes, "t.glb");
    ASSERT_FALSE(r.ok()) << c.message;
    EXPECT_EQ(r.status().code(), StatusCode::kParseError);
    EXPECT_EQ(r.status().message(), c.message);
  }
}

}  // namespace
}  // namespace gait
