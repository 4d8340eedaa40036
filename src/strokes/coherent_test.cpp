#include "strokes/coherent.h"
#include "view/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "render/render.h"
#include "render/scene.h"
#include "synthetic.h"

namespace panomap {
using namespace test;

namespace {

// Forested hills seen from two headings a degree apart.
struct Hills {
  Surface surface;
  std::unique_ptr<TerrainScene> scene;
  Camera a, b;
  GBuffer ga, gb;
};
Hills hills(Class cls = Class::evergreen) {
  Hills h;
  const Terrain t = synthetic_terrain(
      120, 120, 30,
      [](double x, double y) { return 300 + 120 * std::sin(x / 400) * std::cos(y / 500); }, cls);
  h.surface = build_surface(t, flat_options(0));
  h.scene = std::make_unique<TerrainScene>(h.surface);
  CameraOptions co;
  co.tilt_deg = 35;
  co.sky_band = 0;
  const Camera still = make_camera(h.surface, 320, 200, co);
  h.a = orbit_camera(still, 0, 35, still.fov_deg, still.distance_m);
  h.b = orbit_camera(still, 1, 35, still.fov_deg, still.distance_m);
  RenderOptions ro;
  ro.ao_samples = 2;
  h.ga = render(*h.scene, h.surface, h.a, Light{}, ro, 1);
  h.gb = render(*h.scene, h.surface, h.b, Light{}, ro, 1);
  return h;
}

}  // namespace

// Issue 19: a seed is a point of the surface; under a change of heading it moves to its
// reprojection, and almost every seed seen inside both frames is seen in both.
TEST(SurfaceSeeds, MoveToTheirReprojectionUnderAHeadingChange) {
  const Hills h = hills();
  const std::vector<SeenSeed> sa = seen_seeds(h.surface, h.a, h.ga, 0.5, 7);
  const std::vector<SeenSeed> sb = seen_seeds(h.surface, h.b, h.gb, 0.5, 7);
  ASSERT_GT(sa.size(), 10000u);
  std::map<uint64_t, const SeenSeed*> in_b;
  for (const SeenSeed& s : sb) in_b[s.id] = &s;
  size_t inside = 0, found = 0;
  for (const SeenSeed& s : sa) {
    double x = 0, y = 0;
    ASSERT_TRUE(h.b.project(to_d(s.world), x, y));
    if (x < 8 || y < 8 || x > h.b.width - 8 || y > h.b.height - 8) continue;
    ++inside;
    const auto it = in_b.find(s.id);
    if (it == in_b.end()) continue;
    ++found;
    EXPECT_EQ(it->second->world.x, s.world.x) << "the same point of the surface";
    EXPECT_NEAR(it->second->pos.x, x, 1e-3);
    EXPECT_NEAR(it->second->pos.y, y, 1e-3);
  }
  EXPECT_GT(double(found), 0.97 * double(inside)) << found << " of " << inside;
}

TEST(SurfaceSeeds, TheSameFrameGivesTheSameSeedsInTheSameOrder) {
  const Hills h = hills();
  const std::vector<SeenSeed> s1 = seen_seeds(h.surface, h.a, h.ga, 0.5, 7);
  const std::vector<SeenSeed> s2 = seen_seeds(h.surface, h.a, h.ga, 0.5, 7);
  ASSERT_EQ(s1.size(), s2.size());
  for (size_t k = 0; k < s1.size(); ++k) ASSERT_EQ(s1[k].id, s2[k].id);
  const std::vector<SeenSeed> s3 = seen_seeds(h.surface, h.a, h.ga, 0.5, 8);
  EXPECT_NE(s1.front().world.x, s3.front().world.x) << "another seed, other points";
}

// The trees of one frame stand again in the next: the same seeds win (the last frame's
// winners go first), so a one-degree turn keeps nearly all of them.
// The last frame's winners first, each group in its given order, the class filter applied;
// `winners` counts the first group (issue 44 looks the lots up in parallel).
TEST(SurfaceSeeds, WinnersFirstKeepsEachGroupsOrder) {
  std::vector<SeenSeed> seeds;
  for (uint64_t id = 0; id < 20000; ++id) {
    SeenSeed s;
    s.id = (id * 7919) % 20000;  // a shuffled order of distinct ids
    s.cls = id % 5 == 0 ? Class::rock : Class::evergreen;
    seeds.push_back(s);
  }
  std::vector<uint64_t> previous;
  for (uint64_t id = 0; id < 20000; id += 3) previous.push_back(id);
  size_t winners = 0;
  const auto out = winners_first(
      seeds, previous, [](Class c) { return c != Class::rock; }, &winners);
  std::vector<uint64_t> want_won, want_rest;
  for (const SeenSeed& s : seeds) {
    if (s.cls == Class::rock) continue;
    (s.id % 3 == 0 ? want_won : want_rest).push_back(s.id);
  }
  ASSERT_EQ(out.size(), want_won.size() + want_rest.size());
  EXPECT_EQ(winners, want_won.size());
  for (size_t k = 0; k < out.size(); ++k)
    ASSERT_EQ(out[k].id, k < want_won.size() ? want_won[k] : want_rest[k - want_won.size()]) << k;
}

TEST(SeededTrees, ATurnKeepsTheTrees) {
  const Hills h = hills();
  const Image<float> depth01(320, 200, 0.5f);
  ToneCuts cuts;  // all light
  TreeOptions o;
  o.brush_width_px = 3;
  o.pad_px = 1;
  const std::vector<SeenSeed> sa = seen_seeds(h.surface, h.a, h.ga, 0.5, 7);
  const std::vector<TreeSeed> ta = seeded_trees(sa, {}, h.ga, cuts, depth01, o);
  ASSERT_GT(ta.size(), 2000u);
  SeedLooks was;
  for (const TreeSeed& t : ta) was.looks.push_back({t.id, {t.tone, t.shade}});
  was.sort();
  // Again in the same frame: the very same trees.
  const std::vector<TreeSeed> again = seeded_trees(sa, was, h.ga, cuts, depth01, o);
  ASSERT_EQ(again.size(), ta.size());
  const std::vector<SeenSeed> sb = seen_seeds(h.surface, h.b, h.gb, 0.5, 7);
  const std::vector<TreeSeed> tb = seeded_trees(sb, was, h.gb, cuts, depth01, o);
  std::map<uint64_t, int> n;
  for (const TreeSeed& t : tb) n[t.id]++;
  size_t kept = 0, inside = 0;
  for (const TreeSeed& t : ta) {
    if (t.x < 10 || t.x > 310) continue;  // the turn moves the frame's edge over these
    ++inside;
    kept += n.count(t.id);
  }
  EXPECT_GT(double(kept), 0.95 * double(inside)) << kept << " of " << inside;
  // And without the last frame's winners first, fewer stand again: the order is what keeps them.
  const std::vector<TreeSeed> fresh = seeded_trees(sb, {}, h.gb, cuts, depth01, o);
  std::map<uint64_t, int> m;
  for (const TreeSeed& t : fresh) m[t.id]++;
  size_t kept_fresh = 0;
  for (const TreeSeed& t : ta)
    if (t.x >= 10 && t.x <= 310) kept_fresh += m.count(t.id);
  EXPECT_LE(kept_fresh, kept);
  // No tree stands in an earlier one's footprint.
  for (size_t i = 0; i < std::min<size_t>(tb.size(), 400); ++i)
    for (size_t j = 0; j < i; ++j) {
      const float r = tree_radius(o, tb[j].scale);
      const float ry = tree_footprint_ry(o, r, tb[j].facing);
      const float dx = (tb[i].x - tb[j].x) / r, dy = (tb[i].y - tb[j].y) / ry;
      const bool both_stood = was.find(tb[i].id) && was.find(tb[j].id);
      ASSERT_GT(dx * dx + dy * dy, both_stood ? 0.8f * 0.8f : 1.0f) << i << " in " << j;
    }
}

}  // namespace panomap

namespace panomap {
using namespace test;

// A plane falling to the east (grid +i) at a slope of 0.2: its fall line is the row itself, in
// steps of step_m metres, and it stops where the class does.
TEST(SurfaceFallLine, RunsDownTheSlopeAndStopsAtTheClassEdge) {
  Terrain t = synthetic_terrain(
      60, 40, 30, [](double x, double) { return 1000 - 0.2 * x; }, Class::rock);
  for (int j = 0; j < t.classes.height(); ++j)
    for (int i = 45; i < t.classes.width(); ++i) t.classes(i, j) = Class::grass;
  const Surface s = build_surface(t, flat_options(0));
  const std::vector<Vec2> line = surface_fall_line(s, {10.25f, 20.5f}, Class::rock, 600, 7.5);
  ASSERT_GT(line.size(), 10u);
  EXPECT_FLOAT_EQ(line[0].x, 10.25f);
  for (size_t k = 1; k < line.size(); ++k) {
    EXPECT_NEAR(line[k].y, 20.5f, 1e-3) << k;                     // straight down the slope
    EXPECT_NEAR(line[k].x - line[k - 1].x, 7.5 / 30, 1e-3) << k;  // a step is step_m
  }
  // 600 m is 20 cells: the line would reach x = 30.25; a shorter one is cut by nothing here.
  EXPECT_NEAR(line.back().x, 30.25f, 1e-2);
  // Started near the grass, it stops at the last rock vertex (nearest-vertex class).
  const std::vector<Vec2> cut = surface_fall_line(s, {40.0f, 20.5f}, Class::rock, 600, 7.5);
  EXPECT_LT(cut.back().x, 44.5f);
  EXPECT_GT(cut.back().x, 44.0f);
  // A flat surface has no fall line: only the start.
  Terrain flat = synthetic_terrain(
      20, 20, 30, [](double, double) { return 500; }, Class::rock);
  EXPECT_EQ(
      surface_fall_line(build_surface(flat, flat_options(0)), {5, 5}, Class::rock, 300, 7.5).size(),
      1u);
}

// Issue 19: a stroke is a line of the terrain. The same surface line projected into two frames
// a degree of heading apart gives two paths, a pixel of arc length per step (a chord of at most
// a pixel), and the
// first frame's path carried to the second by its surface points lies on the second's.
TEST(SurfaceFallLine, ItsPictureMovesWithTheTerrain) {
  const Hills h = hills();
  // A long line from a point near the middle of the picture.
  const std::vector<Vec2> line =
      surface_fall_line(h.surface, {60.3f, 70.6f}, Class::evergreen, 3000, 5);
  ASSERT_GT(line.size(), 20u);
  const std::vector<Vec2> pa = project_surface_line(h.surface, line, h.a, h.ga, 1000);
  const std::vector<Vec2> pb = project_surface_line(h.surface, line, h.b, h.gb, 1000);
  ASSERT_GT(pa.size(), 10u);
  ASSERT_GT(pb.size(), 10u);
  for (const auto* p : {&pa, &pb})
    for (size_t k = 1; k < p->size(); ++k) {
      EXPECT_LE(length((*p)[k] - (*p)[k - 1]), 1.0001f) << k;
      EXPECT_GT(length((*p)[k] - (*p)[k - 1]), 0.7f) << k;
    }
  // Each grid point projects onto b's path: its distance to b's polyline is a small fraction
  // of a pixel (the polyline's chords of a curved projection).
  auto to_path = [&](Vec2 q) {
    float best = 1e9f;
    for (size_t k = 1; k < pb.size(); ++k) {
      const Vec2 d = pb[k] - pb[k - 1];
      const float u = std::clamp(dot(q - pb[k - 1], d) / dot(d, d), 0.0f, 1.0f);
      best = std::min(best, length(q - (pb[k - 1] + d * u)));
    }
    return best;
  };
  int checked = 0;
  for (size_t k = 0; k < line.size(); ++k) {
    const std::vector<Vec2> one = project_surface_line(h.surface, {line[k]}, h.b, h.gb, 2);
    if (one.empty()) break;
    const std::vector<Vec2> upto(line.begin(), line.begin() + long(k) + 1);
    if (project_surface_line(h.surface, upto, h.b, h.gb, 1000).size() >= pb.size()) break;
    EXPECT_LT(to_path(one[0]), 0.05f) << k;
    ++checked;
  }
  EXPECT_GT(checked, 5);
}

// Issue 19: the cliff strokes of a frame a degree of heading later are the same strokes, in
// continuous occupancy with the last frame's winners first; none stands on an earlier one.
TEST(SeededStrokes, ATurnKeepsTheStrokes) {
  Hills h = hills(Class::rock);
  const Image<float> depth01(320, 200, 0.5f);
  const Image<uint8_t> tone(320, 200, kMedium);
  ToneCuts cuts;
  Palette colors;
  StrokeOptions o;
  o.widths_px = {2, 3};
  o.overlap_px = 1;
  o.min_run_px = 3;
  auto frame = [&](const Camera& cam, GBuffer& g, const SeedLooks& previous, SeedLooks& painted) {
    const FallField field = fall_field(g.gradient, g, g.classes, 1);
    return seeded_strokes(Class::rock, seen_seeds(h.surface, cam, g, 0.5, 7), previous, painted,
                          h.surface, cam, field, g, tone, cuts, depth01, 1, colors, o, Haze{}, 7,
                          20);
  };
  SeedLooks wa, again, wb, fresh;
  const StrokeSet a = frame(h.a, h.ga, {}, wa);
  ASSERT_GT(a.strokes.size(), 300u);
  // The same frame again, its winners first: the same strokes.
  EXPECT_EQ(frame(h.a, h.ga, wa, again).strokes.size(), a.strokes.size());
  EXPECT_EQ(again.ids(), wa.ids());
  const StrokeSet b = frame(h.b, h.gb, wa, wb);
  const StrokeSet c = frame(h.b, h.gb, {}, fresh);
  auto kept = [&](const SeedLooks& next) {
    size_t n = 0;
    for (uint64_t id : wa.ids()) n += next.find(id) != nullptr;
    return n;
  };
  EXPECT_GT(double(kept(wb)), 0.95 * double(wa.looks.size())) << kept(wb);
  EXPECT_LE(kept(fresh), kept(wb));
  // Footprints of different strokes keep their reach: no stroke is drawn over an earlier one.
  for (size_t i = 0; i < std::min<size_t>(b.footprints.size(), 3000); ++i)
    for (size_t j = 0; j < i; ++j) {
      const Footprint &p = b.footprints[i], &q = b.footprints[j];
      if (p.id == q.id) continue;
      const float d = std::hypot(p.x - q.x, p.y - q.y);
      ASSERT_GE(d, std::max(0.56f, p.r + q.r - 0.45f) - 1e-4f) << i << " on " << j;
    }
}

}  // namespace panomap
