#include "strokes/skeletal_strokes.h"
#include "strokes/painters.h"

#include <gtest/gtest.h>

#include <map>

#include "synthetic.h"

namespace panomap {
using namespace test;

namespace {

Brush solid_brush() {
  Brush b;
  b.alpha = Image<float>(32, 8, 1.0f);
  b.tone = Image<float>(32, 8, 1.0f);
  for (int x = 0; x < 32; ++x) b.alpha(x, 0) = b.alpha(x, 7) = 0.5f;
  return b;
}

// Dominant orientation (degrees, image y down, in [0, 180)) of the features in an alpha map,
// from its structure tensor: features run across the dominant gradient.
double orientation(const Image<Rgba8>& layer) {
  double jxx = 0, jxy = 0, jyy = 0;
  for (int y = 1; y + 1 < layer.height(); ++y)
    for (int x = 1; x + 1 < layer.width(); ++x) {
      double gx = (layer(x + 1, y).a - layer(x - 1, y).a) / 2.0;
      double gy = (layer(x, y + 1).a - layer(x, y - 1).a) / 2.0;
      jxx += gx * gx;
      jxy += gx * gy;
      jyy += gy * gy;
    }
  double grad = 0.5 * std::atan2(2 * jxy, jxx - jyy);
  double o = rad2deg(grad) + 90;
  while (o < 0) o += 180;
  while (o >= 180) o -= 180;
  return o;
}

struct Slope {
  GBuffer g;
  FallField field;
  FallLines lines;
};
Slope slope(double angle_deg) {
  Slope s;
  s.g = blank_gbuffer(200, 160);
  const float a = float(deg2rad(angle_deg));
  for (int y = 0; y < 160; ++y)
    for (int x = 0; x < 200; ++x) {
      s.g.gradient(x, y) = {std::cos(a), std::sin(a)};
      s.g.elevation(x, y) = -(std::cos(a) * x + std::sin(a) * y);
    }
  s.field = fall_field(s.g.gradient, s.g, s.g.classes, 0);
  FallLineOptions o;
  o.max_length[size_t(Class::rock)] = 70;
  s.lines = fall_lines(s.field, s.g.elevation, s.g, o);
  return s;
}

}  // namespace

TEST(SkeletalStrokes, FootprintsNeverOverlap) {
  Slope s = slope(63);
  StrokeOptions o;
  Image<uint8_t> tone(200, 160, kMedium);
  Image<float> d01(200, 160, 0.0f);
  const StrokeSet l =
      skeletal_strokes(Class::rock, s.lines, s.field, s.g, tone, d01, 1, Palette{}, o, Haze{}, 1);
  ASSERT_GT(l.strokes.size(), 20u);
  std::map<uint32_t, uint32_t> owner;  // pixel -> stroke
  for (const Footprint& f : l.footprints) {
    const int cx = int(std::floor(f.x)), cy = int(std::floor(f.y)), ri = int(std::ceil(f.r));
    for (int y = cy - ri; y <= cy + ri; ++y)
      for (int x = cx - ri; x <= cx + ri; ++x) {
        bool in = f.r == 0
                      ? (x == cx && y == cy)
                      : (x + 0.5f - f.x) * (x + 0.5f - f.x) + (y + 0.5f - f.y) * (y + 0.5f - f.y) <=
                            f.r * f.r;
        if (!in || x < 0 || y < 0 || x >= 200 || y >= 160) continue;
        auto [it, fresh] = owner.emplace(uint32_t(y * 200 + x), f.id);
        ASSERT_TRUE(fresh || it->second == f.id) << "pixel " << x << "," << y << " in two strokes";
      }
  }
  const Image<Rgba8> layer = paint_strokes(l.strokes, {solid_brush()}, 200, 160);
  EXPECT_GT(coverage(layer, class_mask(s.g.flags, s.g.classes, Class::rock)), 0.8);
}

// The records are what the painter draws: every visible run lies on the path, runs are in
// order and disjoint, and every path point of a visible run has its footprint.
TEST(SkeletalStrokes, RecordsHoldTheirVisibleRuns) {
  Slope s = slope(40);
  StrokeOptions o;
  Image<uint8_t> tone(200, 160, kMedium);
  Image<float> d01(200, 160, 0.0f);
  const StrokeSet l =
      skeletal_strokes(Class::rock, s.lines, s.field, s.g, tone, d01, 3, Palette{}, o, Haze{}, 1);
  ASSERT_FALSE(l.strokes.empty());
  size_t drawn_points = 0;
  for (const Stroke& st : l.strokes) {
    ASSERT_FALSE(st.runs.empty()) << "a record without a visible run";
    EXPECT_LT(st.brush, 3);
    EXPECT_GE(st.width, 3.0f);
    for (size_t r = 0; r < st.runs.size(); ++r) {
      EXPECT_LT(st.runs[r].first, st.runs[r].second);
      EXPECT_LE(st.runs[r].second, st.path.size());
      if (r > 0) {
        EXPECT_LT(st.runs[r - 1].second, st.runs[r].first) << "runs touch or overlap";
      }
      EXPECT_GE(double(st.runs[r].second - st.runs[r].first), o.min_run_px);
      drawn_points += st.runs[r].second - st.runs[r].first;
    }
  }
  EXPECT_EQ(drawn_points, l.footprints.size());
}

// The visible length counts only the runs, along the path; strokes with no run are left out.
TEST(SkeletalStrokes, MeanVisibleLengthCountsTheRunsOnly) {
  Stroke a, b, hidden;
  for (int k = 0; k < 11; ++k) a.path.push_back({float(k), 0});         // 10 px long
  for (int k = 0; k < 21; ++k) b.path.push_back({0, float(k) * 1.5f});  // 30 px long
  a.runs = {{0, 11}};
  b.runs = {{0, 5}, {10, 21}};  // 4 + 10 steps of 1.5 px
  hidden.path = a.path;
  EXPECT_DOUBLE_EQ(mean_visible_length_px({a, b, hidden}), (10 + 21) / 2.0);
  EXPECT_EQ(mean_visible_length_px({}), 0);
}

// A brush that is dense along its spine and fades across, so a stroke's direction shows.
Brush ridge_brush() {
  Brush b;
  b.alpha = Image<float>(32, 9, 0.0f);
  b.tone = Image<float>(32, 9, 1.0f);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 32; ++x) b.alpha(x, y) = float(std::pow(std::sin(kPi * (y + 0.5) / 9), 4));
  return b;
}

TEST(SkeletalStrokes, FollowTheFallLines) {
  for (double angle : {30.0, 63.0, 100.0}) {
    Slope s = slope(angle);
    Image<uint8_t> tone(200, 160, kMedium);
    Image<float> d01(200, 160, 0.0f);
    StrokeOptions o;
    o.widths_px = {5};
    o.overlap_px = 0;
    const StrokeSet l =
        skeletal_strokes(Class::rock, s.lines, s.field, s.g, tone, d01, 1, Palette{}, o, Haze{}, 1);
    double err = std::abs(orientation(paint_strokes(l.strokes, {ridge_brush()}, 200, 160)) - angle);
    err = std::min(err, 180 - err);
    EXPECT_LT(err, 5.0) << angle;
    // And geometrically: consecutive footprints of one stroke step along the fall line.
    double sum = 0;
    int n = 0;
    for (size_t k = 1; k < l.footprints.size(); ++k) {
      const Footprint &a = l.footprints[k - 1], &b = l.footprints[k];
      if (a.id != b.id) continue;
      double d = rad2deg(std::atan2(b.y - a.y, b.x - a.x)) - angle;
      while (d > 180) d -= 360;
      while (d < -180) d += 360;
      sum += std::abs(d);
      ++n;
    }
    ASSERT_GT(n, 100);
    EXPECT_LT(sum / n, 5.0) << angle;
  }
}

TEST(WaterStrokes, HorizontalAndClippedToTheWater) {
  GBuffer g = blank_gbuffer(240, 160, Class::water);
  for (int y = 0; y < 160; ++y)
    for (int x = 0; x < 240; ++x) {
      g.luminance(x, y) = 0.3f + 0.002f * x;
      if (std::hypot(x - 120, (y - 80) * 1.5) > 70) g.classes(x, y) = Class::grass;
    }
  Image<Rgba8> sky(240, 160, Rgba8{200, 210, 230, 255});
  for (int x = 0; x < 240; ++x) sky(x, 0) = Rgba8{60, 90, 160, 255};
  WaterOptions o;
  o.row_spacing_px = 4;
  o.min_length_px = 10;
  o.max_length_px = 40;
  o.width_px = 2;
  const StrokeSet l = water_strokes(g, g.classes, sky, o, 1);
  ASSERT_GT(l.strokes.size(), 30u);
  for (const Stroke& st : l.strokes) {
    ASSERT_EQ(st.path.size(), 2u);
    EXPECT_EQ(st.path[0].y, st.path[1].y) << "water strokes are horizontal";
  }
  const Image<Rgba8> layer = paint_water(l.strokes, class_mask(g.flags, g.classes, Class::water));
  for (size_t i = 0; i < layer.size(); ++i)
    if (layer[i].a > 0) {
      ASSERT_EQ(g.classes[i], Class::water);
    }
  double o_deg = orientation(layer);
  EXPECT_LT(std::min(o_deg, 180 - o_deg), 2.0);
}

// Neighbouring strokes contrast (issue "Brushwork that reads"): on a field of one tone, a share
// tone_jitter of the strokes takes the lighter or the darker tone, half each; none without it.
TEST(SkeletalStrokes, ToneJitterGivesLighterAndDarkerStrokes) {
  Slope s = slope(63);
  Image<uint8_t> tone(200, 160, kMedium);
  Image<float> d01(200, 160, 0.0f);
  Palette colors;
  for (auto& shade : colors.c)
    for (int k = 0; k < 3; ++k) shade[size_t(k)] = {Rgb{0.8f - 0.3f * k}, Rgb{0.8f - 0.3f * k}};
  StrokeOptions o;
  o.widths_px = {3};
  o.darken_max = 0;
  auto counts = [&](double jitter) {
    o.tone_jitter = jitter;
    std::map<int, int> n;  // by red channel, in tenths: 8 light, 5 medium, 2 dark
    for (const Stroke& st :
         skeletal_strokes(Class::rock, s.lines, s.field, s.g, tone, d01, 1, colors, o, Haze{}, 7)
             .strokes)
      n[int(std::lround(st.color.r * 10))]++;
    return n;
  };
  const std::map<int, int> none = counts(0);
  ASSERT_EQ(none.size(), 1u);
  EXPECT_EQ(none.begin()->first, 5);
  std::map<int, int> half = counts(0.5);
  const int total = half[8] + half[5] + half[2];
  ASSERT_GT(total, 50);
  EXPECT_NEAR(double(half[8]) / total, 0.25, 0.1);
  EXPECT_NEAR(double(half[2]) / total, 0.25, 0.1);
}

namespace {

// A brush dark along one edge (its last two rows, tone 0.5; mean 7/8), and a straight white
// stroke 8 px wide on it, rows 16 .. 23.
Brush edged_brush() {
  Brush b;
  b.alpha = Image<float>(32, 8, 1.0f);
  b.tone = Image<float>(32, 8, 1.0f);
  for (int x = 0; x < 32; ++x) b.tone(x, 6) = b.tone(x, 7) = 0.5f;
  return b;
}
Stroke straight_stroke() {
  Stroke st;
  st.cls = Class::rock;
  for (int x = 10; x <= 50; ++x) st.path.push_back({float(x) + 0.5f, 20.0f});
  st.runs = {{0u, uint32_t(st.path.size())}};
  st.width = 8;
  st.color = Rgb{1, 1, 1};
  return st;
}

}  // namespace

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
// Every tone, near and far, in light and shade, one colour.
Palette one_colour(Rgb c) {
  Palette p;
  for (auto& shade : p.c)
    for (auto& t : shade) t = {c, c};
  return p;
}
// Strokes of one width, each its origin's own tone, undarkened.
StrokeOptions plain_strokes(double width_px) {
  StrokeOptions o;
  o.widths_px = {width_px};
  o.darken_max = 0;
  o.tone_jitter = 0;
  return o;
}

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

}  // namespace panomap

namespace panomap {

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
