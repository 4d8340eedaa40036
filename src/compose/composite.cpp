#include "compose/composite.h"

#include <tbb/parallel_for.h>

#include "core/check.h"

namespace panomap {

Rgba8 over(Rgba8 top, Rgba8 bottom) {
  const float ta = top.a / 255.0f, ba = bottom.a / 255.0f;
  const float oa = ta + ba * (1 - ta);
  if (oa <= 0) return {};
  const Rgb c = (to_rgb(top) * ta + to_rgb(bottom) * (ba * (1 - ta))) * (1.0f / oa);
  return to_rgba8(c, oa);
}

void composite_over(Image<Rgba8>& out, const std::vector<const Image<Rgba8>*>& layers) {
  const int W = out.width(), H = out.height();
  for (const auto* l : layers) {
    PANOMAP_CHECK_EQ(l->width(), W);
    PANOMAP_CHECK_EQ(l->height(), H);
  }
  tbb::parallel_for(0, H, [&](int y) {
    for (int x = 0; x < W; ++x) {
      // Accumulate in float so the 8-bit rounding happens once per pixel.
      const Rgba8 b = out(x, y);
      float a = b.a / 255.0f, r = b.r / 255.0f, g = b.g / 255.0f, bl = b.b / 255.0f;
      for (const auto* l : layers) {
        const Rgba8 p = (*l)(x, y);
        const float ta = p.a / 255.0f;
        if (ta <= 0) continue;
        const float oa = ta + a * (1 - ta);
        r = (p.r / 255.0f * ta + r * a * (1 - ta)) / oa;
        g = (p.g / 255.0f * ta + g * a * (1 - ta)) / oa;
        bl = (p.b / 255.0f * ta + bl * a * (1 - ta)) / oa;
        a = oa;
      }
      out(x, y) = to_rgba8(Rgb{r, g, bl}, 1.0f);
    }
  });
}

Image<Rgba8> composite(const std::vector<const Image<Rgba8>*>& layers) {
  PANOMAP_CHECK(!layers.empty());
  Image<Rgba8> out(layers[0]->width(), layers[0]->height());
  composite_over(out, layers);
  return out;
}

void tint(Image<Rgba8>& layer, const Image<float>& strength, Rgb color, float amount) {
  tbb::parallel_for(0, layer.height(), [&](int y) {
    for (int x = 0; x < layer.width(); ++x) {
      float s = strength(x, y) * amount;
      Rgba8& p = layer(x, y);
      if (s <= 0 || p.a == 0) continue;
      Rgba8 q = to_rgba8(mix(to_rgb(p), color, clamp01(s)), p.a / 255.0f);
      q.a = p.a;
      p = q;
    }
  });
}

}  // namespace panomap
