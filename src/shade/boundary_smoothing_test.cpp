#include "shade/boundary_smoothing.h"

#include <gtest/gtest.h>

#include "core/hash.h"
#include "synthetic.h"

namespace panomap {
using namespace test;

TEST(BoundarySmoothing, StraightBoundaryStaysStraight) {
  GBuffer g = blank_gbuffer(80, 60, Class::grass);
  for (int y = 0; y < 60; ++y)
    for (int x = 40; x < 80; ++x) g.classes(x, y) = Class::rock;
  Image<Class> out = smooth_class_boundaries(g, 3);
  EXPECT_EQ(out, g.classes);
}

TEST(BoundarySmoothing, RemovesSinglePixelNoiseAndStaircases) {
  GBuffer g = blank_gbuffer(80, 60, Class::grass);
  g.classes(20, 20) = Class::rock;  // speck
  // A coarse staircase (4-px steps) between two classes along a diagonal.
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 80; ++x)
      if (x / 4 > y / 4 + 8) g.classes(x, y) = Class::snow;
  Image<Class> out = smooth_class_boundaries(g, 3);
  EXPECT_EQ(out(20, 20), Class::grass);
  // The corner pixels of the staircase move towards the diagonal.
  int changed = 0;
  for (size_t i = 0; i < out.size(); ++i) changed += out[i] != g.classes[i];
  EXPECT_GT(changed, 10);
}

TEST(BoundarySmoothing, NotAcrossDepthDiscontinuities) {
  GBuffer g = blank_gbuffer(40, 40, Class::grass);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x)
      if (y < 20) {
        g.classes(x, y) = Class::rock;
        g.distance(x, y) = 9000;
      }                             // far ridge
  g.classes(10, 25) = Class::rock;  // a speck on the near surface next to the far rock
  g.classes(10, 21) = Class::rock;  // rock touching the boundary on the near side
  Image<Class> out = smooth_class_boundaries(g, 3);
  // The far rock does not vote on near pixels: the speck by the edge is grass again, and the
  // far rock's boundary is untouched.
  EXPECT_EQ(out(10, 21), Class::grass);
  for (int x = 0; x < 40; ++x) EXPECT_EQ(out(x, 19), Class::rock);
}

// Away from depth breaks the running-sum vote must equal the plain (2r+1)^2 box vote, for
// every radius and any class pattern.
TEST(BoundarySmoothing, MatchesTheFullBoxVoteOnOneSurface) {
  for (int r : {1, 2, 4, 6}) {
    GBuffer g = blank_gbuffer(90, 70, Class::grass);
    for (size_t i = 0; i < g.classes.size(); ++i)
      g.classes[i] = Class(1 + hash(uint64_t(r), i) % 4);  // water, snow, rock, evergreen
    const Image<Class> out = smooth_class_boundaries(g, r);
    for (int y = 0; y < 70; ++y)
      for (int x = 0; x < 90; ++x) {
        std::array<int, kClassCount> count{};
        for (int yy = std::max(0, y - r); yy <= std::min(69, y + r); ++yy)
          for (int xx = std::max(0, x - r); xx <= std::min(89, x + r); ++xx)
            count[size_t(g.classes(xx, yy))]++;
        const Class own = g.classes(x, y);
        Class pick = own;
        for (int c = 1; c < kClassCount; ++c)
          if (count[size_t(c)] > count[size_t(pick)]) pick = Class(c);
        ASSERT_EQ(out(x, y), pick) << "r=" << r << " at " << x << "," << y;
      }
  }
}

}  // namespace panomap
