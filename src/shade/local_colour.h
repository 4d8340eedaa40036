// Palettes that lean towards the colours of the place (issue 45, design notes §8): each
// class's palette shifted, pixel by pixel, towards the image's local colour of that class.
// Only hue and chroma move: the shift has no luminance, so the tones keep their lightness
// steps, light and shade their warm and cool offsets, and the tone equalisation its thirds.
// The class's stroke and tree palette leans the same way, so the strokes stay the painter's
// marks, in the place's colours.
#pragma once
#include <array>

#include "render/gbuffer.h"
#include "shade/palette.h"
#include "terrain/terrain.h"

namespace panomap {

// A palette's own colour, near and far, as the picture shows the class: the mean of its light
// and its shade colours, weighted by the class's share of pixels in shade (PictureStats). The
// class's mean colour then becomes the image's, while its light stays warmer and its shade
// cooler. (A palette's far colours are already greyer: the painter's own aerial perspective.)
struct PaletteMeans {
  std::array<Rgb, kClassCount> near{}, far{};
  Rgb at(Class k, float t01) const { return mix(near[size_t(k)], far[size_t(k)], t01); }
};
PaletteMeans palette_means(const std::array<Palette, kClassCount>& colors,
                           const std::array<float, kClassCount>& shade_share);

enum class PaletteOf { base, strokes };

struct PaletteShift {
  PaletteMeans base, strokes;               // colors.* and strokes.*
  std::array<Rgb, kClassCount> regional{};  // the image's colour of the class over the image
  std::array<bool, kClassCount> known{};    // the image gave the class a colour
  float strength = 0;                       // imagery.strength; 0: no imagery
  bool any() const { return strength > 0; }
};

// The shift of the base and stroke palettes towards `imagery` (empty imagery or strength 0:
// none).
PaletteShift palette_shift(const std::array<Palette, kClassCount>& base,
                           const std::array<Palette, kClassCount>& strokes,
                           const std::array<float, kClassCount>& shade_share,
                           const LocalColours& imagery, double strength);

// Class k's shift at G-buffer pixel i, at normalised distance t01, to add to any colour of its
// palette there before the aerial perspective: strength x the image's weight there x (local
// colour - the palette's mean at that distance), less its luminance. Where the pixel's
// smoothed class is not its nearest vertex's, the class's regional colour stands in for the
// local one.
inline Rgb local_shift(const PaletteShift& s, const GBuffer& g, size_t i, Class k, float t01,
                       PaletteOf of = PaletteOf::base) {
  const size_t c = size_t(k);
  if (!s.any() || !s.known[c] || g.local_colour.empty()) return {};
  const Rgba8 here = g.local_colour[i];
  const Rgb local = g.classes[i] == k ? to_rgb(here) : s.regional[c];
  const PaletteMeans& m = of == PaletteOf::base ? s.base : s.strokes;
  // In the painting's own (sRGB-encoded) space, less the luminance: as close to moving a*
  // and b* alone as CIELAB would be, for a tenth of the cost per pixel.
  const Rgb d = (local - m.at(k, t01)) * (s.strength * float(here.a) / 255.0f);
  const float l = luminance(d);
  return d - Rgb{l, l, l};
}

// The same shift as it shows after the aerial perspective (which is affine in the colour, so
// the shifted colour's aerial is the colour's plus this).
inline Rgb hazed_local_shift(const PaletteShift& s, const GBuffer& g, size_t i, Class k, float t01,
                             const Haze& haze, PaletteOf of) {
  const Rgb d = local_shift(s, g, i, k, t01, of);
  if (d == Rgb{}) return d;
  return aerial_split(d, t01, haze).color;
}

// The image's local colour of each class as the picture shows it: the CIELAB mean of
// g.local_colour over the class's pixels (those whose nearest vertex is of the class too; half
// a million of them at most, evenly spread), with their count; what --stats sets against the
// painting's own colours.
struct ClassColours {
  std::array<Lab, kClassCount> mean{};
  std::array<int64_t, kClassCount> pixels{};
};
ClassColours image_colours_in_view(const GBuffer& g, const Image<Class>& classes);

// The base palette's near mean as class k takes it at full weight with the image's regional
// colour (--stats).
Rgb shifted_mid(const PaletteShift& s, Class k);

}  // namespace panomap
