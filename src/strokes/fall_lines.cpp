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

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

// Four lanes of floats or ints (GCC/Clang vector extensions; SSE2 on baseline x86-64).
using F4 = float __attribute__((vector_size(16)));
using I4 = int32_t __attribute__((vector_size(16)));

F4 select(I4 take_b, F4 a, F4 b) {  // per lane: take_b ? b : a
  return F4(((I4)b & take_b) | ((I4)a & ~take_b));
}
F4 abs4(F4 a) {
  return F4((I4)a & I4{0x7fffffff, 0x7fffffff, 0x7fffffff, 0x7fffffff});
}
// As std::max: b only where a < b.
F4 max4(F4 a, F4 b) {
  return select(a < b, a, b);
}
F4 sqrt4(F4 a) {  // correctly rounded, as std::sqrt
#if defined(__SSE2__)
  return F4(_mm_sqrt_ps(__m128(a)));
#else
  for (int l = 0; l < 4; ++l) a[l] = std::sqrt(a[l]);
  return a;
#endif
}

// What a masked lane's sample needs: its class code and its home pixel (the step's start).
struct LaneMasks {
  uint32_t masked = 0;  // bit l: lane l is not clean and takes sample<true>'s masks
  const GBuffer* g = nullptr;
  std::array<uint8_t, 4> cls{};
  std::array<size_t, 4> home{};
};

// sample<Masked> in four lanes: the same operations in the same order, so the same bits. A
// masked tap is weighted 0 instead of skipped: its d x 0 is a zero, which leaves a sum that is
// never -0 as it was. A lane that fails (ok = 0) returns (1, 0), which keeps its later taps
// near home.
I4 sample4(const FallField& f, const LaneMasks& m, F4 qx, F4 qy, F4& ox, F4& oy) {
  const F4 fx = qx - 0.5f, fy = qy - 0.5f;
  // floor, which truncation is where a clean lane's fx and fy are positive
  const I4 tx = __builtin_convertvector(fx, I4), ty = __builtin_convertvector(fy, I4);
  const I4 x0 = tx + (__builtin_convertvector(tx, F4) > fx),
           y0 = ty + (__builtin_convertvector(ty, F4) > fy);
  const F4 ax = fx - __builtin_convertvector(x0, F4), ay = fy - __builtin_convertvector(y0, F4);
  const int W = f.width, H = f.height;
  // Per tap k and lane: all ones where the tap counts (always, in a clean lane).
  std::array<I4, 4> valid;
  valid.fill(I4{-1, -1, -1, -1});
  // A masked lane's pixel pair of row y, with zeros outside the picture.
  std::array<std::array<std::array<int16_t, 2>, 2>, 4> pair{};
  for (int l = 0; l < 4; ++l) {
    if (!(m.masked >> l & 1)) continue;
    const size_t home = m.home[size_t(l)];
    const uint8_t home_edge = f.label[home] & FallField::kEdge;
    for (int k = 0; k < 4; ++k) {
      const int x = x0[l] + (k & 1), y = y0[l] + (k >> 1);
      bool ok = x >= 0 && y >= 0 && x < W && y < H;
      if (ok) {
        const size_t j = size_t(y) * size_t(W) + size_t(x);
        const uint8_t lab = f.label[j];
        ok = (lab & FallField::kClass) == m.cls[size_t(l)] &&
             (!((lab & FallField::kEdge) | home_edge) || m.g->continuous(home, j, 2)) &&
             (f.dir[j][0] != 0 || f.dir[j][1] != 0);
      }
      valid[size_t(k)][l] = ok ? -1 : 0;
    }
  }
  // The four taps of each lane as [x0 y0 x1 y1] pairs of int16, two pixels a load.
  const size_t Ws = size_t(W);
  std::array<F4, 4> dx, dy;  // per tap k, across the lanes
#if defined(__SSE2__)
  for (int r = 0; r < 2; ++r) {
    __m128i row[4];
    for (int l = 0; l < 4; ++l) {
      const int y = y0[l] + r, x = x0[l];
      const std::array<int16_t, 2>* src;
      if (y >= 0 && y < H && x >= 0 && x + 1 < W) {
        src = &f.dir[size_t(y) * Ws + size_t(x)];
      } else {  // a masked lane at the picture's edge
        auto& p = pair[size_t(l)];
        for (int i = 0; i < 2; ++i)
          p[size_t(i)] = y >= 0 && y < H && x + i >= 0 && x + i < W
                             ? f.dir[size_t(y) * Ws + size_t(x + i)]
                             : std::array<int16_t, 2>{0, 0};
        src = p.data();
      }
      row[l] = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(src));
    }
    const __m128i a = _mm_unpacklo_epi64(row[0], row[1]), b = _mm_unpacklo_epi64(row[2], row[3]);
    const __m128i lo = _mm_unpacklo_epi16(a, b), hi = _mm_unpackhi_epi16(a, b);
    const __m128i t0 = _mm_unpacklo_epi16(lo, hi), t1 = _mm_unpackhi_epi16(lo, hi);
    // t0 = [x0 of lanes 0-3, y0 of lanes 0-3], t1 the same for the right-hand pixel.
    auto widen = [](__m128i v, bool high) {  // four int16 to float, sign-extended
      const __m128i w = high ? _mm_unpackhi_epi16(v, v) : _mm_unpacklo_epi16(v, v);
      return F4(_mm_cvtepi32_ps(_mm_srai_epi32(w, 16)));
    };
    dx[size_t(2 * r)] = widen(t0, false);
    dy[size_t(2 * r)] = widen(t0, true);
    dx[size_t(2 * r + 1)] = widen(t1, false);
    dy[size_t(2 * r + 1)] = widen(t1, true);
  }
#else
  (void)pair;
  for (int k = 0; k < 4; ++k)
    for (int l = 0; l < 4; ++l) {
      const int x = x0[l] + (k & 1), y = y0[l] + (k >> 1);
      const bool in = x >= 0 && y >= 0 && x < W && y < H;
      const auto d = in ? f.dir[size_t(y) * Ws + size_t(x)] : std::array<int16_t, 2>{0, 0};
      dx[size_t(k)][l] = float(d[0]);
      dy[size_t(k)][l] = float(d[1]);
    }
#endif
  F4 sx{0, 0, 0, 0}, sy{0, 0, 0, 0}, wsum{0, 0, 0, 0};
  for (int k = 0; k < 4; ++k) {
    const F4 w =
        F4((I4)(((k & 1) ? ax : 1.0f - ax) * ((k >> 1) ? ay : 1.0f - ay)) & valid[size_t(k)]);
    sx = sx + (dx[size_t(k)] * (1.0f / 32767)) * w;
    sy = sy + (dy[size_t(k)] * (1.0f / 32767)) * w;
    wsum = wsum + w;
  }
  const F4 l = sqrt4(sx * sx + sy * sy);
  // A clean lane's weights sum to 1, so its test of wsum always passes.
  const I4 ok = (wsum > 1e-6f) & (l >= 1e-6f);
  const F4 inv = 1.0f / select(ok, F4{1, 1, 1, 1}, l);
  ox = select(ok, F4{1, 1, 1, 1}, sx * inv);
  oy = select(ok, F4{0, 0, 0, 0}, sy * inv);
  return ok;
}

// advance_in<Masked> in four lanes.
uint32_t advance4(const FallField& f, const LaneMasks& m, std::array<Vec2, 4>& pos,
                  std::array<int, 4>& px, std::array<int, 4>& py) {
  F4 x, y;
  for (int l = 0; l < 4; ++l) {
    x[l] = pos[size_t(l)].x;
    y[l] = pos[size_t(l)].y;
  }
  F4 k1x, k1y, k2x, k2y, k3x, k3y, k4x, k4y;
  I4 ok = sample4(f, m, x, y, k1x, k1y);
  const F4 h = 1.0f / max4(abs4(k1x), abs4(k1y)), hh = 0.5f * h;
  ok &= sample4(f, m, x + k1x * hh, y + k1y * hh, k2x, k2y);
  ok &= sample4(f, m, x + k2x * hh, y + k2y * hh, k3x, k3y);
  ok &= sample4(f, m, x + k3x * h, y + k3y * h, k4x, k4y);
  const F4 vx = (k1x + k2x * 2.0f + k3x * 2.0f + k4x) * (1.0f / 6),
           vy = (k1y + k2y * 2.0f + k3y * 2.0f + k4y) * (1.0f / 6);
  const F4 mx = max4(abs4(vx), abs4(vy));
  ok &= (sqrt4(vx * vx + vy * vy) >= 0.3f) & (mx > 0);
  const F4 inv = 1.0f / mx, nx = x + vx * inv, ny = y + vy * inv;
  uint32_t moved = 0;
  for (int l = 0; l < 4; ++l) {
    if (!ok[l]) continue;
    const bool masked = m.masked >> l & 1;
    const int qx = masked ? int(std::floor(nx[l])) : int(nx[l]),  // positive where clean
        qy = masked ? int(std::floor(ny[l])) : int(ny[l]);
    if (qx == px[size_t(l)] && qy == py[size_t(l)]) continue;
    if (masked) {  // the pixel reached must be on the picture, of the class, on the surface
      if (qx < 0 || qy < 0 || qx >= f.width || qy >= f.height) continue;
      const size_t j = size_t(qy) * size_t(f.width) + size_t(qx), home = m.home[size_t(l)];
      const uint8_t lab = f.label[j];
      if ((lab & FallField::kClass) != m.cls[size_t(l)]) continue;
      if (((lab | f.label[home]) & FallField::kEdge) && !m.g->continuous(home, j, 1.5f)) continue;
    }
    pos[size_t(l)] = {nx[l], ny[l]};
    px[size_t(l)] = qx;
    py[size_t(l)] = qy;
    moved |= 1u << l;
  }
  return moved;
}

}  // namespace

uint32_t advance_lanes(const FallField& f, const GBuffer& g, std::array<Vec2, 4>& pos,
                       std::array<int, 4>& px, std::array<int, 4>& py) {
  LaneMasks m;
  m.g = &g;
  for (size_t l = 0; l < 4; ++l) {
    m.home[l] = size_t(py[l]) * size_t(f.width) + size_t(px[l]);
    const uint8_t lab = f.label[m.home[l]];
    m.cls[l] = lab & FallField::kClass;
    if (!(lab & FallField::kClean)) m.masked |= 1u << l;
  }
  return advance4(f, m, pos, px, py);
}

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
