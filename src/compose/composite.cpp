#include "compose/composite.h"

#include <tbb/parallel_for.h>

#include "core/check.h"

namespace panomap {

void composite_over(Image<Rgba8>& out, const std::vector<const Image<Rgba8>*>& layers) {
  const int W = out.width(), H = out.height();
  for (const auto* l : layers) {
    PANOMAP_CHECK_EQ(l->width(), W);
    PANOMAP_CHECK_EQ(l->height(), H);
  }
  tbb::parallel_for(0, H, [&](int y) {
    for (int x = 0; x < W; ++x) {
      // Accumulate in float so the 8-bit rounding happens once per pixel.
      RgbaF acc = to_rgbaf(out(x, y));
      for (const auto* l : layers) {
        const Rgba8 p = (*l)(x, y);
        if (p.a > 0) acc = over(to_rgbaf(p), acc);
      }
      out(x, y) = to_rgba8(acc.c, 1.0f);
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

void tint(Image<RgbaF>& layer, const Image<float>& strength, Rgb color, float amount) {
  tbb::parallel_for(0, layer.height(), [&](int y) {
    for (int x = 0; x < layer.width(); ++x) {
      const float s = strength(x, y) * amount;
      RgbaF& p = layer(x, y);
      if (s > 0 && p.a > 0) p.c = mix(p.c, color, clamp01(s));
    }
  });
}

Image<Rgb16> composite16(const Image<RgbaF>& bottom,
                         const std::vector<const Image<Rgba8>*>& layers) {
  const int W = bottom.width(), H = bottom.height();
  for (const auto* l : layers) {
    PANOMAP_CHECK_EQ(l->width(), W);
    PANOMAP_CHECK_EQ(l->height(), H);
  }
  Image<Rgb16> out(W, H);
  tbb::parallel_for(0, H, [&](int y) {
    for (int x = 0; x < W; ++x) {
      RgbaF acc = bottom(x, y);
      for (const auto* l : layers) {
        const Rgba8 p = (*l)(x, y);
        if (p.a > 0) acc = over(to_rgbaf(p), acc);
      }
      out(x, y) = to_rgb16(acc.c);
    }
  });
  return out;
}

}  // namespace panomap
