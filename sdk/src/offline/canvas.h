// Internal (not installed): a small RGB raster for the SDK's PNG pictures —
// the quality maps (quality_report.cpp) and the concept figures
// (figure_*.cpp). Pixels are exact (no anti-aliasing), so tests can read a
// colour back at a known place. Coordinates are pixels, y down, (0, 0) the
// top-left pixel; everything is clipped to the canvas.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gait/core/status.h"

namespace gait::raster {

struct Rgb {
  uint8_t r, g, b;
  bool operator==(const Rgb&) const = default;
};

// stb_easy_font pixels are tiny; x2 is legible.
inline constexpr int kTextScale = 2;
inline constexpr int kTextHeight = 7 * kTextScale;  // cap height of one line (pixels)

class Canvas {
 public:
  Canvas(int w, int h);  // white

  int width() const { return w_; }
  int height() const { return h_; }

  void fill(int x0, int y0, int x1, int y1, Rgb c);  // [x0, x1) x [y0, y1)
  // A rectangle outline `thickness` pixels wide, inside [x0, x1) x [y0, y1).
  void frame(int x0, int y0, int x1, int y1, int thickness, Rgb c);
  // Text with its top-left at (x, y); printable ASCII (others become '?').
  // `scale` multiplies stb_easy_font's pixels (kTextHeight is for the default).
  void text(int x, int y, const std::string& s, Rgb c, int scale = kTextScale);
  static int text_width(const std::string& s, int scale = kTextScale);

  // Every pixel whose centre lies within thickness / 2 of the segment
  // (x0, y0)-(x1, y1) (pixel centres at integer + 0.5): a thick line with
  // round caps. Coordinates are continuous pixels.
  void line(float x0, float y0, float x1, float y1, float thickness, Rgb c);
  // The same, drawn only where the distance along the segment, counted from
  // (x0, y0), falls in the "on" part of a dash period of dash + gap pixels.
  void dashed_line(float x0, float y0, float x1, float y1, float thickness, float dash,
                   float gap, Rgb c);
  // Every pixel whose centre lies within `radius` of (cx, cy).
  void disc(float cx, float cy, float radius, Rgb c);

  // Drawing after this touches only [x0, x1) x [y0, y1) (within the canvas);
  // clear_clip() restores the whole canvas.
  void set_clip(int x0, int y0, int x1, int y1);
  void clear_clip() { set_clip(0, 0, w_, h_); }

  Rgb pixel(int x, int y) const;  // white outside the canvas
  std::vector<uint8_t> release() { return std::move(rgb_); }

 private:
  void put(int x, int y, Rgb c) {
    if (x < cx0_ || y < cy0_ || x >= cx1_ || y >= cy1_) return;
    uint8_t* p = &rgb_[(static_cast<size_t>(y) * w_ + x) * 3];
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
  }
  int w_, h_;
  int cx0_ = 0, cy0_ = 0, cx1_ = 0, cy1_ = 0;  // the clip rectangle
  std::vector<uint8_t> rgb_;
};

// Creates `directory` (and its parents) unless it is one already.
// `what` starts each message ("quality maps", "figures").
// Errors: InvalidArgument on an empty path; IoError when it cannot be made.
Status ensure_directory(const std::string& directory, const char* what);

// Encodes width x height RGB pixels (row-major, top row first) as a PNG.
// Errors: InvalidArgument for a pixel count that does not match; Internal
// when encoding fails (messages name `name`).
Result<std::vector<uint8_t>> encode_png(int width, int height, const std::vector<uint8_t>& rgb,
                                        const char* what, const std::string& name);

// encode_png(), then write_file_replacing() (output_file.h) to `path`. Errors: Internal when encoding fails (message names
// `name`); IoError when the file cannot be written (message names the path).
Status write_png(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb,
                 const char* what, const std::string& name);

}  // namespace gait::raster
