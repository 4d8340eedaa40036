#include "strokes/fall_lines.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/check.h"

namespace panomap {

namespace {

// Class- and depth-masked bilinear sample of the field (notes A1): only neighbours of the
// path's class on the surface of the current pixel contribute.
// Masked = false is for steps from a kClean pixel, whose taps are all valid: the same sums in
// the same order without the tests, so the same path.
template <bool Masked>
bool sample(const FallField& f, const GBuffer& g, uint8_t cls, size_t home, Vec2 q, Vec2& out) {
  const float fx = q.x - 0.5f, fy = q.y - 0.5f;
  // From a kClean pixel (x, y >= 2) fx and fy are positive, where truncation is floor: the
  // same taps without the floor's cost on the hot path.
  const int x0 = Masked ? int(std::floor(fx)) : int(fx),
            y0 = Masked ? int(std::floor(fy)) : int(fy);
  const float ax = fx - float(x0), ay = fy - float(y0);
  const uint8_t home_edge = f.label[home] & FallField::kEdge;
  Vec2 sum{0, 0};
  float wsum = 0;
  for (int k = 0; k < 4; ++k) {
    const int x = x0 + (k & 1), y = y0 + (k >> 1);
    if constexpr (Masked) {
      if (x < 0 || y < 0 || x >= f.width || y >= f.height) continue;
    }
    const size_t j = size_t(y) * size_t(f.width) + size_t(x);
    const Vec2 d = f.direction(j);
    if constexpr (Masked) {
      const uint8_t lab = f.label[j];
      if ((lab & FallField::kClass) != cls) continue;
      if (((lab & FallField::kEdge) | home_edge) && !g.continuous(home, j, 2)) continue;
      if (d.x == 0 && d.y == 0) continue;
    }
    const float w = ((k & 1) ? ax : 1 - ax) * ((k >> 1) ? ay : 1 - ay);
    sum = sum + d * w;
    wsum += w;
  }
  if constexpr (Masked) {
    if (wsum <= 1e-6f) return false;  // unmasked, the four weights sum to 1
  }
  const float l = length(sum);
  if (l < 1e-6f) return false;
  out = sum * (1.0f / l);
  return true;
}

}  // namespace

namespace {

template <bool Masked>
bool advance_in(const FallField& f, const GBuffer& g, uint8_t cls, Vec2& pos, int& px, int& py) {
  const size_t home = size_t(py) * size_t(f.width) + size_t(px);
  // RK4 on the unit field with an L-infinity step: the dominant axis advances exactly one
  // pixel per step (notes A2), so parallel neighbours stay one pixel apart instead of
  // drifting into each other, which keeps pruned paths long at generic angles; and every
  // step lands in an 8-neighbour, so a path is a chain with no repeated pixel. The taps of
  // such a step lie within 2 pixels of home, which is what kClean vouches for.
  Vec2 k1, k2, k3, k4;
  if (!sample<Masked>(f, g, cls, home, pos, k1)) return false;
  const float h = 1.0f / std::max(std::abs(k1.x), std::abs(k1.y));
  if (!sample<Masked>(f, g, cls, home, pos + k1 * (0.5f * h), k2)) return false;
  if (!sample<Masked>(f, g, cls, home, pos + k2 * (0.5f * h), k3)) return false;
  if (!sample<Masked>(f, g, cls, home, pos + k3 * h, k4)) return false;
  const Vec2 v = (k1 + k2 * 2 + k3 * 2 + k4) * (1.0f / 6);
  const float m = std::max(std::abs(v.x), std::abs(v.y));
  if (length(v) < 0.3f || m <= 0) return false;  // pit or saddle: the field folds back
  pos = pos + v * (1.0f / m);
  const int nx = Masked ? int(std::floor(pos.x)) : int(pos.x),  // positive where clean
      ny = Masked ? int(std::floor(pos.y)) : int(pos.y);
  if (nx == px && ny == py) return false;
  if constexpr (Masked) {
    if (nx < 0 || ny < 0 || nx >= f.width || ny >= f.height) return false;
    const size_t j = size_t(ny) * size_t(f.width) + size_t(nx);
    const uint8_t lab = f.label[j];
    if ((lab & FallField::kClass) != cls) return false;
    if (((lab | f.label[home]) & FallField::kEdge) && !g.continuous(home, j, 1.5f)) return false;
  }
  px = nx;
  py = ny;
  return true;
}

}  // namespace

bool advance(const FallField& f, const GBuffer& g, Class cls_, Vec2& pos, int& px, int& py) {
  const uint8_t cls = uint8_t(cls_);
  const uint8_t home = f.label[size_t(py) * size_t(f.width) + size_t(px)];
  return home == (cls | FallField::kClean)  // clean implies no edge
             ? advance_in<false>(f, g, cls, pos, px, py)
             : advance_in<true>(f, g, cls, pos, px, py);
}

namespace {

constexpr uint32_t kNone = 0xffffffffu;

}  // namespace

// Elevation range per class label (one parallel pass; min/max are exact, so the reduction
// order does not matter).
ElevationRanges elevation_ranges(const FallField& f, const Image<float>& elevation) {
  using Range = ElevationRanges;
  const int W = f.width;
  Range empty;
  empty.fill({1e30f, -1e30f});
  return tbb::parallel_reduce(
      tbb::blocked_range<int>(0, f.height), empty,
      [&](const tbb::blocked_range<int>& r, Range acc) {
        for (int y = r.begin(); y < r.end(); ++y)
          for (size_t i = size_t(y) * size_t(W), e = i + size_t(W); i < e; ++i) {
            auto& [l, h] = acc[f.label[i] & FallField::kClass];
            l = std::min(l, elevation[i]);
            h = std::max(h, elevation[i]);
          }
        return acc;
      },
      [](Range a, const Range& b) {
        for (size_t k = 0; k < a.size(); ++k)
          a[k] = {std::min(a[k].first, b[k].first), std::max(a[k].second, b[k].second)};
        return a;
      });
}

namespace {

// A block of the window, [x0, x1) x [y0, y1) in window pixels.
struct Block {
  int x0, y0, x1, y1;
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
  bool on_edge(int x, int y) const { return x == x0 || x == x1 - 1 || y == y0 || y == y1 - 1; }
};

// The blocks of the grid fixed to the picture that the window covers, in picture order.
std::vector<Block> blocks_of(const GBuffer& g, int b) {
  const PixelWindow w = g.window;
  auto first = [&](int o) { return o - ((o % b) + b) % b; };  // grid line at or before o
  std::vector<Block> out;
  for (int by = first(w.y0); by < w.y0 + g.height; by += b)
    for (int bx = first(w.x0); bx < w.x0 + g.width; bx += b)
      out.push_back({std::max(0, bx - w.x0), std::max(0, by - w.y0),
                     std::min(g.width, bx + b - w.x0), std::min(g.height, by + b - w.y0)});
  return out;
}

// The paths of one class traced in one block: pixels of path k are
// pixels[start[k] .. start[k] + len[k]); exit[k] is where it would step out of the block.
struct Task {
  std::vector<uint32_t> pixels, start, len, exit;
};

// Upstream first: a stable counting sort of the block's pixels of the class into elevation
// buckets, highest first; each unclaimed pixel starts a path that claims pixels downhill.
Task trace_block(const FallField& f, const GBuffer& g, const Image<float>& elevation, Class cls,
                 std::pair<float, float> range, Block bl, const FallLineOptions& o,
                 Image<uint8_t>& claimed) {
  const int W = f.width;
  const uint8_t code = uint8_t(cls);
  const int cap = o.max_length[size_t(cls)];
  const int nb = std::max(1, o.elevation_buckets);
  const auto [lo, hi] = range;
  const float sc = hi > lo ? float(nb) / (hi - lo) : 0.0f;
  auto bucket = [&](uint32_t i) {
    // Clamped: a tile's pixels may lie outside the picture's range, taken from the pre-pass.
    return nb - 1 - std::clamp(int((elevation[i] - lo) * sc), 0, nb - 1);
  };
  std::vector<uint32_t> count(size_t(nb) + 1, 0);
  auto each = [&](auto&& fn) {
    for (int y = bl.y0; y < bl.y1; ++y)
      for (size_t i = size_t(y) * size_t(W) + size_t(bl.x0), e = i + size_t(bl.x1 - bl.x0); i < e;
           ++i)
        if ((f.label[i] & FallField::kClass) == code) fn(uint32_t(i));
  };
  each([&](uint32_t i) { count[size_t(bucket(i)) + 1]++; });
  for (int b = 0; b < nb; ++b) count[size_t(b) + 1] += count[size_t(b)];
  std::vector<uint32_t> order(count[size_t(nb)]);
  each([&](uint32_t i) { order[count[size_t(bucket(i))]++] = i; });

  Task t;
  for (uint32_t p : order) {
    if (claimed[p]) continue;
    claimed[p] = 1;
    t.start.push_back(uint32_t(t.pixels.size()));
    t.pixels.push_back(p);
    uint32_t n = 1, exit = kNone;
    int px = int(p % uint32_t(W)), py = int(p / uint32_t(W));
    Vec2 pos{float(px) + 0.5f, float(py) + 0.5f};
    while (int(n) < cap && advance(f, g, cls, pos, px, py)) {
      const uint32_t q = uint32_t(py) * uint32_t(W) + uint32_t(px);
      if (!bl.contains(px, py)) {  // leaves the block: join across the seam later
        exit = q;
        break;
      }
      if (claimed[q]) break;
      claimed[q] = 1;
      t.pixels.push_back(q);
      ++n;
    }
    t.len.push_back(n);
    t.exit.push_back(exit);
  }
  return t;
}

// A path is a chain of task paths, joined across block seams: a list through `next`, held in
// flat arrays indexed by the task paths in (class, block, path) order (no allocation per path).
struct Chains {
  std::vector<size_t> base;  // task ti's paths are base[ti] .. base[ti + 1)
  std::vector<uint32_t> task, len, exit, next, tail;
  std::vector<uint8_t> consumed;
};

// Seam joining, in a fixed order (class, block, path): a path that left its block is joined
// to the path that starts where it would have stepped, when the joined length fits the cap.
Chains join_seams(const std::vector<Task>& tasks, const std::vector<Class>& classes,
                  const std::vector<Block>& blocks, int W, const FallLineOptions& o) {
  const size_t nblocks = blocks.size();
  Chains c;
  c.base.assign(tasks.size() + 1, 0);
  for (size_t ti = 0; ti < tasks.size(); ++ti) c.base[ti + 1] = c.base[ti] + tasks[ti].len.size();
  const size_t n = c.base.back();
  c.task.resize(n);
  c.len.resize(n);
  c.exit.resize(n);
  c.next.assign(n, kNone);
  c.tail.resize(n);
  c.consumed.assign(n, 0);
  // Origin pixel -> path, for the origins on a block's edge (a pixel starts one path at most).
  std::vector<std::pair<uint32_t, uint32_t>> seam_origin;
  for (size_t ti = 0; ti < tasks.size(); ++ti) {
    const Task& t = tasks[ti];
    const Block& bl = blocks[ti % nblocks];
    for (size_t k = 0; k < t.len.size(); ++k) {
      const uint32_t i = uint32_t(c.base[ti] + k);
      c.task[i] = uint32_t(ti);
      c.len[i] = t.len[k];
      c.exit[i] = t.exit[k];
      c.tail[i] = i;
      const uint32_t origin = t.pixels[t.start[k]];
      if (bl.on_edge(int(origin % uint32_t(W)), int(origin / uint32_t(W))))
        seam_origin.emplace_back(origin, i);
    }
  }
  std::sort(seam_origin.begin(), seam_origin.end());
  auto starting_at = [&](uint32_t pixel) {
    auto it = std::lower_bound(seam_origin.begin(), seam_origin.end(),
                               std::pair<uint32_t, uint32_t>{pixel, 0});
    return it != seam_origin.end() && it->first == pixel ? it->second : kNone;
  };
  for (size_t ci = 0; ci < classes.size(); ++ci) {
    const uint32_t cap = uint32_t(o.max_length[size_t(classes[ci])]);
    for (size_t i = c.base[ci * nblocks]; i < c.base[(ci + 1) * nblocks]; ++i)
      while (!c.consumed[i] && c.exit[i] != kNone) {
        const uint32_t d = starting_at(c.exit[i]);
        if (d == kNone || d == i || c.consumed[d] || c.len[i] + c.len[d] > cap) break;
        c.next[c.tail[i]] = d;
        c.tail[i] = c.tail[d];
        c.len[i] += c.len[d];
        c.exit[i] = c.exit[d];
        c.consumed[d] = 1;
      }
  }
  return c;
}

// The chains as one flat pixel list, by a counting sort on length: longest first, ties in
// (class, block, path) order. The pixels are copied in parallel, each path to its own offset.
void longest_first(const Chains& c, const std::vector<Task>& tasks, FallLines& out) {
  const uint32_t n = uint32_t(c.len.size());
  size_t max_len = 0, paths = 0;
  for (uint32_t i = 0; i < n; ++i)
    if (!c.consumed[i]) {
      max_len = std::max(max_len, size_t(c.len[i]));
      ++paths;
    }
  std::vector<uint32_t> slot_start(max_len + 2, 0);
  for (uint32_t i = 0; i < n; ++i)
    if (!c.consumed[i]) slot_start[max_len - c.len[i] + 1]++;
  for (size_t k = 0; k + 1 < slot_start.size(); ++k) slot_start[k + 1] += slot_start[k];
  std::vector<uint32_t> sorted(paths);
  for (uint32_t i = 0; i < n; ++i)
    if (!c.consumed[i]) sorted[slot_start[max_len - c.len[i]]++] = i;
  out.offset.resize(paths + 1);
  out.offset[0] = 0;
  for (size_t j = 0; j < paths; ++j) out.offset[j + 1] = out.offset[j] + c.len[sorted[j]];
  out.pixels.resize(out.offset.back());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, paths), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t j = r.begin(); j < r.end(); ++j) {
      uint32_t* dst = out.pixels.data() + out.offset[j];
      for (uint32_t i = sorted[j]; i != kNone; i = c.next[i]) {
        const Task& t = tasks[c.task[i]];
        const size_t k = i - c.base[c.task[i]];
        dst = std::copy_n(t.pixels.begin() + t.start[k], t.len[k], dst);
      }
    }
  });
}

}  // namespace

FallLines fall_lines(const FallField& f, Image<float> elevation, const GBuffer& g,
                     const FallLineOptions& o, const ElevationRanges& range) {
  const int W = f.width, H = f.height;
  FallLines out;
  out.width = W;
  out.height = H;
  Image<uint8_t> claimed(W, H, 0);
  std::vector<Class> classes;
  for (int c = 1; c < kClassCount; ++c)
    if (o.max_length[size_t(c)] > 0) classes.push_back(Class(c));
  const std::vector<Block> blocks = blocks_of(g, std::max(8, o.block_px));
  const size_t nblocks = blocks.size();
  std::vector<Task> tasks(classes.size() * nblocks);
  tbb::parallel_for(size_t(0), tasks.size(), [&](size_t ti) {
    const Class cls = classes[ti / nblocks];
    tasks[ti] =
        trace_block(f, g, elevation, cls, range[size_t(cls)], blocks[ti % nblocks], o, claimed);
  });
  longest_first(join_seams(tasks, classes, blocks, W, o), tasks, out);
  return out;
}

std::vector<Vec2> path_positions(const FallField& f, const GBuffer& g,
                                 std::span<const uint32_t> path) {
  std::vector<Vec2> pos;
  if (path.empty()) return pos;
  const uint32_t W = uint32_t(f.width);
  int px = int(path[0] % W), py = int(path[0] / W);
  const Class cls = f.class_at(path[0]);
  Vec2 p{float(px) + 0.5f, float(py) + 0.5f};
  pos.push_back(p);
  for (size_t k = 1; k < path.size(); ++k) {
    Vec2 q = p;
    int qx = px, qy = py;
    if (advance(f, g, cls, q, qx, qy) && uint32_t(qy) * W + uint32_t(qx) == path[k]) {
      p = q;
      px = qx;
      py = qy;
    } else {  // cannot happen for paths from fall_lines(); keep the pixel centre
      px = int(path[k] % W);
      py = int(path[k] / W);
      p = {float(px) + 0.5f, float(py) + 0.5f};
    }
    pos.push_back(p);
  }
  return pos;
}

Image<uint32_t> path_ids(const FallLines& lines) {
  Image<uint32_t> ids(lines.width, lines.height, 0);
  for (size_t k = 0; k < lines.count(); ++k)
    for (uint32_t p : lines.path(k)) ids[p] = uint32_t(k + 1);
  return ids;
}

void declare_fall_line_keys(Keys& keys, int& tree_length_px, int& cliff_length_px,
                            int& smoothing_px) {
  // fall lines (§4.3)
  keys.pixel_length("fall_lines.tree_length_px", tree_length_px, 1, 1000, "5",
                    "path length cap for the forest classes (paper: 50)");
  keys.pixel_length("fall_lines.cliff_length_px", cliff_length_px, 1, 1000, "5",
                    "path length cap for rock and snow (paper: 70)");
  keys.integer("fall_lines.smoothing_px", smoothing_px, -1, 64, "px", "4.3",
               "direction-field smoothing radius; auto = one DEM cell in pixels", true);
}

}  // namespace panomap
