#include "strokes/fall_lines.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <functional>
#include <optional>
#include <utility>

#include "core/check.h"

namespace panomap {
namespace {

// advance_lanes() for the lanes in `busy` (not 0); an idle lane repeats a busy one's step, and
// its result is not reported.
uint32_t advance_busy(const FallField& f, const GBuffer& g, uint32_t busy, std::array<Vec2, 4>& pos,
                      std::array<int, 4>& px, std::array<int, 4>& py) {
  const size_t b = size_t(std::countr_zero(busy));
  for (size_t l = 0; l < 4; ++l)
    if (!(busy >> l & 1)) {
      pos[l] = pos[b];
      px[l] = px[b];
      py[l] = py[b];
    }
  return advance_lanes(f, g, pos, px, py) & busy;
}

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

// One (class, block) task traced upstream first: a stable counting sort of the block's pixels
// of the class into elevation buckets, highest first; each unclaimed pixel starts a path that
// claims pixels downhill until it meets a claimed one, leaves the class, stalls or hits the cap.
class BlockTracer {
 public:
  BlockTracer(const FallField& f, const Image<float>& elevation, Class cls,
              std::pair<float, float> range, Block bl, const FallLineOptions& o,
              Image<uint8_t>& claimed, Task& out)
      : f_(f),
        code_(uint8_t(cls)),
        bl_(bl),
        cap_(o.max_length[size_t(cls)]),
        claimed_(claimed),
        t_(out) {
    const int W = f.width, nb = std::max(1, o.elevation_buckets);
    const float lo = range.first, hi = range.second;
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
          if ((f.label[i] & FallField::kClass) == code_) fn(uint32_t(i));
    };
    each([&](uint32_t i) { count[size_t(bucket(i)) + 1]++; });
    for (int b = 0; b < nb; ++b) count[size_t(b) + 1] += count[size_t(b)];
    order_.resize(count[size_t(nb)]);
    each([&](uint32_t i) { order_[count[size_t(bucket(i))]++] = i; });
    t_.pixels.reserve(order_.size());  // paths claim the class's pixels of the block, no more
  }

  // Starts the next path at the next unclaimed pixel in the order; false when none is left.
  bool start() {
    while (next_ < order_.size() && claimed_[order_[next_]]) ++next_;
    if (next_ == order_.size()) return false;
    const uint32_t p = order_[next_++];
    claimed_[p] = 1;
    t_.start.push_back(uint32_t(t_.pixels.size()));
    t_.pixels.push_back(p);
    n_ = 1;
    exit_ = kNone;
    px = int(p % uint32_t(f_.width));
    py = int(p / uint32_t(f_.width));
    pos = {float(px) + 0.5f, float(py) + 0.5f};
    return true;
  }
  bool capped() const { return int(n_) >= cap_; }
  // After a step to (px, py): claims it; false where the path ends.
  bool arrive() {
    const uint32_t q = uint32_t(py) * uint32_t(f_.width) + uint32_t(px);
    if (!bl_.contains(px, py)) {  // leaves the block: join across the seam later
      exit_ = q;
      return false;
    }
    if (claimed_[q]) return false;
    claimed_[q] = 1;
    t_.pixels.push_back(q);
    ++n_;
    return true;
  }
  void finish() {
    t_.len.push_back(n_);
    t_.exit.push_back(exit_);
  }

  Vec2 pos;
  int px = 0, py = 0;

 private:
  const FallField& f_;
  uint8_t code_;
  Block bl_;
  int cap_;
  Image<uint8_t>& claimed_;
  Task& t_;
  std::vector<uint32_t> order_;
  size_t next_ = 0;
  uint32_t n_ = 0, exit_ = kNone;
};

// The tasks [first, last) traced four at a time, one path of each in a lane, so that four
// independent chains of dependent samples overlap (the step is latency bound). Each task is
// traced exactly as on its own: its paths do not depend on the lanes.
void trace_tasks(const FallField& f, const GBuffer& g, size_t first, size_t last,
                 const std::function<BlockTracer(size_t)>& tracer) {
  std::array<std::optional<BlockTracer>, 4> lane;
  size_t next = first;
  auto refill = [&](size_t l) {  // the lane's next path, from its task or the next ones
    while (true) {
      if (lane[l] && lane[l]->start()) return;
      if (next == last) {
        lane[l].reset();
        return;
      }
      lane[l].emplace(tracer(next++));
    }
  };
  for (size_t l = 0; l < 4; ++l) refill(l);
  std::array<Vec2, 4> pos;
  std::array<int, 4> px, py;
  while (lane[0] || lane[1] || lane[2] || lane[3]) {
    uint32_t in_lane = 0;
    for (size_t l = 0; l < 4; ++l) {
      if (lane[l] && lane[l]->capped()) {
        lane[l]->finish();
        refill(l);
      }
      if (!lane[l]) continue;
      in_lane |= 1u << l;
      pos[l] = lane[l]->pos;
      px[l] = lane[l]->px;
      py[l] = lane[l]->py;
    }
    if (!in_lane) break;
    const uint32_t moved = advance_busy(f, g, in_lane, pos, px, py);
    for (size_t l = 0; l < 4; ++l) {
      if (!(in_lane >> l & 1)) continue;
      BlockTracer& t = *lane[l];
      if (moved >> l & 1) {
        t.pos = pos[l];
        t.px = px[l];
        t.py = py[l];
        if (t.arrive()) continue;
      }
      t.finish();
      refill(l);
    }
  }
}

// A path is a chain of task paths, joined across block seams: a list through `next`, held in
// flat arrays indexed by the task paths in (class, block, path) order (no allocation per path).
struct Chains {
  std::vector<size_t> base;  // task ti's paths are base[ti] .. base[ti + 1)
  // Filled in parallel: storage from PixelAllocator, whose fresh pages are zero already.
  template <typename T>
  using Array = std::vector<T, PixelAllocator<T>>;
  Array<uint32_t> task, len, exit, next, tail;
  Array<uint8_t> consumed;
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
  c.consumed.resize(n);
  // Origin pixel -> path, for the origins on a block's edge (a pixel starts one path at most).
  // Filled task by task in parallel, each into its own slots and its own list of seam origins.
  std::vector<std::vector<std::pair<uint32_t, uint32_t>>> seam_of(tasks.size());
  tbb::parallel_for(size_t(0), tasks.size(), [&](size_t ti) {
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
        seam_of[ti].emplace_back(origin, i);
    }
  });
  std::vector<std::pair<uint32_t, uint32_t>> seam_origin;
  for (const auto& v : seam_of) seam_origin.insert(seam_origin.end(), v.begin(), v.end());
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
void longest_first(const Chains& c, const std::vector<Task>& tasks,
                   const std::vector<Class>& classes, size_t nblocks, FallLines& out) {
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
  out.cls.resize(paths);
  out.pixels.resize(out.offset.back());  // zero pages, faulted in by the threads below
  prefault(out.pixels.data(), out.pixels.size() * sizeof(uint32_t));
  tbb::parallel_for(tbb::blocked_range<size_t>(0, paths), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t j = r.begin(); j < r.end(); ++j) {
      out.cls[j] = classes[c.task[sorted[j]] / nblocks];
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
  const std::function<BlockTracer(size_t)> tracer = [&](size_t ti) {
    const Class cls = classes[ti / nblocks];
    return BlockTracer(f, elevation, cls, range[size_t(cls)], blocks[ti % nblocks], o, claimed,
                       tasks[ti]);
  };
  constexpr size_t kTasksPerGroup = 8;
  tbb::parallel_for(size_t(0), (tasks.size() + kTasksPerGroup - 1) / kTasksPerGroup,
                    [&](size_t gi) {
                      trace_tasks(f, g, gi * kTasksPerGroup,
                                  std::min(tasks.size(), (gi + 1) * kTasksPerGroup), tracer);
                    });
  longest_first(join_seams(tasks, classes, blocks, W, o), tasks, classes, nblocks, out);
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

std::vector<std::vector<Vec2>> path_positions(const FallField& f, const GBuffer& g,
                                              const FallLines& lines,
                                              std::span<const uint32_t> ids) {
  std::vector<std::vector<Vec2>> out(ids.size());
  const uint32_t W = uint32_t(f.width);
  // Four paths at a time, one in each lane (as the tracing). Each path's positions are those
  // of path_positions().
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, ids.size(), 64), [&](const tbb::blocked_range<size_t>& r) {
        struct Lane {
          size_t j = 0, k = 0;  // the path (index into ids) and its next element
          std::span<const uint32_t> path;
        };
        std::array<std::optional<Lane>, 4> lane;
        size_t next = r.begin();
        std::array<Vec2, 4> pos;
        std::array<int, 4> px{}, py{};
        auto start = [&](size_t l) {  // the lane's next path with more than its origin
          lane[l].reset();
          while (next < r.end()) {
            const size_t j = next++;
            const std::span<const uint32_t> path = lines.path(ids[j]);
            std::vector<Vec2>& p = out[j];
            p.reserve(path.size());
            if (path.empty()) continue;
            px[l] = int(path[0] % W);
            py[l] = int(path[0] / W);
            pos[l] = {float(px[l]) + 0.5f, float(py[l]) + 0.5f};
            p.push_back(pos[l]);
            if (path.size() == 1) continue;
            lane[l] = Lane{j, 1, path};
            return;
          }
        };
        // The step to path element k is taken (q = the pixel reached) or replaced by its centre.
        auto land = [&](size_t l, bool moved) {
          Lane& ln = *lane[l];
          const uint32_t want = ln.path[ln.k];
          if (!moved || uint32_t(py[l]) * W + uint32_t(px[l]) != want) {
            px[l] = int(want % W);
            py[l] = int(want / W);
            pos[l] = {float(px[l]) + 0.5f, float(py[l]) + 0.5f};
          }
          out[ln.j].push_back(pos[l]);
          if (++ln.k == ln.path.size()) start(l);
        };
        for (size_t l = 0; l < 4; ++l) start(l);
        while (lane[0] || lane[1] || lane[2] || lane[3]) {
          uint32_t in_lane = 0;
          for (size_t l = 0; l < 4; ++l)
            if (lane[l]) in_lane |= 1u << l;
          // A lane that did not move keeps its place, which land() then replaces.
          const uint32_t moved = advance_busy(f, g, in_lane, pos, px, py);
          for (size_t l = 0; l < 4; ++l)
            if (in_lane >> l & 1) land(l, moved >> l & 1);
        }
      });
  return out;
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
