#include "shade/shore.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <tbb/parallel_for.h>

namespace panomap {

Image<float> shore_line(const GBuffer& g, const Image<Class>& classes, double width_px) {
  const int W = g.width, H = g.height;
  Image<float> s(W, H, 0.0f);
  if (!(width_px > 0)) return s;
  // Chamfer distance (1, sqrt 2) from water pixels, passed only between neighbours on one
  // surface, capped just beyond the width: two raster passes, O(1) per pixel at any width.
  const float far = float(width_px) + 2;
  // Distances never pass `far`, so only rows within reach of a water row take part: a map
  // with a few lakes costs a few bands, not two passes over the poster.
  const int reach = int(std::ceil(far)) + 1;
  std::vector<uint8_t> water_row(size_t(H), 0), active(size_t(H), 0);
  tbb::parallel_for(0, H, [&](int y) {
    for (int x = 0; x < W && !water_row[size_t(y)]; ++x) {
      const size_t i = s.index(x, y);
      water_row[size_t(y)] = g.is_terrain(i) && classes[i] == Class::water;
    }
  });
  for (int y = 0; y < H; ++y)
    if (water_row[size_t(y)])
      for (int k = std::max(0, y - reach); k <= std::min(H - 1, y + reach); ++k)
        active[size_t(k)] = 1;
  // Chamfer distance (1, sqrt 2) from water pixels, passed only between neighbours on one
  // surface, capped just beyond the width: two raster passes, O(1) per pixel at any width.
  Image<float> d(W, H, far);
  for (int y = 0; y < H; ++y)
    if (water_row[size_t(y)])
      for (int x = 0; x < W; ++x)
        if (const size_t i = d.index(x, y); g.is_terrain(i) && classes[i] == Class::water) d[i] = 0;
  auto relax = [&](int x, int y, int dx, int dy, float step) {
    const int xx = x + dx, yy = y + dy;
    if (!d.contains(xx, yy)) return;
    const size_t i = d.index(x, y), j = d.index(xx, yy);
    if (d[j] + step < d[i] && g.is_terrain(i) && g.is_terrain(j) && g.continuous(i, j, step))
      d[i] = d[j] + step;
  };
  constexpr float kDiag = 1.41421356f;
  for (int y = 0; y < H; ++y) {
    if (!active[size_t(y)]) continue;
    for (int x = 0; x < W; ++x) {
      relax(x, y, -1, 0, 1);
      relax(x, y, -1, -1, kDiag);
      relax(x, y, 0, -1, 1);
      relax(x, y, 1, -1, kDiag);
    }
  }
  for (int y = H - 1; y >= 0; --y) {
    if (!active[size_t(y)]) continue;
    for (int x = W - 1; x >= 0; --x) {
      relax(x, y, 1, 0, 1);
      relax(x, y, 1, 1, kDiag);
      relax(x, y, 0, 1, 1);
      relax(x, y, -1, 1, kDiag);
    }
  }
  const float w = float(width_px);
  tbb::parallel_for(0, H, [&](int y) {
    if (!active[size_t(y)]) return;
    for (int x = 0; x < W; ++x)
      if (const size_t i = s.index(x, y); d[i] > 0 && d[i] <= w) s[i] = 1.0f - (d[i] - 1.0f) / w;
  });
  return s;
}

void declare_keys(Keys& keys, ShoreOptions& o) {
  keys.pixels("coast.width_px", o.width_px, 0, 100, PixelScale::size, "-",
              "width of the light shore line where land meets water, at the reference width");
  keys.real("coast.strength", o.strength, 0, 1, "", "-", "shore line strength; 0 = none");
  keys.color("coast.color", o.color, "-", "colour of the shore line");
}

}  // namespace panomap
