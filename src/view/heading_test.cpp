#include "view/heading.h"

#include <gtest/gtest.h>

#include <cmath>

#include "app/config.h"
#include "synthetic.h"

namespace panomap {
using namespace test;

namespace {
double heading_for(const Terrain& t, const Config& c) {
  return choose_heading(t, c.surface, c.camera, c.width, c.height);
}

// A square plain with one tall cone off-centre `toward` (0 = north, 90 = east, ...).
Terrain plain_with_cone(double toward) {
  const double cx = 0.35 * 12000 * std::sin(toward * M_PI / 180);
  const double cy = 0.35 * 12000 * std::cos(toward * M_PI / 180);
  return synthetic_terrain(121, 121, 100, [&](double x, double y) {
    return 500 + std::max(0.0, 2500 - 0.8 * std::hypot(x - cx, y - cy));
  });
}
}  // namespace

// The highest summit never stands in the foreground: of the four views, the one looking away
// from it (the cone right in front of the eye) is never chosen, wherever the cone is.
TEST(ChooseHeading, NeverPutsTheSummitInTheForeground) {
  const Config c = default_config();
  for (double toward : {0.0, 90.0, 180.0, 270.0}) {
    const double away = std::fmod(toward + 180, 360);
    EXPECT_NE(heading_for(plain_with_cone(toward), c), away) << "cone toward " << toward;
  }
}

// A view that nothing sets apart (a cone in the middle of a square plain) goes to north:
// maps are read north-up.
TEST(ChooseHeading, TiesGoNorth) {
  const Terrain cone = synthetic_terrain(121, 121, 100, [](double x, double y) {
    return 500 + std::max(0.0, 2500 - 0.8 * std::hypot(x, y));
  });
  EXPECT_EQ(heading_for(cone, default_config()), 0);
}

}  // namespace panomap
