#include "view/path.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/check.h"
#include "gdal_fixtures.h"

namespace panomap {
namespace {

std::string path_file(const std::string& name, const std::string& text) {
  const std::string p = test::temp_dir() + "/" + name;
  std::ofstream(p) << text;
  return p;
}

Camera still() {
  Camera c;
  c.width = 320;
  c.height = 180;
  c.target = {0, 0, 0};
  return orbit_camera(c, 270, 30, 20, 5000);
}

TEST(CameraPath, AFrameEveryOneOverFpsWithBothEnds) {
  CameraPath p;
  p.fps = 24;
  p.keyframes = {Keyframe{0.0, {}, {}}, Keyframe{0.5, {}, {}}};
  const std::vector<double> t = frame_times(p);
  ASSERT_EQ(t.size(), 13u) << "0.5 s at 24 fps";
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_NEAR(t.back(), 0.5, 1e-12);
  p.keyframes = {Keyframe{2.0, {}, {}}};
  EXPECT_EQ(frame_times(p).size(), 1u) << "one keyframe, one frame";
}

TEST(CameraPath, KeysPassThroughTheKeyframesAndLeftOutOnesAreTheStills) {
  const std::string f = path_file("p.toml", R"(fps = 10
[[keyframe]]
time_s = 0
camera.heading_deg = 260
[[keyframe]]
time_s = 1
camera.heading_deg = 270
light.altitude_deg = 50
[[keyframe]]
time_s = 3
camera.heading_deg = 300
)");
  const CameraPath p = read_camera_path(f);
  ASSERT_EQ(p.keyframes.size(), 3u);
  const Camera s = still();
  const Light l{225, 35};
  for (auto [t, h] : {std::pair{0.0, 260.0}, {1.0, 270.0}, {3.0, 300.0}})
    EXPECT_NEAR(view_at(p, t, s, l).camera.heading_deg, h, 1e-9) << t;
  EXPECT_NEAR(view_at(p, 1, s, l).light.altitude_deg, 50, 1e-9);
  EXPECT_NEAR(view_at(p, 0, s, l).light.altitude_deg, 35, 1e-9) << "left out: the still's";
  EXPECT_NEAR(view_at(p, 2, s, l).camera.tilt_deg, 30, 1e-9) << "never set: the still's";
  // Smooth: between keyframes the heading runs on without a kink at t = 1.
  const double d1 =
      view_at(p, 1.0, s, l).camera.heading_deg - view_at(p, 0.99, s, l).camera.heading_deg;
  const double d2 =
      view_at(p, 1.01, s, l).camera.heading_deg - view_at(p, 1.0, s, l).camera.heading_deg;
  EXPECT_NEAR(d1, d2, 0.02 * std::abs(d1));
}

TEST(CameraPath, TheStillsOwnKeysGiveTheStillsView) {
  const Camera s = still();
  const Camera c = orbit_camera(s, s.heading_deg, s.tilt_deg, s.fov_deg, s.distance_m);
  EXPECT_NEAR(c.focal_px, s.focal_px, 1e-9 * s.focal_px);
  double x = 0, y = 0;
  ASSERT_TRUE(c.project({100, 200, 50}, x, y));
  double sx = 0, sy = 0;
  ASSERT_TRUE(s.project({100, 200, 50}, sx, sy));
  EXPECT_NEAR(x, sx, 1e-6);
  EXPECT_NEAR(y, sy, 1e-6);
}

TEST(CameraPath, BadFilesNameTheLineAndTheKey) {
  auto why = [](const std::string& text) {
    try {
      read_camera_path(path_file("bad.toml", text));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(why("fps = 24\n").find("no [[keyframe]]"), std::string::npos);
  EXPECT_NE(why("[[keyframe]]\ntime_s = 1\n[[keyframe]]\ntime_s = 1\n").find("must increase"),
            std::string::npos);
  EXPECT_NE(why("[[keyframe]]\ntime_s = 0\ncamera.zoom = 2\n").find("camera.zoom"),
            std::string::npos);
  EXPECT_NE(why("[[keyframe]]\ncamera.tilt_deg = 20\n").find("without time_s"), std::string::npos);
  EXPECT_NE(why("[[keyframe]]\ntime_s = 0\ncamera.tilt_deg = 95\n").find("1 to 89"),
            std::string::npos);
  EXPECT_NE(why("fps = 0\n[[keyframe]]\ntime_s = 0\n").find("fps"), std::string::npos);
  EXPECT_NE(why("speed = 3\n[[keyframe]]\ntime_s = 0\n").find("speed"), std::string::npos);
  EXPECT_EQ(why("[[keyframe]]\ntime_s = 0\n"), "accepted");
}

}  // namespace
}  // namespace panomap
