#include "strokes/skeletal_strokes.h"
#include "strokes/painters.h"

#include <gtest/gtest.h>

#include <map>

#include "stroke_fixtures.h"
#include "synthetic.h"

namespace panomap {
using namespace test;

namespace {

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

}  // namespace panomap
