#include "shade/tone.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace panomap {
namespace {

constexpr int kBins = 4096;
constexpr int kSets = kClassCount * 2;  // (class, light/shade)

int set_of(const GBuffer& g, const Image<Class>& classes, size_t i) {
  return int(classes[i]) * 2 + (g.in_shade(i) ? 1 : 0);
}

// The count and light/medium/dark share of each set, over `own`.
void tone_shares(const GBuffer& g, const Image<Class>& classes, const Image<uint8_t>& tone,
                 PixelWindow own, ToneStats& stats) {
  std::array<std::array<int64_t, 3>, kSets> counts{};
  for (int y = own.y0; y < own.y1(); ++y)
    for (size_t i = g.flags.index(own.x0, y), e = i + size_t(own.width); i < e; ++i)
      if (g.is_terrain(i)) counts[size_t(set_of(g, classes, i))][tone[i]]++;
  for (int s = 0; s < kSets; ++s) {
    auto& st = stats.sets[size_t(s / 2)][size_t(s % 2)];
    st.count = counts[size_t(s)][0] + counts[size_t(s)][1] + counts[size_t(s)][2];
    for (int t = 0; t < 3; ++t)
      st.fractions[size_t(t)] =
          st.count ? double(counts[size_t(s)][size_t(t)]) / double(st.count) : 0.0;
  }
}

}  // namespace

// Streaming over the image (no per-set index lists): range, histogram, the bin each cut
// falls in; only the members of those (at most two per set) bins are sorted.
ToneCuts tone_cuts(const GBuffer& g, const Image<Class>& classes) {
  const size_t N = g.flags.size();
  std::array<float, kSets> lo, hi;
  lo.fill(1e30f);
  hi.fill(-1e30f);
  for (size_t i = 0; i < N; ++i) {
    if (!g.is_terrain(i)) continue;
    const int s = set_of(g, classes, i);
    lo[size_t(s)] = std::min(lo[size_t(s)], g.luminance[i]);
    hi[size_t(s)] = std::max(hi[size_t(s)], g.luminance[i]);
  }
  std::array<float, kSets> scale;
  for (int s = 0; s < kSets; ++s)
    scale[size_t(s)] =
        hi[size_t(s)] > lo[size_t(s)] ? float(kBins) / (hi[size_t(s)] - lo[size_t(s)]) : 0.0f;
  auto bin_of = [&](int s, size_t i) {
    return std::min(kBins - 1, int((g.luminance[i] - lo[size_t(s)]) * scale[size_t(s)]));
  };
  std::vector<int64_t> hist(size_t(kSets) * kBins, 0);
  for (size_t i = 0; i < N; ++i)
    if (g.is_terrain(i)) {
      const int s = set_of(g, classes, i);
      hist[size_t(s) * kBins + size_t(bin_of(s, i))]++;
    }
  // Per set: members brighter than each bin (ranks run from the brightest: rank < n/3 is
  // light, < 2n/3 medium, else dark), and the bin holding each cut's rank.
  std::vector<int64_t> start(hist.size(), 0);
  std::vector<uint8_t> holds(hist.size(), 0);
  std::array<std::array<int64_t, 2>, kSets> cut{};
  ToneCuts out;
  for (int s = 0; s < kSets; ++s) {
    int64_t acc = 0;
    for (int b = kBins - 1; b >= 0; --b) {
      start[size_t(s) * kBins + size_t(b)] = acc;
      acc += hist[size_t(s) * kBins + size_t(b)];
    }
    cut[size_t(s)] = {int64_t(std::llround(double(acc) / 3)),
                      int64_t(std::llround(2.0 * double(acc) / 3))};
    for (int c = 0; c < 2; ++c) {  // a cut past the last member: every pixel is before it
      ToneKey& k = out.cuts[size_t(s / 2)][size_t(s % 2)][size_t(c)];
      k = {-std::numeric_limits<float>::infinity(), 0, 0};
    }
    for (int b = 0; b < kBins; ++b) {
      const size_t k = size_t(s) * kBins + size_t(b);
      for (int64_t c : cut[size_t(s)])
        if (start[k] <= c && c < start[k] + hist[k]) holds[k] = 1;
    }
  }
  std::vector<std::vector<uint32_t>> members(hist.size());
  for (size_t i = 0; i < N; ++i) {
    if (!g.is_terrain(i)) continue;
    const int s = set_of(g, classes, i);
    const size_t k = size_t(s) * kBins + size_t(bin_of(s, i));
    if (holds[k]) members[k].push_back(uint32_t(i));
  }
  auto key = [&](uint32_t i) { return ToneKey{g.luminance[i], g.distance[i], g.picture_index(i)}; };
  tbb::parallel_for(size_t(0), members.size(), [&](size_t k) {
    auto& m = members[k];
    if (m.empty()) return;
    std::sort(m.begin(), m.end(), [&](uint32_t a, uint32_t c) { return key(a).before(key(c)); });
    const int s = int(k / kBins);
    for (int c = 0; c < 2; ++c) {
      const int64_t r = cut[size_t(s)][size_t(c)] - start[k];
      if (r >= 0 && r < int64_t(m.size()))
        out.cuts[size_t(s / 2)][size_t(s % 2)][size_t(c)] = key(m[size_t(r)]);
    }
  });
  return out;
}

// Equal luminances are split by the spatially smooth ray distance (nearer first), then by
// index, so a flat DEM gets clean contours (notes A8).
ToneResult tone(const GBuffer& g, const Image<Class>& classes, const ToneCuts& cuts) {
  ToneResult r;
  r.tone = Image<uint8_t>(g.width, g.height, kNoTone);
  tbb::parallel_for(0, g.height, [&](int y) {
    for (size_t i = size_t(y) * size_t(g.width), e = i + size_t(g.width); i < e; ++i) {
      if (!g.is_terrain(i)) continue;
      const auto& c = cuts.cuts[size_t(classes[i])][g.in_shade(i) ? 1 : 0];
      const ToneKey k{g.luminance[i], g.distance[i], g.picture_index(i)};
      r.tone[i] = k.before(c[0]) ? kLight : k.before(c[1]) ? kMedium : kDark;
    }
  });
  tone_shares(g, classes, r.tone, {0, 0, g.width, g.height}, r.stats);
  return r;
}

ToneStats tone_stats(const GBuffer& g, const Image<Class>& classes, const Image<uint8_t>& tone,
                     PixelWindow own) {
  ToneStats s;
  tone_shares(g, classes, tone, own, s);
  return s;
}

ToneStats& operator+=(ToneStats& a, const ToneStats& b) {
  for (size_t k = 0; k < a.sets.size(); ++k)
    for (size_t sh = 0; sh < 2; ++sh) {
      ToneSetStats& x = a.sets[k][sh];
      const ToneSetStats& y = b.sets[k][sh];
      const int64_t n = x.count + y.count;
      for (size_t t = 0; t < 3; ++t)
        x.fractions[t] =
            n ? (x.fractions[t] * double(x.count) + y.fractions[t] * double(y.count)) / double(n)
              : 0.0;
      x.count = n;
    }
  return a;
}

}  // namespace panomap
