// The direction field the fall lines follow (paper §4.3; notes §5.1): the G-buffer's downhill
// directions smoothed over about one DEM cell, masked by class and depth, with the labels
// that let the tracer skip the masks where they cannot matter.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "strokes/fall_lines.h"

namespace panomap {

namespace {

// Class code per pixel (0 for sky), with kEdge where an 8-neighbour lies across a depth break.
Image<uint8_t> field_labels(const GBuffer& g, const Image<Class>& classes) {
  const int W = g.width, H = g.height;
  Image<uint8_t> label(W, H, 0);
  tbb::parallel_for(0, H, [&](int y) {
    for (int x = 0; x < W; ++x) {
      const size_t i = label.index(x, y);
      if (!g.is_terrain(i)) continue;
      uint8_t lab = uint8_t(classes[i]);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if ((dx | dy) == 0 || !label.contains(xx, yy)) continue;
          const size_t j = label.index(xx, yy);
          if (g.is_terrain(j) && !g.continuous(i, j)) lab |= FallField::kEdge;
        }
      label[i] = lab;
    }
  });
  return label;
}

// One line of the masked box: cut into runs of one class away from silhouettes, where a
// prefix sum gives each box in O(1); pixels next to a depth jump sum their box explicitly
// with the distance test.
void box_line(const Vec2* in, const uint8_t* lab, const float* dist, Vec2* out, int n, int radius,
              float jump, std::vector<Vec2>& prefix) {
  prefix.resize(size_t(n) + 1);
  prefix[0] = {0, 0};
  for (int k = 0; k < n; ++k) prefix[size_t(k) + 1] = prefix[size_t(k)] + in[k];
  int a = 0;
  while (a < n) {
    const uint8_t l = lab[a];
    if (l == 0) {
      out[a] = {0, 0};
      ++a;
      continue;
    }
    if (l & FallField::kEdge) {
      Vec2 sum{0, 0};
      for (int d = -radius; d <= radius; ++d) {
        const int j = a + d;
        if (j < 0 || j >= n || (lab[j] & FallField::kClass) != (l & FallField::kClass)) continue;
        const float ta = dist[a], tb = dist[j];
        if (std::abs(ta - tb) <= jump * std::min(ta, tb) * float(std::abs(d))) sum = sum + in[j];
      }
      out[a] = sum;
      ++a;
      continue;
    }
    int b = a + 1;
    while (b < n && lab[b] == l) ++b;
    for (int k = a; k < b; ++k) {
      const int lo = std::max(a, k - radius), hi = std::min(b - 1, k + radius);
      out[k] = prefix[size_t(hi) + 1] - prefix[size_t(lo)];
    }
    a = b;
  }
}

// The columns of `rows` (the row pass's output) boxed and renormalised into `cur`, in blocks
// gathered into contiguous lines (cache-friendly).
void box_columns(const Image<Vec2>& rows, const Image<uint8_t>& label, const GBuffer& g, int radius,
                 Image<Vec2>& cur) {
  const int W = rows.width(), H = rows.height();
  constexpr int kBlock = 16;
  tbb::parallel_for(0, (W + kBlock - 1) / kBlock, [&](int bx) {
    const int x0 = bx * kBlock, nx = std::min(kBlock, W - x0);
    const size_t n = static_cast<size_t>(H);
    // Gather the block row by row (contiguous reads), then run each column as a line.
    std::vector<Vec2> in(n * kBlock), out(n), prefix;
    std::vector<uint8_t> lab(n * kBlock);
    std::vector<float> dist(n * kBlock);
    for (int y = 0; y < H; ++y) {
      const size_t row = rows.index(x0, y);
      for (int c = 0; c < nx; ++c) {
        const size_t k = size_t(c) * n + size_t(y);
        in[k] = rows[row + size_t(c)];
        lab[k] = label[row + size_t(c)];
        dist[k] = g.distance[row + size_t(c)];
      }
    }
    for (int c = 0; c < nx; ++c) {
      const size_t o = size_t(c) * n;
      box_line(&in[o], &lab[o], &dist[o], out.data(), H, radius, g.jump_per_px, prefix);
      for (int y = 0; y < H; ++y) in[o + size_t(y)] = out[size_t(y)];
    }
    for (int y = 0; y < H; ++y) {
      const size_t row = rows.index(x0, y);
      for (int c = 0; c < nx; ++c) {
        const Vec2 v = in[size_t(c) * n + size_t(y)];
        const float l = length(v);
        cur[row + size_t(c)] = l > 1e-6f ? v * (1.0f / l) : Vec2{0, 0};
      }
    }
  });
}

// Sets kClean where the 5x5 pixels around (all inside the window) share the pixel's class,
// with no edge and a defined direction. Rows first: `row` holds the label where the row's 5
// pixels are all good and alike, else 0; then a pixel is clean where its column's 5 entries
// of `row` are one nonzero label (the pass reads `row` only, so it may write the labels).
void mark_clean(FallField& f) {
  const int W = f.width, H = f.height;
  auto good = [&](size_t i) {
    const uint8_t l = f.label[i];
    return l != 0 && !(l & FallField::kEdge) && (f.dir[i][0] != 0 || f.dir[i][1] != 0);
  };
  Image<uint8_t> row(W, H, 0);
  tbb::parallel_for(0, H, [&](int y) {
    for (int x = 2; x + 2 < W; ++x) {
      const size_t i = row.index(x, y);
      bool ok = true;
      for (int d = -2; ok && d <= 2; ++d)
        ok = f.label[i + size_t(d)] == f.label[i] && good(i + size_t(d));
      row[i] = ok ? f.label[i] : 0;
    }
  });
  tbb::parallel_for(2, std::max(2, H - 2), [&](int y) {
    for (int x = 2; x + 2 < W; ++x) {
      const size_t i = row.index(x, y);
      bool ok = row[i] != 0;
      for (int d = -2; ok && d <= 2; ++d) ok = row[row.index(x, y + d)] == row[i];
      if (ok) f.label[i] |= FallField::kClean;
    }
  });
}

}  // namespace

FallField fall_field_labels(const GBuffer& g, const Image<Class>& classes) {
  FallField f;
  f.width = g.width;
  f.height = g.height;
  f.label = field_labels(g, classes);
  return f;
}

FallField fall_field(Image<Vec2> gradient, const GBuffer& g, const Image<Class>& classes,
                     int radius) {
  FallField f;
  const int W = g.width, H = g.height;
  f.width = W;
  f.height = H;
  f.label = field_labels(g, classes);
  // Box smoothing of the unit vectors, separable, masked by class and depth continuity, then
  // renormalised; two passes approximate a Gaussian.
  Image<Vec2> cur = std::move(gradient);
  Image<Vec2> tmp(radius > 0 ? W : 0, radius > 0 ? H : 0);
  for (int pass = 0; pass < (radius > 0 ? 2 : 0); ++pass) {
    tbb::parallel_for(0, H, [&](int y) {
      std::vector<Vec2> prefix;
      const size_t o = tmp.index(0, y);
      box_line(&cur[o], &f.label[o], &g.distance[o], &tmp[o], W, radius, g.jump_per_px, prefix);
    });
    box_columns(tmp, f.label, g, radius, cur);
  }
  f.dir = Image<std::array<int16_t, 2>>(W, H);
  tbb::parallel_for(0, H, [&](int y) {
    for (size_t i = f.dir.index(0, y), e = i + size_t(W); i < e; ++i)
      f.dir[i] = {int16_t(std::lround(cur[i].x * 32767)), int16_t(std::lround(cur[i].y * 32767))};
  });
  mark_clean(f);
  return f;
}

}  // namespace panomap
