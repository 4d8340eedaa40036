#include "labels/placement.h"

#include <algorithm>
#include <cmath>

namespace panomap {
namespace {

struct Box {
  double x0, y0, x1, y1;
  bool overlaps(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

// The block's top-left for direction (dx, dy) (each -1, 0 or 1) at distance d from the anchor:
// the block's nearest corner or edge midpoint sits d away along that direction.
Box box_at(const LabelCandidate& c, int dx, int dy, double d) {
  const double r = d / (dx != 0 && dy != 0 ? std::sqrt(2.0) : 1.0);
  double x = dx > 0 ? c.ax + r : dx < 0 ? c.ax - r - c.w : c.ax - c.w / 2;
  double y = dy > 0 ? c.ay + r : dy < 0 ? c.ay - r - c.h : c.ay - c.h / 2;
  return {x, y, x + c.w, y + c.h};
}

// Whether the segment (ax, ay)-(bx, by) passes through the box (Liang-Barsky clipping).
bool crosses(const Box& b, double ax, double ay, double bx, double by) {
  double t0 = 0, t1 = 1;
  const double dx = bx - ax, dy = by - ay;
  for (auto [p, q] : {std::pair{-dx, ax - b.x0}, std::pair{dx, b.x1 - ax},
                      std::pair{-dy, ay - b.y0}, std::pair{dy, b.y1 - ay}}) {
    if (p == 0) {
      if (q < 0) return false;
      continue;
    }
    const double t = q / p;
    if (p < 0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  return true;
}

// Directions in order of preference: upper right first (Imhof), or above for a summit, whose
// name is read against the sky over it.
std::vector<std::pair<int, int>> directions(const LabelCandidate& c) {
  if (c.above_first) return {{0, -1}, {1, -1}, {-1, -1}, {1, 0}, {-1, 0}, {1, 1}, {-1, 1}, {0, 1}};
  return {{1, -1}, {1, 1}, {-1, -1}, {-1, 1}, {1, 0}, {-1, 0}, {0, -1}, {0, 1}};
}

}  // namespace

std::vector<Placement> place_labels(const std::vector<LabelCandidate>& cands, int width, int height,
                                    const PlacementOptions& o) {
  std::vector<Placement> out(cands.size());
  std::vector<Box> taken;  // placed blocks and marks
  std::vector<size_t> considered;
  const Box picture{o.margin_px, o.margin_px, width - o.margin_px, height - o.margin_px};
  auto clear = [&](const Box& b) {
    return std::none_of(taken.begin(), taken.end(), [&](const Box& t) { return t.overlaps(b); });
  };
  auto fits = [&](const Box& b) {
    return b.x0 >= picture.x0 && b.y0 >= picture.y0 && b.x1 <= picture.x1 && b.y1 <= picture.y1 &&
           clear(b);
  };
  for (size_t k = 0; k < cands.size(); ++k) {
    const LabelCandidate& c = cands[k];
    Placement& p = out[k];
    if (c.name.empty()) {
      p.status = LabelStatus::unnamed;
      continue;
    }
    const bool duplicate = std::any_of(considered.begin(), considered.end(), [&](size_t j) {
      const double d = std::hypot(cands[j].ax - c.ax, cands[j].ay - c.ay);
      return d < o.duplicate_px || (d < o.same_name_px && cands[j].name == c.name);
    });
    considered.push_back(k);
    if (duplicate) {
      p.status = LabelStatus::duplicate;
      continue;
    }
    const double m = c.mark_px / 2;
    const Box mark{c.ax - m, c.ay - m, c.ax + m, c.ay + m};
    if (c.mark_px > 0 && !clear(mark)) continue;  // the place itself is under another name
    std::vector<std::pair<Box, bool>> tries;      // (block, leader)
    if (c.on_feature) tries.push_back({box_at(c, 0, 0, 0), false});
    for (auto [dx, dy] : directions(c)) tries.push_back({box_at(c, dx, dy, m + o.gap_px), false});
    for (double ring : {1.0, 1.8, 2.8})
      for (auto [dx, dy] : directions(c))
        tries.push_back({box_at(c, dx, dy, m + o.gap_px + ring * o.leader_px), true});
    for (const auto& [b, leader] : tries) {
      if (!fits(b)) continue;
      // A leader crosses no other name (it ends on the block's nearest point).
      const double ex = std::clamp(c.ax, b.x0, b.x1), ey = std::clamp(c.ay, b.y0, b.y1);
      if (leader && std::any_of(taken.begin(), taken.end(),
                                [&](const Box& t) { return crosses(t, c.ax, c.ay, ex, ey); }))
        continue;
      p = {LabelStatus::placed, b.x0, b.y0, b.x1, b.y1, leader};
      taken.push_back(b);
      if (c.mark_px > 0) taken.push_back(mark);
      break;
    }
  }
  return out;
}

}  // namespace panomap
