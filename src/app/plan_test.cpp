#include "app/plan.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace panomap {
namespace {

// A tile paints the plan's water strokes as the untiled render does, so every field that the
// painters read must come back from the JSON (issue 18).
TEST(Plan, WaterStrokesComeBackWithEveryFieldThePaintersRead) {
  Plan p;
  p.commit = "test";
  p.grid = tile_grid(512, 256, 256, 64, 64);
  Stroke s;
  s.id = 123456789;
  s.cls = Class::water;
  s.path = {{1.5f, 2.5f}, {2.5f, 2.5f}, {3.5f, 2.5f}};
  s.runs = {{0, 2}};
  s.width = 2.5f;
  s.opacity = 0.7f;
  s.taper_px = 4;
  s.brush = 1;
  s.rimless = true;
  s.lit_side = -1.25f;
  s.color = {0.25f, 0.5f, 0.75f};
  s.lift = {0.125f, 0.0625f, 0.03125f};
  p.shared.water = {s};

  const auto path = std::filesystem::temp_directory_path() / "panomap_plan_test.json";
  std::ofstream(path) << plan_json(p);
  const Plan q = read_plan(path.string());
  std::filesystem::remove(path);

  ASSERT_EQ(q.shared.water.size(), 1u);
  const Stroke& t = q.shared.water[0];
  EXPECT_EQ(t.id, s.id);
  EXPECT_EQ(t.cls, s.cls);
  ASSERT_EQ(t.path.size(), s.path.size());
  for (size_t k = 0; k < s.path.size(); ++k) {
    EXPECT_EQ(t.path[k].x, s.path[k].x);
    EXPECT_EQ(t.path[k].y, s.path[k].y);
  }
  EXPECT_EQ(t.runs, s.runs);
  EXPECT_EQ(t.width, s.width);
  EXPECT_EQ(t.opacity, s.opacity);
  EXPECT_EQ(t.taper_px, s.taper_px);
  EXPECT_EQ(t.brush, s.brush);
  EXPECT_EQ(t.rimless, s.rimless);
  EXPECT_EQ(t.lit_side, s.lit_side);
  EXPECT_EQ(t.color.r, s.color.r);
  EXPECT_EQ(t.color.b, s.color.b);
  EXPECT_EQ(t.lift.r, s.lift.r);
  EXPECT_EQ(t.lift.g, s.lift.g);
  EXPECT_EQ(t.lift.b, s.lift.b);
}

}  // namespace
}  // namespace panomap
