#include "shade/base_color.h"

#include <gtest/gtest.h>

#include "compose/composite.h"
#include "synthetic.h"

namespace panomap {
using namespace test;

namespace {
Palette two_tone() {
  Palette p;
  for (int s = 0; s < 2; ++s)
    for (int t = 0; t < 3; ++t) {
      p.c[size_t(s)][size_t(t)][0] = Rgb{1, 0, 0} * (1.0f - 0.2f * t - 0.3f * s);
      p.c[size_t(s)][size_t(t)][1] = Rgb{0, 0, 1} * (1.0f - 0.2f * t - 0.3f * s);
    }
  return p;
}
}  // namespace

TEST(BaseColor, LookupAndDistanceBlendAtBothEnds) {
  Palette p = two_tone();
  EXPECT_EQ(p.at(false, kLight, 0), (Rgb{1, 0, 0}));
  EXPECT_EQ(p.at(false, kLight, 1), (Rgb{0, 0, 1}));
  Rgb mid = p.at(true, kDark, 0.5f);
  EXPECT_NEAR(mid.r, 0.5f * 0.3f, 1e-6);
  EXPECT_NEAR(mid.b, 0.5f * 0.3f, 1e-6);
  // Next darker by luminance among the six: medium in light (0.8) -> light in shade (0.7);
  // the darkest goes to itself x 0.8.
  EXPECT_NEAR(luminance(p.next_darker(false, kMedium, 0)), luminance(p.at(true, kLight, 0)), 1e-6);
  const Rgb darkest = p.at(true, kDark, 0);
  EXPECT_NEAR(luminance(p.next_darker(true, kDark, 0)), 0.8f * luminance(darkest), 1e-6);

  GBuffer g = blank_gbuffer(10, 1);
  for (int x = 0; x < 10; ++x) g.distance(x, 0) = 1000.0f + 100.0f * x;
  Image<float> d01 = normalised_distance(g);
  EXPECT_NEAR(d01(0, 0), 0, 1e-6);
  EXPECT_NEAR(d01(9, 0), 1, 1e-6);
  BaseOptions o;
  o.aerial.strength = 0;
  o.aerial.desaturation = 0;
  o.aerial.horizon_strength = 0;
  o.colors[size_t(Class::rock)] = p;
  Image<uint8_t> tone(10, 1, kLight);
  Image<Rgba8> base = base_color(g, g.classes, tone, d01, o);
  EXPECT_EQ(base(0, 0), (Rgba8{255, 0, 0, 255}));
  EXPECT_EQ(base(9, 0), (Rgba8{0, 0, 255, 255}));
}

// Open woodland (issue 40): a forest pixel under a canopy cover of c % takes c % of the
// forest's colour and the rest from the open ground's; without a cover it is all forest.
TEST(BaseColor, OpenForestShowsTheOpenGroundInTheShareLeftOpen) {
  GBuffer g = blank_gbuffer(3, 1);
  for (int x = 0; x < 3; ++x) g.classes(x, 0) = Class::evergreen;
  BaseOptions o;
  o.aerial.strength = o.aerial.desaturation = o.aerial.horizon_strength = 0;
  Palette forest, shrub;
  for (auto& shade : forest.c)
    for (auto& tone : shade) tone = {Rgb{0, 0.4f, 0}, Rgb{0, 0.4f, 0}};
  for (auto& shade : shrub.c)
    for (auto& tone : shade) tone = {Rgb{0.8f, 0.6f, 0.2f}, Rgb{0.8f, 0.6f, 0.2f}};
  o.colors[size_t(Class::evergreen)] = forest;
  o.colors[size_t(Class::shrub)] = shrub;
  o.open_ground = Class::shrub;
  const Image<uint8_t> tone(3, 1, kMedium);
  const Image<float> d01(3, 1, 0.0f);
  const Image<Rgba8> dense = base_color(g, g.classes, tone, d01, o);
  g.tree_cover = Image<uint8_t>(3, 1, 100);
  g.tree_cover(1, 0) = 25;
  g.tree_cover(2, 0) = 0;
  const Image<Rgba8> open = base_color(g, g.classes, tone, d01, o);
  EXPECT_EQ(open(0, 0), dense(0, 0));  // full cover: the forest's own colour
  EXPECT_EQ(open(2, 0), to_rgba8(Rgb{0.8f, 0.6f, 0.2f}, 1.0f));  // no trees: the ground
  EXPECT_EQ(open(1, 0), to_rgba8(mix(Rgb{0.8f, 0.6f, 0.2f}, Rgb{0, 0.4f, 0}, 0.25f), 1.0f));
}

TEST(BaseColor, AerialPerspectiveMonotoneInDistance) {
  AerialOptions a;
  const Rgb haze{0.85f, 0.88f, 0.92f};
  const Rgb c{0.3f, 0.5f, 0.1f};
  auto dist = [&](Rgb x) {
    return std::abs(x.r - haze.r) + std::abs(x.g - haze.g) + std::abs(x.b - haze.b);
  };
  auto sat = [](Rgb x) { return std::max({x.r, x.g, x.b}) - std::min({x.r, x.g, x.b}); };
  double prev_d = 1e9, prev_s = 1e9;
  for (float t = 0; t <= 1.0f; t += 0.05f) {
    Rgb v = aerial(c, t, a, haze);
    EXPECT_LE(dist(v), prev_d + 1e-6);
    EXPECT_LE(sat(v), prev_s + 1e-6);
    prev_d = dist(v);
    prev_s = sat(v);
  }
}

// The horizon haze leaves the near part of the depth range alone and takes the far end most of
// the way to the haze colour, value and contrast alike: two colours far apart near are close
// far.
TEST(BaseColor, HorizonHazeFadesOnlyTheFarEnd) {
  AerialOptions a, plain;
  plain.horizon_strength = 0;
  const Rgb haze{0.85f, 0.88f, 0.92f}, dark{0.1f, 0.2f, 0.05f}, light{0.6f, 0.7f, 0.4f};
  for (float t : {0.0f, 0.3f, float(a.horizon_start)}) {
    const Rgb v = aerial(dark, t, a, haze), w = aerial(dark, t, plain, haze);
    EXPECT_FLOAT_EQ(v.r, w.r);
    EXPECT_FLOAT_EQ(v.g, w.g);
  }
  const Rgb fd = aerial(dark, 1, a, haze), fl = aerial(light, 1, a, haze);
  const Rgb nd = aerial(dark, 0, a, haze), nl = aerial(light, 0, a, haze);
  EXPECT_LT(std::abs(luminance(fl) - luminance(fd)),
            0.3f * std::abs(luminance(nl) - luminance(nd)));
  EXPECT_LT(std::abs(fd.b - haze.b), 0.3f * std::abs(nd.b - haze.b));
}

TEST(BaseColor, SkyFillsExactlyThePixelsWithNoTerrain) {
  GBuffer g = blank_gbuffer(50, 40);
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 50; ++x) g.flags(x, y) = kSky;
  Camera cam;
  cam.width = 50;
  cam.height = 40;
  cam.forward = {0, 1, 0};
  cam.right = {1, 0, 0};
  cam.up = {0, 0, 1};
  cam.focal_px = 40;
  cam.cx = 25;
  cam.cy = 20;
  Image<Rgba8> s = sky(cam, SkyOptions{}, horizon_row(skyline(g)), beyond_terrain(g, 12));
  EXPECT_EQ(horizon_row(skyline(g)), 12);
  EXPECT_NE(s(0, 0), s(0, 11));  // a gradient, zenith at the top
  Image<uint8_t> tone(50, 40, kMedium);
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 50; ++x) tone(x, y) = kNoTone;
  Image<Rgba8> base = base_color(g, g.classes, tone, normalised_distance(g), BaseOptions{});
  Image<Rgba8> out = composite({&s, &base});
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 50; ++x) {
      bool sky_px = y < 12;
      EXPECT_EQ(base(x, y).a, sky_px ? 0 : 255);
      if (sky_px)
        EXPECT_EQ(out(x, y), s(x, y));
      else
        EXPECT_EQ(out(x, y), base(x, y));
    }
}

TEST(Silhouettes, OnARidgeInFrontOfAFartherRidgeOnly) {
  // Near ridge in the lower half (1000 m), a far slope behind it (5000 m).
  GBuffer g = blank_gbuffer(60, 60);
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 60; ++x) g.distance(x, y) = y >= 30 ? 1000.0f + y : 5000.0f + y;
  SilhouetteOptions o;
  Image<float> s = silhouettes(g, o, 4);
  int on = 0;
  for (int x = 0; x < 60; ++x) on += s(x, 29) > 0.5f;  // far side, just above the crest
  EXPECT_EQ(on, 60);
  EXPECT_EQ(s(30, 45), 0.0f);
  EXPECT_EQ(s(30, 5), 0.0f);
  // A single continuous slope: none anywhere.
  GBuffer slope = blank_gbuffer(60, 60);
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 60; ++x) slope.distance(x, y) = 1000.0f + 3.0f * (60 - y);
  Image<float> none = silhouettes(slope, o, 4);
  for (size_t i = 0; i < none.size(); ++i) ASSERT_EQ(none[i], 0.0f);
  o.mode = SilhouetteMode::line;
  Image<float> line = silhouettes(g, o, 4);
  EXPECT_GT(line(30, 30), 0.5f);  // the near crest
}

}  // namespace panomap
