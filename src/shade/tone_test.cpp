#include "shade/tone.h"

#include <gtest/gtest.h>

#include "core/hash.h"
#include "synthetic.h"

namespace panomap {
using namespace test;

TEST(Tone, EachToneHoldsAThirdOfItsSet) {
  GBuffer g = blank_gbuffer(301, 157);
  for (size_t i = 0; i < g.flags.size(); ++i) {
    g.luminance[i] = hash_float(3, i);
    g.classes[i] = i % 3 ? Class::rock : Class::grass;
    if (i % 7 == 0) g.flags[i] |= kShade;
    if (i % 11 == 0) g.flags[i] = kSky;
  }
  ToneResult r = tone(g, g.classes);
  for (Class c : {Class::rock, Class::grass})
    for (int sh = 0; sh < 2; ++sh) {
      const ToneSetStats& st = r.stats.sets[size_t(c)][size_t(sh)];
      ASSERT_GT(st.count, 1000);
      int64_t counts[3] = {0, 0, 0};
      for (size_t i = 0; i < g.flags.size(); ++i)
        if (g.is_terrain(i) && g.classes[i] == c && g.in_shade(i) == bool(sh)) counts[r.tone[i]]++;
      for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(counts[k] * 3 - st.count), 3) << k;
      // Ordered: every light pixel is at least as bright as every medium pixel.
      float min_light = 2, max_medium = -1;
      for (size_t i = 0; i < g.flags.size(); ++i) {
        if (!g.is_terrain(i) || g.classes[i] != c || g.in_shade(i) != bool(sh)) continue;
        if (r.tone[i] == kLight) min_light = std::min(min_light, g.luminance[i]);
        if (r.tone[i] == kMedium) max_medium = std::max(max_medium, g.luminance[i]);
      }
      EXPECT_GE(min_light, max_medium);
    }
  for (size_t i = 0; i < g.flags.size(); ++i)
    if (!g.is_terrain(i)) {
      ASSERT_EQ(r.tone[i], kNoTone);
    }
}

TEST(Tone, EqualLuminancesSplitIntoContiguousRegions) {
  // A flat DEM: one luminance everywhere; distance grows with the row (far at the top).
  GBuffer g = blank_gbuffer(200, 150);
  for (int y = 0; y < 150; ++y)
    for (int x = 0; x < 200; ++x) g.distance(x, y) = 5000.0f - 10.0f * y + 0.001f * x;
  ToneResult r = tone(g, g.classes);
  // Each row is one tone, and tones change at most twice going down: three bands.
  int changes = 0;
  for (int y = 0; y < 150; ++y) {
    for (int x = 1; x < 200; ++x) ASSERT_EQ(r.tone(x, y), r.tone(0, y)) << "stripes in row " << y;
    if (y > 0 && r.tone(0, y) != r.tone(0, y - 1)) ++changes;
  }
  EXPECT_EQ(changes, 2);
  EXPECT_EQ(r.stats.sets[size_t(Class::rock)][0].fractions[0], 1.0 / 3);
}

}  // namespace panomap
