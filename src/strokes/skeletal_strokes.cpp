#include "strokes/skeletal_strokes.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numeric>

#include "core/hash.h"

namespace panomap {
namespace {

// Accumulates one stroke's alpha as a max (so a stroke never double-blends itself), then
// composites it over the layer in one go.
struct Scratch {
  Image<uint8_t> alpha;
  std::vector<uint32_t> touched;
  void put(int x, int y, float a) {
    if (!alpha.contains(x, y) || a <= 0) return;
    uint8_t& d = alpha(x, y);
    uint8_t v = to_u8(a);
    if (d == 0 && v > 0) touched.push_back(uint32_t(alpha.index(x, y)));
    d = std::max(d, v);
  }
  void flush(Image<Rgba8>& layer, Rgb col) {
    for (uint32_t i : touched) {
      paint_over(layer[i], col, alpha[i] / 255.0f);
      alpha[i] = 0;
    }
    touched.clear();
  }
};

}  // namespace

StrokeLayer skeletal_strokes(Class cls, const FallLines& lines, const FallField& field,
                             const Image<uint8_t>& tone, const Image<float>& depth01,
                             const std::vector<Brush>& brushes, const Palette& colors,
                             const StrokeOptions& o) {
  const int W = lines.width, H = lines.height;
  const GBuffer& g = *field.gbuffer;
  StrokeLayer out;
  out.layer = Image<Rgba8>(W, H);
  Image<uint32_t> occupancy(W, H, 0);  // stroke id owning each footprint pixel, 0 = free
  Scratch scratch{Image<uint8_t>(W, H, 0), {}};
  std::vector<uint8_t> drawn;
  for (size_t k = 0; k < lines.count(); ++k) {
    auto path = lines.path(k);
    if ((*field.classes)[path[0]] != cls || brushes.empty() || o.widths_px.empty()) continue;
    const uint32_t id = uint32_t(k + 1);
    std::vector<Vec2> pos = path_positions(field, path);
    const double w = std::max(
        1.0, o.widths_px[std::min(o.widths_px.size() - 1,
                                  size_t(hash_float(o.seed, id, 1) * float(o.widths_px.size())))]);
    const double fw = std::max(1.0, w - o.overlap_px);
    const float fr = float(fw / 2);
    const int fri = int(std::ceil(fr));
    // Occupancy: test the footprint at each point against earlier strokes (a stroke never
    // blocks itself), drop visible runs shorter than min_run (specks), then mark what is
    // kept, so the footprints of dropped specks stay free for later strokes.
    drawn.assign(pos.size(), 0);
    auto for_disc = [&](size_t i, auto&& fn) {
      const int cx = int(std::floor(pos[i].x)), cy = int(std::floor(pos[i].y));
      for (int y = cy - fri; y <= cy + fri; ++y)
        for (int x = cx - fri; x <= cx + fri; ++x) {
          if (!occupancy.contains(x, y)) continue;
          bool in;
          if (fw <= 1) {
            in = x == cx && y == cy;
          } else {
            const float dx = float(x) + 0.5f - pos[i].x, dy = float(y) + 0.5f - pos[i].y;
            in = dx * dx + dy * dy <= fr * fr;
          }
          if (in && !fn(x, y)) return false;
        }
      return true;
    };
    for (size_t i = 0; i < pos.size(); ++i)
      drawn[i] = for_disc(i, [&](int x, int y) { return occupancy(x, y) == 0; });
    // The extension down the fall line goes on only while its footprints are free (it is
    // brushwork beyond the pruned path, never a reason to test the whole cap length).
    if (int(pos.size()) < o.extend_to_px && !pos.empty() && drawn.back()) {
      Vec2 p = pos.back();
      int px = int(std::floor(p.x)), py = int(std::floor(p.y));
      while (int(pos.size()) < o.extend_to_px && advance(field, cls, p, px, py)) {
        pos.push_back(p);
        const bool free =
            for_disc(pos.size() - 1, [&](int x, int y) { return occupancy(x, y) == 0; });
        if (!free) {
          pos.pop_back();
          break;
        }
        drawn.push_back(1);
      }
    }
    for (size_t i = 0; i < pos.size();) {
      if (!drawn[i]) {
        ++i;
        continue;
      }
      size_t j = i;
      while (j < pos.size() && drawn[j]) ++j;
      if (double(j - i) < o.min_run_px)
        std::fill(drawn.begin() + long(i), drawn.begin() + long(j), 0);
      i = j;
    }
    for (size_t i = 0; i < pos.size(); ++i) {
      if (!drawn[i]) continue;
      for_disc(i, [&](int x, int y) {
        occupancy(x, y) = id;
        return true;
      });
      out.footprints.push_back({pos[i].x, pos[i].y, fw <= 1 ? 0.0f : fr, id});
    }
    if (std::find(drawn.begin(), drawn.end(), 1) == drawn.end()) continue;
    ++out.count;

    // Skeletal stroke: brush u runs along the whole path's arc length, v across its width.
    std::vector<float> arc(pos.size(), 0);
    for (size_t i = 1; i < pos.size(); ++i) arc[i] = arc[i - 1] + length(pos[i] - pos[i - 1]);
    const float total = std::max(1.0f, arc.back() + 1.0f);
    const Brush& b = brushes[std::min(brushes.size() - 1,
                                      size_t(hash_float(o.seed, id, 2) * float(brushes.size())))];
    const uint32_t origin = path[0];
    const float d01 = depth01[origin];
    const bool shade = g.in_shade(origin);
    const int tn = tone[origin] == kNoTone ? int(kMedium) : int(tone[origin]);
    const Rgb col = aerial(mix(colors.at(shade, tn, d01), colors.next_darker(shade, tn, d01),
                               float(o.darken_max) * hash_float(o.seed, id, 3)),
                           d01, o.aerial, o.haze);
    const float hw = float(w / 2);
    for (size_t i = 0; i < pos.size(); ++i) {
      if (!drawn[i]) continue;
      const Vec2 a = pos[i];
      const Vec2 nb =
          i + 1 < pos.size() ? pos[i + 1] : (i > 0 ? a + (a - pos[i - 1]) : a + Vec2{0, 1});
      const Vec2 seg = nb - a;
      const float sl = std::max(1e-3f, length(seg));
      const Vec2 t = seg * (1.0f / sl), n{-t.y, t.x};
      // Cover from half a step behind to half a step ahead, so runs are continuous.
      for (float s = -0.5f * sl; s < 0.5f * sl; s += 0.5f) {
        const Vec2 c = a + t * s;
        const float u = (arc[i] + s + 0.5f) / total;
        for (float off = -hw; off <= hw; off += 0.5f) {
          const float v = (off + hw) / float(w);
          const float alpha = b.alpha_at(u, v) * float(o.opacity);
          const Vec2 p = c + n * off;
          scratch.put(int(std::floor(p.x)), int(std::floor(p.y)), alpha);
        }
      }
    }
    scratch.flush(out.layer, col);
  }
  int64_t cls_px = 0, covered = 0;
  for (size_t i = 0; i < out.layer.size(); ++i)
    if (g.is_terrain(i) && (*field.classes)[i] == cls) {
      ++cls_px;
      if (out.layer[i].a >= 64) ++covered;
    }
  out.coverage = cls_px ? double(covered) / double(cls_px) : 0;
  return out;
}

StrokeLayer water_strokes(const GBuffer& g, const Image<Class>& classes, const Image<Rgba8>& sky,
                          const WaterOptions& o) {
  const int W = g.width, H = g.height;
  StrokeLayer out;
  out.layer = Image<Rgba8>(W, H);
  // The sky's darkest and lightest colours (2nd and 98th luminance percentiles).
  std::vector<std::pair<float, Rgb>> sk;
  for (size_t i = 0; i < sky.size(); i += 97)
    sk.push_back({luminance(to_rgb(sky[i])), to_rgb(sky[i])});
  std::sort(sk.begin(), sk.end(), [](auto& a, auto& b) { return a.first < b.first; });
  const Rgb dark = sk.empty() ? Rgb{0.3f, 0.4f, 0.6f} : sk[sk.size() * 2 / 100].second;
  const Rgb light = sk.empty() ? Rgb{0.9f, 0.9f, 0.9f} : sk[sk.size() * 98 / 100].second;
  auto is_water = [&](size_t i) { return g.is_terrain(i) && classes[i] == Class::water; };
  // Water luminance range (2-98 %), from a histogram: luminance lies in [0, 1].
  constexpr int kBins = 1024;
  using Histogram = std::array<int64_t, kBins>;
  auto bin = [](float l) { return std::clamp(int(l * float(kBins)), 0, kBins - 1); };
  const Histogram hist = tbb::parallel_reduce(
      tbb::blocked_range<int>(0, H), Histogram{},
      [&](const tbb::blocked_range<int>& rows, Histogram h) {
        for (int y = rows.begin(); y < rows.end(); ++y)
          for (size_t i = g.flags.index(0, y), e = i + size_t(W); i < e; ++i)
            if (is_water(i)) h[size_t(bin(g.luminance[i]))]++;
        return h;
      },
      [](Histogram a, const Histogram& b) {
        for (size_t k = 0; k < a.size(); ++k) a[k] += b[k];
        return a;
      });
  const int64_t water_px = std::accumulate(hist.begin(), hist.end(), int64_t{0});
  if (water_px == 0) return out;
  auto percentile = [&](int64_t rank) {
    int64_t seen = 0;
    for (int k = 0; k < kBins; ++k)
      if ((seen += hist[size_t(k)]) > rank) return (float(k) + 0.5f) / float(kBins);
    return 1.0f;
  };
  const float lo = percentile(water_px * 2 / 100), hi = percentile(water_px * 98 / 100);
  const int spacing = std::max(2, int(std::lround(o.row_spacing_px)));
  const float hw = float(std::max(1.0, o.width_px)) / 2;
  const int reach = int(std::ceil(hw));
  // A stroke covers each of its pixels once, so it is painted straight into the layer.
  for (int row = 0; row * spacing < H; ++row) {
    const int y = row * spacing + int(hash_float(o.seed, uint64_t(row), 7) * float(spacing));
    if (y >= H) break;
    int x = 0;
    while (x < W) {
      if (!is_water(g.flags.index(x, y))) {
        ++x;
        continue;
      }
      const uint64_t id = uint64_t(y) * uint64_t(W) + uint64_t(x);
      const float len =
          float(o.min_length_px + (o.max_length_px - o.min_length_px) * hash_float(o.seed, id, 8));
      const int gap = int(std::lround(len * (0.2 + 0.8 * hash_float(o.seed, id, 9))));
      const int xe = std::min(W, x + std::max(2, int(len)));
      const int xm = std::min(W - 1, (x + xe) / 2);
      const size_t ci = g.flags.index(xm, y);
      const float lum = hi > lo ? clamp01((g.luminance[ci] - lo) / (hi - lo)) : 0.5f;
      const Rgb col = mix(dark, light, lum);
      const float taper = std::max(1.0f, len * 0.25f);
      for (int dy = -reach; dy <= reach; ++dy) {
        const int yy = y + dy;
        if (yy < 0 || yy >= H) continue;
        const float across = 1.0f - std::min(1.0f, std::abs(float(dy)) / (hw + 0.5f));
        for (int xx = x; xx < xe; ++xx) {
          const size_t j = g.flags.index(xx, yy);
          if (!is_water(j)) continue;  // clipped to the water
          const float s = float(xx - x) + 0.5f;
          const float a_end = std::min({1.0f, s / taper, (float(xe - x) - s) / taper});
          const uint8_t a = to_u8(float(o.opacity) * a_end * across);
          if (a > 0) paint_over(out.layer[j], col, float(a) / 255.0f);
        }
      }
      ++out.count;
      x = xe + gap;
    }
  }
  const int64_t covered = tbb::parallel_reduce(
      tbb::blocked_range<int>(0, H), int64_t{0},
      [&](const tbb::blocked_range<int>& rows, int64_t n) {
        for (int y = rows.begin(); y < rows.end(); ++y)
          for (size_t i = g.flags.index(0, y), e = i + size_t(W); i < e; ++i)
            n += is_water(i) && out.layer[i].a >= 64;
        return n;
      },
      std::plus<>());
  out.coverage = water_px ? double(covered) / double(water_px) : 0;
  return out;
}

}  // namespace panomap
