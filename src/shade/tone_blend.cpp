#include "shade/tone_blend.h"

#include <tbb/parallel_for.h>

#include <tbb/blocked_range.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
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

// One line (a row or a column), blended from its copy: a pixel with another tone of its set
// within r, or a pixel the other pass blended, takes the mean of its set's pixels within r.
// Window sums come from prefix sums per set present in the line, so the cost does not grow
// with r (at print size r is 27 px). `marks` (may be null) are the other pass's; `blended`
// (may be null) records this pass's.
class LineBlend {
 public:
  template <typename Px>
  void run(const Px* copy, Px* out, size_t stride, const uint8_t* sets, const uint8_t* tones,
           const uint8_t* marks, uint8_t* blended, int n, int r) {
    slot_.fill(-1);
    int m = 0;
    for (int j = 0; j < n; ++j)
      if (sets[j] != kNoSet && slot_[sets[j]] < 0) slot_[sets[j]] = m++;
    if (m == 0) return;
    const size_t N = size_t(n) + 1;
    count_.assign(size_t(m) * N, 0);
    same_.assign(size_t(m) * 3 * N, 0);
    sum_.assign(size_t(m) * 3 * N, 0.0);
    for (int s = 0; s < m; ++s) {
      int32_t* c = &count_[size_t(s) * N];
      int32_t* t = &same_[size_t(s) * 3 * N];
      double* v = &sum_[size_t(s) * 3 * N];
      for (int j = 0; j < n; ++j) {
        const bool in = sets[j] != kNoSet && slot_[sets[j]] == s;
        c[j + 1] = c[j] + in;
        for (int k = 0; k < 3; ++k) {
          t[size_t(k) * N + size_t(j) + 1] =
              t[size_t(k) * N + size_t(j)] + (in && tones[j] == k && !(marks && marks[j]));
        }
        const Rgb p = in ? load(copy[j]) : Rgb{0, 0, 0};
        v[size_t(j) + 1] = v[j] + p.r;
        v[N + size_t(j) + 1] = v[N + size_t(j)] + p.g;
        v[2 * N + size_t(j) + 1] = v[2 * N + size_t(j)] + p.b;
      }
    }
    for (int k = 0; k < n; ++k) {
      if (sets[k] == kNoSet || tones[k] > 2) continue;
      const size_t s = size_t(slot_[sets[k]]);
      const size_t lo = size_t(std::max(0, k - r)), hi = size_t(std::min(n, k + r + 1));
      const int32_t* c = &count_[s * N];
      const int32_t* t = &same_[(s * 3 + tones[k]) * N];
      const int32_t all = c[hi] - c[lo];
      if (all == t[hi] - t[lo]) continue;  // nothing else of its set nearby
      const double* v = &sum_[s * 3 * N];
      const double inv = 1.0 / all;
      store(out[size_t(k) * stride],
            Rgb{float((v[hi] - v[lo]) * inv), float((v[N + hi] - v[N + lo]) * inv),
                float((v[2 * N + hi] - v[2 * N + lo]) * inv)});
      if (blended) blended[k] = 1;
    }
  }

 private:
  std::array<int, 256> slot_;
  std::vector<int32_t> count_, same_;
  std::vector<double> sum_;
};

// Along x, in place: each row is copied first, so the window reads the unblended row. The rows
// run in parallel; `changed` records which pixels were blended.
template <typename Px>
void pass_x(Image<Px>& img, const Image<uint8_t>& set, const Image<uint8_t>& tone,
            Image<uint8_t>& changed, int r) {
  const int W = img.width();
  tbb::parallel_for(
      tbb::blocked_range<int>(0, img.height()), [&](const tbb::blocked_range<int>& rows) {
        LineBlend line;
        std::vector<Px> row(static_cast<size_t>(W));
        for (int y = rows.begin(); y < rows.end(); ++y) {
          const size_t o = img.index(0, y);
          std::copy(&img[o], &img[o] + W, row.begin());
          line.run(row.data(), &img[o], 1, &set[o], &tone[o], nullptr, &changed[o], W, r);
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
    LineBlend line;
    for (int x = x0; x < x1; ++x) {
      const size_t c = size_t(x - x0) * size_t(H);
      line.run(&copy[c], &img(x, 0), size_t(W), &sets[c], &tones[c], &marks[c], nullptr, H, r);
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
