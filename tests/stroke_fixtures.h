// Strokes on test G-buffers: brushes, a planar slope with its field and fall lines, and plain
// stroke options, shared by the stroke tests.
#pragma once
#include <cmath>

#include "strokes/brush.h"
#include "strokes/fall_lines.h"
#include "strokes/skeletal_strokes.h"
#include "synthetic.h"

namespace panomap::test {

// A brush opaque but for half-transparent first and last rows, of tone 1.
inline Brush solid_brush() {
  Brush b;
  b.alpha = Image<float>(32, 8, 1.0f);
  b.tone = Image<float>(32, 8, 1.0f);
  for (int x = 0; x < 32; ++x) b.alpha(x, 0) = b.alpha(x, 7) = 0.5f;
  return b;
}

// A planar slope falling at angle_deg in the picture (image y down), with its field and lines.
struct Slope {
  GBuffer g;
  FallField field;
  FallLines lines;
};
inline Slope slope(double angle_deg) {
  Slope s;
  s.g = blank_gbuffer(200, 160);
  const float a = float(deg2rad(angle_deg));
  for (int y = 0; y < 160; ++y)
    for (int x = 0; x < 200; ++x) {
      s.g.gradient(x, y) = {std::cos(a), std::sin(a)};
      s.g.elevation(x, y) = -(std::cos(a) * x + std::sin(a) * y);
    }
  s.field = fall_field(s.g.gradient, s.g, s.g.classes, 0);
  FallLineOptions o;
  o.max_length[size_t(Class::rock)] = 70;
  s.lines = fall_lines(s.field, s.g.elevation, s.g, o);
  return s;
}

// A brush that is dense along its spine and fades across, so a stroke's direction shows.
inline Brush ridge_brush() {
  Brush b;
  b.alpha = Image<float>(32, 9, 0.0f);
  b.tone = Image<float>(32, 9, 1.0f);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 32; ++x) b.alpha(x, y) = float(std::pow(std::sin(kPi * (y + 0.5) / 9), 4));
  return b;
}

// A brush dark along one edge (its last two rows, tone 0.5; mean 7/8), and a straight white
// stroke 8 px wide on it, rows 16 .. 23.
inline Brush edged_brush() {
  Brush b;
  b.alpha = Image<float>(32, 8, 1.0f);
  b.tone = Image<float>(32, 8, 1.0f);
  for (int x = 0; x < 32; ++x) b.tone(x, 6) = b.tone(x, 7) = 0.5f;
  return b;
}
inline Stroke straight_stroke() {
  Stroke st;
  st.cls = Class::rock;
  for (int x = 10; x <= 50; ++x) st.path.push_back({float(x) + 0.5f, 20.0f});
  st.runs = {{0u, uint32_t(st.path.size())}};
  st.width = 8;
  st.color = Rgb{1, 1, 1};
  return st;
}

// Every tone, near and far, in light and shade, one colour.
inline Palette one_colour(Rgb c) {
  Palette p;
  for (auto& shade : p.c)
    for (auto& t : shade) t = {c, c};
  return p;
}

// Strokes of one width, each its origin's own tone, undarkened.
inline StrokeOptions plain_strokes(double width_px) {
  StrokeOptions o;
  o.widths_px = {width_px};
  o.darken_max = 0;
  o.tone_jitter = 0;
  return o;
}

}  // namespace panomap::test
