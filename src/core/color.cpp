#include "core/color.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace panomap {

namespace {
constexpr double kXn = 0.95047, kZn = 1.08883;  // D65 white
double to_linear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
double to_encoded(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055;
}
double f_lab(double t) {
  return t > 216.0 / 24389 ? std::cbrt(t) : (24389.0 / 27 * t + 16) / 116;
}
double f_lab_inverse(double f) {
  return f * f * f > 216.0 / 24389 ? f * f * f : (116 * f - 16) * 27 / 24389;
}
}  // namespace

Lab to_lab(Rgb c) {
  const double r = to_linear(c.r), g = to_linear(c.g), b = to_linear(c.b);
  const double X = (0.4124 * r + 0.3576 * g + 0.1805 * b) / kXn;
  const double Y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
  const double Z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / kZn;
  const double fy = f_lab(Y);
  return {float(116 * fy - 16), float(500 * (f_lab(X) - fy)), float(200 * (fy - f_lab(Z)))};
}

Rgb from_lab(Lab c) {
  const double fy = (c.L + 16) / 116.0, fx = fy + c.a / 500.0, fz = fy - c.b / 200.0;
  const double X = f_lab_inverse(fx) * kXn, Y = f_lab_inverse(fy), Z = f_lab_inverse(fz) * kZn;
  const double r = 3.2406 * X - 1.5372 * Y - 0.4986 * Z;
  const double g = -0.9689 * X + 1.8758 * Y + 0.0415 * Z;
  const double b = 0.0557 * X - 0.2040 * Y + 1.0570 * Z;
  return {float(to_encoded(r)), float(to_encoded(g)), float(to_encoded(b))};
}

bool parse_hex_color(const std::string& text, Rgb& out) {
  if (text.size() != 7 || text[0] != '#') return false;
  unsigned v = 0;
  for (size_t i = 1; i < 7; ++i) {
    char c = text[i];
    unsigned d;
    if (c >= '0' && c <= '9')
      d = unsigned(c - '0');
    else if (c >= 'a' && c <= 'f')
      d = unsigned(c - 'a' + 10);
    else if (c >= 'A' && c <= 'F')
      d = unsigned(c - 'A' + 10);
    else
      return false;
    v = v * 16 + d;
  }
  out = {((v >> 16) & 255) / 255.0f, ((v >> 8) & 255) / 255.0f, (v & 255) / 255.0f};
  return true;
}

std::string to_hex(Rgb c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", to_u8(c.r), to_u8(c.g), to_u8(c.b));
  return buf;
}

}  // namespace panomap
