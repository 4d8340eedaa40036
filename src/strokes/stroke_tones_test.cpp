// How a stroke is shaded (§3.2, §4.3): its brush's tone across it (core and rim), the rim
// lifted on its lit side, the haze far away, and the low cast of Berann's snow.
#include <gtest/gtest.h>

#include "stroke_fixtures.h"
#include "strokes/painters.h"
#include "strokes/skeletal_strokes.h"

namespace panomap {
using namespace test;

// The painter shades a stroke by its brush's tone: a brush dark along one edge paints that
// edge darker than the core, in the stroke's own colour. And it covers by area: a straight
// stroke 8 px wide on pixel boundaries is opaque across its 8 rows and leaves the rest empty.
TEST(SkeletalStrokes, BrushToneGivesACoreAndAnEdge) {
  const Brush b = edged_brush();
  const Stroke st = straight_stroke();
  const Image<Rgba8> l = paint_strokes({st}, {b}, 64, 40);
  EXPECT_EQ(l(30, 18).r, 255);  // the core: the colour itself
  EXPECT_EQ(l(30, 18).a, 255);
  EXPECT_NEAR(l(30, 23).r, 128, 2);  // the last row: the dark edge (the normal is +y)
  EXPECT_LT(l(30, 22).r, 160);       // the row above: mostly edge (the tone is bilinear)
  EXPECT_EQ(l(30, 23).a, 255);
  EXPECT_EQ(l(30, 16).a, 255);
  EXPECT_EQ(l(30, 15).a, 0);
  EXPECT_EQ(l(30, 24).a, 0);
}

// A lit rim (§3.2 "highlights"): the dark edge on the side the stroke's lit_side names is
// lifted by |lit_side| times its depth below the core, here 1.8 x 0.5 above 0.5; on the other
// side (no rim in this brush) nothing changes, and the core keeps its tone.
TEST(SkeletalStrokes, LitRimIsLiftedAboveTheCoreOnItsSide) {
  Brush b = edged_brush();
  b.core_tone = core_tone_of(b);
  EXPECT_FLOAT_EQ(b.core_tone, 1);
  Stroke st = straight_stroke();  // along +x: its normal (-t.y, t.x) is +y, the dark edge's side
  st.color = Rgb{0.5f, 0.5f, 0.5f};
  const Image<Rgba8> dark = paint_strokes({st}, {b}, 64, 40);
  st.lit_side = 1.8f;
  const Image<Rgba8> lit = paint_strokes({st}, {b}, 64, 40);
  st.lit_side = -1.8f;
  const Image<Rgba8> other = paint_strokes({st}, {b}, 64, 40);
  EXPECT_NEAR(dark(30, 23).r, 64, 2);
  EXPECT_NEAR(lit(30, 23).r, 179, 2);  // (0.5 + 1.8 x 0.5) x 0.5
  EXPECT_NEAR(lit(30, 18).r, 128, 1);  // the core
  for (int y = 14; y < 26; ++y) {
    EXPECT_EQ(other(30, y).r, dark(30, y).r) << y;
    EXPECT_EQ(lit(30, y).a, dark(30, y).a) << y;  // the same coverage
  }
  // A lit rim's paint stops at white.
  st.color = Rgb{1, 1, 1};
  st.lit_side = 2;
  EXPECT_EQ(paint_strokes({st}, {b}, 64, 40)(30, 23).r, 255);
}

// The core tone a lit rim is lifted towards: the mean over the brush's opaque texels nearer
// its highest tone than its lowest.
TEST(SkeletalStrokes, CoreToneIsTheMeanOfTheLighterTexels) {
  Brush b = edged_brush();
  for (int x = 0; x < 32; ++x)
    for (int y = 0; y < 6; ++y) b.tone(x, y) = y % 2 ? 0.8f : 0.9f;  // a core of 0.85, rim 0.5
  EXPECT_NEAR(core_tone_of(b), 0.85, 1e-5);
  for (int x = 0; x < 32; ++x) b.alpha(x, 0) = b.alpha(x, 1) = 0.1f;  // faint: not counted
  EXPECT_NEAR(core_tone_of(b), 0.85, 1e-5);
  for (int x = 0; x < 32; ++x) b.tone(x, 2) = b.tone(x, 3) = 0.9f;
  EXPECT_NEAR(core_tone_of(b), (3 * 0.9 + 0.8) / 4, 1e-5);  // rows 2-5
  b.tone = Image<float>();
  EXPECT_FLOAT_EQ(core_tone_of(b), 1);
}

// A rimless stroke (too narrow for its rim to show) is painted in the brush's mean tone across
// its width, the same on every row; the same stroke with its rim has a dark edge.
TEST(SkeletalStrokes, RimlessStrokesTakeTheMeanToneAcross) {
  const Brush b = edged_brush();
  EXPECT_NEAR(b.tone_across(0.5f), 0.875f, 1e-6);
  Stroke st = straight_stroke();
  st.rimless = true;
  const Image<Rgba8> flat = paint_strokes({st}, {b}, 64, 40);
  for (int y = 16; y <= 23; ++y) EXPECT_NEAR(flat(30, y).r, 223, 1) << y;  // 0.875 x 255
  st.rimless = false;
  const Image<Rgba8> rimmed = paint_strokes({st}, {b}, 64, 40);
  EXPECT_LT(rimmed(30, 23).r, 140);
}

// Strokes take the base's aerial perspective, their brush's shading with them (§4.2): with
// full strength and no darkening, a far stroke is the haze colour in its core and in its
// rim, and a near one keeps its palette colour. (The rim faded with the core only in colour,
// not in value: far cliffs were drawn as dark outlines in the haze.)

TEST(SkeletalStrokes, FarStrokesFadeIntoTheHazeRimAndAll) {
  Slope s = slope(63);
  Image<uint8_t> tone(200, 160, kMedium);
  const Palette colors = one_colour(Rgb{0, 0, 1});
  const StrokeOptions o = plain_strokes(8);
  const Haze haze{{1.0, 0.0}, Rgb{1, 0, 0}};
  for (float d : {0.0f, 1.0f}) {
    const Image<float> d01(200, 160, d);
    const StrokeSet set =
        skeletal_strokes(Class::rock, s.lines, s.field, s.g, tone, d01, 1, colors, o, haze, 3);
    ASSERT_FALSE(set.strokes.empty());
    const Rgb want = d > 0 ? Rgb{1, 0, 0} : Rgb{0, 0, 1};
    for (const Stroke& st : set.strokes)
      for (float t : {1.0f, 0.5f}) {  // the core, and a rim at half its tone
        const Rgb c = painted(st, t);
        if (d > 0 || t == 1) {
          EXPECT_NEAR(std::abs(c.r - want.r) + std::abs(c.g - want.g) + std::abs(c.b - want.b), 0,
                      1e-5)
              << d << " " << t;
        }
      }
  }
  // The painter lays colour x tone + lift: the dark edge of a stroke all lift is no darker.
  Stroke st = straight_stroke();
  st.color = Rgb{0, 0, 0};
  st.lift = Rgb{1, 0, 0};
  const Image<Rgba8> l = paint_strokes({st}, {edged_brush()}, 64, 40);
  EXPECT_EQ(l(30, 18).r, 255);
  EXPECT_EQ(l(30, 23).r, 255);  // the edge row, tone 0.5
  EXPECT_EQ(l(30, 23).b, 0);
}

// Strokes narrower than rim_min_width_px are recorded rimless, the others not.
TEST(SkeletalStrokes, NarrowStrokesAreRecordedRimless) {
  Slope s = slope(63);
  Image<uint8_t> tone(200, 160, kMedium);
  Image<float> d01(200, 160, 0.0f);
  StrokeOptions o;
  o.widths_px = {2, 3};
  o.rim_min_width_px = 2.5;
  const StrokeSet l =
      skeletal_strokes(Class::rock, s.lines, s.field, s.g, tone, d01, 1, Palette{}, o, Haze{}, 1);
  ASSERT_FALSE(l.strokes.empty());
  int rimless = 0;
  for (const Stroke& st : l.strokes) {
    EXPECT_EQ(st.rimless, st.width < 2.5f) << st.width;
    rimless += st.rimless;
  }
  EXPECT_GT(rimless, 0);
  EXPECT_LT(rimless, int(l.strokes.size()));
}

// The painter works in row bands of 64: a stroke across a band's edge must paint as it does
// anywhere else. Crossing strokes, curved and overlapping, are painted, then the same strokes
// 16 rows lower (the band edges elsewhere on them): every pixel must match its shifted twin,
// up to the float rounding of the shifted positions (a sample lost at a band's edge would
// take a pixel's alpha down by far more).
TEST(SkeletalStrokes, RowBandsLeaveNoSeam) {
  std::vector<Stroke> strokes;
  for (int k = 0; k < 6; ++k) {
    Stroke st;
    st.id = uint64_t(k + 1);
    st.cls = Class::rock;
    // Mostly along the rows, waving across the band edges at rows 64 and 128, so that the
    // width, across, is what reaches over an edge.
    for (int i = 0; i < 120; ++i) {
      const float t = float(i);
      st.path.push_back(
          {30.0f + t * 1.1f + 0.37f,
           40.0f + 30.0f * float(k % 3) + 12.0f * std::sin(t / 9.0f + float(k)) + 0.21f});
    }
    st.runs = {{0u, 50u}, {60u, 120u}};
    st.width = 3.0f + 1.5f * float(k);
    st.opacity = 0.8f;
    st.color = Rgb{0.2f + 0.1f * float(k), 0.5f, 0.7f};
    strokes.push_back(st);
  }
  std::vector<Stroke> lower = strokes;
  for (Stroke& st : lower)
    for (Vec2& p : st.path) p.y += 16;
  const Image<Rgba8> a = paint_strokes(strokes, {ridge_brush()}, 200, 240);
  const Image<Rgba8> b = paint_strokes(lower, {ridge_brush()}, 200, 256);
  int painted = 0, worst = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 200; ++x) {
      const Rgba8 p = a(x, y), q = b(x, y + 16);
      painted += p.a > 0;
      for (int d : {p.r - q.r, p.g - q.g, p.b - q.b, p.a - q.a})
        worst = std::max(worst, std::abs(d));
    }
  EXPECT_GT(painted, 2000);
  EXPECT_LE(worst, 2);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 200; ++x) ASSERT_EQ(b(x, y).a, 0);
}

// Berann's snow is white high up and takes a cast low down, in light only (§3.2): each lit
// stroke is tinted by mix(white, low_cast, strength x lowness), lowness from its origin's
// height in the class's range; shade keeps its colours, and no heights means no cast.
TEST(SkeletalStrokes, LitStrokesLowDownTakeTheLowCast) {
  Slope s = slope(63);
  const Image<uint8_t> tone(200, 160, kMedium);
  const Image<float> d01(200, 160, 0.0f);
  const Palette colors = one_colour(Rgb{1, 1, 1});
  StrokeOptions o = plain_strokes(6);
  o.low_cast = {1, 0.5f, 0};
  o.low_cast_strength = 1;
  o.low_cast_span = 1;
  const Haze none{{0.0, 0.0}, Rgb{1, 1, 1}};
  const auto range = elevation_ranges(s.field, s.g.elevation)[size_t(Class::rock)];
  const Image<uint8_t> height = class_height(s.field, s.g.elevation, Class::rock, range);
  const StrokeSet lit = skeletal_strokes(Class::rock, s.lines, s.field, s.g, tone, d01, 1, colors,
                                         o, none, 3, &height);
  ASSERT_GT(lit.strokes.size(), 10u);
  float lowest = 1, highest = 0;
  for (const Stroke& st : lit.strokes) {
    const float low = 1.0f - float(height[st.id]) / 255;
    EXPECT_NEAR(st.color.r, 1.0f, 1e-5);
    EXPECT_NEAR(st.color.g, 1.0f - 0.5f * low, 1e-5);
    EXPECT_NEAR(st.color.b, 1.0f - low, 1e-5);
    lowest = std::min(lowest, st.color.b);
    highest = std::max(highest, st.color.b);
  }
  EXPECT_LT(lowest, 0.3f);  // the strokes span the range: warm low down, white high up
  EXPECT_GT(highest, 0.7f);
  for (const Stroke& st :
       skeletal_strokes(Class::rock, s.lines, s.field, s.g, tone, d01, 1, colors, o, none, 3)
           .strokes)
    EXPECT_NEAR(st.color.b, 1.0f, 1e-5);  // no heights, no cast
  for (size_t i = 0; i < s.g.flags.size(); ++i) s.g.flags[i] |= kShade;
  for (const Stroke& st : skeletal_strokes(Class::rock, s.lines, s.field, s.g, tone, d01, 1, colors,
                                           o, none, 3, &height)
                              .strokes)
    EXPECT_NEAR(st.color.b, 1.0f, 1e-5);  // in shade, none
}

// Which rim is lit follows the light in the picture: strokes running down a slope, the light
// from the left, light their left rim (the normal (-t.y, t.x) of a downward path is -x), from
// the right the other; a light along the strokes lights neither rim, nor does lit_rim 0, nor
// shade.
TEST(SkeletalStrokes, LitSideFacesTheLight) {
  Slope s = slope(90);
  Image<uint8_t> tone(200, 160, kMedium);
  Image<float> d01(200, 160, 0.0f);
  StrokeOptions o = plain_strokes(8);
  o.lit_rim = 0.8;
  auto strokes = [&](Vec2 light, const GBuffer& g) {
    return skeletal_strokes(Class::rock, s.lines, s.field, g, tone, d01, 1, Palette{}, o, Haze{}, 1,
                            nullptr, light)
        .strokes;
  };
  auto sides = [&](Vec2 light, const GBuffer& g) {
    std::vector<float> v;
    for (const Stroke& st : strokes(light, g)) v.push_back(st.lit_side);
    return v;
  };
  const std::vector<float> left = sides({-1, 0}, s.g), right = sides({1, 0}, s.g);
  ASSERT_GT(left.size(), 10u);
  for (float f : left) EXPECT_NEAR(f, 1.8f, 1e-4);
  for (float f : right) EXPECT_NEAR(f, -1.8f, 1e-4);
  for (float f : sides({0, -1}, s.g)) EXPECT_EQ(f, 0);
  GBuffer shade = s.g;
  for (size_t i = 0; i < shade.flags.size(); ++i) shade.flags[i] |= kShade;
  for (float f : sides({-1, 0}, shade)) EXPECT_EQ(f, 0);
  o.lit_rim = 0;
  for (float f : sides({-1, 0}, s.g)) EXPECT_EQ(f, 0);
  // Painted with a brush dark along both edges, each stroke's left rim is the light one.
  o.lit_rim = 0.8;
  Brush rims = edged_brush();
  for (int x = 0; x < 32; ++x) rims.tone(x, 0) = rims.tone(x, 1) = 0.5f;
  rims.core_tone = core_tone_of(rims);
  int n = 0;
  for (Stroke st : strokes({-1, 0}, s.g)) {
    if (st.path.size() < 20 || st.path.front().x < 10 || st.path.front().x > 190) continue;
    st.color = Rgb{0.5f, 0.5f, 0.5f};
    const Image<Rgba8> l = paint_strokes({st}, {rims}, 200, 160);
    const Vec2 p = st.path[st.path.size() / 2];  // its rims are 2 px wide, from 2 to 4 px out
    const int y = int(p.y);
    EXPECT_GT(l(int(p.x - 3), y).r, l(int(p.x + 3), y).r + 60) << p.x << " " << p.y;
    ++n;
  }
  EXPECT_GT(n, 3);
}

}  // namespace panomap
