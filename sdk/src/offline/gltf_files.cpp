#include "gltf_files.h"
#include "printable.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <utility>

#include <nlohmann/json.hpp>

namespace gait::gltf_files {
namespace {

namespace fs = std::filesystem;

Status parse_error(const std::string& src, const std::string& what) {
  return {StatusCode::kParseError, src + ": " + what};
}

// tinygltf's percent-decoding (dlib::urldecode in tiny_gltf.h, which is not
// exported), mirrored byte for byte so that a uri is checked exactly as
// tinygltf will open it: '+' is a space, "%XY" one byte (a non-hex digit
// counts as 0), a '%' without two characters after it stays.
int hex_value(unsigned char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return 0;
}

std::string url_decode(std::string_view s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '+') {
      out += ' ';
    } else if (s[i] == '%' && s.size() > i + 2) {
      out += static_cast<char>((hex_value(static_cast<unsigned char>(s[i + 1])) << 4) |
                               hex_value(static_cast<unsigned char>(s[i + 2])));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

bool is_alpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }

// A uri in a message.
std::string shown(std::string_view s) { return printable(s, 200); }

// The unsigned integer fields tinygltf reads with ParseUnsignedProperty (a
// negative or fractional value is taken as absent there).
bool unsigned_field(const std::string& array, const std::string& key) {
  if (array == "accessors") return key == "byteOffset" || key == "count";
  if (array == "bufferViews")
    return key == "byteOffset" || key == "byteLength" || key == "byteStride";
  if (array == "buffers") return key == "byteLength";
  return false;
}

// A SAX pass over the document that knows where it is: the top-level array,
// the element index and the key inside that element (depth 3:
// root object > array > element object > value).
class Scanner {
 public:
  using json = nlohmann::json;
  Scanner(const std::string& src, std::vector<UriField>* uris) : src_(src), uris_(uris) {}
  Status status;

  bool null() { return scalar(); }
  bool boolean(bool) { return scalar(); }
  bool number_integer(json::number_integer_t v) {
    if (at_field() && unsigned_field(array_key(), frames_[2].key) && v < 0)
      return refuse(std::to_string(v) + " is negative");
    return scalar();
  }
  bool number_unsigned(json::number_unsigned_t) { return scalar(); }
  bool number_float(json::number_float_t v, const std::string& text) {
    if (at_field() && unsigned_field(array_key(), frames_[2].key))
      return refuse(text + (v < 0 ? " is negative" : " is not an integer"));
    return scalar();
  }
  bool string(std::string& s) {
    if (at_field() && frames_[2].key == "uri" &&
        (array_key() == "buffers" || array_key() == "images") && s.rfind("data:", 0) != 0)
      uris_->push_back({field(), s, url_decode(s)});
    return scalar();
  }
  bool binary(json::binary_t&) { return scalar(); }
  bool start_object(size_t) {
    begin_value();
    // An element of the top-level "nodes" array.
    if (frames_.size() == 2 && !frames_[0].array && frames_[0].key == "nodes" &&
        ++nodes_ > kMaxNodes) {
      status = {StatusCode::kUnsupported,
                src_ + ": more than " + std::to_string(kMaxNodes) +
                    " nodes; Gait imports a character, not a scene of that size"};
      return false;
    }
    frames_.push_back({false, -1, {}});
    return true;
  }
  bool key(std::string& k) {
    frames_.back().key = k;
    return true;
  }
  bool end_object() {
    frames_.pop_back();
    return true;
  }
  bool start_array(size_t) {
    begin_value();
    frames_.push_back({true, -1, {}});
    return true;
  }
  bool end_array() {
    frames_.pop_back();
    return true;
  }
  bool parse_error(size_t, const std::string&, const nlohmann::detail::exception&) {
    return false;  // tinygltf reports malformed JSON with its own message
  }

 private:
  struct Frame {
    bool array;
    long index;
    std::string key;
  };
  void begin_value() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
  }
  bool scalar() {
    begin_value();
    return true;
  }
  // A value directly inside an element of a top-level array.
  bool at_field() const {
    return frames_.size() == 3 && !frames_[0].array && frames_[1].array && !frames_[2].array;
  }
  const std::string& array_key() const { return frames_[0].key; }
  std::string field() const {
    return frames_[0].key + "[" + std::to_string(frames_[1].index) + "]." + frames_[2].key;
  }
  bool refuse(const std::string& what) {
    status = gltf_files::parse_error(src_, field() + ": " + what + "; expected an integer of 0 or more");
    return false;
  }

  const std::string& src_;
  std::vector<UriField>* uris_;
  std::vector<Frame> frames_;
  size_t nodes_ = 0;
};

uint32_t u32_at(std::span<const uint8_t> b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);  // GLB is little-endian, as is every target we build for
  return v;
}

std::string chunk_type_name(uint32_t type) {
  char buf[48];
  char tag[5];
  std::memcpy(tag, &type, 4);
  for (char& c : std::span(tag, 4))
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
  tag[4] = 0;
  std::snprintf(buf, sizeof buf, "0x%08x ('%s')", type, tag);
  return buf;
}

}  // namespace

Status scan_json(std::string_view json, const std::string& src, std::vector<UriField>* uris) {
  Scanner scanner(src, uris);
  nlohmann::json::sax_parse(json.begin(), json.end(), &scanner,
                            nlohmann::json::input_format_t::json, /*strict=*/false);
  return scanner.status;
}

Status check_glb_layout(std::span<const uint8_t> bytes, const std::string& src,
                        std::string_view* json) {
  const std::string what = src + ": not a valid GLB: ";
  const uint64_t size = bytes.size();
  if (size < 12)
    return {StatusCode::kParseError,
            what + "truncated: " + std::to_string(size) + " bytes, the GLB header needs 12"};
  const uint32_t version = u32_at(bytes, 4);
  if (version != 2)
    return {StatusCode::kUnsupported,
            src + ": GLB version " + std::to_string(version) + "; Gait reads glTF 2.0 (version 2)"};
  const uint64_t length = u32_at(bytes, 8);
  if (size < 20)
    return {StatusCode::kParseError, what + "truncated: " + std::to_string(size) +
                                         " bytes, the header and the JSON chunk header need 20"};
  if (length > size)
    return {StatusCode::kParseError, what + "the header says the file has " +
                                         std::to_string(length) + " bytes, it has " +
                                         std::to_string(size) + " (truncated?)"};
  const uint64_t json_length = u32_at(bytes, 12);
  const uint32_t json_type = u32_at(bytes, 16);
  if (json_type != 0x4E4F534Au)
    return {StatusCode::kParseError, what + "the first chunk has type " +
                                         chunk_type_name(json_type) + ", expected JSON"};
  if (json_length < 1) return {StatusCode::kParseError, what + "the JSON chunk is empty"};
  const uint64_t json_end = 20 + json_length;
  if (json_end > length)
    return {StatusCode::kParseError,
            what + "the JSON chunk's length " + std::to_string(json_length) +
                " runs past the GLB length: it ends at byte " + std::to_string(json_end) +
                ", the header says the file has " + std::to_string(length)};
  if (json_end < length) {
    if (json_end + 12 > length)
      return {StatusCode::kParseError,
              what + std::to_string(length - json_end) +
                  " bytes follow the JSON chunk, too few for a BIN chunk (8 bytes of chunk "
                  "header and at least 4 of data)"};
    const uint64_t bin_length = u32_at(bytes, json_end);
    const uint32_t bin_type = u32_at(bytes, json_end + 4);
    if (bin_type != 0x004E4942u)
      return {StatusCode::kParseError, what + "the second chunk has type " +
                                           chunk_type_name(bin_type) + ", expected BIN"};
    if (bin_length < 4 || bin_length % 4 != 0)
      return {StatusCode::kParseError, what + "the BIN chunk's length " +
                                           std::to_string(bin_length) +
                                           " is not a positive multiple of 4"};
    if (json_end + 8 + bin_length > length)
      return {StatusCode::kParseError,
              what + "the BIN chunk's length " + std::to_string(bin_length) +
                  " runs past the GLB length: it ends at byte " +
                  std::to_string(json_end + 8 + bin_length) + ", the header says the file has " +
                  std::to_string(length)};
  }
  *json = std::string_view(reinterpret_cast<const char*>(bytes.data()) + 20, json_length);
  return Status::Ok();
}

std::string lexical_refusal(std::string_view u) {
  if (u.empty()) return "it is empty";
  if (u.find('\0') != std::string_view::npos) return "it holds a NUL character";
  if (u[0] == '/' || u[0] == '\\') return "it is an absolute path";
  if (u.size() >= 2 && is_alpha(u[0]) && u[1] == ':') return "it starts with a drive letter";
  // RFC 3986 scheme: a letter, then letters, digits, '+', '-' or '.', then ':'.
  size_t k = 1;
  while (k < u.size() && (is_alpha(u[k]) || (u[k] >= '0' && u[k] <= '9') || u[k] == '+' ||
                          u[k] == '-' || u[k] == '.'))
    ++k;
  if (is_alpha(u[0]) && k < u.size() && u[k] == ':')
    return "it has a URI scheme ('" + std::string(u.substr(0, k + 1)) + "')";
  size_t begin = 0;
  while (begin <= u.size()) {
    size_t end = u.find_first_of("/\\", begin);
    if (end == std::string_view::npos) end = u.size();
    if (u.substr(begin, end - begin) == "..") return "it has a '..' segment";
    begin = end + 1;
  }
  return {};
}

ExternalFiles::ExternalFiles(std::string base_dir, bool allow, std::vector<UriField> uris,
                             std::function<void(const std::string&)> on_open)
    : base_dir_(std::move(base_dir)),
      allow_(allow),
      uris_(std::move(uris)),
      on_open_(std::move(on_open)) {
  // tinygltf's JoinPath: base + '/' + uri unless base ends with '/'.
  prefix_ = base_dir_.empty() || base_dir_.back() == '/' ? base_dir_ : base_dir_ + "/";
  if (allow_) {
    std::error_code ec;
    const fs::path real = fs::canonical(base_dir_.empty() ? "." : base_dir_, ec);
    if (!ec) base_real_ = real.string();
  }
}

tinygltf::FsCallbacks ExternalFiles::callbacks() {
  return {&ExternalFiles::exists, &ExternalFiles::expand, &ExternalFiles::read,
          &ExternalFiles::write, this};
}

Status ExternalFiles::check_uris(const std::string& src) {
  if (!allow_) return Status::Ok();
  for (const UriField& u : uris_)
    if (std::string why = lexical_refusal(u.decoded); !why.empty())
      refuse(StatusCode::kUnsupported, u.decoded, why);
  return first_error(src, true);
}

void ExternalFiles::refuse(StatusCode code, const std::string& decoded, const std::string& why) {
  for (const Refusal& r : refusals_)
    if (r.decoded == decoded) return;
  refusals_.push_back({code, decoded, why});
}

std::string ExternalFiles::resolve(const std::string& path, bool record) {
  if (!allow_) {
    if (record) refuse(StatusCode::kUnsupported, path, "in memory");
    return {};
  }
  // tinygltf tries base_dir/uri, then ./uri: only the first is ours.
  if (path.compare(0, prefix_.size(), prefix_) != 0) return {};
  const std::string decoded = path.substr(prefix_.size());
  if (std::string why = lexical_refusal(decoded); !why.empty()) {
    if (record) refuse(StatusCode::kUnsupported, decoded, why);
    return {};
  }
  if (base_real_.empty()) {
    if (record) refuse(StatusCode::kIoError, decoded, "the glTF's folder cannot be resolved");
    return {};
  }
  std::error_code ec;
  const fs::path real = fs::weakly_canonical(fs::path(base_real_) / decoded, ec);
  if (ec) {
    if (record) refuse(StatusCode::kIoError, decoded, "cannot be resolved: " + ec.message());
    return {};
  }
  const std::string r = real.string();
  const std::string inside = base_real_.back() == '/' ? base_real_ : base_real_ + "/";
  if (r.compare(0, inside.size(), inside) != 0) {
    if (record)
      refuse(StatusCode::kUnsupported, decoded,
             "its real path (through a symbolic link) lies outside the glTF's folder");
    return {};
  }
  const fs::file_status st = fs::status(real, ec);
  if (ec || !fs::exists(st)) {
    if (record) refuse(StatusCode::kNotFound, decoded, "no such file in the glTF's folder");
    return {};
  }
  if (!fs::is_regular_file(st)) {
    if (record) refuse(StatusCode::kUnsupported, decoded, "it is not a regular file");
    return {};
  }
  return r;
}

bool ExternalFiles::exists(const std::string& path, void* self) {
  return !static_cast<ExternalFiles*>(self)->resolve(path, true).empty();
}

// No shell-style expansion (tinygltf's default uses wordexp): taken as is.
std::string ExternalFiles::expand(const std::string& path, void*) { return path; }

bool ExternalFiles::read(std::vector<unsigned char>* out, std::string* err,
                         const std::string& path, void* self) {
  auto* files = static_cast<ExternalFiles*>(self);
  const std::string real = files->resolve(path, true);
  if (real.empty()) {
    if (err) *err += "refused\n";
    return false;
  }
  const std::string decoded = path.substr(files->prefix_.size());
  if (files->on_open_) files->on_open_(real);
  std::error_code ec;
  const uintmax_t size = fs::file_size(real, ec);
  if (!ec && size > std::numeric_limits<uint32_t>::max()) {
    files->refuse(StatusCode::kUnsupported, decoded, "it is 4 GiB or larger");
    return false;
  }
  std::ifstream in(real, std::ios::binary);
  if (in) out->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (!in && !in.eof()) {
    files->refuse(StatusCode::kIoError, decoded,
                  std::string("cannot be read: ") + std::strerror(errno));
    if (err) *err += "cannot be read\n";
    return false;
  }
  return true;
}

bool ExternalFiles::write(std::string* err, const std::string&, const std::vector<unsigned char>&,
                          void*) {
  if (err) *err += "the importer does not write files\n";
  return false;
}

std::string ExternalFiles::field_of(const std::string& decoded) const {
  for (const UriField& u : uris_)
    if (u.decoded == decoded) return u.field + " '" + shown(u.uri) + "'";
  return "uri '" + shown(decoded) + "'";
}

Status ExternalFiles::first_error(const std::string& src, bool load_failed) const {
  for (const Refusal& r : refusals_) {
    if (!allow_)
      return {StatusCode::kUnsupported,
              src + ": refers to the external file '" + shown(r.decoded) +
                  "'; in-memory glTF must embed its buffers and images "
                  "(GLB chunk or data: URIs); use import_gltf with a path"};
    switch (r.code) {
      case StatusCode::kNotFound:
        if (!load_failed) continue;  // a missing image: tinygltf goes on without it
        return {r.code, src + ": " + field_of(r.decoded) + ": " + r.why};
      case StatusCode::kUnsupported:
        return {r.code, src + ": " + field_of(r.decoded) + " is refused: " + r.why +
                            "; a glTF's external buffers and images must be files in its own "
                            "folder or below"};
      default:
        return {r.code, src + ": " + field_of(r.decoded) + ": " + r.why};
    }
  }
  return Status::Ok();
}

}  // namespace gait::gltf_files
