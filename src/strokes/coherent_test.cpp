#include "strokes/coherent.h"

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
Hills hills() {
  Hills h;
  const Terrain t = synthetic_terrain(
      120, 120, 30,
      [](double x, double y) { return 300 + 120 * std::sin(x / 400) * std::cos(y / 500); },
      Class::evergreen);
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
