// One step down a fall line (paper §4.3, notes A1): the class- and depth-masked bilinear
// sample of the direction field, an RK4 step on it, and the same four at a time in SSE lanes
// with the very same float operations, so the same positions to the bit.
#include <algorithm>
#include <array>
#include <cmath>

#include "core/lanes.h"
#include "strokes/fall_lines.h"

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
// Per tap k and lane: all ones where the tap counts (always, in a clean lane). A masked lane's
// tap counts where it lies on the picture, in the lane's class, on its home's surface and has a
// direction.
std::array<I4, 4> tap_validity(const FallField& f, const LaneMasks& m, I4 x0, I4 y0) {
  std::array<I4, 4> valid;
  valid.fill(I4{-1, -1, -1, -1});
  for (int l = 0; l < 4; ++l) {
    if (!(m.masked >> l & 1)) continue;
    const size_t home = m.home[size_t(l)];
    const uint8_t home_edge = f.label[home] & FallField::kEdge;
    for (int k = 0; k < 4; ++k) {
      const int x = x0[l] + (k & 1), y = y0[l] + (k >> 1);
      bool ok = x >= 0 && y >= 0 && x < f.width && y < f.height;
      if (ok) {
        const size_t j = size_t(y) * size_t(f.width) + size_t(x);
        const uint8_t lab = f.label[j];
        ok = (lab & FallField::kClass) == m.cls[size_t(l)] &&
             (!((lab & FallField::kEdge) | home_edge) || m.g->continuous(home, j, 2)) &&
             (f.dir[j][0] != 0 || f.dir[j][1] != 0);
      }
      valid[size_t(k)][l] = ok ? -1 : 0;
    }
  }
  return valid;
}

// The four taps' directions of each lane, per tap k across the lanes (zeros outside the
// picture): with SSE2, each lane's row pair [x0 y0 x1 y1] as int16, two pixels a load.
void load_taps(const FallField& f, I4 x0, I4 y0, std::array<F4, 4>& dx, std::array<F4, 4>& dy) {
  const int W = f.width, H = f.height;
  const size_t Ws = size_t(W);
#if defined(__SSE2__)
  std::array<std::array<std::array<int16_t, 2>, 2>, 4> pair{};  // a lane at the picture's edge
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
  for (int k = 0; k < 4; ++k)
    for (int l = 0; l < 4; ++l) {
      const int x = x0[l] + (k & 1), y = y0[l] + (k >> 1);
      const bool in = x >= 0 && y >= 0 && x < W && y < H;
      const auto d = in ? f.dir[size_t(y) * Ws + size_t(x)] : std::array<int16_t, 2>{0, 0};
      dx[size_t(k)][l] = float(d[0]);
      dy[size_t(k)][l] = float(d[1]);
    }
#endif
}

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
  const std::array<I4, 4> valid = tap_validity(f, m, x0, y0);
  std::array<F4, 4> dx, dy;
  load_taps(f, x0, y0, dx, dy);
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

}  // namespace panomap
