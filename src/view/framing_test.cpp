#include "view/framing.h"

#include <gtest/gtest.h>

#include <cmath>

namespace panomap {

namespace {
// A whole view of 800 x 500 whose terrain is a trapezoid, as a slab seen from above at an angle:
// its far edge at row 150 from x 300 to 500, its near edge past the bottom from x 100 to 700,
// with a notch in its left side (a ragged outline).
Camera whole_view() {
  Camera c;
  c.width = 800;
  c.height = 500;
  c.focal_px = 1000;
  c.cx = 400;
  c.cy = 250;
  c.eye = {0, 0, 0};
  c.forward = {0, 1, 0};
  c.right = {1, 0, 0};
  c.up = {0, 0, 1};
  return c;
}

// Terrain at a pixel position of `c`, through the normalised image plane (so any crop of the
// whole view sees the same trapezoid).
bool trapezoid(const Camera& c, double x, double y) {
  const double X = (x - c.cx) / c.focal_px, Y = (c.cy - y) / c.focal_px;
  const double row = 250 - 1000 * Y, col = 400 + 1000 * X;  // in the whole view's pixels
  if (row < 150) return false;
  const double f = (row - 150) / 350.0;  // 0 at the far edge, 1 at the bottom
  const double left = 300 - 200 * f, right = 500 + 200 * f;
  if (row > 300 && row < 320 && col < left + 30) return false;  // the notch
  return col >= left && col <= right;
}
}  // namespace

// The crop fills the frame (its borders on terrain), keeps the sky band, keeps the aspect and
// the eye, and frame_fill of the whole view shows what it fixed.
TEST(Framing, CropFillsTheFrameWithSkyAbove) {
  const Camera whole = whole_view();
  EXPECT_LT(frame_fill(whole, trapezoid, 0.3 * whole.height), 0.8);
  const auto c = fill_frame(whole, trapezoid, 0.12);
  ASSERT_TRUE(c.has_value());
  EXPECT_GE(frame_fill(*c, trapezoid, 0.12 * c->height), 0.995);
  EXPECT_EQ(c->width, whole.width);
  EXPECT_EQ(c->eye.x, whole.eye.x);
  EXPECT_GT(c->focal_px, whole.focal_px) << "a crop is a longer focal length";
  // The far edge (the horizon) sits near the sky band's foot.
  int first = -1;
  for (int y = 0; y < c->height && first < 0; ++y)
    if (trapezoid(*c, c->width / 2.0, y + 0.5)) first = y;
  EXPECT_NEAR(first, 0.12 * c->height, 0.03 * c->height);
}

// A sliver of terrain cannot fill a frame: the caller keeps its own view.
TEST(Framing, DegenerateTerrainGivesNoCrop) {
  auto sliver = [](const Camera& c, double x, double y) {
    const double row = 250 - 1000 * (c.cy - y) / c.focal_px;
    const double col = 400 + 1000 * (x - c.cx) / c.focal_px;
    return row > 200 && row < 203 && col > 100 && col < 700;
  };
  EXPECT_FALSE(fill_frame(whole_view(), sliver, 0.12).has_value());
}

}  // namespace panomap
