// Glaciers from the snowline (issue 40): ice gathers above the equilibrium line and flows down
// the fall line until it has melted. Each cell gains ice in proportion to its height above
// the line and loses it, twice as fast, below it (the mass-balance gradient is steeper in the
// ablation zone, Benn & Evans 2010 ch. 2); the balance is routed downhill from the highest cell
// to the lowest, shared among the lower neighbours by slope (multiple-flow routing). A cell
// is ice where the flux through it stays positive: the balance-flux model of a steady
// glacier, which sends tongues down the valleys below big accumulation basins and leaves
// small, low summits bare.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "terrain/terrain.h"

namespace panomap {

Image<uint8_t> glacier_ice(const Terrain& t, const Image<float>& z, const Image<float>& snowline,
                           double ablation_ratio) {
  const int w = z.width(), h = z.height();
  Image<uint8_t> ice(w, h, 0);
  std::vector<uint32_t> order;
  bool any = false;
  for (size_t i = 0; i < z.size(); ++i) {
    if (t.state[i] == CellState::outside) continue;
    order.push_back(uint32_t(i));
    any |= z[i] >= snowline[i];
  }
  if (!any) return ice;
  // Highest first; ties in raster order, so the result is the same on every machine.
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return z[a] > z[b]; });
  std::vector<float> flux(z.size(), 0.0f);
  const double dx = t.dx, dy = t.dy;
  for (const uint32_t i : order) {
    const float above = z[i] - snowline[i];
    const double f = flux[i] + (above >= 0 ? above : ablation_ratio * above);
    if (f <= 0) continue;
    // Where an inventory was surveyed, its outlines are the glaciers: only the snow above the
    // line is the classifier's.
    if (!t.glaciers_known.empty() && t.glaciers_known[i] && above < 0) continue;
    ice[i] = 1;
    const int x = int(i % uint32_t(w)), y = int(i / uint32_t(w));
    double weights[8], sum = 0;
    size_t to[8];
    int n = 0;
    for (int ny = y - 1; ny <= y + 1; ++ny)
      for (int nx = x - 1; nx <= x + 1; ++nx) {
        if ((nx == x && ny == y) || !z.contains(nx, ny)) continue;
        const size_t j = z.index(nx, ny);
        if (t.state[j] == CellState::outside || z[j] >= z[i]) continue;
        const double d = std::hypot((nx - x) * dx, (ny - y) * dy);
        const double s = (z[i] - z[j]) / d;
        weights[n] = s * s;  // steeper neighbours take more (MFD with exponent 2)
        to[n++] = j;
        sum += s * s;
      }
    for (int k = 0; k < n; ++k) flux[to[k]] += float(f * weights[k] / sum);
  }
  return ice;
}

}  // namespace panomap
