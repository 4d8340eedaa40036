#include "shade/tone_blend.h"

#include <gtest/gtest.h>

#include <cmath>

#include "shade/palette.h"
#include "synthetic.h"

namespace panomap {
using namespace test;

namespace {

// Grass, light tone on the left half and dark on the right (a step of 100 in red), rock in the
// bottom rows with the grass's dark colour; the right quarter of the grass is in shade.
struct Field {
  GBuffer g = blank_gbuffer(80, 40, Class::grass);
  Image<uint8_t> tone = Image<uint8_t>(80, 40, kLight);
  Image<Rgba8> base = Image<Rgba8>(80, 40, Rgba8{200, 100, 50, 255});
  Field() {
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 80; ++x) {
        if (x >= 40) {
          tone(x, y) = kDark;
          base(x, y).r = 100;
        }
        if (y >= 30) {
          g.classes(x, y) = Class::rock;
          tone(x, y) = kMedium;
          base(x, y).r = 100;
        }
        if (x >= 60) g.flags(x, y) |= kShade;
      }
  }
};

}  // namespace

TEST(ToneBlend, ZeroRadiusIsThePapersHardBins) {
  Field f;
  Image<Rgba8> b = f.base;
  soften_tone_edges(b, f.g, f.g.classes, f.tone, 0);
  EXPECT_EQ(b, f.base);
}

TEST(ToneBlend, ATonesBoundaryBecomesARampAndNothingElseChanges) {
  Field f;
  Image<Rgba8> b = f.base;
  soften_tone_edges(b, f.g, f.g.classes, f.tone, 4);
  const int y = 10;
  // A linear ramp 2r + 1 = 9 pixels wide, centred on the boundary, monotone, no step above
  // the full step over the ramp's width (rounded).
  for (int x = 0; x < 35; ++x) EXPECT_EQ(b(x, y).r, 200) << x;
  for (int x = 45; x < 60; ++x) EXPECT_EQ(b(x, y).r, 100) << x;
  for (int x = 35; x < 45; ++x) {
    EXPECT_LE(b(x + 1, y).r, b(x, y).r) << x;
    EXPECT_LE(b(x, y).r - b(x + 1, y).r, 100 / 9 + 1) << x;
  }
  EXPECT_NEAR(b(39, y).r, 156, 1);  // 5 light + 4 dark of 9
  // The other channels, the same in both tones, are untouched.
  for (int x = 0; x < 80; ++x) EXPECT_EQ(b(x, y).g, 100);
  // Rock below, of one tone, takes nothing from the grass: classes never mix.
  for (int x = 0; x < 80; ++x)
    for (int yy = 30; yy < 40; ++yy) ASSERT_EQ(b(x, yy), f.base(x, yy)) << x << " " << yy;
  // Light and shade of one tone meet at x = 60: that edge is the form and stays sharp.
  EXPECT_EQ(b(59, y).r, 100);
  EXPECT_EQ(b(60, y).r, 100);
}

TEST(ToneBlend, ExactAndEightBitAgree) {
  Field f;
  Image<RgbaF> e(80, 40);
  for (size_t i = 0; i < e.size(); ++i) e[i] = to_rgbaf(f.base[i]);
  Image<Rgba8> b = f.base;
  soften_tone_edges(b, f.g, f.g.classes, f.tone, 3);
  soften_tone_edges(e, f.g, f.g.classes, f.tone, 3);
  for (size_t i = 0; i < e.size(); ++i) ASSERT_NEAR(e[i].c.r * 255, b[i].r, 0.51) << i;
}

}  // namespace panomap
