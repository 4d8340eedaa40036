#include "compose/color_transfer.h"

#include <gtest/gtest.h>

#include "compose/composite.h"
#include "core/hash.h"

namespace panomap {

namespace {
Image<Rgba8> noise(int w, int h, uint64_t seed, Rgb base, float spread) {
  Image<Rgba8> im(w, h);
  for (size_t i = 0; i < im.size(); ++i) {
    Rgb c{base.r + spread * (hash_float(seed, i, 0) - 0.5f),
          base.g + spread * (hash_float(seed, i, 1) - 0.5f),
          base.b + spread * (hash_float(seed, i, 2) - 0.5f)};
    im[i] = to_rgba8(c, 1);
  }
  return im;
}
}  // namespace

// Reinhard transfer matches each channel's mean and spread to the target's, measured before
// clamping (notes A16): |dmean| <= 0.02 sigma_target, |dsigma|/sigma_target <= 2 %.
TEST(ColorTransfer, MatchesTargetStatistics) {
  const Image<Rgba8> src = noise(120, 90, 1, {0.3f, 0.5f, 0.3f}, 0.3f);
  const Image<Rgba8> tgt = noise(100, 70, 2, {0.6f, 0.45f, 0.35f}, 0.5f);
  for (TransferSpace space : {TransferSpace::lab, TransferSpace::rgb}) {
    const ChannelStats got = channel_stats(transfer_unclamped(src, tgt, space));
    const ChannelStats want = channel_stats(to_space(tgt, space));
    for (size_t c = 0; c < 3; ++c) {
      EXPECT_LE(std::abs(got.mean[c] - want.mean[c]), 0.02 * want.sigma[c]) << c;
      EXPECT_LE(std::abs(got.sigma[c] - want.sigma[c]) / want.sigma[c], 0.02) << c;
    }
  }
  // And the clamped 8-bit result moves the source's mean colour towards the target's.
  const Image<Rgba8> out = color_transfer(src, tgt, TransferSpace::lab);
  double sr = 0, orr = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    sr += src[i].r;
    orr += out[i].r;
  }
  EXPECT_GT(orr / out.size(), sr / out.size() + 30);
}

TEST(Composite, OverOperatorAndOrder) {
  Image<Rgba8> bottom(2, 1, Rgba8{0, 0, 255, 255});
  Image<Rgba8> top(2, 1, Rgba8{255, 0, 0, 0});
  top(1, 0) = {255, 0, 0, 128};
  Image<Rgba8> out = composite({&bottom, &top});
  EXPECT_EQ(out(0, 0), (Rgba8{0, 0, 255, 255}));
  EXPECT_NEAR(out(1, 0).r, 128, 1);
  EXPECT_NEAR(out(1, 0).b, 127, 1);
  EXPECT_EQ(out(1, 0).a, 255);
}

}  // namespace panomap
