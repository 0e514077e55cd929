#include "gait/offline/bvh_importer.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <system_error>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "gait/offline/leg_map_detect.h"

namespace gait {
namespace {

// Real skeletons have tens to a few hundred joints; the cap keeps quadratic
// helpers (ancestor searches in leg detection) cheap on hostile input.
constexpr int kMaxJoints = 10000;
// Frames x joints kept in one clip (40 bytes each: 640 MiB at the cap).
// Hours of mocap fit; a bigger request is refused rather than attempted.
constexpr size_t kMaxClipTransforms = size_t{1} << 24;
// Files beyond this are refused before reading (BVH is ~1 MB per minute).
constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{1} << 30;

constexpr float kDegToRad = kPi / 180.0f;

// ---------------------------------------------------------------- text ----

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}
bool is_line_space(char c) { return c != '\n' && is_space(c); }

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    const char x = a[i] >= 'A' && a[i] <= 'Z' ? a[i] - 'A' + 'a' : a[i];
    const char y = b[i] >= 'A' && b[i] <= 'Z' ? b[i] - 'A' + 'a' : b[i];
    if (x != y) return false;
  }
  return true;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// What a message shows of the offending text: printable, and short.
std::string shown(std::string_view s) {
  constexpr size_t kMax = 40;
  std::string r;
  for (size_t i = 0; i < s.size() && i < kMax; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    r += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (s.size() > kMax) r += "...";
  return r;
}

struct Token {
  std::string_view text;  // empty: end of line or end of file
  int line = 1;
};

// Whitespace-separated tokens with line numbers; '{' and '}' are tokens of
// their own even when glued to a word.
class Lexer {
 public:
  explicit Lexer(std::string_view s) : s_(s) {
    if (s_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;  // UTF-8 byte order mark
  }

  int line() const { return line_; }

  Token next() {
    while (pos_ < s_.size() && is_space(s_[pos_])) advance();
    return word();
  }

  // Next token on the current line; empty at the line end (left unconsumed).
  Token next_on_line() {
    while (pos_ < s_.size() && is_line_space(s_[pos_])) ++pos_;
    return word();
  }

  // The rest of the current line, trimmed; the newline is left unconsumed.
  Token rest_of_line() {
    const size_t start = pos_;
    while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
    return {trim(s_.substr(start, pos_ - start)), line_};
  }

  // The rest of the line up to a '{' (consumed, *brace = true) or the line
  // end (left unconsumed), trimmed.
  Token rest_of_line_until_brace(bool* brace) {
    const size_t start = pos_;
    while (pos_ < s_.size() && s_[pos_] != '\n' && s_[pos_] != '{') ++pos_;
    const Token t{trim(s_.substr(start, pos_ - start)), line_};
    *brace = pos_ < s_.size() && s_[pos_] == '{';
    if (*brace) ++pos_;
    return t;
  }

  // The next line with any non-blank text, trimmed, consuming its newline.
  // Empty text at the end of the input (line() is then the last line).
  Token next_line() {
    while (pos_ < s_.size()) {
      const size_t start = pos_;
      const int line = line_;
      while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
      const std::string_view text = trim(s_.substr(start, pos_ - start));
      if (pos_ < s_.size()) advance();  // the newline
      if (!text.empty()) {
        last_line_ = line;
        return {text, line};
      }
    }
    return {{}, last_line_};
  }

 private:
  void advance() {
    if (s_[pos_] == '\n') ++line_;
    ++pos_;
  }

  Token word() {
    // The end of the input is reported on the last line with content, not
    // on the empty "line" after a final newline.
    if (pos_ >= s_.size()) return {{}, last_line_};
    if (s_[pos_] == '\n') return {{}, line_};
    const size_t start = pos_;
    if (s_[pos_] == '{' || s_[pos_] == '}') {
      ++pos_;
    } else {
      while (pos_ < s_.size() && !is_space(s_[pos_]) && s_[pos_] != '{' && s_[pos_] != '}') ++pos_;
    }
    last_line_ = line_;
    return {s_.substr(start, pos_ - start), line_};
  }

  std::string_view s_;
  size_t pos_ = 0;
  int line_ = 1;
  int last_line_ = 1;  // line of the last token or line returned
};

// A number with std::from_chars (locale-independent); a leading '+' is
// accepted as strtod would. False unless the whole token is a number.
// Drops one leading '+', which from_chars rejects; false for "+-1".
bool strip_plus(std::string_view* s) {
  if (s->empty() || s->front() != '+') return !s->empty();
  s->remove_prefix(1);
  return !s->empty() && s->front() != '-';
}

bool to_double(std::string_view s, double* out) {
  if (!strip_plus(&s)) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

bool to_int64(std::string_view s, int64_t* out) {
  if (!strip_plus(&s)) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

// ------------------------------------------------------------ hierarchy ----

enum class Channel : uint8_t { kXpos, kYpos, kZpos, kXrot, kYrot, kZrot };

bool is_rotation(Channel c) { return c >= Channel::kXrot; }
int axis_of(Channel c) { return static_cast<int>(c) % 3; }

bool parse_channel(std::string_view s, Channel* out) {
  static constexpr std::pair<const char*, Channel> kNames[] = {
      {"Xposition", Channel::kXpos}, {"Yposition", Channel::kYpos}, {"Zposition", Channel::kZpos},
      {"Xrotation", Channel::kXrot}, {"Yrotation", Channel::kYrot}, {"Zrotation", Channel::kZrot}};
  for (const auto& [name, c] : kNames) {
    if (iequals(s, name)) {
      *out = c;
      return true;
    }
  }
  return false;
}

struct RawJoint {
  std::string name;  // empty for End Sites until named
  int parent = kNoJoint;
  double offset[3] = {0.0, 0.0, 0.0};  // file units, file axes
  std::vector<Channel> channels;
  size_t first_channel = 0;  // index of its first value in a frame line
  bool end_site = false;
  bool has_offset = false;
  bool has_channels = false;
  int line = 0;
};

struct RawBvh {
  std::vector<RawJoint> joints;
  size_t channel_count = 0;
  int frame_count = 0;
  double frame_time = 0.0;
  std::vector<float> values;  // frame_count x channel_count, file order
  std::vector<int> frame_lines;  // line of each frame in the file
};

class Parser {
 public:
  Parser(std::string_view text, const std::string& source) : lex_(text), source_(source) {}

  Status parse(RawBvh* out) {
    out_ = out;
    GAIT_RETURN_IF_ERROR(parse_hierarchy());
    name_end_sites();
    return parse_motion();
  }

 private:
  Status error(int line, const std::string& expected, std::string_view got) {
    return {StatusCode::kParseError, source_ + ":" + std::to_string(line) + ": expected " +
                                         expected + ", got '" + shown(got) + "'"};
  }
  Status error_eof(int line, const std::string& expected) {
    return {StatusCode::kParseError,
            source_ + ":" + std::to_string(line) + ": expected " + expected + ", got end of file"};
  }
  Status error_eol(int line, const std::string& expected) {
    return {StatusCode::kParseError,
            source_ + ":" + std::to_string(line) + ": expected " + expected + ", got end of line"};
  }

  Status parse_hierarchy() {
    const Token head = lex_.next();
    if (head.text.empty()) return error_eof(head.line, "HIERARCHY");
    if (!iequals(head.text, "HIERARCHY")) return error(head.line, "HIERARCHY", head.text);

    std::vector<int> open;  // joints whose '{' is not yet closed
    for (;;) {
      const Token t = lex_.next();
      if (open.empty()) {
        if (t.text.empty())
          return error_eof(t.line, out_->joints.empty() ? "ROOT" : "ROOT or MOTION");
        if (iequals(t.text, "ROOT")) {
          GAIT_RETURN_IF_ERROR(begin_joint(t, kNoJoint, &open));
        } else if (iequals(t.text, "MOTION") && !out_->joints.empty()) {
          return Status::Ok();
        } else {
          return error(t.line, out_->joints.empty() ? "ROOT" : "ROOT or MOTION", t.text);
        }
        continue;
      }
      const int j = open.back();
      const char* kInBlock = "OFFSET, CHANNELS, JOINT, End Site or '}'";
      if (t.text.empty()) return error_eof(t.line, std::string(kInBlock) + " (unclosed '{')");
      if (iequals(t.text, "OFFSET")) {
        if (out_->joints[j].has_offset) return error(t.line, "one OFFSET per joint", t.text);
        GAIT_RETURN_IF_ERROR(parse_offset(j));
      } else if (iequals(t.text, "CHANNELS")) {
        GAIT_RETURN_IF_ERROR(parse_channels(t, j));
      } else if (iequals(t.text, "JOINT")) {
        GAIT_RETURN_IF_ERROR(begin_joint(t, j, &open));
      } else if (iequals(t.text, "End")) {
        GAIT_RETURN_IF_ERROR(parse_end_site(t, j));
      } else if (t.text == "}") {
        if (!out_->joints[j].has_offset)
          return error(t.line, "OFFSET in joint '" + out_->joints[j].name + "'", t.text);
        open.pop_back();
      } else {
        return error(t.line, kInBlock, t.text);
      }
    }
  }

  // After ROOT or JOINT: the name (rest of the line, may hold spaces), then
  // '{' on the same line or the next token.
  Status begin_joint(const Token& keyword, int parent, std::vector<int>* open) {
    bool brace = false;
    const Token name = lex_.rest_of_line_until_brace(&brace);
    const std::string what = std::string("a joint name after ") + std::string(keyword.text);
    if (name.text.empty()) {
      const Token got = brace ? Token{"{", keyword.line} : lex_.next();
      return got.text.empty() ? error_eof(got.line, what) : error(keyword.line, what, got.text);
    }
    if (name.text.find('}') != std::string_view::npos)
      return error(name.line, "a joint name without braces", name.text);
    if (out_->joints.size() >= static_cast<size_t>(kMaxJoints))
      return error(name.line, "at most " + std::to_string(kMaxJoints) + " joints", name.text);
    std::string key(name.text);
    if (const auto [it, fresh] = names_.emplace(key, name.line); !fresh)
      return error(name.line,
                   "a unique joint name (first used at line " + std::to_string(it->second) + ")",
                   name.text);
    if (!brace) {
      const Token b = lex_.next();
      if (b.text.empty()) return error_eof(b.line, "'{' after joint '" + key + "'");
      if (b.text != "{") return error(b.line, "'{' after joint '" + key + "'", b.text);
    }
    RawJoint joint;
    joint.name = std::move(key);
    joint.parent = parent;
    joint.line = name.line;
    out_->joints.push_back(std::move(joint));
    open->push_back(static_cast<int>(out_->joints.size()) - 1);
    return Status::Ok();
  }

  // Three numbers on the OFFSET line.
  Status parse_offset(int j) {
    static const char* kAxes[] = {"x", "y", "z"};
    RawJoint& joint = out_->joints[j];
    for (int k = 0; k < 3; ++k) {
      const Token t = lex_.next_on_line();
      const std::string what = std::string("OFFSET ") + kAxes[k] + " (a number)";
      if (t.text.empty()) return error_eol(t.line, what);
      double v = 0.0;
      if (!to_double(t.text, &v)) return error(t.line, what, t.text);
      if (!std::isfinite(v) || std::abs(v) > std::numeric_limits<float>::max())
        return error(t.line, "a finite OFFSET", t.text);
      joint.offset[k] = v;
    }
    const Token extra = lex_.next_on_line();
    if (!extra.text.empty())
      return error(extra.line, "end of line after the 3 OFFSET values", extra.text);
    joint.has_offset = true;
    return Status::Ok();
  }

  // "CHANNELS n name1 .. namen", all on one line.
  Status parse_channels(const Token& keyword, int j) {
    RawJoint& joint = out_->joints[j];
    if (joint.has_channels) return error(keyword.line, "one CHANNELS per joint", keyword.text);
    const Token count_token = lex_.next_on_line();
    if (count_token.text.empty())
      return error_eol(count_token.line, "a channel count after CHANNELS");
    int64_t count = 0;
    if (!to_int64(count_token.text, &count) || count < 0)
      return error(count_token.line, "a channel count (0 or more)", count_token.text);
    joint.first_channel = out_->channel_count;
    for (int64_t k = 0; k < count; ++k) {
      const Token t = lex_.next_on_line();
      const std::string what =
          std::to_string(count) + " channel names (" + std::to_string(k) + " so far)";
      if (t.text.empty()) return error_eol(t.line, what);
      Channel c = Channel::kXpos;
      if (!parse_channel(t.text, &c))
        return error(t.line,
                     "a channel name (Xposition, Yposition, Zposition, "
                     "Xrotation, Yrotation or Zrotation)",
                     t.text);
      joint.channels.push_back(c);
    }
    const Token extra = lex_.next_on_line();
    if (!extra.text.empty())
      return error(extra.line,
                   "end of line after " + std::to_string(count) + " channel names (CHANNELS " +
                       std::to_string(count) + ")",
                   extra.text);
    joint.has_channels = true;
    out_->channel_count += joint.channels.size();
    return Status::Ok();
  }

  // "End Site { OFFSET x y z }".
  Status parse_end_site(const Token& keyword, int parent) {
    const Token site = lex_.next();
    if (site.text.empty()) return error_eof(site.line, "'Site' after 'End'");
    if (!iequals(site.text, "Site")) return error(site.line, "'Site' after 'End'", site.text);
    if (out_->joints.size() >= static_cast<size_t>(kMaxJoints))
      return error(keyword.line, "at most " + std::to_string(kMaxJoints) + " joints", "End Site");
    RawJoint joint;
    joint.parent = parent;
    joint.end_site = true;
    joint.line = keyword.line;
    out_->joints.push_back(std::move(joint));
    const int j = static_cast<int>(out_->joints.size()) - 1;
    Token t = lex_.next();
    if (t.text.empty()) return error_eof(t.line, "'{' after End Site");
    if (t.text != "{") return error(t.line, "'{' after End Site", t.text);
    for (;;) {
      t = lex_.next();
      if (t.text.empty()) return error_eof(t.line, "OFFSET or '}' in End Site");
      if (iequals(t.text, "OFFSET") && !out_->joints[j].has_offset) {
        GAIT_RETURN_IF_ERROR(parse_offset(j));
      } else if (t.text == "}") {
        if (!out_->joints[j].has_offset) return error(t.line, "OFFSET in End Site", t.text);
        return Status::Ok();
      } else {
        return error(t.line,
                     out_->joints[j].has_offset ? "'}' closing End Site" : "OFFSET in End Site",
                     t.text);
      }
    }
  }

  // End Sites are named "<Parent>_End" once every real name is known, so a
  // real joint called that (even later in the file) keeps its name.
  void name_end_sites() {
    std::unordered_set<std::string> used;
    for (const RawJoint& j : out_->joints)
      if (!j.end_site) used.insert(j.name);
    for (RawJoint& j : out_->joints) {
      if (!j.end_site) continue;
      const std::string base = out_->joints[j.parent].name + "_End";
      std::string name = base;
      for (int k = 2; used.count(name); ++k) name = base + std::to_string(k);
      used.insert(name);
      j.name = std::move(name);
    }
  }

  Status parse_motion() {
    // Nothing may follow MOTION on its line.
    const Token rest = lex_.rest_of_line();
    if (!rest.text.empty()) return error(rest.line, "end of line after MOTION", rest.text);

    // "Frames: n"
    Token t = lex_.next_line();
    if (t.text.empty()) return error_eof(t.line, "'Frames: <count>'");
    std::string_view value;
    if (!header_value(t.text, "frames", &value)) return error(t.line, "'Frames: <count>'", t.text);
    int64_t frames = 0;
    if (!to_int64(value, &frames)) return error(t.line, "a frame count", value);
    if (frames < 1) return error(t.line, "a frame count of at least 1", value);
    if (frames > std::numeric_limits<int>::max())
      return error(t.line, "a frame count below 2^31", value);
    const int frames_line = t.line;

    // "Frame Time: seconds"
    t = lex_.next_line();
    if (t.text.empty()) return error_eof(t.line, "'Frame Time: <seconds>'");
    if (!header_value(t.text, "frame time", &value))
      return error(t.line, "'Frame Time: <seconds>'", t.text);
    double frame_time = 0.0;
    if (!to_double(value, &frame_time)) return error(t.line, "a frame time in seconds", value);
    if (!(frame_time > 0.0) || !std::isfinite(frame_time) ||
        !std::isfinite(static_cast<float>(1.0 / frame_time)))
      return error(t.line, "a positive, finite frame time in seconds", value);

    const size_t channels = out_->channel_count;
    if (channels == 0)
      return error(t.line, "at least one channel in the hierarchy to animate",
                   "CHANNELS 0 everywhere");

    // Values are appended a verified line at a time, so storage never
    // exceeds what the text actually holds, whatever "Frames:" claims.
    std::vector<float>& values = out_->values;
    int64_t read = 0;
    for (;;) {
      t = lex_.next_line();
      if (t.text.empty()) break;
      if (read == frames)
        return error(t.line,
                     std::to_string(frames) + " frame lines (Frames: at line " +
                         std::to_string(frames_line) + ") and then the end of file",
                     t.text);
      GAIT_RETURN_IF_ERROR(parse_frame_line(t, channels, &values));
      out_->frame_lines.push_back(t.line);
      ++read;
    }
    if (read < frames)
      return error_eof(t.line, std::to_string(frames) + " frame lines (Frames: at line " +
                                   std::to_string(frames_line) + "), have " + std::to_string(read));
    out_->frame_count = static_cast<int>(frames);
    out_->frame_time = frame_time;
    return Status::Ok();
  }

  // "Key: value" with the key compared case-insensitively and inner
  // whitespace collapsed ("Frame   Time:" is "frame time").
  static bool header_value(std::string_view line, std::string_view key, std::string_view* value) {
    const size_t colon = line.find(':');
    if (colon == std::string_view::npos) return false;
    std::string k;
    for (char c : trim(line.substr(0, colon))) {
      if (is_space(c)) {
        if (!k.empty() && k.back() != ' ') k += ' ';
      } else {
        k += c;
      }
    }
    if (!iequals(k, key)) return false;
    *value = trim(line.substr(colon + 1));
    return true;
  }

  Status parse_frame_line(const Token& line, size_t channels, std::vector<float>* values) {
    const size_t start = values->size();
    size_t count = 0;
    std::string_view s = line.text;
    while (!s.empty()) {
      size_t end = 0;
      while (end < s.size() && !is_space(s[end])) ++end;
      const std::string_view word = s.substr(0, end);
      s.remove_prefix(end);
      while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
      ++count;
      if (count > channels) {
        // Count the rest for the message, without storing it.
        while (!s.empty()) {
          size_t e = 0;
          while (e < s.size() && !is_space(s[e])) ++e;
          s.remove_prefix(e);
          while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
          ++count;
        }
        values->resize(start);
        return error(line.line, std::to_string(channels) + " values (one per channel)",
                     std::to_string(count) + " values");
      }
      double v = 0.0;
      if (!to_double(word, &v)) return error(line.line, "a number", word);
      if (!std::isfinite(v) || std::abs(v) > std::numeric_limits<float>::max())
        return error(line.line, "a finite number", word);
      values->push_back(static_cast<float>(v));
    }
    if (count < channels)
      return error(line.line, std::to_string(channels) + " values (one per channel)",
                   std::to_string(count) + " values");
    return Status::Ok();
  }

  Lexer lex_;
  const std::string& source_;
  RawBvh* out_ = nullptr;
  std::unordered_map<std::string, int> names_;  // real joint name -> line
};

// ----------------------------------------------------------- geometry ----

Skeleton raw_skeleton(const RawBvh& bvh) {
  Skeleton s;
  for (const RawJoint& j : bvh.joints) {
    s.names.push_back(j.name);
    s.parents.push_back(j.parent);
    Transform t;
    t.translation = Vec3(static_cast<float>(j.offset[0]), static_cast<float>(j.offset[1]),
                         static_cast<float>(j.offset[2]));
    s.rest.push_back(t);
  }
  return s;
}

// Model-space rest positions: rest rotations are identity, so offsets add.
std::vector<Vec3> rest_positions(const Skeleton& s) {
  std::vector<Vec3> p(s.names.size());
  for (size_t i = 0; i < p.size(); ++i) {
    const int parent = i < s.parents.size() ? s.parents[i] : kNoJoint;
    const Vec3 t = i < s.rest.size() ? s.rest[i].translation : Vec3(0.0f);
    p[i] = parent >= 0 && static_cast<size_t>(parent) < i ? p[parent] + t : t;
  }
  return p;
}

// The exact unit nearest to `scale` in ratio, if within 30% of it.
float snap_to_unit(float scale) {
  static constexpr float kUnits[] = {
      0.001f,     // millimetres
      0.01f,      // centimetres
      0.0254f,    // inches
      0.056444f,  // CMU units: (1 / 0.45) * 2.54 / 100
      1.0f,       // metres
  };
  const float kTolerance = std::log(1.3f);
  float best = scale, best_distance = kTolerance;
  for (float unit : kUnits) {
    const float d = std::abs(std::log(scale / unit));
    if (d <= best_distance) {
      best = unit;
      best_distance = d;
    }
  }
  return best;
}

// Lower-cased name without a "namespace:" prefix.
std::string plain_name(std::string_view name) {
  const size_t colon = name.rfind(':');
  if (colon != std::string_view::npos) name.remove_prefix(colon + 1);
  std::string r(name);
  for (char& c : r)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return r;
}

// The legs of a skeleton in file axes, found by structure (names as hints)
// with +Y up and with +Z up; the axis the found legs stand along more
// closely wins. `z_up` says which. Fails when neither finds two legs.
Result<LegMap> raw_legs(const Skeleton& s, const std::vector<Vec3>& p, bool* z_up) {
  *z_up = false;
  float best_alignment = -1.0f;
  Result<LegMap> best = Status{StatusCode::kNotFound, "no legs"};
  for (const bool z : {false, true}) {
    LegDetectOptions o;
    o.up = z ? Vec3(0, 0, 1) : Vec3(0, 1, 0);
    Result<LegMap> legs = detect_leg_map(s, {}, o);
    if (!legs.ok()) continue;
    Vec3 along(0.0f);
    for (const LegJoints& leg : legs->legs) along += p[leg.upper] - p[leg.foot];
    const float len = glm::length(along);
    const float alignment = len > 0.0f ? std::abs(glm::dot(along, o.up)) / len : 0.0f;
    if (alignment > best_alignment) {
      best_alignment = alignment;
      best = std::move(legs);
      *z_up = z;
    }
  }
  return best;
}

// True when the rest skeleton's body extends along Z: legs point down -Z
// and the head sits above the hips along +Z.
bool looks_z_up(const Skeleton& s) {
  const std::vector<Vec3> p = rest_positions(s);
  Vec3 up(0.0f);  // sums of "upward" vectors; only its direction matters
  int hips = 0;   // the first root unless the legs say otherwise
  bool z_up = false;
  if (Result<LegMap> legs = raw_legs(s, p, &z_up); legs.ok()) {
    hips = legs->hips;
    for (const LegJoints& leg : legs->legs) up += p[leg.upper] - p[leg.foot];
  }
  int head = kNoJoint;
  for (int i = 0; i < s.joint_count() && head == kNoJoint; ++i)
    if (plain_name(s.names[i]) == "head") head = i;
  for (int i = 0; i < s.joint_count() && head == kNoJoint; ++i) {
    const std::string n = plain_name(s.names[i]);
    if (n.find("head") != std::string::npos && n.find("end") == std::string::npos) head = i;
  }
  if (head != kNoJoint && head != hips) up += p[head] - p[hips];
  return up.z > 0.0f && up.z > std::abs(up.y) && up.z > std::abs(up.x);
}

// The basis change for Z-up files: -90 degrees about X, (x, y, z) ->
// (x, z, -y), so +Z becomes +Y and +Y becomes -Z.
Vec3 z_up_to_y_up(const Vec3& v) { return {v.x, v.z, -v.y}; }

Quat joint_rotation(const RawJoint& joint, const float* frame_values) {
  static const Vec3 kAxes[3] = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  Quat q(1.0f, 0.0f, 0.0f, 0.0f);
  for (size_t c = 0; c < joint.channels.size(); ++c) {
    if (!is_rotation(joint.channels[c])) continue;
    const float degrees = frame_values[joint.first_channel + c];
    // Listed order composes left to right: R = R1 * R2 * R3.
    q = q * glm::angleAxis(degrees * kDegToRad, kAxes[axis_of(joint.channels[c])]);
  }
  return glm::normalize(q);
}

float rotation_angle(const Quat& q) { return 2.0f * std::acos(std::min(1.0f, std::abs(q.w))); }

// Frame 0 is a reference pose (the T-pose CMU conversions put first) when it
// is near the zero pose while frame 1 is not, and the step from frame 0 to 1
// dwarfs the clip's usual step between frames. Only joints that move count:
// static ones (the Daz file's fingers hold the same bend in every frame)
// would dilute the averages. "Near zero" is on average over those joints:
// CMU reference frames still bend a few of them by 10-20 degrees. Measured
// (mean angles in degrees): 02_01 frame 0 3.9, frame 1 23, step 0->1 22
// against a median step of 0.66; 16_15: 0.7, 6.5, 6.6 against 0.46.
bool starts_with_reference_pose(const RawBvh& bvh) {
  const int n = bvh.frame_count;
  if (n < 3) return false;
  std::vector<const RawJoint*> rotated;
  for (const RawJoint& j : bvh.joints)
    for (Channel c : j.channels)
      if (is_rotation(c)) {
        rotated.push_back(&j);
        break;
      }
  if (rotated.empty()) return false;
  // Rotations per frame (frame-major); bounded by the values read, since
  // each rotated joint has at least one value per frame.
  const size_t jr = rotated.size();
  std::vector<Quat> q(static_cast<size_t>(n) * jr);
  for (int f = 0; f < n; ++f)
    for (size_t k = 0; k < jr; ++k)
      q[f * jr + k] = joint_rotation(*rotated[k], bvh.values.data() + f * bvh.channel_count);
  auto between = [&](int f, int g, size_t k) {
    return rotation_angle(glm::conjugate(q[f * jr + k]) * q[g * jr + k]);
  };
  constexpr float kStill = 0.5f * kDegToRad;  // radians: below this a joint is static
  std::vector<size_t> moving;
  for (size_t k = 0; k < jr; ++k)
    for (int f = 0; f < n; ++f)
      if (between(1, f, k) > kStill) {
        moving.push_back(k);
        break;
      }
  if (moving.empty()) return false;
  auto mean_angle = [&](int f) {
    double sum = 0.0;
    for (size_t k : moving) sum += rotation_angle(q[f * jr + k]);
    return sum / moving.size();
  };
  auto mean_step = [&](int f) {  // frame f -> f + 1
    double sum = 0.0;
    for (size_t k : moving) sum += between(f, f + 1, k);
    return sum / moving.size();
  };
  constexpr double kNearZero = 8.0 * kDegToRad;  // mean angle, radians
  const double a0 = mean_angle(0), a1 = mean_angle(1);
  if (!(a0 <= kNearZero && a0 <= 0.5 * a1)) return false;
  std::vector<double> steps;
  for (int f = 1; f + 1 < n; ++f) steps.push_back(mean_step(f));
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  const double typical = steps[steps.size() / 2];
  constexpr double kMinJump = 1.0 * kDegToRad;  // radians; ignore jitter on still clips
  const double jump = mean_step(0);
  return jump >= kMinJump && jump >= 5.0 * typical;
}

Status range_error(const std::string& source, const std::string& what) {
  return {StatusCode::kOutOfRange, source + ": " + what};
}

}  // namespace

float detect_bvh_scale(const Skeleton& raw) {
  const std::vector<Vec3> p = rest_positions(raw);
  bool z_up = false;
  if (Result<LegMap> legs = raw_legs(raw, p, &z_up); legs.ok()) {
    double length = 0.0;
    for (const LegJoints& leg : legs->legs)
      length += glm::length(p[leg.lower] - p[leg.upper]) + glm::length(p[leg.foot] - p[leg.lower]);
    length /= kSideCount;
    constexpr double kLegMetres = 0.9;  // a human leg is ~0.8-1.0 m
    if (length > 0.0 && std::isfinite(length))
      return snap_to_unit(static_cast<float>(kLegMetres / length));
  }
  if (p.empty()) return 1.0f;
  Vec3 lo = p[0], hi = p[0];
  for (const Vec3& q : p) {
    lo = glm::min(lo, q);
    hi = glm::max(hi, q);
  }
  const Vec3 extent = hi - lo;
  const float largest = std::max(extent.x, std::max(extent.y, extent.z));
  constexpr float kFigureMetres = 1.7f;  // height (or T-pose arm span)
  if (!(largest > 0.0f) || !std::isfinite(largest)) return 1.0f;
  return snap_to_unit(kFigureMetres / largest);
}

// Values that parse but no capture holds, refused here with the file, line
// and joint (a root channel of 1e38 passed import and broke the bake):
// positions and offsets farther than kMaxMetres once scaled, angles beyond
// kMaxDegrees.
constexpr double kMaxMetres = 10000.0;
constexpr double kMaxDegrees = 1e6;

Status check_values(const RawBvh& bvh, int first, int kept, float scale,
                    const std::string& source) {
  static const char* kChannel[] = {"Xposition", "Yposition", "Zposition",
                                   "Xrotation", "Yrotation", "Zrotation"};
  auto refuse = [&](int line, const std::string& joint, const std::string& what, double v,
                    const std::string& why) {
    char num[32];
    std::snprintf(num, sizeof num, "%g", v);
    return Status{StatusCode::kOutOfRange, source + ":" + std::to_string(line) + ": joint '" +
                                               joint + "' " + what + " is " + num + ": " + why};
  };
  char why[160];
  for (const RawJoint& j : bvh.joints)
    for (int k = 0; k < 3; ++k)
      if (std::abs(j.offset[k] * scale) > kMaxMetres) {
        std::snprintf(why, sizeof why,
                      "%g m at %g m per file unit; Gait takes offsets within %g km",
                      j.offset[k] * scale, scale, kMaxMetres / 1000.0);
        return refuse(j.line, j.name.empty() ? "End Site" : j.name,
                      std::string("OFFSET ") + "xyz"[k], j.offset[k], why);
      }
  for (int f = first; f < first + kept; ++f) {
    const float* values = bvh.values.data() + static_cast<size_t>(f) * bvh.channel_count;
    const int line = static_cast<size_t>(f) < bvh.frame_lines.size() ? bvh.frame_lines[f] : 0;
    for (const RawJoint& j : bvh.joints)
      for (size_t c = 0; c < j.channels.size(); ++c) {
        const double v = values[j.first_channel + c];
        const char* name = kChannel[static_cast<int>(j.channels[c])];
        if (is_rotation(j.channels[c])) {
          if (std::abs(v) > kMaxDegrees) {
            std::snprintf(why, sizeof why, "Gait takes angles within %g degrees", kMaxDegrees);
            return refuse(line, j.name, name, v, why);
          }
        } else if (std::abs(v * scale) > kMaxMetres) {
          std::snprintf(why, sizeof why,
                        "%g m at %g m per file unit; Gait takes positions within %g km", v * scale,
                        scale, kMaxMetres / 1000.0);
          return refuse(line, j.name, name, v, why);
        }
      }
  }
  return Status::Ok();
}

Result<Character> parse_bvh(std::string_view text, const std::string& source_name,
                            const BvhImportOptions& options) {
  if (options.scale < 0.0f || !std::isfinite(options.scale))
    return Status{StatusCode::kInvalidArgument,
                  source_name +
                      ": scale must be 0 (detect) or a positive metres "
                      "per file unit, got " +
                      std::to_string(options.scale)};
  if (options.first_frame < -1 || options.last_frame < -1)
    return range_error(source_name,
                       "first_frame and last_frame must be -1 (auto) or "
                       "a frame index, got " +
                           std::to_string(options.first_frame) + " and " +
                           std::to_string(options.last_frame));

  RawBvh bvh;
  Parser parser(text, source_name);
  GAIT_RETURN_IF_ERROR(parser.parse(&bvh));

  // Frame range.
  const int n = bvh.frame_count;
  if (options.first_frame >= n || options.last_frame >= n)
    return range_error(source_name, "frame range " + std::to_string(options.first_frame) + ".." +
                                        std::to_string(options.last_frame) +
                                        " is outside the file's frames 0.." +
                                        std::to_string(n - 1));
  const int last = options.last_frame >= 0 ? options.last_frame : n - 1;
  int first = options.first_frame;
  if (first < 0) first = last >= 1 && starts_with_reference_pose(bvh) ? 1 : 0;
  if (first > last)
    return range_error(source_name, "first_frame " + std::to_string(first) +
                                        " is after last_frame " + std::to_string(last));
  const int kept = last - first + 1;
  const size_t joint_count = bvh.joints.size();
  if (static_cast<size_t>(kept) * joint_count > kMaxClipTransforms)
    return Status{StatusCode::kUnsupported,
                  source_name + ": " + std::to_string(kept) + " frames x " +
                      std::to_string(joint_count) + " joints exceeds the " +
                      std::to_string(kMaxClipTransforms) +
                      " transforms one clip may hold; import a range with "
                      "first_frame/last_frame"};

  const Skeleton raw = raw_skeleton(bvh);
  const float scale = options.scale > 0.0f ? options.scale : detect_bvh_scale(raw);
  GAIT_RETURN_IF_ERROR(check_values(bvh, first, kept, scale, source_name));
  const bool z_up = options.up == UpAxis::kZ || (options.up == UpAxis::kAuto && looks_z_up(raw));
  const Quat basis = glm::angleAxis(-0.5f * kPi, Vec3(1, 0, 0));
  auto to_gait = [&](const Vec3& v) { return z_up ? z_up_to_y_up(v) : v; };

  Character ch;
  ch.name = std::filesystem::path(source_name).stem().string();
  ch.source = source_name;
  ch.clip_name = "bvh";
  ch.skeleton.names = raw.names;
  ch.skeleton.parents = raw.parents;
  ch.skeleton.rest.resize(joint_count);
  for (size_t j = 0; j < joint_count; ++j)
    ch.skeleton.rest[j].translation = to_gait(raw.rest[j].translation * scale);

  ch.clip.fps = static_cast<float>(1.0 / bvh.frame_time);
  ch.clip.frame_count = kept;
  ch.clip.joint_count = static_cast<int>(joint_count);
  ch.clip.locals.resize(static_cast<size_t>(kept) * joint_count);
  for (int f = 0; f < kept; ++f) {
    const float* values = bvh.values.data() + static_cast<size_t>(first + f) * bvh.channel_count;
    std::span<Transform> out = ch.clip.frame(f);
    for (size_t j = 0; j < joint_count; ++j) {
      const RawJoint& joint = bvh.joints[j];
      Vec3 t = raw.rest[j].translation;
      for (size_t c = 0; c < joint.channels.size(); ++c)
        if (!is_rotation(joint.channels[c]))
          t[axis_of(joint.channels[c])] = values[joint.first_channel + c];
      Quat q = joint_rotation(joint, values);
      if (z_up) q = glm::normalize(basis * q * glm::conjugate(basis));
      out[j].translation = to_gait(t * scale);
      out[j].rotation = q;
    }
  }
  if (Status st = ch.skeleton.validate(); !st.ok())
    return Status{StatusCode::kInternal, source_name + ": " + st.message()};
  if (Status st = ch.clip.validate(); !st.ok())
    return Status{StatusCode::kInternal, source_name + ": " + st.message()};
  return ch;
}

Result<Character> import_bvh(const std::string& path, const BvhImportOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) return Status{StatusCode::kNotFound, path + ": no such file"};
  if (fs::is_directory(status))
    return Status{StatusCode::kIoError, path + ": is a directory, not a BVH file"};
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) return Status{StatusCode::kIoError, path + ": cannot read: " + ec.message()};
  if (size > kMaxFileBytes)
    return Status{StatusCode::kUnsupported,
                  path + ": " + std::to_string(size) + " bytes is larger than the " +
                      std::to_string(kMaxFileBytes) + " a BVH file may have"};
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status{StatusCode::kIoError, path + ": cannot open for reading"};
  std::string text(static_cast<size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (in.gcount() != static_cast<std::streamsize>(size))
    return Status{StatusCode::kIoError, path + ": read " + std::to_string(in.gcount()) + " of " +
                                            std::to_string(size) + " bytes"};
  return parse_bvh(text, path, options);
}

}  // namespace gait
