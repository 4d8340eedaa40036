#include "labels/prominence.h"

#include <algorithm>
#include <cstdint>
#include <numeric>

namespace panomap {
namespace {

struct UnionFind {
  std::vector<int32_t> parent;  // -1: not yet reached
  int32_t find(int32_t i) {
    while (parent[size_t(i)] != i) {
      parent[size_t(i)] = parent[size_t(parent[size_t(i)])];  // path halving
      i = parent[size_t(i)];
    }
    return i;
  }
};

}  // namespace

std::vector<Summit> prominent_summits(const Image<float>& height, const Image<CellState>& state,
                                      double min_prominence_m) {
  const int W = height.width(), H = height.height();
  const size_t n = height.size();
  auto in_picture = [&](size_t i) { return state.data()[i] != CellState::outside; };
  std::vector<int32_t> order;
  order.reserve(n);
  for (size_t i = 0; i < n; ++i)
    if (in_picture(i)) order.push_back(int32_t(i));
  if (order.empty()) return {};
  const float* h = height.data();
  // Highest first; ties by index, so plateaus resolve the same way every run.
  std::sort(order.begin(), order.end(),
            [&](int32_t a, int32_t b) { return h[a] != h[b] ? h[a] > h[b] : a < b; });
  UnionFind uf{std::vector<int32_t>(n, -1)};
  std::vector<int32_t> peak(n, -1);       // per root: its highest cell
  std::vector<double> prominence(n, -1);  // per summit cell, once it is merged into higher
  for (const int32_t c : order) {
    const int cx = c % W, cy = c / W;
    uf.parent[size_t(c)] = c;
    peak[size_t(c)] = c;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = cx + dx, y = cy + dy;
        if ((dx == 0 && dy == 0) || x < 0 || y < 0 || x >= W || y >= H) continue;
        const int32_t nb = int32_t(y) * W + x;
        if (uf.parent[size_t(nb)] < 0) continue;  // lower, or left out
        const int32_t ra = uf.find(nb), rc = uf.find(c);
        if (ra == rc) continue;
        // c is the saddle between the two regions: the lower summit's prominence ends here.
        const int32_t pa = peak[size_t(ra)], pc = peak[size_t(rc)];
        const bool a_higher = h[pa] > h[pc] || (h[pa] == h[pc] && pa < pc);
        const int32_t hi = a_higher ? pa : pc, lo = a_higher ? pc : pa;
        if (lo != c) prominence[size_t(lo)] = double(h[lo]) - double(h[c]);
        uf.parent[size_t(rc)] = ra;
        peak[size_t(ra)] = hi;
      }
  }
  const double lowest = double(h[order.back()]);
  for (const int32_t c : order)
    if (uf.find(c) == c) prominence[size_t(peak[size_t(c)])] = double(h[peak[size_t(c)]]) - lowest;
  auto on_edge = [&](int x, int y) {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int u = x + dx, v = y + dy;
        if (u < 0 || v < 0 || u >= W || v >= H) return true;
        if (!in_picture(size_t(v) * size_t(W) + size_t(u))) return true;
      }
    return false;
  };
  std::vector<Summit> out;
  for (const int32_t c : order) {
    const double p = prominence[size_t(c)];
    if (p < min_prominence_m || p <= 0) continue;
    const int x = c % W, y = c / W;
    if (on_edge(x, y)) continue;
    out.push_back({x, y, double(h[c]), p});
  }
  std::stable_sort(out.begin(), out.end(), [](const Summit& a, const Summit& b) {
    return a.prominence_m > b.prominence_m;
  });
  return out;
}

}  // namespace panomap
