#include "core/image.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "core/color.h"
#include "core/hash.h"
#include "core/vec.h"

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

// Storage comes from calloc with plain values left unwritten, big rasters prefaulted and
// filled in parallel: every pixel must still hold the fill, in every size class, and after
// the same memory is handed out again.
TEST(Image, FillHoldsForSmallAndPosterSizedRasters) {
  for (int round = 0; round < 2; ++round)
    for (int w : {1, 300, 3000}) {
      const int h = w == 1 ? 1 : 1500;
      Image<Rgba8> zero(w, h);
      Image<Rgba8> red(w, h, Rgba8{255, 0, 0, 255});
      Image<Vec2> v(w, h, Vec2{0.5f, -1});
      for (size_t i = 0; i < zero.size(); ++i) {
        ASSERT_EQ(zero[i], Rgba8{}) << w << " at " << i;
        ASSERT_EQ(red[i], (Rgba8{255, 0, 0, 255})) << w << " at " << i;
        ASSERT_EQ(v[i].x, 0.5f);
        ASSERT_EQ(v[i].y, -1.0f);
      }
      // Dirty the memory before it is freed: the next round's zero raster must not see it.
      for (size_t i = 0; i < zero.size(); ++i) zero[i] = Rgba8{1, 2, 3, 4};
      Image<Rgba8> copy = red;
      EXPECT_EQ(copy, red);
    }
}

// Huge pages where the system hands them out on request: a poster-sized raster's pages are
// then 2 MB each, one fault and one TLB entry where there were 512.
size_t anon_huge_kb() {
  std::ifstream f("/proc/self/smaps_rollup");
  for (std::string line; std::getline(f, line);)
    if (line.rfind("AnonHugePages:", 0) == 0) return std::stoul(line.substr(14));
  return 0;
}

TEST(Image, PosterSizedRastersAskForHugePages) {
  std::ifstream thp("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string mode;
  std::getline(thp, mode);
  if (mode.find("[madvise]") == std::string::npos)
    GTEST_SKIP() << "transparent huge pages are not on request here: " << mode;
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's allocator maps its own pages";
#endif
  for (const float fill : {0.0f, 1.0f}) {  // prefaulted, and filled in parallel
    release_kept_blocks();                 // a fresh block, not the last round's
    const size_t before = anon_huge_kb();
    Image<float> im(4096, 4096, fill);  // 64 MB
    // At least one: the kernel falls back to small pages where memory is fragmented.
    EXPECT_GE(anon_huge_kb(), before + 2048) << "fill " << fill;
    EXPECT_EQ(im[im.size() / 2], fill);
  }
}

// A freed poster-sized block is kept and handed out again for the same size, zeroed; kept
// blocks never take the process past its high-water mark: a fresh block beyond it first frees
// them (core/image.h).
TEST(Image, FreedLargeBlocksAreReusedZeroedWithinTheHighWaterMark) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "under AddressSanitizer large blocks go straight back to it";
#endif
  release_kept_blocks();
  const Rgba8* first = nullptr;
  {
    Image<Rgba8> a(3000, 1000, Rgba8{9, 9, 9, 9});  // 12 MB
    first = a.data();
  }
  EXPECT_EQ(kept_block_bytes(), size_t(3000) * 1000 * sizeof(Rgba8));
  {
    Image<Rgba8> b(3000, 1000);  // the same size: the kept block, zeroed
    EXPECT_EQ(b.data(), first);
    for (size_t i = 0; i < b.size(); i += 997) ASSERT_EQ(b[i], Rgba8{}) << i;
    EXPECT_EQ(kept_block_bytes(), 0u);
    Image<float> c(3000, 1000);  // 12 MB too, as bytes: the same block size is the key
  }
  EXPECT_EQ(kept_block_bytes(), 2 * size_t(3000) * 1000 * 4);
  {
    // 36 MB more than the 24 MB ever held: the kept blocks are freed first.
    Image<float> d(3000, 3000);
    EXPECT_EQ(kept_block_bytes(), 0u);
  }
  {
    // 12 MB beside the kept 36 MB would pass the 36 MB mark: the kept block is freed first.
    Image<float> e(3000, 1000);
    EXPECT_EQ(kept_block_bytes(), 0u);
  }
  {
    // 24 MB beside the kept 12 MB stays within the mark: that block is kept meanwhile.
    Image<float> f(3000, 2000);
    EXPECT_EQ(kept_block_bytes(), size_t(3000) * 1000 * 4);
  }
  release_kept_blocks();
  EXPECT_EQ(kept_block_bytes(), 0u);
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
