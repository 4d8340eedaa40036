// Glaciers from the snowline (issue 40): ice gathers above the equilibrium line and flows down
// the fall line until it has melted. Each cell gains ice in proportion to its height above
// the line and loses it, twice as fast, below it (the mass-balance gradient is steeper in the
// ablation zone, Benn & Evans 2010 ch. 2); the balance is routed downhill from the highest cell
// to the lowest, shared among the lower neighbours by slope (multiple-flow routing). A cell
// is ice where the flux through it stays positive: the balance-flux model of a steady
// glacier, which sends tongues down the valleys below big accumulation basins and leaves
// small, low summits bare.
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "terrain/terrain.h"

namespace panomap {

// Each key is the height's bits, ordered as the heights are and inverted, above the cell's
// index: one parallel sort of unique keys gives the order of a stable sort.
std::vector<uint32_t> highest_first(const Image<float>& z, const Image<CellState>& state, float lo,
                                    float hi) {
  std::vector<uint64_t> keys;
  for (size_t i = 0; i < z.size(); ++i) {
    const float v = z[i] + 0.0f;  // -0 as +0: the two heights are equal
    if (state[i] == CellState::outside || !(v >= lo && v < hi)) continue;
    uint32_t b;
    std::memcpy(&b, &v, sizeof b);
    const uint32_t ascending = (b & 0x80000000u) ? ~b : (b | 0x80000000u);
    keys.push_back((uint64_t(~ascending) << 32) | uint64_t(i));
  }
  tbb::parallel_sort(keys.begin(), keys.end());
  std::vector<uint32_t> order(keys.size());
  tbb::parallel_for(size_t(0), keys.size(), [&](size_t k) { order[k] = uint32_t(keys[k]); });
  return order;
}

namespace {

// The height bands the ice is routed through, from the top: a band is sorted only when ice
// still flows into it, so the ice of a poster's grid, which ends well above the valleys, takes
// a few small sorts instead of one of all its 3.5 M cells (0.43 -> 0.04 s).
constexpr float kBandM = 250;

// One cell's balance routed to its lower neighbours by slope (multiple-flow routing);
// `pending` counts the cells below that hold flux.
void route(const Terrain& t, const Image<float>& z, uint32_t i, double f, std::vector<float>& flux,
           int64_t& pending) {
  const int w = z.width();
  const int x = int(i % uint32_t(w)), y = int(i / uint32_t(w));
  double weights[8], sum = 0;
  size_t to[8];
  int n = 0;
  for (int ny = y - 1; ny <= y + 1; ++ny)
    for (int nx = x - 1; nx <= x + 1; ++nx) {
      if ((nx == x && ny == y) || !z.contains(nx, ny)) continue;
      const size_t j = z.index(nx, ny);
      if (t.state[j] == CellState::outside || z[j] >= z[i]) continue;
      const double d = std::hypot((nx - x) * t.dx, (ny - y) * t.dy);
      const double s = (z[i] - z[j]) / d;
      weights[n] = s * s;  // steeper neighbours take more (MFD with exponent 2)
      to[n++] = j;
      sum += s * s;
    }
  for (int k = 0; k < n; ++k) {
    const bool had = flux[to[k]] > 0;
    flux[to[k]] += float(f * weights[k] / sum);
    pending += !had && flux[to[k]] > 0;
  }
}

}  // namespace

Image<uint8_t> glacier_ice(const Terrain& t, const Image<float>& z, const Image<float>& snowline,
                           double ablation_ratio) {
  Image<uint8_t> ice(z.width(), z.height(), 0);
  bool any = false;
  float lowest_line = std::numeric_limits<float>::infinity();
  for (size_t i = 0; i < z.size(); ++i) {
    if (t.state[i] == CellState::outside) continue;
    any |= z[i] >= snowline[i];
    lowest_line = std::min(lowest_line, snowline[i]);
  }
  if (!any) return ice;
  std::vector<float> flux(z.size(), 0.0f);
  // Highest first, band by band. Below every snowline each cell only loses ice, so once no
  // cell still to come holds flux, none can turn to ice: the walk stops.
  int64_t pending = 0;
  const float floor = float(t.min_height) - 1;
  for (float hi = std::numeric_limits<float>::infinity(), lo = lowest_line; hi > floor;
       hi = lo, lo = lo - kBandM < floor ? -std::numeric_limits<float>::infinity() : lo - kBandM) {
    for (const uint32_t i : highest_first(z, t.state, lo, hi)) {
      if (flux[i] > 0) --pending;
      const float above = z[i] - snowline[i];
      const double f = flux[i] + (above >= 0 ? above : ablation_ratio * above);
      if (f <= 0) continue;
      // Where an inventory was surveyed, its outlines are the glaciers: only the snow above the
      // line is the classifier's.
      if (!t.glaciers_known.empty() && t.glaciers_known[i] && above < 0) continue;
      ice[i] = 1;
      route(t, z, i, f, flux, pending);
    }
    if (pending == 0) break;
  }
  return ice;
}

}  // namespace panomap
