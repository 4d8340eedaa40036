#include "strokes/trees.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/hash.h"

namespace panomap {

std::vector<TreeSeed> tree_seeds(const FallLines& lines, const GBuffer& g,
                                 const Image<Class>& classes, const Image<uint8_t>& tone,
                                 const Image<float>& depth01, const TreeOptions& o) {
  const int W = g.width, H = g.height;
  Image<uint8_t> used(W, H, 0);
  std::vector<TreeSeed> seeds;
  for (size_t k = 0; k < lines.count(); ++k) {
    auto path = lines.path(k);
    if (!is_forest(classes[path[0]])) continue;
    size_t len = 0;
    while (len < path.size()) {
      const uint32_t p = path[len];
      if (used[p]) {  // CircleAvailable fails: try the next path element
        len += 1;
        continue;
      }
      const int x = int(p % uint32_t(W)), y = int(p / uint32_t(W));
      const float s = tree_scale(o, depth01[p]);
      const float r = tree_radius(o, s);
      TreeSeed t;
      t.x = float(x) + 0.5f;
      t.y = float(y) + 0.5f;
      t.distance = g.distance[p];
      t.facing = g.facing[p];
      t.scale = s;
      t.cls = classes[p];
      t.tone = tone[p] == kNoTone ? uint8_t(kMedium) : tone[p];
      t.shade = g.in_shade(p);
      t.index = uint32_t(seeds.size());
      seeds.push_back(t);
      const int ri = int(std::ceil(r));
      for (int dy = -ri; dy <= ri; ++dy)
        for (int dx = -ri; dx <= ri; ++dx) {
          if (float(dx * dx + dy * dy) > r * r) continue;
          int xx = x + dx, yy = y + dy;
          if (xx >= 0 && yy >= 0 && xx < W && yy < H) used(xx, yy) = 1;
        }
      len += size_t(tree_stride(o, s, g.facing[p]));
    }
  }
  return seeds;
}

Image<Rgba8> paint_trees(const std::vector<TreeSeed>& seeds, const Image<float>& depth01,
                         const std::array<std::vector<Brush>, kClassCount>& brushes,
                         const std::array<Palette, kClassCount>& colors, const TreeOptions& o,
                         int W, int H) {
  Image<Rgba8> layer(W, H);
  // Back to front: far trees first, so near ones overlap them.
  std::vector<uint32_t> order(seeds.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [&](uint32_t a, uint32_t b) { return seeds[a].distance > seeds[b].distance; });
  struct Stamp {
    const Brush* brush;
    Rgb col;
    float x0, y0, bw, bh;
    int ix0, iy0, ix1, iy1;
  };
  std::vector<Stamp> stamps;
  stamps.reserve(order.size());
  for (uint32_t k : order) {
    const TreeSeed& t = seeds[k];
    const auto& set = brushes[size_t(t.cls)];
    if (set.empty()) continue;
    const Brush& b =
        set[std::min(set.size() - 1, size_t(hash_float(o.seed, t.index, 1) * float(set.size())))];
    const float d01 = depth01[layer.index(int(t.x), int(t.y))];
    const Palette& pal = colors[size_t(t.cls)];
    const Rgb base = pal.at(t.shade, t.tone, d01);
    const Rgb col = aerial(mix(base, pal.next_darker(t.shade, t.tone, d01),
                               float(o.darken_max) * hash_float(o.seed, t.index, 2)),
                           d01, o.aerial, o.haze);
    const float bw = std::max(1.0f, float(o.brush_width_px) * t.scale);
    const float bh = bw * b.aspect();
    // Anchored bottom-centre on the seed.
    const float x0 = t.x - bw / 2, y0 = t.y - bh;
    const int ix0 = std::max(0, int(std::floor(x0))), iy0 = std::max(0, int(std::floor(y0)));
    const int ix1 = std::min(W, int(std::ceil(x0 + bw))), iy1 = std::min(H, int(std::ceil(t.y)));
    if (ix0 < ix1 && iy0 < iy1) stamps.push_back({&b, col, x0, y0, bw, bh, ix0, iy0, ix1, iy1});
  }
  // Rows in bands, painted in parallel: each band composites, in the same back-to-front
  // order, every tree that reaches into it, so each pixel gets exactly the serial result.
  constexpr int kBand = 32;
  const int bands = (H + kBand - 1) / kBand;
  std::vector<std::vector<uint32_t>> in_band(size_t(std::max(0, bands)));
  for (uint32_t k = 0; k < stamps.size(); ++k)
    for (int band = stamps[k].iy0 / kBand; band <= (stamps[k].iy1 - 1) / kBand; ++band)
      in_band[size_t(band)].push_back(k);
  tbb::parallel_for(0, bands, [&](int band) {
    const int by0 = band * kBand, by1 = std::min(H, by0 + kBand);
    for (uint32_t k : in_band[size_t(band)]) {
      const Stamp& st = stamps[k];
      for (int y = std::max(by0, st.iy0); y < std::min(by1, st.iy1); ++y)
        for (int x = st.ix0; x < st.ix1; ++x) {
          const float u = (float(x) + 0.5f - st.x0) / st.bw, v = (float(y) + 0.5f - st.y0) / st.bh;
          if (u < 0 || u > 1 || v < 0 || v > 1) continue;
          const float a = st.brush->alpha_at(u, v);
          if (a <= 0.004f) continue;
          paint_over(layer(x, y), st.col * st.brush->tone_at(u, v), a);
        }
    }
  });
  return layer;
}

double density_cv(const std::vector<uint32_t>& trees, const GBuffer& g, const Image<Class>& classes,
                  double focal_px) {
  // Deciles of facing over forest pixels from a fine histogram (a sort of 12 M floats costs
  // a second at poster size).
  constexpr int kBins = 4096;
  std::vector<int64_t> hist(kBins, 0);
  auto bin = [](float f) { return std::min(kBins - 1, int(std::max(0.0f, f) * kBins)); };
  int64_t n_forest = 0;
  for (size_t i = 0; i < g.flags.size(); ++i)
    if (g.is_terrain(i) && is_forest(classes[i]) && g.facing[i] > 0) {
      hist[size_t(bin(g.facing[i]))]++;
      ++n_forest;
    }
  if (n_forest < 10 || trees.empty()) return 0;
  std::vector<int> decile_of_bin(kBins, 0);
  int64_t acc = 0;
  for (int b = 0; b < kBins; ++b) {
    decile_of_bin[size_t(b)] = std::min(9, int(acc * 10 / n_forest));
    acc += hist[size_t(b)];
  }
  auto decile = [&](float v) { return decile_of_bin[size_t(bin(v))]; };
  std::array<double, 10> area{}, count{};
  const double inv_f2 = 1.0 / (focal_px * focal_px);
  for (size_t i = 0; i < g.flags.size(); ++i)
    if (g.is_terrain(i) && is_forest(classes[i]) && g.facing[i] > 0)
      area[size_t(decile(g.facing[i]))] +=
          double(g.distance[i]) * g.distance[i] * inv_f2 / std::max(0.02f, g.facing[i]);
  for (uint32_t p : trees)
    if (g.facing[p] > 0) count[size_t(decile(g.facing[p]))] += 1;
  double mean = 0, sq = 0;
  int n = 0;
  for (int d = 0; d < 10; ++d) {
    if (area[size_t(d)] <= 0) continue;
    double dens = count[size_t(d)] / area[size_t(d)];
    mean += dens;
    sq += dens * dens;
    ++n;
  }
  if (n == 0 || mean <= 0) return 0;
  mean /= n;
  double var = std::max(0.0, sq / n - mean * mean);
  return std::sqrt(var) / mean;
}

std::vector<uint32_t> jittered_tree_pixels(const GBuffer& g, const Image<Class>& classes,
                                           size_t count, uint64_t seed) {
  std::vector<uint32_t> out;
  size_t forest = 0;
  for (size_t i = 0; i < g.flags.size(); ++i)
    if (g.is_terrain(i) && is_forest(classes[i])) ++forest;
  if (forest == 0 || count == 0) return out;
  const double cell = std::sqrt(double(forest) / double(count));
  const int nx = std::max(1, int(g.width / cell)), ny = std::max(1, int(g.height / cell));
  const double cw = double(g.width) / nx, ch = double(g.height) / ny;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      uint64_t id = uint64_t(j) * uint64_t(nx) + uint64_t(i);
      int x = std::min(g.width - 1, int((i + hash_float(seed, id, 11)) * cw));
      int y = std::min(g.height - 1, int((j + hash_float(seed, id, 12)) * ch));
      size_t p = g.flags.index(x, y);
      if (g.is_terrain(p) && is_forest(classes[p])) out.push_back(uint32_t(p));
    }
  return out;
}

}  // namespace panomap
