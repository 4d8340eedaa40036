// Palettes that lean to the place's colours (issue 45): only hue and chroma move, by the
// strength and the image's weight, with the class's own light and shade offsets kept; and no
// imagery changes no pixel.
#include "shade/local_colour.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "shade/base_color.h"
#include "synthetic.h"

namespace panomap {
using namespace test;

namespace {

// A khaki palette: warm light tones, cool darker shade, greyer far off.
Palette khaki() {
  Palette p;
  const Rgb lit[3] = {{0.81f, 0.75f, 0.55f}, {0.70f, 0.64f, 0.45f}, {0.59f, 0.54f, 0.37f}};
  const Rgb shade[3] = {{0.50f, 0.48f, 0.45f}, {0.42f, 0.40f, 0.40f}, {0.34f, 0.33f, 0.34f}};
  for (int t = 0; t < 3; ++t) {
    p.c[0][size_t(t)] = {lit[t], mix(lit[t], Rgb{0.7f, 0.7f, 0.7f}, 0.5f)};
    p.c[1][size_t(t)] = {shade[t], mix(shade[t], Rgb{0.5f, 0.5f, 0.55f}, 0.5f)};
  }
  return p;
}

// Imagery whose every cell of `k` has the colour `c` at weight `a`.
LocalColours uniform(Class k, Rgb c, uint8_t a) {
  LocalColours l;
  l.cells = Image<Rgba8>(4, 4, to_rgba8(c, a / 255.0f));
  l.regional[size_t(k)] = c;
  l.samples[size_t(k)] = 16;
  return l;
}

double hue_gap(Rgb a, Rgb b) {
  const Lab x = to_lab(a), y = to_lab(b);
  double d = std::abs(std::atan2(x.b, x.a) - std::atan2(y.b, y.a));
  return std::min(d, 2 * M_PI - d);
}

}  // namespace

TEST(LocalColour, OnlyHueAndChromaMoveTowardsTheImage) {
  std::array<Palette, kClassCount> colors{};
  colors[size_t(Class::shrub)] = khaki();
  const Rgb red_soil{0.55f, 0.36f, 0.27f};
  std::array<float, kClassCount> shade_share{};
  shade_share[size_t(Class::shrub)] = 0.3f;
  GBuffer g = blank_gbuffer(4, 4, Class::shrub);
  g.local_colour = Image<Rgba8>(4, 4, to_rgba8(red_soil, 1));
  double last_gap = 10;
  for (float strength : {0.0f, 0.35f, 0.7f, 1.0f}) {
    const PaletteShift s =
        palette_shift(colors, colors, shade_share, uniform(Class::shrub, red_soil, 255), strength);
    const Rgb d = local_shift(s, g, 0, Class::shrub, 0.2f);
    EXPECT_NEAR(luminance(d), 0, 1e-6) << strength;  // the tones keep their lightness
    // Every colour of the palette moves by the same shift: light and shade keep their offset.
    const Rgb lit = colors[size_t(Class::shrub)].at(false, kLight, 0.2f) + d;
    const Rgb dark = colors[size_t(Class::shrub)].at(true, kDark, 0.2f) + d;
    EXPECT_NEAR(luminance(lit) - luminance(dark),
                luminance(colors[size_t(Class::shrub)].at(false, kLight, 0.2f)) -
                    luminance(colors[size_t(Class::shrub)].at(true, kDark, 0.2f)),
                1e-5);
    // The class's mean colour (light and shade as the picture shows them) turns to the
    // image's hue, further with more strength, and reaches it at full strength.
    const Rgb mean = s.any() ? s.base.at(Class::shrub, 0.2f) + d
                             : palette_means(colors, shade_share).at(Class::shrub, 0.2f);
    const double gap = hue_gap(mean, red_soil);
    EXPECT_LT(gap, last_gap) << strength;
    last_gap = gap;
    if (strength == 1.0f) {
      EXPECT_LT(gap, 0.03);
    }
  }
}

TEST(LocalColour, NoImageNoWeightOrAnUntakenClassShiftsNothing) {
  std::array<Palette, kClassCount> colors{};
  colors[size_t(Class::rock)] = khaki();
  const std::array<float, kClassCount> shade_share{};
  GBuffer g = blank_gbuffer(4, 4, Class::rock);
  const Rgb red{0.6f, 0.3f, 0.2f};
  EXPECT_FALSE(palette_shift(colors, colors, shade_share, LocalColours{}, 0.7).any());
  EXPECT_FALSE(palette_shift(colors, colors, shade_share, uniform(Class::rock, red, 255), 0).any());
  // Off the image (weight 0): the style's palette.
  g.local_colour = Image<Rgba8>(4, 4, to_rgba8(red, 0));
  const PaletteShift s =
      palette_shift(colors, colors, shade_share, uniform(Class::rock, red, 255), 0.7);
  EXPECT_EQ(local_shift(s, g, 0, Class::rock, 0), Rgb{});
  // A class the image gave no colour (snow, water) keeps its palette at full weight too.
  g.local_colour = Image<Rgba8>(4, 4, to_rgba8(red, 1));
  EXPECT_EQ(local_shift(s, g, 0, Class::snow, 0), Rgb{});
  // Half the weight, half the shift.
  const Rgb full = local_shift(s, g, 0, Class::rock, 0);
  g.local_colour = Image<Rgba8>(4, 4, Rgba8{to_u8(red.r), to_u8(red.g), to_u8(red.b), 128});
  const Rgb half = local_shift(s, g, 0, Class::rock, 0);
  EXPECT_NEAR(half.r, full.r * 128 / 255, 1e-3);
  EXPECT_NEAR(half.b, full.b * 128 / 255, 1e-3);
}

TEST(LocalColour, ASmoothedClassTakesItsOwnRegionalColourNotItsNeighbours) {
  std::array<Palette, kClassCount> colors{};
  colors[size_t(Class::rock)] = khaki();
  colors[size_t(Class::grass)] = khaki();
  LocalColours img = uniform(Class::rock, {0.6f, 0.3f, 0.2f}, 255);
  img.regional[size_t(Class::grass)] = {0.3f, 0.6f, 0.3f};
  img.samples[size_t(Class::grass)] = 16;
  const PaletteShift s = palette_shift(colors, colors, {}, img, 1);
  // The pixel's nearest vertex is rock (its local colour red), but smoothing made it grass.
  GBuffer g = blank_gbuffer(1, 1, Class::rock);
  g.local_colour = Image<Rgba8>(1, 1, to_rgba8({0.6f, 0.3f, 0.2f}, 1));
  const Rgb grass =
      colors[size_t(Class::grass)].at(false, kMedium, 0) + local_shift(s, g, 0, Class::grass, 0);
  EXPECT_LT(to_lab(grass).a, -5);  // green, as the image's grass
  const Rgb rock =
      colors[size_t(Class::rock)].at(false, kMedium, 0) + local_shift(s, g, 0, Class::rock, 0);
  EXPECT_GT(to_lab(rock).a, 10);  // red, as the image's rock here
}

TEST(LocalColour, WithoutImageryTheBaseIsUnchangedAndWithItItsLightnessIsKept) {
  GBuffer g = blank_gbuffer(16, 8, Class::shrub);
  for (int x = 0; x < 16; ++x)
    for (int y = 0; y < 8; ++y) g.distance(x, y) = 1000.0f + 50.0f * x;
  Image<Class> classes(16, 8, Class::shrub);
  Image<uint8_t> tone(16, 8, kMedium);
  const Image<float> d01 = normalised_distance(g);
  BaseOptions o;
  o.colors[size_t(Class::shrub)] = khaki();
  const Image<Rgba8> plain = base_color(g, classes, tone, d01, o);
  const Image<Rgba8> unshifted = base_color(g, classes, tone, d01, o, PaletteShift{});
  EXPECT_TRUE(std::equal(plain.pixels().begin(), plain.pixels().end(), unshifted.pixels().begin()));
  g.local_colour = Image<Rgba8>(16, 8, to_rgba8({0.55f, 0.36f, 0.27f}, 1));
  const PaletteShift s =
      palette_shift(o.colors, o.colors, {}, uniform(Class::shrub, {0.55f, 0.36f, 0.27f}, 255), 0.7);
  const Image<Rgba8> leaning = base_color(g, classes, tone, d01, o, s);
  for (int x = 0; x < 16; ++x) {
    const Rgb a = to_rgb(plain(x, 4)), b = to_rgb(leaning(x, 4));
    EXPECT_NEAR(luminance(a), luminance(b), 2.0f / 255) << x;
    EXPECT_LT(hue_gap(b, {0.55f, 0.36f, 0.27f}), hue_gap(a, {0.55f, 0.36f, 0.27f})) << x;
  }
}

}  // namespace panomap
