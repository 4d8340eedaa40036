#include "shade/local_colour.h"

#include <algorithm>

namespace panomap {

PaletteMeans palette_means(const std::array<Palette, kClassCount>& colors,
                           const std::array<float, kClassCount>& shade_share) {
  PaletteMeans m;
  for (size_t k = 0; k < size_t(kClassCount); ++k)
    for (int shade = 0; shade < 2; ++shade) {
      const float w = (shade ? shade_share[k] : 1 - shade_share[k]) / 3;
      for (int tone = 0; tone < 3; ++tone) {
        m.near[k] = m.near[k] + colors[k].at(shade == 1, tone, 0) * w;
        m.far[k] = m.far[k] + colors[k].at(shade == 1, tone, 1) * w;
      }
    }
  return m;
}

PaletteShift palette_shift(const std::array<Palette, kClassCount>& base,
                           const std::array<Palette, kClassCount>& strokes,
                           const std::array<float, kClassCount>& shade_share,
                           const LocalColours& imagery, double strength) {
  PaletteShift s;
  if (imagery.empty() || strength <= 0) return s;
  s.strength = float(strength);
  s.base = palette_means(base, shade_share);
  s.strokes = palette_means(strokes, shade_share);
  s.regional = imagery.regional;
  for (size_t k = 0; k < size_t(kClassCount); ++k) s.known[k] = imagery.samples[k] > 0;
  return s;
}

ClassColours image_colours_in_view(const GBuffer& g, const Image<Class>& classes) {
  ClassColours out;
  if (g.local_colour.empty()) return out;
  std::array<std::array<double, 3>, kClassCount> sum{};
  // Half a million pixels at most, evenly spread: CIELAB per pixel of a poster would cost a
  // second for a report's figure.
  const size_t stride = std::max<size_t>(1, classes.size() / 500000);
  for (size_t i = 0; i < classes.size(); i += stride) {
    const Class k = classes[i];
    if (!g.is_terrain(i) || g.classes[i] != k || g.local_colour[i].a == 0) continue;
    const Lab l = to_lab(to_rgb(g.local_colour[i]));
    auto& s = sum[size_t(k)];
    s[0] += l.L, s[1] += l.a, s[2] += l.b;
    ++out.pixels[size_t(k)];
  }
  for (size_t k = 0; k < size_t(kClassCount); ++k)
    if (const double n = double(out.pixels[k]); n > 0)
      out.mean[k] = {float(sum[k][0] / n), float(sum[k][1] / n), float(sum[k][2] / n)};
  return out;
}

Rgb shifted_mid(const PaletteShift& s, Class k) {
  const size_t c = size_t(k);
  if (!s.any() || !s.known[c]) return s.base.near[c];
  const Rgb d = (s.regional[c] - s.base.near[c]) * s.strength;
  const float l = luminance(d);
  return s.base.near[c] + d - Rgb{l, l, l};
}

}  // namespace panomap
