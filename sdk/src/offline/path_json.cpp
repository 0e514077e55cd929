// The path file of `gait follow`: {"waypoints": [[x, z], ...], "speed": m/s,
// "facing": null | rad}. Every error names the file, the line and the
// column.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "gait/offline/path_eval.h"
#include "printable.h"

namespace gait {
namespace {

using nlohmann::json;

static_assert(ControllerSettings{}.stand_speed == kMinPathSpeed,
              "a path's least speed is the stand speed");

// A char iterator that counts how far nlohmann's lexer has read, so the
// parser callback knows where in the text each key and array begins.
class CountingIterator {
 public:
  using iterator_category = std::forward_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;
  CountingIterator(const char* p, const char* begin, size_t* read)
      : p_(p), begin_(begin), read_(read) {}
  reference operator*() const { return *p_; }
  CountingIterator& operator++() {
    ++p_;
    *read_ = std::max(*read_, static_cast<size_t>(p_ - begin_));
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const CountingIterator& o) const { return p_ == o.p_; }
  bool operator!=(const CountingIterator& o) const { return p_ != o.p_; }

 private:
  const char* p_;
  const char* begin_;
  size_t* read_;
};

// "name:line:column" of a byte offset.
std::string where(const std::string& text, const std::string& name, size_t offset) {
  offset = std::min(offset, text.size());
  size_t line = 1, column = 1;
  for (size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return name + ":" + std::to_string(line) + ":" + std::to_string(column);
}

// Edit distance, for "did you mean" on an unknown key (keys are short).
size_t distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string shown_key(const std::string& k) { return printable(k, 40); }

// nlohmann's parse_error message without its "[json.exception...] parse
// error at line L, column C: " prefix (we give the position ourselves).
std::string syntax_error(const std::string& what) {
  const size_t at = what.find(": ", what.find("column"));
  return at == std::string::npos ? what : what.substr(at + 2);
}

// The start of the scalar that ends at or just before `end` (the lexer reads
// one character past a number).
size_t scalar_start(const std::string& text, size_t end) {
  size_t i = std::min(end, text.size());
  auto structural = [](char c) {
    return c == ',' || c == ']' || c == '}' || c == ':' || c == '[' || c == '{' ||
           std::isspace(static_cast<unsigned char>(c));
  };
  while (i > 0 && structural(text[i - 1])) --i;
  if (i > 0 && text[i - 1] == '"') {
    --i;
    while (i > 0 && !(text[i - 1] == '"' && (i < 2 || text[i - 2] != '\\'))) --i;
    return i > 0 ? i - 1 : 0;
  }
  while (i > 0 && !structural(text[i - 1]) && text[i - 1] != '"') --i;
  return i;
}

}  // namespace

Result<PathSpec> parse_path_json(const std::string& text, const std::string& source_name) {
  auto error = [&](size_t offset, const std::string& what) {
    return Status{StatusCode::kParseError, where(text, source_name, offset) + ": " + what};
  };
  // Where each top-level key and each waypoint starts (byte offsets).
  std::map<std::string, size_t> key_at;
  std::vector<size_t> waypoint_at;
  std::vector<std::pair<std::string, size_t>> keys;  // in file order, duplicates included
  size_t read = 0;
  std::string top_key;
  const json::parser_callback_t cb = [&](int depth, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::key && depth == 1) {
      // `read` is just past the key's closing quote: back to its opening one.
      size_t q = read >= 2 ? read - 2 : 0;
      while (q > 0) {
        if (text[q] == '"') {
          size_t backslashes = 0;
          while (q >= 1 + backslashes && text[q - 1 - backslashes] == '\\') ++backslashes;
          if (backslashes % 2 == 0) break;
        }
        --q;
      }
      top_key = parsed.get<std::string>();
      keys.emplace_back(top_key, q);
      key_at.emplace(top_key, q);
    }
    // An element of "waypoints" begins: `read` is just past its '[' or '{',
    // or just past a scalar (and the character after it).
    if (depth == 2 && top_key == "waypoints") {
      if (event == json::parse_event_t::array_start || event == json::parse_event_t::object_start)
        waypoint_at.push_back(read - 1);
      else if (event == json::parse_event_t::value)
        waypoint_at.push_back(scalar_start(text, read));
    }
    return true;
  };
  json j;
  try {
    const char* b = text.data();
    j = json::parse(CountingIterator(b, b, &read), CountingIterator(b + text.size(), b, &read), cb);
  } catch (const json::parse_error& e) {
    return error(e.byte > 0 ? e.byte - 1 : 0, "not valid JSON: " + syntax_error(e.what()));
  } catch (const std::exception& e) {
    return error(0, std::string("not valid JSON: ") + e.what());
  }
  size_t first = 0;
  while (first < text.size() && std::isspace(static_cast<unsigned char>(text[first]))) ++first;
  if (!j.is_object())
    return error(first, "expected an object {\"waypoints\": [[x, z], ...], \"speed\": m/s, "
                        "\"facing\": null | radians}");
  static const char* kKeys[] = {"waypoints", "speed", "facing"};
  for (size_t i = 0; i < keys.size(); ++i) {
    const std::string& k = keys[i].first;
    for (size_t e = 0; e < i; ++e)
      if (keys[e].first == k)
        return error(keys[i].second, "the key \"" + shown_key(k) + "\" is given twice");
    if (std::find(std::begin(kKeys), std::end(kKeys), k) == std::end(kKeys)) {
      std::string hint;
      for (const char* known : kKeys)
        if (distance(k, known) <= 2) hint = " (did you mean \"" + std::string(known) + "\"?)";
      return error(keys[i].second, "unknown key \"" + shown_key(k) + "\"" + hint +
                                  "; a path file has \"waypoints\", \"speed\" and \"facing\"");
    }
  }
  if (!j.contains("waypoints"))
    return error(first, "no \"waypoints\"; expected \"waypoints\": [[x, z], ...]");
  const json& w = j["waypoints"];
  if (!w.is_array())
    return error(key_at["waypoints"], "\"waypoints\": expected an array [[x, z], ...]");
  if (w.empty()) return error(key_at["waypoints"], "\"waypoints\" is empty; give at least one");
  PathSpec p;
  p.name = source_name;
  p.waypoints.reserve(w.size());
  for (size_t i = 0; i < w.size(); ++i) {
    const size_t at = i < waypoint_at.size() ? waypoint_at[i] : key_at["waypoints"];
    const std::string field = "waypoints[" + std::to_string(i) + "]";
    if (!w[i].is_array() || w[i].size() != 2 || !w[i][0].is_number() || !w[i][1].is_number())
      return error(at, field + ": expected [x, z] (two numbers, metres)");
    const double x = w[i][0].get<double>(), z = w[i][1].get<double>();
    if (!std::isfinite(x) || !std::isfinite(z) || std::abs(x) > 1e6 || std::abs(z) > 1e6)
      return error(at, field + ": expected a position within 1000 km of the origin");
    p.waypoints.emplace_back(static_cast<float>(x), static_cast<float>(z));
  }
  if (j.contains("speed")) {
    const json& s = j["speed"];
    const double v = s.is_number() ? s.get<double>() : std::nan("");
    // Compared as the float it becomes, so "0.05" is the limit itself.
    const float f = static_cast<float>(v);
    if (!(f >= kMinPathSpeed) || !(f <= kMaxPathSpeed)) {
      char range[96];
      std::snprintf(range, sizeof range, "a speed in metres per second from %g to %g",
                    static_cast<double>(kMinPathSpeed), static_cast<double>(kMaxPathSpeed));
      std::string got = s.dump();
      if (got.size() > 40) got = got.substr(0, 40) + "...";
      std::string why;
      if (s.is_number() && v > 0.0 && f < kMinPathSpeed)
        why = " (slower than that a character stands still and never arrives)";
      return error(key_at["speed"], "\"speed\": expected " + std::string(range) + ", got " + got +
                                        why);
    }
    p.speed = f;
  }
  if (j.contains("facing") && !j["facing"].is_null()) {
    const json& f = j["facing"];
    if (!f.is_number() || !std::isfinite(f.get<double>()) || std::abs(f.get<double>()) > 1e6)
      return error(key_at["facing"], "\"facing\": expected null or an angle in radians");
    p.facing = static_cast<float>(f.get<double>());
  }
  return p;
}

Result<PathSpec> load_path_json(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return Status{StatusCode::kNotFound, path + ": no such file"};
  if (!fs::is_regular_file(st))
    return Status{StatusCode::kIoError, path + ": not a regular file; expected a path JSON file"};
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return Status{StatusCode::kIoError, path + ": cannot open: " + std::strerror(errno)};
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_path_json(ss.str(), path);
}

}  // namespace gait
