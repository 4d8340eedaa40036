// Tonal segmentation (paper §4.2, principle 8): per class and per light/shade set, three-bin
// histogram equalisation of luminance into light, medium and dark, a third each.
#pragma once
#include <array>
#include <cstdint>

#include "render/gbuffer.h"
#include "shade/palette.h"

namespace panomap {

struct ToneSetStats {
  int64_t count = 0;
  std::array<double, 3> fractions{0, 0, 0};  // light, medium, dark
};
struct ToneStats {
  // [class][0 = light, 1 = shade]
  std::array<std::array<ToneSetStats, 2>, kClassCount> sets{};
};

struct ToneResult {
  Image<uint8_t> tone;  // Tone per pixel; kNoTone for sky
  ToneStats stats;
};

// Equal luminances cannot be split by value, so ties at a threshold are broken by a spatially
// smooth second key, the ray distance (nearer first), then by pixel index: a flat DEM gets
// clean contours, never noise or stripes (notes A8). A 4096-bin histogram finds the two
// boundary bins; only their members are sorted.
// classes: the smoothed classes (the G-buffer holds the raw ones).
ToneResult tone(const GBuffer& g, const Image<Class>& classes);

}  // namespace panomap
