#include "shade/shore.h"

#include <gtest/gtest.h>

#include "synthetic.h"

namespace panomap {
using namespace test;

// Water in the left 20 columns, land beyond: the shore is strongest on the first land pixel,
// fades over the width and is zero beyond it and on the water; a farther ridge (a depth jump)
// breaks it.
TEST(Shore, LightOnTheLandBesideTheWaterOnly) {
  GBuffer g = blank_gbuffer(60, 20, Class::grass);
  Image<Class> classes(60, 20, Class::grass);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) classes(x, y) = Class::water;
  for (int y = 10; y < 20; ++y)  // the lower half of the land lies on a surface far behind
    for (int x = 20; x < 60; ++x) g.distance(x, y) = 5000;
  const Image<float> s = shore_line(g, classes, 4);
  EXPECT_FLOAT_EQ(s(20, 5), 1.0f);
  EXPECT_GT(s(21, 5), s(22, 5));
  EXPECT_GT(s(23, 5), 0.0f);
  EXPECT_EQ(s(25, 5), 0.0f);
  EXPECT_EQ(s(10, 5), 0.0f) << "the water itself is not lit";
  EXPECT_EQ(s(20, 15), 0.0f) << "land on another surface than the water";
  EXPECT_EQ(shore_line(g, classes, 0)(20, 5), 0.0f) << "width 0: no shore";
}

}  // namespace panomap
