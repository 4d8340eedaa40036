#include "strokes/painters.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "render/gbuffer.h"

namespace panomap {
namespace {

// Accumulates one stroke's coverage (area x the brush's alpha, clamped at 1 when flushed) and its
// alpha-weighted tone, then composites it over the layer in one go. Each brush sample stands for
// its share of the stroke's area and is spread over the pixels its small square covers, so a
// stroke a pixel or two wide is area-sampled, as a vector renderer covers it, not aliased.
struct Scratch {
  Image<float> alpha, tone;  // the band's rows: picture row y0 + r is row r
  int y0 = 0;
  std::vector<uint32_t> touched;
  // A sample stands for a square half a pixel wide around p: its paint goes to the pixels that
  // square overlaps, by the overlap.
  void put(Vec2 p, float a, float t) {
    if (a <= 0) return;
    const float lx = p.x - 0.25f, ly = p.y - 0.25f;
    const int x0 = int(std::floor(lx)), y0 = int(std::floor(ly));
    const float fx = std::min(1.0f, (float(x0 + 1) - lx) * 2),
                fy = std::min(1.0f, (float(y0 + 1) - ly) * 2);
    add(x0, y0, a * fx * fy, t);
    if (fx < 1) add(x0 + 1, y0, a * (1 - fx) * fy, t);
    if (fy < 1) add(x0, y0 + 1, a * fx * (1 - fy), t);
    if (fx < 1 && fy < 1) add(x0 + 1, y0 + 1, a * (1 - fx) * (1 - fy), t);
  }
  void add(int x, int y, float a, float t) {
    if (a <= 0 || !alpha.contains(x, y - y0)) return;
    const size_t i = alpha.index(x, y - y0);
    if (alpha[i] == 0) touched.push_back(uint32_t(i));
    alpha[i] += a;
    tone[i] += a * t;
  }
  void flush(Image<Rgba8>& layer, const Stroke& st) {
    const size_t offset = size_t(y0) * size_t(alpha.width());
    for (uint32_t i : touched) {
      const float a = std::min(1.0f, alpha[i]);
      if (a >= 0.5f / 255) paint_over(layer[offset + i], painted(st, tone[i] / alpha[i]), a);
      alpha[i] = tone[i] = 0;
    }
    touched.clear();
  }
};

// The step from path point i to the next (the last point repeats the step before it).
Vec2 step_of(const std::vector<Vec2>& pos, size_t i) {
  const Vec2 a = pos[i];
  const Vec2 nb = i + 1 < pos.size() ? pos[i + 1] : (i > 0 ? a + (a - pos[i - 1]) : a + Vec2{0, 1});
  return nb - a;
}

// How far from a path point, in rows, its samples can paint: half its step along, the half
// width across, and the pixel a sample's square spreads into.
float point_reach(float step, float half_width) {
  return 0.5f * step + half_width + 1.5f;
}

void paint_skeletal(const Stroke& st, const Brush& b, std::vector<uint8_t>& drawn,
                    Scratch& scratch) {
  const std::vector<Vec2>& pos = st.path;
  drawn.assign(pos.size(), 0);
  for (auto [first, last] : st.runs) std::fill(drawn.begin() + first, drawn.begin() + last, 1);
  std::vector<float> arc(pos.size(), 0);
  for (size_t i = 1; i < pos.size(); ++i) arc[i] = arc[i - 1] + length(pos[i] - pos[i - 1]);
  const float total = std::max(1.0f, arc.back() + 1.0f);
  const float w = st.width, hw = w / 2;
  // Samples about half a pixel apart across, at their centres, each for its share of the width.
  const int across = std::max(1, int(std::ceil(w / 0.5f)));
  const float step_o = w / float(across);
  const float band0 = float(scratch.y0), band1 = float(scratch.y0 + scratch.alpha.height());
  for (size_t i = 0; i < pos.size(); ++i) {
    if (!drawn[i]) continue;
    const Vec2 a = pos[i];
    const Vec2 seg = step_of(pos, i);
    const float sl = std::max(1e-3f, length(seg));
    const float reach = point_reach(sl, hw);
    if (a.y + reach < band0 || a.y - reach >= band1) continue;  // no sample in the band
    const Vec2 t = seg * (1.0f / sl), n{-t.y, t.x};
    // Cover from half a step behind to half a step ahead, so runs are continuous.
    const int along = std::max(1, int(std::ceil(sl / 0.5f)));
    const float step_s = sl / float(along), area = step_s * step_o;
    for (int ks = 0; ks < along; ++ks) {
      const float s = -0.5f * sl + (float(ks) + 0.5f) * step_s;
      const Vec2 c = a + t * s;
      const float u = (arc[i] + s + 0.5f) / total;
      const float flat = st.rimless ? std::min(1.0f, b.tone_across(u)) : 1.0f;
      for (int ko = 0; ko < across; ++ko) {
        const float off = -hw + (float(ko) + 0.5f) * step_o;
        const float v = (off + hw) / w;
        // tone_across is 1 for a brush without tone, as tone is here.
        float tone = st.rimless || b.tone.empty() ? flat : std::min(1.0f, b.tone_at(u, v));
        if ((v - 0.5f) * st.lit_side > 0) tone = lit_tone(tone, b.core_tone, std::abs(st.lit_side));
        scratch.put(c + n * off, b.alpha_at(u, v) * st.opacity * area, tone);
      }
    }
  }
}

// A brush's summed-area tables of alpha and alpha x tone, (w + 1) x (h + 1): the integral of
// the texels over any box, so a tree a few pixels wide is area-sampled (each pixel takes the mean
// of the brush over its footprint) rather than point-sampled at its centre, which aliases.
struct BrushIntegral {
  int w = 0, h = 0;
  std::vector<double> alpha, shade;  // row-major, (w + 1) per row
  explicit BrushIntegral(const Brush& b) : w(b.alpha.width()), h(b.alpha.height()) {
    alpha.assign(size_t(w + 1) * size_t(h + 1), 0);
    shade = alpha;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const size_t i = size_t(y + 1) * size_t(w + 1) + size_t(x + 1);
        const double a = b.alpha(x, y), t = b.tone.empty() ? 1.0 : b.tone(x, y);
        alpha[i] = a + alpha[i - 1] + alpha[i - size_t(w + 1)] - alpha[i - size_t(w + 2)];
        shade[i] = a * t + shade[i - 1] + shade[i - size_t(w + 1)] - shade[i - size_t(w + 2)];
      }
  }
  // A fractional texel coordinate on one axis of n texels, clamped: its texel and the
  // fraction into it.
  struct Axis {
    int i;
    double f;
  };
  static Axis axis(double x, int n) {
    x = std::clamp(x, 0.0, double(n));
    const int i = std::min(int(x), n - 1);
    return {i, x - i};
  }
  // The table at a fractional texel position: bilinear, which is exact for box texels.
  static double at(const std::vector<double>& s, int w, Axis x, Axis y) {
    const size_t r = size_t(w + 1), k = size_t(y.i) * r + size_t(x.i);
    const double fx = x.f, fy = y.f;
    return (s[k] * (1 - fx) + s[k + 1] * fx) * (1 - fy) +
           (s[k + r] * (1 - fx) + s[k + r + 1] * fx) * fy;
  }
};

// The items that reach into each band, in item order; reach[k] is item k's first and last
// band (last < first: none). A pass over the items per group of bands, in parallel, where one
// serial pass binning them all had been a large part of painting a preview's trees.
std::vector<std::vector<uint32_t>> band_lists(const std::vector<std::pair<int, int>>& reach,
                                              int bands) {
  std::vector<std::vector<uint32_t>> in_band(size_t(std::max(0, bands)));
  constexpr int kGroup = 8;
  tbb::parallel_for(0, (bands + kGroup - 1) / kGroup, [&](int grp) {
    const int b0 = grp * kGroup, b1 = std::min(bands, b0 + kGroup);
    for (uint32_t k = 0; k < reach.size(); ++k) {
      const int lo = std::max(b0, reach[k].first), hi = std::min(b1 - 1, reach[k].second);
      for (int band = lo; band <= hi; ++band) in_band[size_t(band)].push_back(k);
    }
  });
  return in_band;
}

// A tree's brush placed in the picture: its box in pixels and texels.
struct TreeStamp {
  const BrushIntegral* brush = nullptr;  // none: the tree paints nothing
  Rgb col, lift;
  float x0, y0, bw, bh;
  int ix0, iy0, ix1, iy1;
  bool mirrored;
};

// The stamps in the trees' order (empty ones kept, so each is found by its tree's index), set
// up in parallel.
std::vector<TreeStamp> tree_stamps(
    const std::vector<Tree>& trees, const std::array<std::vector<Brush>, kClassCount>& brushes,
    const std::array<std::vector<BrushIntegral>, kClassCount>& integrals, int W, int H) {
  std::vector<TreeStamp> stamps(trees.size());
  tbb::parallel_for(size_t(0), trees.size(), [&](size_t k) {
    const Tree& t = trees[k];
    const auto& set = brushes[size_t(t.cls)];
    if (t.brush >= set.size() || set[t.brush].alpha.empty()) return;
    const float bw = t.width, bh = bw * set[t.brush].aspect();
    const float x0 = t.x - bw / 2, y0 = t.y - bh;  // anchored bottom-centre on the seed
    const int ix0 = std::max(0, int(std::floor(x0))), iy0 = std::max(0, int(std::floor(y0)));
    const int ix1 = std::min(W, int(std::ceil(x0 + bw))), iy1 = std::min(H, int(std::ceil(t.y)));
    if (ix0 < ix1 && iy0 < iy1)
      stamps[k] = TreeStamp{&integrals[size_t(t.cls)][t.brush],
                            t.color,
                            t.lift,
                            x0,
                            y0,
                            bw,
                            bh,
                            ix0,
                            iy0,
                            ix1,
                            iy1,
                            t.mirrored};
  });
  return stamps;
}

}  // namespace

Image<Rgba8> paint_strokes(const std::vector<Stroke>& strokes, const std::vector<Brush>& brushes,
                           int W, int H) {
  Image<Rgba8> layer(W, H);
  // Row bands in parallel: each takes, in record order, the strokes that reach into it and
  // accumulates only its own rows, so every pixel sums the same samples in the same order and
  // sees the same strokes composited in the same order as one serial pass.
  constexpr int kBand = 64;
  const int bands = (H + kBand - 1) / kBand;
  // Each stroke's bands (its reach, in parallel), then each band's strokes in record order.
  std::vector<std::pair<int, int>> reach(strokes.size(), {0, -1});
  tbb::parallel_for(size_t(0), strokes.size(), [&](size_t k) {
    const Stroke& st = strokes[k];
    if (st.path.empty() || st.brush >= brushes.size()) return;
    float lo = 1e30f, hi = -1e30f;
    for (size_t i = 0; i < st.path.size(); ++i) {
      const float r = point_reach(std::max(1e-3f, length(step_of(st.path, i))), st.width / 2);
      lo = std::min(lo, st.path[i].y - r), hi = std::max(hi, st.path[i].y + r);
    }
    reach[k] = {std::clamp(int(std::floor(lo / kBand)), 0, bands - 1),
                std::clamp(int(std::floor(hi / kBand)), 0, bands - 1)};
  });
  const std::vector<std::vector<uint32_t>> in_band = band_lists(reach, bands);
  tbb::parallel_for(0, bands, [&](int band) {
    const int y0 = band * kBand, h = std::min(H, y0 + kBand) - y0;
    Scratch scratch{Image<float>(W, h, 0.0f), Image<float>(W, h, 0.0f), y0, {}};
    std::vector<uint8_t> drawn;
    for (uint32_t k : in_band[size_t(band)]) {
      const Stroke& st = strokes[k];
      paint_skeletal(st, brushes[st.brush], drawn, scratch);
      scratch.flush(layer, st);
    }
  });
  return layer;
}

Image<Rgba8> paint_water(const std::vector<Stroke>& strokes, const Image<uint8_t>& water) {
  const int W = water.width(), H = water.height();
  Image<Rgba8> layer(W, H);
  // A stroke covers each of its pixels once, so it is painted straight into the layer.
  for (const Stroke& st : strokes) {
    const int x = int(st.path.front().x), xe = int(st.path.back().x);
    const int y = int(std::floor(st.path.front().y));
    const float hw = st.width / 2;
    const int reach = int(std::ceil(hw));
    for (int dy = -reach; dy <= reach; ++dy) {
      const int yy = y + dy;
      if (yy < 0 || yy >= H) continue;
      const float across = 1.0f - std::min(1.0f, std::abs(float(dy)) / (hw + 0.5f));
      for (int xx = x; xx < xe; ++xx) {
        const size_t j = water.index(xx, yy);
        if (!water[j]) continue;  // clipped to the water
        const float s = float(xx - x) + 0.5f;
        const float a_end = std::min({1.0f, s / st.taper_px, (float(xe - x) - s) / st.taper_px});
        const uint8_t a = to_u8(st.opacity * a_end * across);
        if (a > 0) paint_over(layer[j], painted(st, 1), float(a) / 255.0f);
      }
    }
  }
  return layer;
}

Image<Rgba8> paint_trees(const std::vector<Tree>& trees,
                         const std::array<std::vector<Brush>, kClassCount>& brushes, int W, int H) {
  Image<Rgba8> layer(W, H);
  std::array<std::vector<BrushIntegral>, kClassCount> integrals;
  for (size_t k = 0; k < kClassCount; ++k)
    for (const Brush& b : brushes[k]) integrals[k].emplace_back(b);
  const std::vector<TreeStamp> stamps = tree_stamps(trees, brushes, integrals, W, H);
  constexpr int kBand = 32;
  const int bands = (H + kBand - 1) / kBand;
  std::vector<std::pair<int, int>> reach(stamps.size(), {0, -1});
  tbb::parallel_for(size_t(0), stamps.size(), [&](size_t k) {
    if (stamps[k].brush) reach[k] = {stamps[k].iy0 / kBand, (stamps[k].iy1 - 1) / kBand};
  });
  const std::vector<std::vector<uint32_t>> in_band = band_lists(reach, bands);
  tbb::parallel_for(0, bands, [&](int band) {
    const int by0 = band * kBand, by1 = std::min(H, by0 + kBand);
    // The tables at the pixel corners of one corner row, for alpha and alpha x tone: each
    // corner is shared by four pixels, so it is looked up once.
    std::vector<double> top_a, top_s, bot_a, bot_s;
    std::vector<BrushIntegral::Axis> columns;
    for (uint32_t k : in_band[size_t(band)]) {
      const TreeStamp& st = stamps[k];
      const BrushIntegral& b = *st.brush;
      // Texels per pixel, and the pixel's area in texels.
      const double sx = b.w / double(st.bw), sy = b.h / double(st.bh), area = sx * sy;
      // Mirrored, the table is read from its right edge: a pixel's integral is taken between
      // corners in decreasing order, so it comes out negated.
      const double sign = st.mirrored ? -1 : 1;
      const int ya = std::max(by0, st.iy0), yb = std::min(by1, st.iy1);
      const size_t n = size_t(st.ix1 - st.ix0) + 1;
      // The corner columns' texel coordinates, the same for every corner row.
      columns.resize(n);
      for (size_t i = 0; i < n; ++i) {
        const double tx0 = (st.ix0 + int(i) - st.x0) * sx, tx = st.mirrored ? b.w - tx0 : tx0;
        columns[i] = BrushIntegral::axis(tx, b.w);
      }
      auto corners = [&](int y, std::vector<double>& ca, std::vector<double>& cs) {
        ca.resize(n);
        cs.resize(n);
        const BrushIntegral::Axis ty = BrushIntegral::axis((y - st.y0) * sy, b.h);
        for (size_t i = 0; i < n; ++i) {
          ca[i] = BrushIntegral::at(b.alpha, b.w, columns[i], ty);
          cs[i] = BrushIntegral::at(b.shade, b.w, columns[i], ty);
        }
      };
      if (ya < yb) corners(ya, top_a, top_s);
      for (int y = ya; y < yb; ++y) {
        corners(y + 1, bot_a, bot_s);
        for (size_t i = 0; i + 1 < n; ++i) {
          const double a = sign * (bot_a[i + 1] - bot_a[i] - top_a[i + 1] + top_a[i]);
          if (a <= 0.004 * area) continue;
          const double sh = sign * (bot_s[i + 1] - bot_s[i] - top_s[i + 1] + top_s[i]);
          paint_over(layer(st.ix0 + int(i), y), st.col * float(sh / a) + st.lift, float(a / area));
        }
        std::swap(top_a, bot_a);
        std::swap(top_s, bot_s);
      }
    }
  });
  return layer;
}

Image<uint8_t> class_mask(const Image<uint8_t>& gflags, const Image<Class>& classes, Class cls) {
  Image<uint8_t> m(gflags.width(), gflags.height());
  tbb::parallel_for(0, m.height(), [&](int y) {
    for (size_t i = m.index(0, y), e = i + size_t(m.width()); i < e; ++i)
      m[i] = !(gflags[i] & kSky) && classes[i] == cls;
  });
  return m;
}

double coverage(const Image<Rgba8>& layer, const Image<uint8_t>& mask) {
  using Counts = std::pair<int64_t, int64_t>;
  const Counts n = tbb::parallel_reduce(
      tbb::blocked_range<int>(0, mask.height()), Counts{0, 0},
      [&](const tbb::blocked_range<int>& rows, Counts c) {
        for (int y = rows.begin(); y < rows.end(); ++y)
          for (size_t i = mask.index(0, y), e = i + size_t(mask.width()); i < e; ++i)
            if (mask[i]) {
              ++c.first;
              c.second += layer[i].a >= 64;
            }
        return c;
      },
      [](Counts a, Counts b) {
        return Counts{a.first + b.first, a.second + b.second};
      });
  return n.first ? double(n.second) / double(n.first) : 0;
}

}  // namespace panomap
