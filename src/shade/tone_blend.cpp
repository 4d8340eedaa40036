#include "shade/tone_blend.h"

#include <tbb/parallel_for.h>

#include <cmath>

#include "shade/palette.h"

namespace panomap {
namespace {

constexpr uint8_t kNoSet = 255;

Rgb load(const Rgba8& p) {
  return to_rgb(p);
}
Rgb load(const RgbaF& p) {
  return p.c;
}
void store(Rgba8& p, Rgb c) {
  p = to_rgba8(c, p.a / 255.0f);
}
void store(RgbaF& p, Rgb c) {
  p.c = c;
}

// One pass along x (dx = 1) or y: the mean of the same-set pixels in the window where the window
// holds another tone of the set, or a pixel the previous pass changed.
template <typename Px>
void pass(const Image<Px>& in, Image<Px>& out, const Image<uint8_t>& set,
          const Image<uint8_t>& tone, const Image<uint8_t>& changed_in, Image<uint8_t>& changed_out,
          int r, bool along_x) {
  const int W = in.width(), H = in.height();
  tbb::parallel_for(0, H, [&](int y) {
    for (int x = 0; x < W; ++x) {
      const size_t i = in.index(x, y);
      out[i] = in[i];
      changed_out[i] = 0;
      if (set[i] == kNoSet) continue;
      Rgb sum{0, 0, 0};
      int n = 0;
      bool edge = false;
      for (int d = -r; d <= r; ++d) {
        const int xx = along_x ? x + d : x, yy = along_x ? y : y + d;
        if (xx < 0 || yy < 0 || xx >= W || yy >= H) continue;
        const size_t j = in.index(xx, yy);
        if (set[j] != set[i]) continue;
        edge |= tone[j] != tone[i] || (!changed_in.empty() && changed_in[j]);
        sum = sum + load(in[j]);
        ++n;
      }
      if (!edge) continue;
      store(out[i], sum * (1.0f / float(n)));
      changed_out[i] = 1;
    }
  });
}

template <typename Px>
void soften(Image<Px>& base, const GBuffer& g, const Image<Class>& classes,
            const Image<uint8_t>& tone, double radius_px) {
  const int r = int(std::lround(radius_px));
  if (r < 1 || base.empty()) return;
  Image<uint8_t> set(base.width(), base.height(), kNoSet);
  tbb::parallel_for(0, base.height(), [&](int y) {
    for (size_t i = set.index(0, y), e = i + size_t(set.width()); i < e; ++i)
      if (g.is_terrain(i) && tone[i] != kNoTone && classes[i] != Class::water)
        set[i] = uint8_t(int(classes[i]) * 2 + (g.in_shade(i) ? 1 : 0));
  });
  Image<Px> tmp(base.width(), base.height());
  Image<uint8_t> changed(base.width(), base.height(), 0), changed2(base.width(), base.height(), 0);
  pass(base, tmp, set, tone, Image<uint8_t>(), changed, r, true);
  pass(tmp, base, set, tone, changed, changed2, r, false);
}

}  // namespace

void soften_tone_edges(Image<Rgba8>& base, const GBuffer& g, const Image<Class>& classes,
                       const Image<uint8_t>& tone, double radius_px) {
  soften(base, g, classes, tone, radius_px);
}
void soften_tone_edges(Image<RgbaF>& base, const GBuffer& g, const Image<Class>& classes,
                       const Image<uint8_t>& tone, double radius_px) {
  soften(base, g, classes, tone, radius_px);
}

}  // namespace panomap
