#include "strokes/trees.h"
#include "strokes/brush.h"
#include "strokes/painters.h"

#include <gtest/gtest.h>

#include <tbb/global_control.h>
#include <algorithm>

#include "synthetic.h"

namespace panomap {
using namespace test;

namespace {
struct Forest {
  GBuffer g;
  FallLines lines;
  Image<uint8_t> tone;
  Image<float> depth01;
};
Forest forest(int w, int h) {
  Forest f;
  f.g = blank_gbuffer(w, h, Class::evergreen);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      Vec2 d{0.15f * std::sin(float(x) / 20.0f), 1.0f};
      f.g.gradient(x, y) = d * (1.0f / length(d));
      f.g.elevation(x, y) = float(-y - 0.3 * x);
      f.g.facing(x, y) = 0.2f + 0.8f * float(x) / float(w);  // turns away towards the left
      if (x > w / 2 && y < h / 3) f.g.classes(x, y) = Class::deciduous;
    }
  FallLineOptions o;
  o.max_length[size_t(Class::evergreen)] = o.max_length[size_t(Class::deciduous)] = 50;
  FallField field = fall_field(f.g.gradient, f.g, f.g.classes, 0);
  f.lines = fall_lines(field, f.g.elevation, f.g, o);
  f.tone = Image<uint8_t>(w, h, kMedium);
  f.depth01 = Image<float>(w, h, 0.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) f.depth01(x, y) = 1.0f - float(y) / float(h);
  return f;
}
}  // namespace

TEST(TreeSeeds, CentreTestSpacing) {
  Forest f = forest(200, 150);
  TreeOptions o;
  std::vector<TreeSeed> seeds = tree_seeds(f.lines, f.g, f.g.classes, f.tone, f.depth01, o);
  ASSERT_GT(seeds.size(), 100u);
  // No seed lies within an earlier seed's footprint (pixel centres): the disc of its radius,
  // foreshortened up and down by its facing.
  int closer = 0;
  for (size_t k = 0; k < seeds.size(); ++k)
    for (size_t j = 0; j < k; ++j) {
      const float r = tree_radius(o, seeds[j].scale);
      const float ry = tree_footprint_ry(o, r, seeds[j].facing);
      const float dx = seeds[k].x - seeds[j].x, dy = seeds[k].y - seeds[j].y;
      ASSERT_GT(dx * dx / (r * r) + dy * dy / (ry * ry), 1) << k << " within " << j;
      closer += dx * dx + dy * dy <= r * r;
    }
  // Where the surface turns away, trees stand closer than a disc would allow.
  EXPECT_GT(closer, 0);
  // Both forest classes share one mask: trees on both.
  int dec = 0;
  for (const auto& s : seeds) dec += s.cls == Class::deciduous;
  EXPECT_GT(dec, 5);
  // Far trees are smaller (perspective factor).
  for (const auto& s : seeds)
    ASSERT_NEAR(s.scale, tree_scale(o, f.depth01(int(s.x), int(s.y))), 1e-6);
}

TEST(TreeSeeds, StrideShrinksWhereTheSurfaceTurnsAwayAndNeverBelowOne) {
  TreeOptions o;
  o.spacing_px = 12;
  int prev = 1 << 30;
  for (float facing = 1.0f; facing >= -0.5f; facing -= 0.05f) {
    int s = tree_stride(o, 1.0f, facing);
    EXPECT_GE(s, 1);
    EXPECT_LE(s, prev);
    prev = s;
  }
  EXPECT_EQ(tree_stride(o, 1.0f, 1.0f), 12);
  EXPECT_EQ(tree_stride(o, 1.0f, -0.3f), 1);
  EXPECT_EQ(tree_stride(o, 0.5f, 1.0f), 6);
}

TEST(TreeSeeds, SameTreesLayerForOneAndTwoThreads) {
  Forest f = forest(160, 120);
  TreeOptions o;
  std::array<std::vector<Brush>, kClassCount> brushes;
  Brush b;
  b.alpha = Image<float>(4, 8, 1.0f);
  b.tone = Image<float>(4, 8, 1.0f);
  brushes[size_t(Class::evergreen)] = {b};
  brushes[size_t(Class::deciduous)] = {b, b};
  std::array<Palette, kClassCount> colors{};
  Image<Rgba8> a, c;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    auto s = tree_seeds(f.lines, f.g, f.g.classes, f.tone, f.depth01, o);
    a = paint_trees(
        tree_records(s, f.depth01, {0, 0, 0, 0, 1, 2, 0}, colors, o, Haze{}, 1, {-1, 0}), brushes,
        160, 120);
  }
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    auto s = tree_seeds(f.lines, f.g, f.g.classes, f.tone, f.depth01, o);
    c = paint_trees(
        tree_records(s, f.depth01, {0, 0, 0, 0, 1, 2, 0}, colors, o, Haze{}, 1, {-1, 0}), brushes,
        160, 120);
  }
  EXPECT_EQ(a, c);
}

// Trees take the base's aerial perspective: with full strength and no darkening, a tree on
// the far edge is the haze colour and a near one keeps its palette colour.
TEST(TreeSeeds, FarTreesFadeIntoTheHaze) {
  Forest f = forest(160, 120);
  TreeOptions o;
  o.darken_max = 0;
  const Haze haze{{1.0, 0.0}, Rgb{1, 0, 0}};
  std::array<std::vector<Brush>, kClassCount> brushes;
  Brush b;
  b.alpha = Image<float>(4, 8, 1.0f);
  b.tone = Image<float>(4, 8, 1.0f);
  brushes[size_t(Class::evergreen)] = brushes[size_t(Class::deciduous)] = {b};
  std::array<Palette, kClassCount> colors{};
  for (auto& p : colors)
    for (auto& shade : p.c)
      for (auto& tone : shade) tone = {Rgb{0, 0, 1}, Rgb{0, 0, 1}};
  std::vector<TreeSeed> seeds = {TreeSeed{80, 119}, TreeSeed{80, 8}};  // near, far
  for (auto& t : seeds) {
    t.cls = Class::evergreen;
    t.tone = kMedium;
  }
  seeds[0].distance = 1;
  seeds[1].distance = 2;
  seeds[1].index = 1;
  const Image<Rgba8> l = paint_trees(
      tree_records(seeds, f.depth01, {0, 0, 0, 0, 1, 1, 0}, colors, o, haze, 1, {-1, 0}), brushes,
      160, 120);
  const Rgba8 near = l(80, 117), far = l(80, 6);
  EXPECT_EQ(near.a, 255);
  EXPECT_LT(near.r, 10);
  EXPECT_GT(near.b, 200);
  EXPECT_EQ(far.a, 255);
  EXPECT_GT(far.r, 200);  // depth01 there is 1 - 8/120
  EXPECT_LT(far.b, 40);
  // A brush's shading fades with it: a half-tone brush is dark near and haze far.
  b.tone = Image<float>(4, 8, 0.5f);
  brushes[size_t(Class::evergreen)] = {b};
  const Image<Rgba8> d = paint_trees(
      tree_records(seeds, f.depth01, {0, 0, 0, 0, 1, 1, 0}, colors, o, haze, 1, {-1, 0}), brushes,
      160, 120);
  EXPECT_LT(d(80, 117).b, 140);
  EXPECT_NEAR(d(80, 6).r, far.r, 12);
  EXPECT_LT(d(80, 6).b, 40);
}

// A tree is area-sampled: an opaque brush 3.5 px wide, standing between pixel centres, puts
// exactly its area into the layer, full alpha inside and the covered share on its edges.
TEST(TreeSeeds, TreesAreAreaSampled) {
  std::array<std::vector<Brush>, kClassCount> brushes;
  Brush b;
  b.alpha = Image<float>(8, 16, 1.0f);
  b.tone = Image<float>(8, 16, 1.0f);
  brushes[size_t(Class::evergreen)] = {b};
  Tree t;
  t.cls = Class::evergreen;
  t.x = 10.25f;  // spans x 8.5 .. 12.0
  t.y = 20.0f;   // spans y 13.0 .. 20.0 (aspect 2)
  t.width = 3.5f;
  t.color = Rgb{1, 1, 1};
  const Image<Rgba8> l = paint_trees({t}, brushes, 24, 24);
  double sum = 0;
  for (size_t i = 0; i < l.size(); ++i) sum += l[i].a / 255.0;
  EXPECT_NEAR(sum, 3.5 * 7.0, 0.05);
  EXPECT_EQ(l(9, 15).a, 255);
  EXPECT_NEAR(l(8, 15).a, 128, 1);  // half of the pixel covered
  EXPECT_EQ(l(12, 15).a, 0);
  EXPECT_EQ(l(10, 20).a, 0);
}

TEST(TreeSeeds, DensityCvBeatsJitteredSampling) {
  // Facing varies across the image: image-space jitter ignores it, Algorithm 2 does not.
  Forest f = forest(400, 300);
  TreeOptions o;
  o.spacing_px = 3;  // dense: the footprints, not the stride, decide how close trees stand
  o.pad_px = 1;
  o.brush_width_px = 4;
  auto seeds = tree_seeds(f.lines, f.g, f.g.classes, f.tone, f.depth01, o);
  std::vector<uint32_t> px;
  for (const auto& s : seeds) px.push_back(uint32_t(f.g.flags.index(int(s.x), int(s.y))));
  double ours = density_cv(px, f.g, f.g.classes, 1000);
  double jit =
      density_cv(jittered_tree_pixels(f.g, f.g.classes, seeds.size(), 1), f.g, f.g.classes, 1000);
  EXPECT_LT(ours, 0.9 * jit) << ours << " vs " << jit;  // issue "Brushwork": <= 0.9 of jitter
}

// A minimum width grows the brush, its padding and the spacing by one factor, so the forest
// keeps its proportions; it leaves trees that are wide enough, and options without one, alone.
TEST(TreeOptions, AMinimumWidthGrowsTheForestTogether) {
  TreeOptions o;
  o.brush_width_px = 2;
  o.pad_px = 0.75;
  o.spacing_px = 2.25;
  EXPECT_EQ(at_least_wide(o).brush_width_px, 2);  // unset: as scaled
  o.min_width_px = 5;
  const TreeOptions w = at_least_wide(o);
  EXPECT_DOUBLE_EQ(w.brush_width_px, 5);
  EXPECT_DOUBLE_EQ(w.pad_px, 0.75 * 2.5);
  EXPECT_DOUBLE_EQ(w.spacing_px, 2.25 * 2.5);
  EXPECT_DOUBLE_EQ(w.perspective, o.perspective);
  o.min_width_px = 1.5;  // already wider
  EXPECT_DOUBLE_EQ(at_least_wide(o).brush_width_px, 2);
  EXPECT_DOUBLE_EQ(at_least_wide(o).spacing_px, 2.25);
}

// The tree brushes are drawn lit from the left (§3.2: light from the front-left, principle 7):
// a tree whose light comes from the right in the picture is mirrored, painted as the exact
// mirror image of the unmirrored tree, and the switch goes tree by tree near straight up.
// Back to front (principle 3): far trees first, ties by id, whatever order the seeds came in;
// classes without brushes are left out. -0 and +0 are one distance.
TEST(TreeSeeds, RecordsRunFarToNearThenById) {
  std::vector<TreeSeed> seeds;
  const float distances[] = {5, 0.0f, -0.0f, 120, 5, 1e6f, 0.5f, 5, 120, 3e-3f};
  for (int k = 0; k < 400; ++k) {
    TreeSeed t{float(k % 20) + 0.5f, float(k / 20) + 0.5f};
    t.cls = k % 13 == 0 ? Class::deciduous : Class::evergreen;
    t.distance = distances[(k * 7) % 10];
    t.id = uint64_t((k * 7919) % 401);
    seeds.push_back(t);
  }
  const Image<float> d01(20, 20, 0.0f);
  const std::array<Palette, kClassCount> colors{};
  const std::vector<Tree> trees =
      tree_records(seeds, d01, {0, 0, 0, 0, 1, 0, 0}, colors, TreeOptions{}, Haze{}, 1, {-1, 0});
  size_t evergreens = 0;
  for (const TreeSeed& t : seeds) evergreens += t.cls == Class::evergreen;
  ASSERT_EQ(trees.size(), evergreens);
  for (size_t r = 1; r < trees.size(); ++r) {
    EXPECT_EQ(trees[r].cls, Class::evergreen);
    const Tree &a = trees[r - 1], &b = trees[r];
    ASSERT_TRUE(a.distance > b.distance || (a.distance == b.distance && a.id < b.id))
        << r << ": " << a.distance << "/" << a.id << " before " << b.distance << "/" << b.id;
  }
}

TEST(TreeSeeds, TreesLitFromTheRightAreMirrored) {
  std::vector<TreeSeed> seeds;
  for (int k = 0; k < 400; ++k) {
    TreeSeed t{float(k % 20) * 8 + 4.5f, float(k / 20) * 6 + 10.5f};
    t.cls = Class::evergreen;
    t.distance = 1;
    t.id = uint64_t(k) * 7919;
    seeds.push_back(t);
  }
  const Image<float> d01(160, 140, 0.0f);
  const std::array<Palette, kClassCount> colors{};
  const TreeOptions o;
  auto mirrored = [&](Vec2 light) {
    int n = 0;
    for (const Tree& t :
         tree_records(seeds, d01, {0, 0, 0, 0, 1, 1, 0}, colors, o, Haze{}, 1, light))
      n += t.mirrored;
    return n;
  };
  EXPECT_EQ(mirrored({-1, 0}), 0);
  EXPECT_EQ(mirrored({1, 0}), 400);
  EXPECT_EQ(mirrored({-0.6f, -0.8f}), 0);
  EXPECT_NEAR(mirrored({0, -1}), 200, 40);  // straight up: each at its own threshold
  EXPECT_LT(mirrored({-0.05f, -1}), mirrored({0.05f, -1}));

  // The shipped tree brush, lighter on its left, painted both ways about x = 30.
  std::array<std::vector<Brush>, kClassCount> brushes;
  brushes[size_t(Class::evergreen)] = {
      load_brush(std::string(PANOMAP_SOURCE_DIR) + "/brushes/berann/tree_1.png")};
  Tree t;
  t.x = 30;
  t.y = 40;
  t.width = 8;
  t.cls = Class::evergreen;
  t.color = {0.8f, 0.8f, 0.8f};
  const Image<Rgba8> plain = paint_trees({t}, brushes, 60, 50);
  t.mirrored = true;
  const Image<Rgba8> flipped = paint_trees({t}, brushes, 60, 50);
  double left = 0, right = 0;
  for (int y = 0; y < 50; ++y)
    for (int x = 0; x < 60; ++x) {
      const Rgba8 a = plain(x, y), b = flipped(59 - x, y);
      EXPECT_NEAR(a.a, b.a, 1) << x << " " << y;
      EXPECT_NEAR(a.g, b.g, 1) << x << " " << y;
      if (a.a > 200) (x < 30 ? left : right) += a.g;
    }
  EXPECT_GT(left, right * 1.05);  // unmirrored, the lit side is the left
}

}  // namespace panomap

namespace panomap {
using namespace test;

// Bushes on dry ground (issue 45): on shrub, where no canopy cover is given, a stipple of small
// bushes with no fall lines, as many per area as Algorithm 2 packs (more where they are smaller:
// far, or on slopes turned away), the same places in a tile as in the whole picture, and other
// places for another seed; thinned to the density by their ids; none on grass. With a cover,
// the shrub grows scattered trees along its fall lines instead.
TEST(TreeSeeds, ShrubGrowsALightStippleOfBushes) {
  Forest f = forest(200, 150);
  for (int y = 0; y < 150; ++y)
    for (int x = 0; x < 200; ++x) f.g.classes(x, y) = x < 100 ? Class::shrub : Class::grass;
  TreeOptions o;
  o.bush_density = 1;  // every place Algorithm 2's packing gives, first
  const std::vector<TreeSeed> seeds = bush_seeds(f.g, f.g.classes, f.tone, f.depth01, o, 7);
  ASSERT_GT(seeds.size(), 200u);
  size_t near = 0, far = 0;
  for (const TreeSeed& t : seeds) {
    EXPECT_EQ(t.cls, Class::shrub);
    EXPECT_LT(t.x, 100) << "no bush on the grass";
    EXPECT_NEAR(t.scale, tree_scale(o, f.depth01(int(t.x), int(t.y))) * o.bush_scale, 1e-5);
    (t.y < 75 ? far : near) += 1;
  }
  // Places per pixel: about one per kBushPacking r ry, so the far half (smaller) holds more.
  double expected = 0;
  for (int y = 0; y < 150; ++y)
    for (int x = 0; x < 100; ++x) {
      const float r = tree_radius(o, tree_scale(o, f.depth01(x, y)) * float(o.bush_scale));
      expected += 1.0 / (kBushPacking * r * tree_footprint_ry(o, r, f.g.facing(x, y)));
    }
  EXPECT_NEAR(double(seeds.size()) / expected, 1.0, 0.1);
  EXPECT_GT(far, near);
  // A window of the picture (a tile and its halo) holds the very places the whole one has there.
  GBuffer w = blank_gbuffer(60, 40, Class::shrub);
  w.window = {70, 50, 60, 40};
  w.picture_width = 200, w.picture_height = 150;
  Image<float> d(60, 40);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 60; ++x) {
      w.facing(x, y) = f.g.facing(70 + x, 50 + y);
      w.classes(x, y) = f.g.classes(70 + x, 50 + y);
      d(x, y) = f.depth01(70 + x, 50 + y);
    }
  std::vector<uint64_t> in_tile, in_whole;
  for (const TreeSeed& t : bush_seeds(w, w.classes, Image<uint8_t>(60, 40, kMedium), d, o, 7))
    in_tile.push_back(t.id);
  for (const TreeSeed& t : seeds)
    if (t.x >= 70 && t.x < 130 && t.y >= 50 && t.y < 90) in_whole.push_back(t.id);
  std::sort(in_tile.begin(), in_tile.end());
  std::sort(in_whole.begin(), in_whole.end());
  ASSERT_FALSE(in_whole.empty());
  EXPECT_EQ(in_tile, in_whole);
  // Another seed, other places.
  const std::vector<TreeSeed> other = bush_seeds(f.g, f.g.classes, f.tone, f.depth01, o, 8);
  size_t same = 0;
  for (size_t k = 0; k < std::min(other.size(), seeds.size()); ++k)
    same += other[k].id == seeds[k].id;
  EXPECT_LT(same, seeds.size() / 10);
  const size_t all = seeds.size();
  std::vector<TreeSeed> kept = seeds;
  thin_bushes(kept, 0.3, 7);
  EXPECT_NEAR(double(kept.size()) / double(all), 0.3, 0.05);
  std::vector<TreeSeed> again = seeds;
  thin_bushes(again, 0.3, 7);
  ASSERT_EQ(again.size(), kept.size());
  for (size_t k = 0; k < kept.size(); ++k) EXPECT_EQ(again[k].id, kept[k].id);
  std::vector<TreeSeed> none = seeds;
  thin_bushes(none, 0, 7);
  EXPECT_TRUE(none.empty());
  // At a density, bush_seeds makes just the places thin_bushes would keep of them all.
  TreeOptions thin = o;
  thin.bush_density = 0.3;
  const std::vector<TreeSeed> born = bush_seeds(f.g, f.g.classes, f.tone, f.depth01, thin, 7);
  ASSERT_EQ(born.size(), kept.size());
  for (size_t k = 0; k < kept.size(); ++k) EXPECT_EQ(born[k].id, kept[k].id);
  // No bushes from Algorithm 2's walk; a canopy cover given: the shrub's scattered trees.
  FallLineOptions fo;
  fo.max_length[size_t(Class::shrub)] = 50;
  const FallField field = fall_field(f.g.gradient, f.g, f.g.classes, 0);
  f.lines = fall_lines(field, f.g.elevation, f.g, fo);
  EXPECT_TRUE(tree_seeds(f.lines, f.g, f.g.classes, f.tone, f.depth01, o).empty());
  f.g.tree_cover = Image<uint8_t>(200, 150, 20);
  const auto trees = tree_seeds(f.lines, f.g, f.g.classes, f.tone, f.depth01, o);
  EXPECT_FALSE(trees.empty());
  for (const TreeSeed& t : trees) EXPECT_EQ(t.cls, Class::evergreen);
}

}  // namespace panomap
