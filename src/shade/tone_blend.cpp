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
// Window sums come from prefix sums over each set's own pixels in line order (the line's
// prefix sums with the other sets' pixels, which add nothing, left out), and a window's ends
// are found by two cursors per set that only move forward: O(n) a line, whatever r (at print
// size r is 27 px) and however many sets the line crosses. `marks` (may be null) are the other
// pass's; `blended` (may be null) records this pass's.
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
    // The members of each set, in line order: set s holds pos_[first_[s] .. first_[s + 1]).
    first_.assign(size_t(m) + 1, 0);
    for (int j = 0; j < n; ++j)
      if (sets[j] != kNoSet) ++first_[size_t(slot_[sets[j]]) + 1];
    for (int s = 0; s < m; ++s) first_[size_t(s) + 1] += first_[size_t(s)];
    pos_.resize(first_[size_t(m)]);
    fill_ = first_;
    for (int j = 0; j < n; ++j)
      if (sets[j] != kNoSet) pos_[fill_[size_t(slot_[sets[j]])]++] = j;
    // Prefix sums per set, one entry more than its members, at first_[s] + s.
    const size_t P = pos_.size() + size_t(m);
    same_.assign(3 * P, 0);
    sum_.assign(3 * P, 0.0);
    for (int s = 0; s < m; ++s) {
      const size_t o = first_[size_t(s)] + size_t(s);
      for (size_t q = first_[size_t(s)], i = o; q < first_[size_t(s) + 1]; ++q, ++i) {
        const int j = pos_[q];
        for (size_t k = 0; k < 3; ++k)
          same_[k * P + i + 1] = same_[k * P + i] + (tones[j] == k && !(marks && marks[j]));
        const Rgb p = load(copy[j]);
        sum_[i + 1] = sum_[i] + p.r;
        sum_[P + i + 1] = sum_[P + i] + p.g;
        sum_[2 * P + i + 1] = sum_[2 * P + i] + p.b;
      }
    }
    lo_ = first_;  // per set, its first member at or after the window's start
    hi_ = first_;  // and after its end
    for (int k = 0; k < n; ++k) {
      if (sets[k] == kNoSet || tones[k] > 2) continue;
      const size_t s = size_t(slot_[sets[k]]), end = first_[s + 1];
      const int lo = k - r, hi = k + r + 1;
      while (lo_[s] < end && pos_[lo_[s]] < lo) ++lo_[s];
      while (hi_[s] < end && pos_[hi_[s]] < hi) ++hi_[s];
      const size_t a = lo_[s] + s, b = hi_[s] + s;  // prefix indices
      const size_t tk = size_t(tones[k]) * P;
      const int32_t all = int32_t(b - a);
      if (all == same_[tk + b] - same_[tk + a]) continue;  // nothing else of its set nearby
      const double inv = 1.0 / all;
      store(out[size_t(k) * stride],
            Rgb{float((sum_[b] - sum_[a]) * inv), float((sum_[P + b] - sum_[P + a]) * inv),
                float((sum_[2 * P + b] - sum_[2 * P + a]) * inv)});
      if (blended) blended[k] = 1;
    }
  }

 private:
  std::array<int, 256> slot_;
  std::vector<size_t> first_, fill_, lo_, hi_;
  std::vector<int> pos_;
  std::vector<int32_t> same_;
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
