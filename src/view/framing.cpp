#include "view/framing.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace panomap {
namespace {

constexpr int kProbeWidth = 400;

// The whole view's terrain mask on a probe grid, and each column's first terrain row.
struct Probe {
  int w = 0, h = 0;
  std::vector<uint8_t> hit;
  std::vector<int> top;  // h where the column shows no terrain
  bool at(int i, int j) const {
    return i >= 0 && j >= 0 && i < w && j < h && hit[size_t(j) * w + i];
  }
};

Probe probe(const Camera& whole, const TerrainAt& terrain_at) {
  Probe p;
  p.w = kProbeWidth;
  p.h = std::max(8, int(std::lround(double(kProbeWidth) * whole.height / whole.width)));
  p.hit.assign(size_t(p.w) * p.h, 0);
  const double sx = double(whole.width) / p.w, sy = double(whole.height) / p.h;
  tbb::parallel_for(0, p.h, [&](int j) {
    for (int i = 0; i < p.w; ++i)
      p.hit[size_t(j) * p.w + i] = terrain_at(whole, (i + 0.5) * sx, (j + 0.5) * sy);
  });
  p.top.assign(size_t(p.w), p.h);
  for (int i = 0; i < p.w; ++i)
    for (int j = 0; j < p.h; ++j)
      if (p.at(i, j)) {
        p.top[size_t(i)] = j;
        break;
      }
  return p;
}

// A crop in probe cells: columns [x0, x0 + s), rows [y0, y0 + s * h / w).
struct Crop {
  int x0 = 0, s = 0;
  double y0 = 0;
};

// The tops of a run of columns, counted by row (a probe's rows are few): the crops of one width
// slide along the columns, one column in and one out, so each crop's horizon costs a walk over
// the rows instead of a sort of its columns.
class RunTops {
 public:
  explicit RunTops(int rows) : count_(size_t(rows) + 1, 0) {}
  void add(int top) { ++count_[size_t(top)]; }
  void remove(int top) { --count_[size_t(top)]; }
  // The k-th lowest top (0-based), as std::nth_element gives it.
  int kth(int k) const {
    int seen = 0;
    for (size_t r = 0; r < count_.size(); ++r)
      if ((seen += count_[r]) > k) return int(r);
    return int(count_.size()) - 1;
  }
  int lowest() const {  // the largest row
    for (size_t r = count_.size(); r-- > 0;)
      if (count_[r] > 0) return int(r);
    return 0;
  }

 private:
  std::vector<int> count_;
};

// The crop of width s starting at column x0, placed so the horizon (the median top of its
// columns, or with `lowest` the lowest: a skyline that slopes, as a rotated outline's far edge
// does) sits `sky_band` of its height below its top; nullopt unless its borders, one probe cell
// outside, are terrain all along (the margin covers the probe's coarseness).
std::optional<Crop> place(const Probe& p, int x0, int s, double sky_band, int horizon) {
  if (horizon >= p.h) return {};
  const double hs = double(s) * p.h / p.w;
  const double y0 = horizon - sky_band * hs;
  const int bottom = int(std::ceil(y0 + hs));  // the first row below the crop
  if (bottom >= p.h || y0 < -0.5 * hs) return {};
  for (int i = x0 - 1; i <= x0 + s; ++i)
    if (!p.at(i, bottom)) return {};
  for (int j = horizon + 1; j <= bottom; ++j)
    if (!p.at(x0 - 1, j) || !p.at(x0 + s, j)) return {};
  return Crop{x0, s, y0};
}

// The camera that shows the crop whose top-left corner is probe cell (x0, y0) and whose width
// is s probe cells: the same eye, its focal length and principal point scaled about it.
Camera cropped(const Camera& whole, const Probe& p, double x0, double y0, double s) {
  const double cell_x = double(whole.width) / p.w, cell_y = double(whole.height) / p.h;
  const double scale = double(p.w) / s;
  Camera c = whole;
  c.focal_px = whole.focal_px * scale;
  c.cx = (whole.cx - x0 * cell_x) * scale;
  c.cy = (whole.cy - y0 * cell_y) * scale;
  c.fov_deg = rad2deg(2 * std::atan(c.width / 2.0 / c.focal_px));
  return c;
}

}  // namespace

double frame_fill(const Camera& c, const TerrainAt& terrain_at, double horizon_row) {
  const int y_from = std::clamp(int(std::ceil(horizon_row)), 0, c.height - 1);
  std::vector<std::pair<double, double>> px;
  for (int x = 0; x < c.width; ++x) px.emplace_back(x + 0.5, c.height - 0.5);
  for (int y = y_from; y < c.height - 1; ++y) {
    px.emplace_back(0.5, y + 0.5);
    px.emplace_back(c.width - 0.5, y + 0.5);
  }
  std::vector<uint8_t> hit(px.size());
  tbb::parallel_for(size_t(0), px.size(),
                    [&](size_t k) { hit[k] = terrain_at(c, px[k].first, px[k].second); });
  return double(std::count(hit.begin(), hit.end(), 1)) / double(px.size());
}

std::optional<Camera> fill_frame(const Camera& whole, const TerrainAt& terrain_at, double sky_band,
                                 std::optional<std::pair<double, double>> subject) {
  const Probe p = probe(whole, terrain_at);
  std::vector<Crop> feasible;
  // The widest crops (down to 90 % of the widest that fits).
  // A level skyline first; a sloping one (the far edge of a rotated outline) by its lowest
  // point, so the sides below it are terrain and the slope lies in the sky band.
  int widest = 0;
  for (bool lowest : {false, true}) {
    if (!feasible.empty()) break;
    for (int s = p.w - 2; s >= p.w / 10; s -= std::max(1, p.w / 200)) {
      if (widest > 0 && s < 0.9 * widest) break;
      RunTops run(p.h);  // columns [x0, x0 + s)
      for (int i = 1; i < std::min(p.w, 1 + s); ++i) run.add(p.top[size_t(i)]);
      for (int x0 = 1; x0 + s < p.w; ++x0) {
        if (x0 > 1) {
          run.remove(p.top[size_t(x0 - 1)]);
          run.add(p.top[size_t(x0 + s - 1)]);
        }
        const int horizon = lowest ? run.lowest() : run.kth(s / 2);
        if (const auto c = place(p, x0, s, sky_band, horizon)) {
          widest = std::max(widest, s);
          feasible.push_back(*c);
        }
      }
    }
  }
  if (feasible.empty()) return {};
  const double sub_x = subject ? subject->first * p.w / whole.width : -1;
  auto keeps_subject = [&](const Crop& c) {
    return subject && sub_x >= c.x0 + 0.2 * c.s && sub_x <= c.x0 + 0.8 * c.s;
  };
  auto score = [&](const Crop& c) {  // lower is better
    const double off = std::abs(c.x0 + c.s / 2.0 - p.w / 2.0) / p.w;
    return (keeps_subject(c) ? 0.0 : 10.0) + (widest - c.s) * 1.0 / p.w + off;
  };
  const Crop* best = &feasible[0];
  for (const Crop& c : feasible)
    if (score(c) < score(*best)) best = &c;
  // At full size: tighten about the horizon's centre until the borders are terrain; keep the
  // best if none reaches 99.5 % (a far valley notching the skyline at a side is sky, rightly).
  double x0 = best->x0, y0 = best->y0, s = best->s;
  const double hs0 = s * p.h / p.w;
  const double hx = x0 + s / 2, hy = y0 + sky_band * hs0;  // the horizon's centre, probe cells
  std::optional<Camera> kept;
  double kept_fill = 0.99;
  for (int k = 0; k < 12; ++k) {
    const Camera c = cropped(whole, p, x0, y0, s);
    const double fill = frame_fill(c, terrain_at, sky_band * c.height);
    if (fill >= 0.995) return c;
    if (fill >= kept_fill) {
      kept = c;
      kept_fill = fill;
    }
    s *= 0.985;
    x0 = hx - s / 2;
    y0 = hy - sky_band * s * p.h / p.w;
  }
  return kept;
}

}  // namespace panomap
