// tools/figures.cpp, the measure of the issues' figures from a --layers folder. Its texture
// figure divides the final's high-pass by the base's: the base as the final is painted, laid
// over the sky, not base.png's transparent (black) sky.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "io/image_io.h"

namespace panomap::test {
namespace {

// A layers folder of snow under a band of sky: the base a grey with a fine pattern (plus or
// minus `swing` DN, times `gain` in the final), the final the base laid over the sky.
std::string snow_under_sky(const std::string& name, double gain) {
  const std::string dir = fresh_dir(name);
  const int W = 96, H = 64, sky_rows = 20, swing = 20;
  Image<float> depth(W, H, 0.0f);
  Image<uint8_t> cls(W, H, 0), shade(W, H, 0);
  Image<Rgba8> base(W, H), sky(W, H), final_(W, H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t i = base.index(x, y);
      sky[i] = {200, 215, 235, 255};
      if (y < sky_rows) {
        final_[i] = sky[i];  // base.png stays transparent black here
        continue;
      }
      const int s = ((x * 7 + y * 13) % 5) - 2;  // -2..2
      const auto grey = [](int v) { return uint8_t(std::clamp(v, 0, 255)); };
      const uint8_t b = grey(150 + s * swing / 2), f = grey(150 + int(s * swing / 2 * gain));
      base[i] = {b, b, b, 255};
      final_[i] = {f, f, f, 255};
      depth[i] = 1000.0f + float(y);
      cls[i] = 2;  // snow
      shade[i] = 255;
    }
  write_float(dir + "/depth.tif", depth);
  write_gray8(dir + "/class.tif", cls);
  write_gray8(dir + "/shade.png", shade);
  write_rgba(dir + "/base.png", base, true);
  write_rgba(dir + "/sky.png", sky, true);
  write_rgba(dir + "/final.png", final_, true);
  return dir;
}

double snow_texture(const std::string& dir) {
  const CliRun r = run_binary(PANOMAP_FIGURES_BINARY, dir);
  EXPECT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
  return nlohmann::json::parse(r.out).at("texture_snow").get<double>();
}

TEST(Figures, TextureOfAnUnchangedBaseIsOneAlongTheSkyline) {
  // Read alone, base.png's sky is black: the skyline rows' 7x7 means took it in, and the base
  // measured far more texture than the same pixels in the final (0.77 here).
  EXPECT_NEAR(snow_texture(snow_under_sky("figures_same", 1.0)), 1.0, 0.01);
}

TEST(Figures, TextureGrowsWithTheFinalsContrast) {
  EXPECT_NEAR(snow_texture(snow_under_sky("figures_double", 2.0)), 2.0, 0.15);
}

}  // namespace
}  // namespace panomap::test
