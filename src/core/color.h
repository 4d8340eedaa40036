// Linear-ish RGB colours in [0, 1] as used by the style files (sRGB-encoded values; the
// painting is composed in that space, as a painter mixes pigments, not light).
#pragma once
#include <array>
#include <cstdint>
#include <string>

#include "core/vec.h"

namespace panomap {

struct Rgb {
  float r = 0, g = 0, b = 0;
  Rgb operator+(Rgb o) const { return {r + o.r, g + o.g, b + o.b}; }
  Rgb operator-(Rgb o) const { return {r - o.r, g - o.g, b - o.b}; }
  Rgb operator*(float s) const { return {r * s, g * s, b * s}; }
  bool operator==(const Rgb&) const = default;
};
inline float luminance(Rgb c) {
  return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}
inline Rgb mix(Rgb a, Rgb b, float t) {
  return a + (b - a) * t;
}

// Straight (not premultiplied) alpha, 8 bits: the layer format, 4 B/px.
struct Rgba8 {
  uint8_t r = 0, g = 0, b = 0, a = 0;
  bool operator==(const Rgba8&) const = default;
};

inline uint8_t to_u8(float v) {
  return uint8_t(clamp01(v) * 255.0f + 0.5f);
}
inline Rgba8 to_rgba8(Rgb c, float a) {
  return {to_u8(c.r), to_u8(c.g), to_u8(c.b), to_u8(a)};
}
inline Rgb to_rgb(Rgba8 p) {
  return {p.r / 255.0f, p.g / 255.0f, p.b / 255.0f};
}

// A straight-alpha colour in float, for blending without 8-bit rounding in between.
struct RgbaF {
  Rgb c;
  float a = 0;
};
inline RgbaF to_rgbaf(Rgba8 p) {
  return {to_rgb(p), p.a / 255.0f};
}

// 16 bits a channel, opaque: the TIFF painting, with levels between the 8-bit steps.
struct Rgb16 {
  uint16_t r = 0, g = 0, b = 0;
};
inline uint16_t to_u16(float v) {
  return uint16_t(clamp01(v) * 65535.0f + 0.5f);
}
inline Rgb16 to_rgb16(Rgb c) {
  return {to_u16(c.r), to_u16(c.g), to_u16(c.b)};
}

// Porter-Duff "over" with straight alpha (paper §4.4): the one blend every brush, stroke,
// stamp and layer composite uses.
inline RgbaF over(RgbaF top, RgbaF bottom) {
  const float oa = top.a + bottom.a * (1 - top.a);
  if (oa <= 0) return {};
  return {(top.c * top.a + bottom.c * (bottom.a * (1 - top.a))) * (1.0f / oa), oa};
}

// Paints colour c with coverage a over the 8-bit pixel d.
inline void paint_over(Rgba8& d, Rgb c, float a) {
  const RgbaF o = over({c, a}, to_rgbaf(d));
  if (o.a > 0) d = to_rgba8(o.c, o.a);
}

// CIELAB (D65) of an sRGB-encoded colour, and back (clamped into the sRGB gamut): the space in
// which an image's local colour is measured and a palette's hue and chroma are compared.
struct Lab {
  float L = 0, a = 0, b = 0;
};
Lab to_lab(Rgb c);
Rgb from_lab(Lab c);

// "#rrggbb" -> Rgb; returns false when the text is not of that form.
bool parse_hex_color(const std::string& text, Rgb& out);
std::string to_hex(Rgb c);

}  // namespace panomap
