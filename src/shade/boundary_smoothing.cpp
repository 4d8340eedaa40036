#include "shade/boundary_smoothing.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <array>
#include <cmath>
#include <vector>

namespace panomap {

Image<Class> smooth_class_boundaries(const GBuffer& g, int radius) {
  const int W = g.width, H = g.height;
  Image<Class> out = g.classes;
  if (radius <= 0) return out;
  // Only pixels within `radius` of a class edge can change: find them with a separable
  // dilation of the edge mask, then filter just those.
  Image<uint8_t> edge(W, H, 0);
  tbb::parallel_for(0, H, [&](int y) {
    for (int x = 0; x < W; ++x) {
      size_t i = g.classes.index(x, y);
      if (!g.is_terrain(i)) continue;
      Class c = g.classes[i];
      if ((x + 1 < W && g.is_terrain(i + 1) && g.classes[i + 1] != c) ||
          (y + 1 < H && g.is_terrain(i + size_t(W)) && g.classes[i + size_t(W)] != c))
        edge[i] = 1;
    }
  });
  Image<uint8_t> near_h(W, H, 0), near(W, H, 0);
  tbb::parallel_for(0, H, [&](int y) {
    int last = -1000000;
    for (int x = 0; x < W; ++x) {
      if (edge(x, y)) last = x;
      if (x - last <= radius + 1) near_h(x, y) = 1;
    }
    last = 1000000;
    for (int x = W - 1; x >= 0; --x) {
      if (edge(x, y)) last = x;
      if (last - x <= radius + 1) near_h(x, y) = 1;
    }
  });
  // Vertically, both ways, in column strips walked row by row (streams through memory).
  tbb::parallel_for(tbb::blocked_range<int>(0, W, 256), [&](const tbb::blocked_range<int>& cols) {
    std::vector<int> last(size_t(cols.size()));
    std::fill(last.begin(), last.end(), -1000000);
    for (int y = 0; y < H; ++y)
      for (int x = cols.begin(); x < cols.end(); ++x) {
        int& l = last[size_t(x - cols.begin())];
        if (near_h(x, y)) l = y;
        if (y - l <= radius + 1) near(x, y) = 1;
      }
    std::fill(last.begin(), last.end(), 1000000);
    for (int y = H - 1; y >= 0; --y)
      for (int x = cols.begin(); x < cols.end(); ++x) {
        int& l = last[size_t(x - cols.begin())];
        if (near_h(x, y)) l = y;
        if (l - y <= radius + 1) near(x, y) = 1;
      }
  });
  // Large boxes are sampled on a lattice of at most 7 x 7 taps spread over the box: the vote
  // is the same up to sampling noise, and the cost per pixel stays constant as the radius
  // (one DEM cell in pixels) grows with the output size.
  const int n = std::min(2 * radius + 1, 7);
  std::vector<int> offs;
  for (int k = 0; k < n; ++k)
    offs.push_back(n == 1 ? 0 : int(std::lround(-radius + double(k) * 2 * radius / (n - 1))));
  tbb::parallel_for(0, H, [&](int y) {
    for (int x = 0; x < W; ++x) {
      const size_t i = g.classes.index(x, y);
      if (!near(x, y) || !g.is_terrain(i)) continue;
      std::array<int, kClassCount> count{};
      for (int dy : offs) {
        int yy = y + dy;
        if (yy < 0 || yy >= H) continue;
        for (int dx : offs) {
          int xx = x + dx;
          if (xx < 0 || xx >= W) continue;
          size_t j = g.classes.index(xx, yy);
          if (!g.is_terrain(j)) continue;
          float sep = float(std::max(std::abs(dx), std::abs(dy)));
          if (!g.continuous(i, j, sep)) continue;
          count[size_t(g.classes[j])]++;
        }
      }
      const Class own = g.classes[i];
      int best = count[size_t(own)];
      Class pick = own;
      for (int c = 1; c < kClassCount; ++c)
        if (count[size_t(c)] > best) {
          best = count[size_t(c)];
          pick = Class(c);
        }
      out[i] = pick;
    }
  });
  return out;
}

}  // namespace panomap
