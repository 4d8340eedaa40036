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
  ToneStats stats;      // of this G-buffer's pixels
};
// Pixels are ranked brightest first: luminance descending, then ray distance ascending, then
// picture index (the order below). A cut is the key of the first pixel of the next tone.
struct ToneKey {
  float luminance = 0, distance = 0;
  uint64_t index = 0;
  bool before(const ToneKey& o) const {
    if (luminance != o.luminance) return luminance > o.luminance;
    if (distance != o.distance) return distance < o.distance;
    return index < o.index;
  }
};
// The two cuts (light|medium, medium|dark) per class and light/shade set: what the tones of a
// picture depend on beyond each pixel, so tiles share them (issue 18).
struct ToneCuts {
  std::array<std::array<std::array<ToneKey, 2>, 2>, kClassCount> cuts{};  // [class][shade]
};

// Equal luminances cannot be split by value, so ties at a threshold are broken by a spatially
// smooth second key, the ray distance (nearer first), then by pixel index: a flat DEM gets
// clean contours, never noise or stripes (notes A8). A 4096-bin histogram finds the two
// boundary bins; only their members are sorted.
// classes: the smoothed classes (the G-buffer holds the raw ones).
ToneCuts tone_cuts(const GBuffer& g, const Image<Class>& classes);
// The tone of one point of a set (a class, in light or shade) from the cuts.
inline uint8_t tone_of(const ToneCuts& cuts, Class cls, bool shade, const ToneKey& key) {
  const auto& c = cuts.cuts[size_t(cls)][shade ? 1 : 0];
  return key.before(c[0]) ? kLight : key.before(c[1]) ? kMedium : kDark;
}
// Each pixel's tone from the cuts: exact thirds when the cuts come from the same G-buffer.
ToneResult tone(const GBuffer& g, const Image<Class>& classes, const ToneCuts& cuts);
inline ToneResult tone(const GBuffer& g, const Image<Class>& classes) {
  return tone(g, classes, tone_cuts(g, classes));
}
// The sets' counts and shares over the pixels of `own` (G-buffer pixels): a tile's own, which
// tiles add up to the picture's (issue 18).
ToneStats tone_stats(const GBuffer& g, const Image<Class>& classes, const Image<uint8_t>& tone,
                     PixelWindow own);
// Adds another region's counts; shares weighted by count.
ToneStats& operator+=(ToneStats& a, const ToneStats& b);

}  // namespace panomap
