#include "shade/tone_blend.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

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

// The mean of the same-set pixels of `line` (n values, their sets in `sets`) within r of k.
template <typename Px>
Rgb window_mean(const Px* line, const uint8_t* sets, int n, int k, int r) {
  Rgb sum{0, 0, 0};
  int count = 0;
  for (int j = std::max(0, k - r); j <= std::min(n - 1, k + r); ++j) {
    if (sets[j] != sets[k]) continue;
    sum = sum + load(line[j]);
    ++count;
  }
  return sum * (1.0f / float(count));
}

// Whether the window around k holds another tone of k's set, or a pixel the other pass blended.
bool near_edge(const uint8_t* sets, const uint8_t* tones, const uint8_t* marked, int n, int k,
               int r) {
  for (int j = std::max(0, k - r); j <= std::min(n - 1, k + r); ++j) {
    if (sets[j] == sets[k] && (tones[j] != tones[k] || (marked && marked[j]))) return true;
  }
  return false;
}

// Along x, in place: each row is copied first, so the window reads the unblended row. The rows
// run in parallel; `changed` records which pixels were blended.
template <typename Px>
void pass_x(Image<Px>& img, const Image<uint8_t>& set, const Image<uint8_t>& tone,
            Image<uint8_t>& changed, int r) {
  const int W = img.width();
  tbb::parallel_for(0, img.height(), [&](int y) {
    const size_t o = img.index(0, y);
    std::vector<Px> row(&img[o], &img[o] + W);
    for (int x = 0; x < W; ++x) {
      if (set[o + size_t(x)] == kNoSet || !near_edge(&set[o], &tone[o], nullptr, W, x, r)) continue;
      store(img[o + size_t(x)], window_mean(row.data(), &set[o], W, x, r));
      changed[o + size_t(x)] = 1;
    }
  });
}

// Along y, in place: strips of columns (pixels, sets, tones, marks) are copied out column-major
// (a small buffer, not a second picture), then each column is blended from the copy.
template <typename Px>
void pass_y(Image<Px>& img, const Image<uint8_t>& set, const Image<uint8_t>& tone,
            const Image<uint8_t>& changed, int r) {
  const int W = img.width(), H = img.height();
  constexpr int kStrip = 32;
  tbb::parallel_for(0, (W + kStrip - 1) / kStrip, [&](int strip) {
    const int x0 = strip * kStrip, x1 = std::min(W, x0 + kStrip);
    const size_t n = size_t(x1 - x0) * size_t(H);
    std::vector<Px> copy(n);
    std::vector<uint8_t> sets(n), tones(n), marks(n);
    for (int y = 0; y < H; ++y)
      for (int x = x0; x < x1; ++x) {
        const size_t k = size_t(x - x0) * size_t(H) + size_t(y), i = img.index(x, y);
        copy[k] = img[i];
        sets[k] = set[i];
        tones[k] = tone[i];
        marks[k] = changed[i];
      }
    for (int x = x0; x < x1; ++x) {
      const size_t c = size_t(x - x0) * size_t(H);
      for (int y = 0; y < H; ++y) {
        if (sets[c + size_t(y)] == kNoSet || !near_edge(&sets[c], &tones[c], &marks[c], H, y, r))
          continue;
        store(img(x, y), window_mean(&copy[c], &sets[c], H, y, r));
      }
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
  Image<uint8_t> changed(base.width(), base.height(), 0);
  pass_x(base, set, tone, changed, r);
  pass_y(base, set, tone, changed, r);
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
