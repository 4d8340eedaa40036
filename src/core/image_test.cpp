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

// A freed poster-sized block is kept and handed out again, whole or cut, zeroed; kept
// blocks never take the process past its high-water mark: a fresh block beyond it first frees
// them (core/image.h).
TEST(Image, FreedLargeBlocksAreReusedZeroedWithinTheHighWaterMark) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "under AddressSanitizer large blocks go straight back to it";
#endif
  release_kept_blocks();
  // Blocks are whole 2 MB pieces: 12 MB of pixels hold 6 of them.
  const size_t piece = size_t(2) << 20, mb12 = size_t(3000) * 1000 * 4;
  const size_t kept12 = (mb12 + piece - 1) / piece * piece;
  const Rgba8* first = nullptr;
  {
    Image<Rgba8> a(3000, 1000, Rgba8{9, 9, 9, 9});
    first = a.data();
  }
  EXPECT_EQ(kept_block_bytes(), kept12);
  {
    Image<Rgba8> b(3000, 1000);  // the same size: the kept block, zeroed
    EXPECT_EQ(b.data(), first);
    for (size_t i = 0; i < b.size(); i += 997) ASSERT_EQ(b[i], Rgba8{}) << i;
    EXPECT_EQ(kept_block_bytes(), 0u);
    Image<float> c(3000, 1000);
  }
  EXPECT_EQ(kept_block_bytes(), 2 * kept12);
  {
    // 36 MB more than the 24 MB ever held: the kept blocks are freed first.
    Image<float> d(3000, 3000);
    EXPECT_EQ(kept_block_bytes(), 0u);
  }
  {
    // 12 MB beside the kept 36 MB would stay within the mark: it is cut from the kept block.
    Image<float> e(3000, 1000, 5.0f);
    EXPECT_GT(kept_block_bytes(), 0u);
  }
  release_kept_blocks();
  // One freed block serves two smaller ones, each zeroed, without a fresh mapping; freed again,
  // the two are joined and serve a block of the first size whole.
  const char* region = nullptr;
  {
    Image<Vec2> wide(3000, 1000, Vec2{7, 7});  // 24 MB
    region = reinterpret_cast<const char*>(wide.data());
  }
  const size_t kept24 = kept_block_bytes();
  EXPECT_EQ(kept24, 2 * kept12);
  {
    Image<float> h1(3000, 1000), h2(3000, 1000);
    const char* p1 = reinterpret_cast<const char*>(h1.data());
    const char* p2 = reinterpret_cast<const char*>(h2.data());
    EXPECT_EQ(p1, region);
    EXPECT_EQ(p2, region + kept12);
    for (size_t i = 0; i < h1.size(); i += 997) ASSERT_EQ(h1[i], 0.0f) << i;
    for (size_t i = 0; i < h2.size(); i += 997) ASSERT_EQ(h2[i], 0.0f) << i;
    EXPECT_EQ(kept_block_bytes(), 0u);
  }
  EXPECT_EQ(kept_block_bytes(), kept24);
  {
    Image<Vec2> again(3000, 1000);
    EXPECT_EQ(reinterpret_cast<const char*>(again.data()), region);
    EXPECT_EQ(kept_block_bytes(), 0u);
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
