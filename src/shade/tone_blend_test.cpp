#include "shade/tone_blend.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/hash.h"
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

// The rule itself, pixel by pixel: along x, a pixel with another tone of its set (class and
// light/shade) within r takes the mean of its set's pixels within r; then along y the same,
// and also where the x pass blended. Each pass reads the picture as it was before it.
Image<RgbaF> blended_by_hand(const Image<RgbaF>& in, const GBuffer& g, const Image<uint8_t>& tone,
                             int r) {
  const int W = in.width(), H = in.height();
  auto set = [&](int x, int y) {
    const size_t i = in.index(x, y);
    return g.classes[i] == Class::water ? -1 : int(g.classes[i]) * 2 + (g.in_shade(i) ? 1 : 0);
  };
  Image<uint8_t> marked(W, H, 0);
  Image<RgbaF> cur = in;
  for (int pass = 0; pass < 2; ++pass) {
    const Image<RgbaF> before = cur;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const int s = set(x, y);
        if (s < 0) continue;
        bool other = pass == 1 && marked(x, y);
        Rgb sum{0, 0, 0};
        int n = 0;
        for (int d = -r; d <= r; ++d) {
          const int xx = pass == 0 ? x + d : x, yy = pass == 0 ? y : y + d;
          if (!in.contains(xx, yy) || set(xx, yy) != s) continue;
          sum = sum + before(xx, yy).c;
          ++n;
          other = other || tone(xx, yy) != tone(x, y) || (pass == 1 && marked(xx, yy));
        }
        if (!other) continue;
        cur(x, y).c = sum * (1.0f / float(n));
        if (pass == 0) marked(x, y) = 1;
      }
  }
  return cur;
}

TEST(ToneBlend, AMosaicOfSetsAndTonesBlendsAsTheRuleSays) {
  // Blocks of random class, light/shade and tone, with water among them (never blended), and
  // a colour per pixel: many sets in every line, windows across many boundaries.
  const int W = 120, H = 90, r = 3;
  GBuffer g = blank_gbuffer(W, H, Class::grass);
  Image<uint8_t> tone(W, H, kLight);
  Image<RgbaF> base(W, H);
  const Class classes[] = {Class::grass, Class::rock, Class::snow, Class::water};
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const uint64_t b = hash(7, uint64_t(x / 5 + 100 * (y / 4)));
      const size_t i = base.index(x, y);
      g.classes[i] = classes[b % 4];
      if ((b >> 8) & 1) g.flags[i] |= kShade;
      tone[i] = uint8_t((b >> 16) % 3);
      const uint64_t h = hash(11, i);
      base[i] = {{float(h % 256) / 255, float((h >> 8) % 256) / 255, float((h >> 16) % 256) / 255},
                 1};
    }
  const Image<RgbaF> want = blended_by_hand(base, g, tone, r);
  Image<RgbaF> got = base;
  soften_tone_edges(got, g, g.classes, tone, r);
  int changed = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    ASSERT_NEAR(got[i].c.r, want[i].c.r, 1e-5) << i;
    ASSERT_NEAR(got[i].c.g, want[i].c.g, 1e-5) << i;
    ASSERT_NEAR(got[i].c.b, want[i].c.b, 1e-5) << i;
    changed += got[i].c.r != base[i].c.r;
  }
  EXPECT_GT(changed, W * H / 8);  // a mosaic of boundaries
}

}  // namespace panomap
