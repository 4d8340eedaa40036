#include "core/image.h"

#include <gtest/gtest.h>

#include "core/color.h"
#include "core/hash.h"

namespace panomap {

TEST(Image, RowMajorContiguous) {
  Image<int> im(3, 2, 7);
  EXPECT_EQ(im.size(), 6u);
  im(2, 1) = 5;
  EXPECT_EQ(im[5], 5);
  EXPECT_EQ(im.row(1)[2], 5);
  EXPECT_TRUE(im.contains(2, 1));
  EXPECT_FALSE(im.contains(3, 0));
}

TEST(Hash, DeterministicAndUniform) {
  EXPECT_EQ(hash(1, 2), hash(1, 2));
  EXPECT_NE(hash(1, 2), hash(2, 2));
  double sum = 0;
  for (int i = 0; i < 10000; ++i) {
    float v = hash_float(7, uint64_t(i));
    ASSERT_GE(v, 0.0f);
    ASSERT_LT(v, 1.0f);
    sum += v;
  }
  EXPECT_NEAR(sum / 10000, 0.5, 0.02);
}

TEST(Color, HexRoundTrip) {
  Rgb c;
  ASSERT_TRUE(parse_hex_color("#ff8000", c));
  EXPECT_EQ(to_hex(c), "#ff8000");
  EXPECT_FALSE(parse_hex_color("ff8000", c));
  EXPECT_FALSE(parse_hex_color("#ff80zz", c));
}

}  // namespace panomap
