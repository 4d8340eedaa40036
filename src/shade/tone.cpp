#include "shade/tone.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace panomap {
namespace {

constexpr int kBins = 4096;

void equalise_set(const GBuffer& g, const std::vector<uint32_t>& members, Image<uint8_t>& out,
                  ToneSetStats& stats) {
  const size_t n = members.size();
  stats.count = int64_t(n);
  if (n == 0) return;
  float lo = 1e30f, hi = -1e30f;
  for (uint32_t i : members) {
    lo = std::min(lo, g.luminance[i]);
    hi = std::max(hi, g.luminance[i]);
  }
  const float scale = hi > lo ? float(kBins) / (hi - lo) : 0.0f;
  auto bin_of = [&](uint32_t i) {
    return std::min(kBins - 1, int((g.luminance[i] - lo) * scale));
  };
  std::vector<int64_t> hist(kBins, 0);
  for (uint32_t i : members) hist[size_t(bin_of(i))]++;
  // Ranks run from the brightest: rank < n/3 is light, < 2n/3 medium, else dark.
  const int64_t cut[2] = {int64_t(std::llround(double(n) / 3)),
                          int64_t(std::llround(2.0 * double(n) / 3))};
  // start[b] = number of members in bins brighter than b.
  std::vector<int64_t> start(kBins, 0);
  int64_t acc = 0;
  for (int b = kBins - 1; b >= 0; --b) {
    start[size_t(b)] = acc;
    acc += hist[size_t(b)];
  }
  auto tone_of_rank = [&](int64_t r) -> uint8_t { return r < cut[0] ? kLight : r < cut[1] ? kMedium : kDark; };
  // A bin is split when a cut falls strictly inside it.
  std::vector<char> split(kBins, 0);
  for (int64_t c : cut)
    for (int b = 0; b < kBins; ++b)
      if (start[size_t(b)] < c && c < start[size_t(b)] + hist[size_t(b)]) split[size_t(b)] = 1;
  std::vector<std::vector<uint32_t>> boundary(kBins);
  for (uint32_t i : members) {
    int b = bin_of(i);
    if (split[size_t(b)]) boundary[size_t(b)].push_back(i);
    else out[i] = tone_of_rank(start[size_t(b)]);
  }
  for (int b = 0; b < kBins; ++b) {
    auto& m = boundary[size_t(b)];
    if (m.empty()) continue;
    std::sort(m.begin(), m.end(), [&](uint32_t a, uint32_t c) {
      if (g.luminance[a] != g.luminance[c]) return g.luminance[a] > g.luminance[c];
      if (g.distance[a] != g.distance[c]) return g.distance[a] < g.distance[c];
      return a < c;
    });
    for (size_t k = 0; k < m.size(); ++k) out[m[k]] = tone_of_rank(start[size_t(b)] + int64_t(k));
  }
  int64_t counts[3] = {0, 0, 0};
  for (uint32_t i : members) counts[out[i]]++;
  for (int k = 0; k < 3; ++k) stats.fractions[size_t(k)] = double(counts[k]) / double(n);
}

}  // namespace

ToneResult tone(const GBuffer& g) {
  ToneResult r;
  r.tone = Image<uint8_t>(g.width, g.height, kNoTone);
  std::vector<std::vector<uint32_t>> sets(size_t(kClassCount) * 2);
  for (size_t i = 0; i < g.flags.size(); ++i) {
    if (!g.is_terrain(i)) continue;
    sets[size_t(g.classes[i]) * 2 + (g.in_shade(i) ? 1 : 0)].push_back(uint32_t(i));
  }
  tbb::parallel_for(size_t(0), sets.size(), [&](size_t s) {
    equalise_set(g, sets[s], r.tone, r.stats.sets[s / 2][s % 2]);
  });
  return r;
}

}  // namespace panomap
