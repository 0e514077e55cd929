// Internal (not installed): text from a file, fit for an error message.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace gait {

// `s` with control bytes written as \xNN, cut after `max` characters
// ("..." then), so a hostile name cannot break or flood a message line.
inline std::string printable(std::string_view s, size_t max) {
  std::string out;
  for (size_t i = 0; i < s.size() && i < max; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (s.size() > max) out += "...";
  return out;
}

}  // namespace gait
