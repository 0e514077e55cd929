#include "canvas.h"

#include "gait/offline/output_file.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

// The stb headers are single-file libraries; their implementations are
// compiled here with static linkage so they cannot clash with another copy
// (tinygltf carries its own stb_image_write).
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#endif
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>
#include <stb/stb_easy_font.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace gait::raster {
namespace {

// stb_easy_font covers printable ASCII only.
std::string sanitize(const std::string& s) {
  std::string out = s;
  for (char& ch : out)
    if (static_cast<unsigned char>(ch) < 32 || static_cast<unsigned char>(ch) > 126) ch = '?';
  return out;
}

// Squared distance from p to the segment a-b, and the parameter t in [0, 1]
// of the nearest point.
float segment_distance2(float px, float py, float ax, float ay, float bx, float by, float* t) {
  const float dx = bx - ax, dy = by - ay;
  const float len2 = dx * dx + dy * dy;
  float u = len2 > 0.0f ? ((px - ax) * dx + (py - ay) * dy) / len2 : 0.0f;
  u = std::clamp(u, 0.0f, 1.0f);
  if (t) *t = u;
  const float ex = ax + u * dx - px, ey = ay + u * dy - py;
  return ex * ex + ey * ey;
}

void append_bytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<uint8_t>*>(context);
  const auto* bytes = static_cast<const uint8_t*>(data);
  out->insert(out->end(), bytes, bytes + size);
}

}  // namespace

Canvas::Canvas(int w, int h)
    : w_(std::max(w, 0)),
      h_(std::max(h, 0)),
      cx1_(w_),
      cy1_(h_),
      rgb_(static_cast<size_t>(w_) * h_ * 3, 255) {}

void Canvas::set_clip(int x0, int y0, int x1, int y1) {
  cx0_ = std::clamp(x0, 0, w_);
  cy0_ = std::clamp(y0, 0, h_);
  cx1_ = std::clamp(x1, cx0_, w_);
  cy1_ = std::clamp(y1, cy0_, h_);
}

void Canvas::fill(int x0, int y0, int x1, int y1, Rgb c) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, w_);
  y1 = std::min(y1, h_);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) put(x, y, c);
}

void Canvas::frame(int x0, int y0, int x1, int y1, int thickness, Rgb c) {
  fill(x0, y0, x1, y0 + thickness, c);
  fill(x0, y1 - thickness, x1, y1, c);
  fill(x0, y0, x0 + thickness, y1, c);
  fill(x1 - thickness, y0, x1, y1, c);
}

void Canvas::text(int x, int y, const std::string& s, Rgb c, int scale) {
  std::string ascii = sanitize(s);
  // 64 bytes per quad; '8' alone takes 7 quads, so allow 16 per character
  // (stb_easy_font truncates silently when the buffer is short).
  std::vector<char> quads(ascii.size() * 16 * 64 + 64);
  const int n = stb_easy_font_print(0.0f, 0.0f, ascii.data(), nullptr, quads.data(),
                                    static_cast<int>(quads.size()));
  // Each quad: 4 vertices of (x, y, z float, rgba8) = 16 bytes.
  for (int q = 0; q < n; ++q) {
    float vx[4], vy[4];
    for (int v = 0; v < 4; ++v) {
      const char* p = quads.data() + (q * 4 + v) * 16;
      std::memcpy(&vx[v], p, sizeof(float));
      std::memcpy(&vy[v], p + 4, sizeof(float));
    }
    const float minx = *std::min_element(vx, vx + 4), maxx = *std::max_element(vx, vx + 4);
    const float miny = *std::min_element(vy, vy + 4), maxy = *std::max_element(vy, vy + 4);
    fill(x + static_cast<int>(std::lround(minx * scale)),
         y + static_cast<int>(std::lround(miny * scale)),
         x + static_cast<int>(std::lround(maxx * scale)),
         y + static_cast<int>(std::lround(maxy * scale)), c);
  }
}

int Canvas::text_width(const std::string& s, int scale) {
  std::string ascii = sanitize(s);
  return stb_easy_font_width(ascii.data()) * scale;
}

void Canvas::line(float x0, float y0, float x1, float y1, float thickness, Rgb c) {
  dashed_line(x0, y0, x1, y1, thickness, 0.0f, 0.0f, c);
}

void Canvas::dashed_line(float x0, float y0, float x1, float y1, float thickness, float dash,
                         float gap, Rgb c) {
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1) ||
      !(thickness > 0.0f))
    return;
  const float r = 0.5f * thickness;
  const float r2 = r * r;
  const float len = std::hypot(x1 - x0, y1 - y0);
  const float period = dash + gap;
  const bool dashed = dash > 0.0f && gap > 0.0f;
  const int xa = std::max(0, static_cast<int>(std::floor(std::min(x0, x1) - r)));
  const int xb = std::min(w_ - 1, static_cast<int>(std::ceil(std::max(x0, x1) + r)));
  const int ya = std::max(0, static_cast<int>(std::floor(std::min(y0, y1) - r)));
  const int yb = std::min(h_ - 1, static_cast<int>(std::ceil(std::max(y0, y1) + r)));
  for (int y = ya; y <= yb; ++y)
    for (int x = xa; x <= xb; ++x) {
      float t = 0.0f;
      if (segment_distance2(x + 0.5f, y + 0.5f, x0, y0, x1, y1, &t) > r2) continue;
      if (dashed && std::fmod(t * len, period) > dash) continue;
      put(x, y, c);
    }
}

void Canvas::disc(float cx, float cy, float radius, Rgb c) {
  if (!std::isfinite(cx) || !std::isfinite(cy) || !(radius > 0.0f)) return;
  line(cx, cy, cx, cy, 2.0f * radius, c);
}

Rgb Canvas::pixel(int x, int y) const {
  if (x < 0 || y < 0 || x >= w_ || y >= h_) return {255, 255, 255};
  const uint8_t* p = &rgb_[(static_cast<size_t>(y) * w_ + x) * 3];
  return {p[0], p[1], p[2]};
}

Status ensure_directory(const std::string& directory, const char* what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path dir(directory);
  if (directory.empty())
    return {StatusCode::kInvalidArgument,
            std::string(what) + ": expected a directory, got an empty path"};
  if (!fs::is_directory(dir, ec)) {
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
      return {StatusCode::kIoError, std::string(what) + ": cannot create directory '" +
                                        directory + "': " +
                                        (ec ? ec.message() : "not a directory")};
  }
  return Status::Ok();
}

Result<std::vector<uint8_t>> encode_png(int width, int height, const std::vector<uint8_t>& rgb,
                                        const char* what, const std::string& name) {
  if (width <= 0 || height <= 0 ||
      rgb.size() != static_cast<size_t>(width) * static_cast<size_t>(height) * 3)
    return Status{StatusCode::kInvalidArgument,
                  std::string(what) + ": " + name + ": expected " + std::to_string(width) + " x " +
                      std::to_string(height) + " RGB pixels, got " + std::to_string(rgb.size()) +
                      " bytes"};
  std::vector<uint8_t> png;
  if (!stbi_write_png_to_func(append_bytes, &png, width, height, 3, rgb.data(), width * 3))
    return Status{StatusCode::kInternal, std::string(what) + ": PNG encoding failed for " + name};
  return png;
}

Status write_png(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb,
                 const char* what, const std::string& name) {
  Result<std::vector<uint8_t>> png = encode_png(width, height, rgb, what, name);
  if (!png.ok()) return png.status();
  if (Status st = write_file_replacing(path, *png); !st.ok())
    return {st.code(), std::string(what) + ": " + st.message()};
  return Status::Ok();
}

}  // namespace gait::raster
