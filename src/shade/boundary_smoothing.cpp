#include "shade/boundary_smoothing.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <array>
#include <cmath>
#include <vector>

namespace panomap {
namespace {

// Per-pixel marks, one byte: the horizontal dilations are written first, the vertical pass
// turns them into the final masks.
enum : uint8_t {
  kEdgeNearH = 1,   // within reach of a class edge along the row
  kNearEdge = 2,    // within reach of a class edge in both directions: may change class
  kBreakNearH = 4,  // within reach of a depth break along the row
  kNearBreak = 8,   // the box may hold another surface: vote tap by tap
};

// Class counts of a box, one 16-bit lane per class but none (eight lanes: one vector
// register); lane k counts class k + 1.
struct Counts {
  static constexpr int kFirst = 1;  // the class of lane 0
  std::array<uint16_t, 8> n{};
  void add(const Counts& o) {
    for (size_t k = 0; k < 8; ++k) n[k] = uint16_t(n[k] + o.n[k]);
  }
  void sub(const Counts& o) {
    for (size_t k = 0; k < 8; ++k) n[k] = uint16_t(n[k] - o.n[k]);
  }
};
static_assert(kClassCount - Counts::kFirst <= 8);

// The class with most votes; exact ties keep the pixel's own class. count[k] holds the votes of
// class k + first.
template <typename Count>
Class majority(const Count& count, Class own, int first = 0) {
  int best = int(own) >= first ? int(count[size_t(int(own) - first)]) : 0;
  Class pick = own;
  for (int c = std::max(1, first); c < kClassCount; ++c)
    if (int(count[size_t(c - first)]) > best) {
      best = int(count[size_t(c - first)]);
      pick = Class(c);
    }
  return pick;
}

// Marks every pixel of a row within `reach` of a pixel that has `source` set, as `mark`.
void dilate_row(uint8_t* m, int W, int reach, uint8_t source, uint8_t mark) {
  int last = -1000000;
  for (int x = 0; x < W; ++x) {
    if (m[x] & source) last = x;
    if (x - last <= reach) m[x] |= mark;
  }
  last = 1000000;
  for (int x = W - 1; x >= 0; --x) {
    if (m[x] & source) last = x;
    if (last - x <= reach) m[x] |= mark;
  }
}

// Which pixels may change class (near a class edge) and which boxes may hold another
// surface (near a depth break, or the skyline): row dilations, then column sweeps.
Image<uint8_t> change_marks(const GBuffer& g, int reach) {
  const int W = g.width, H = g.height;
  Image<uint8_t> mark(W, H, 0);
  constexpr uint8_t kEdge = 16, kBreak = 32;  // the sources the row dilations spread
  tbb::parallel_for(0, H, [&](int y) {
    uint8_t* m = &mark(0, y);
    for (int x = 0; x < W; ++x) {
      const size_t i = g.classes.index(x, y);
      if (!g.is_terrain(i)) continue;
      const Class c = g.classes[i];
      uint8_t v = 0;
      auto neighbour = [&](size_t j) {
        if (!g.is_terrain(j))
          v |= kBreak;
        else {
          if (g.classes[j] != c) v |= kEdge;
          if (!g.continuous(i, j)) v |= kBreak;
        }
      };
      if (x + 1 < W) neighbour(i + 1);
      if (y + 1 < H) neighbour(i + size_t(W));
      // A sky pixel above or left is a break too (its own pass skips it).
      if (x > 0 && !g.is_terrain(i - 1)) v |= kBreak;
      if (y > 0 && !g.is_terrain(i - size_t(W))) v |= kBreak;
      m[x] = v;
    }
    dilate_row(m, W, reach, kEdge, kEdgeNearH);
    dilate_row(m, W, reach, kBreak, kBreakNearH);
  });
  // Vertically, both ways, in column strips walked row by row (streams through memory).
  tbb::parallel_for(tbb::blocked_range<int>(0, W, 256), [&](const tbb::blocked_range<int>& cols) {
    const size_t n = size_t(cols.size());
    std::vector<int> last_edge(n), last_break(n);
    auto sweep = [&](int y, int sign) {
      uint8_t* m = &mark(cols.begin(), y);
      for (size_t k = 0; k < n; ++k) {
        if (m[k] & kEdgeNearH) last_edge[k] = y;
        if (m[k] & kBreakNearH) last_break[k] = y;
        if (sign * (y - last_edge[k]) <= reach) m[k] |= kNearEdge;
        if (sign * (y - last_break[k]) <= reach) m[k] |= kNearBreak;
      }
    };
    std::fill(last_edge.begin(), last_edge.end(), -1000000);
    std::fill(last_break.begin(), last_break.end(), -1000000);
    for (int y = 0; y < H; ++y) sweep(y, 1);
    std::fill(last_edge.begin(), last_edge.end(), 1000000);
    std::fill(last_break.begin(), last_break.end(), 1000000);
    for (int y = H - 1; y >= 0; --y) sweep(y, -1);
  });
  return mark;
}

// The box vote where the box may hold another surface: tap by tap with the depth test. Large
// boxes are sampled on a lattice of at most 7 x 7 taps spread over the box, so the cost stays
// bounded as the radius (one DEM cell in pixels) grows.
struct TapVote {
  const GBuffer& g;
  std::vector<int> offs;
  TapVote(const GBuffer& gb, int r) : g(gb) {
    const int n = std::min(2 * r + 1, 7);
    for (int k = 0; k < n; ++k)
      offs.push_back(n == 1 ? 0 : int(std::lround(-r + double(k) * 2 * r / (n - 1))));
  }
  Class operator()(int x, int y, size_t i) const {
    std::array<int, kClassCount> count{};
    for (int dy : offs) {
      const int yy = y + dy;
      if (yy < 0 || yy >= g.height) continue;
      for (int dx : offs) {
        const int xx = x + dx;
        if (xx < 0 || xx >= g.width) continue;
        const size_t j = g.classes.index(xx, yy);
        if (!g.is_terrain(j)) continue;
        if (!g.continuous(i, j, float(std::max(std::abs(dx), std::abs(dy))))) continue;
        count[size_t(g.classes[j])]++;
      }
    }
    return majority(count, g.classes[i]);
  }
};

// Per column, the class counts of rows y-r..y+r, moved by one row (sign +1 adds, -1 removes).
void count_row(const GBuffer& g, std::vector<Counts>& column, int y, int sign) {
  if (y < 0 || y >= g.height) return;
  for (int x = 0; x < g.width; ++x) {
    const size_t i = g.classes.index(x, y);
    if (!g.is_terrain(i) || int(g.classes[i]) < Counts::kFirst) continue;
    uint16_t& c = column[size_t(x)].n[size_t(int(g.classes[i]) - Counts::kFirst)];
    c = uint16_t(c + sign);
  }
}

}  // namespace

Image<Class> smooth_class_boundaries(const GBuffer& g, int radius) {
  const int W = g.width, H = g.height;
  Image<Class> out = g.classes;
  if (radius <= 0) return out;
  const int r = radius;
  // Only pixels within reach of a class edge can change. Where the box also holds a depth
  // break (a silhouette, or the skyline), neighbours on another surface must not vote, so
  // those few pixels test every tap; everywhere else the box is one surface and its counts
  // come from running sums, at a cost per pixel that does not depend on the radius.
  const Image<uint8_t> mark = change_marks(g, radius + 1);
  const TapVote vote_by_taps(g, r);
  // Running sums: per column over the box's rows, along the row over its columns. Each band
  // of rows starts its own column sums.
  tbb::parallel_for(tbb::blocked_range<int>(0, H, 64), [&](const tbb::blocked_range<int>& rows) {
    std::vector<Counts> column(static_cast<size_t>(W));
    for (int y = rows.begin() - r; y < rows.begin() + r; ++y) count_row(g, column, y, 1);
    for (int y = rows.begin(); y < rows.end(); ++y) {
      count_row(g, column, y + r, 1);
      if (y > rows.begin()) count_row(g, column, y - r - 1, -1);
      const uint8_t* m = &mark(0, y);
      bool any = false;
      for (int x = 0; x < W && !any; ++x) any = m[x] & kNearEdge;
      if (!any) continue;
      Counts box;
      for (int x = 0; x < std::min(r, W); ++x) box.add(column[size_t(x)]);
      for (int x = 0; x < W; ++x) {
        if (x + r < W) box.add(column[size_t(x + r)]);
        if (x - r - 1 >= 0) box.sub(column[size_t(x - r - 1)]);
        if (!(m[x] & kNearEdge)) continue;
        const size_t i = g.classes.index(x, y);
        if (!g.is_terrain(i)) continue;
        out[i] = (m[x] & kNearBreak) ? vote_by_taps(x, y, i)
                                     : majority(box.n, g.classes[i], Counts::kFirst);
      }
    }
  });
  return out;
}

}  // namespace panomap
