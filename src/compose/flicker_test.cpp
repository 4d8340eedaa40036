#include "compose/flicker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace panomap {
namespace {

// A camera looking down on the plane z = 0 from 1000 m, and the plane's distances.
FrameView plane(double x_eye, int w = 64, int h = 48) {
  FrameView f;
  f.camera.width = w;
  f.camera.height = h;
  f.camera.eye = {x_eye, 0, 1000};
  f.camera.forward = {0, 0, -1};
  f.camera.right = {1, 0, 0};
  f.camera.up = {0, 1, 0};
  f.camera.focal_px = 50;
  f.camera.cx = w / 2.0;
  f.camera.cy = h / 2.0;
  f.picture = Image<Rgba8>(w, h);
  f.distance = Image<float>(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Vec3d r = f.camera.ray(x + 0.5, y + 0.5);
      f.distance(x, y) = float(1000 / -r.z);
      // A texture fixed to the ground: a ramp in world x.
      const double gx = f.camera.eye.x + r.x * f.distance(x, y);
      f.picture(x, y) = Rgba8{uint8_t(128 + gx / 8), 90, 60, 255};
    }
  return f;
}

TEST(Flicker, NoneForAStillCameraOrATextureThatMovesWithTheGround) {
  EXPECT_NEAR(flicker(plane(0), plane(0)).mean, 0.0, 1e-9);
  const Flicker moved = flicker(plane(0), plane(30));  // 1.5 px to the side
  EXPECT_GT(moved.pixels, 40 * 40);
  EXPECT_LT(moved.mean, 0.6) << "the ramp is linear: bilinear reprojection recovers it";
}

TEST(Flicker, CountsWhatChangesOnTheGroundAndSkipsWhatIsHidden) {
  const FrameView a = plane(0);
  FrameView b = plane(30);
  for (int y = 0; y < 48; ++y) b.picture(10, y) = Rgba8{255, 255, 255, 255};  // a new stroke
  const Flicker f = flicker(a, b);
  EXPECT_GT(f.mean, 2.0);
  // A pixel the previous frame saw at another depth (occluded there) does not count.
  FrameView c = plane(30);
  FrameView hidden = a;
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) hidden.distance(x, y) *= 0.5f;
  EXPECT_EQ(flicker(hidden, c).pixels, 0);
  // Sky is not terrain.
  FrameView sky = plane(0);
  for (size_t i = 0; i < sky.distance.size(); ++i)
    sky.distance[i] = std::numeric_limits<float>::infinity();
  EXPECT_EQ(flicker(a, sky).pixels, 0);
}

TEST(Flicker, MeanDifference) {
  Image<Rgba8> a(4, 4, Rgba8{10, 10, 10, 255}), b = a;
  EXPECT_EQ(mean_difference(a, b), 0.0);
  b(0, 0) = Rgba8{40, 40, 40, 255};
  EXPECT_DOUBLE_EQ(mean_difference(a, b), 30.0 / 16);
}

}  // namespace
}  // namespace panomap
