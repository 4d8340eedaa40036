#include "terrain/surface.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "core/lanes.h"

namespace panomap {

double Exaggeration::local_scale(double h) const {
  double r = h_max - h_min;
  double t = r > 0 ? std::clamp((h - h_min) / r, 0.0, 1.0) : 0.0;
  return s_low + (s_high - s_low) * t;
}

double Exaggeration::operator()(double h) const {
  // Closed form of h_min*s_low + integral of the linear local scale.
  double r = h_max - h_min;
  double d = h - h_min;
  if (r <= 0) return h * s_low;
  if (d <= 0) return h_min * s_low + d * s_low;
  if (d >= r) return h_min * s_low + r * (s_low + s_high) / 2 + (d - r) * s_high;
  return h_min * s_low + s_low * d + (s_high - s_low) * d * d / (2 * r);
}

BaseBend BaseBend::from_angle(double far_angle_deg, double length) {
  BaseBend b;
  b.length = length;
  double th = deg2rad(std::clamp(far_angle_deg, 0.0, 80.0));
  if (th <= 0 || length <= 0) return b;
  // At the far edge X = tan(th)/(2a); s(X) = S gives a = (tan*sec + asinh(tan)) / (4S).
  double tn = std::tan(th);
  b.a = (tn / std::cos(th) + std::asinh(tn)) / (4 * length);
  return b;
}

double BaseBend::x_of_arc(double s) const {
  return x_of_arc(s, s);
}

double BaseBend::x_of_arc(double s, double x) const {
  if (a <= 0) return s;
  for (int k = 0; k < 8; ++k) {
    double q = std::sqrt(1 + 4 * a * a * x * x);
    double f = x * q / 2 + std::asinh(2 * a * x) / (4 * a) - s;
    x -= f / q;  // ds/dx = sqrt(1 + 4a^2x^2)
    if (std::abs(f) < 1e-9 * (1 + std::abs(s))) break;
  }
  return x;
}

Vec3 flat_gradient(const PixelVector<float>& e, int w, int h, double dx, double dy, int i, int j) {
  int ia = std::max(0, i - 1), ib = std::min(w - 1, i + 1);
  int ja = std::max(0, j - 1), jb = std::min(h - 1, j + 1);
  // rows run north to south, so +y (north) is -j
  double hx = (e[size_t(j) * w + ib] - e[size_t(j) * w + ia]) / ((ib - ia) * dx);
  double hy = (e[size_t(ja) * w + i] - e[size_t(jb) * w + i]) / ((jb - ja) * dy);
  return {float(hx), float(hy), float(hx * hx + hy * hy)};
}

namespace {

// Neighbours counter-clockwise seen from above (grid j runs south).
constexpr int kDi[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDj[8] = {0, -1, -1, -1, 0, 1, 1, 1};

Vec3 vertex_normal(const PixelVector<Vec3>& p, int w, int h, int i, int j) {
  const Vec3 c = p[size_t(j) * w + i];
  Vec3 sum{0, 0, 0};
  for (int k = 0; k < 8; ++k) {
    int i0 = i + kDi[k], j0 = j + kDj[k], i1 = i + kDi[(k + 1) % 8], j1 = j + kDj[(k + 1) % 8];
    if (i0 < 0 || j0 < 0 || i0 >= w || j0 >= h || i1 < 0 || j1 < 0 || i1 >= w || j1 >= h) continue;
    Vec3 t = cross(p[size_t(j0) * w + i0] - c, p[size_t(j1) * w + i1] - c);
    sum += normalize(t);
  }
  return normalize(sum);
}

// Four vertices of one row side by side, as lanes.
struct Lanes3 {
  F4 x, y, z;
};
Lanes3 load4(const Vec3* q) {
  return {F4{q[0].x, q[1].x, q[2].x, q[3].x}, F4{q[0].y, q[1].y, q[2].y, q[3].y},
          F4{q[0].z, q[1].z, q[2].z, q[3].z}};
}
// normalize() per lane: the same sum of squares, root, reciprocal and products.
Lanes3 normalize4(Lanes3 a) {
  const F4 l = sqrt4(a.x * a.x + a.y * a.y + a.z * a.z);
  const F4 inv = F4{1, 1, 1, 1} / l;
  const I4 zero = l > F4{0, 0, 0, 0};  // all ones where l > 0
  return {F4((I4)(a.x * inv) & zero), F4((I4)(a.y * inv) & zero), F4((I4)(a.z * inv) & zero)};
}

// vertex_normal() of four interior vertices (i .. i + 3, all 8 triangles present), lane by lane
// the same operations in the same order: the same bits.
void vertex_normals4(const PixelVector<Vec3>& p, int w, int i, int j, Vec3* out) {
  const Lanes3 c = load4(&p[size_t(j) * w + i]);
  Lanes3 n[8];
  for (int k = 0; k < 8; ++k) {
    const Lanes3 q = load4(&p[size_t(j + kDj[k]) * w + i + kDi[k]]);
    n[k] = {q.x - c.x, q.y - c.y, q.z - c.z};
  }
  Lanes3 sum{F4{0, 0, 0, 0}, F4{0, 0, 0, 0}, F4{0, 0, 0, 0}};
  for (int k = 0; k < 8; ++k) {
    const Lanes3 &a = n[k], &b = n[(k + 1) % 8];
    const Lanes3 t =
        normalize4({a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x});
    sum = {sum.x + t.x, sum.y + t.y, sum.z + t.z};
  }
  const Lanes3 r = normalize4(sum);
  for (int l = 0; l < 4; ++l) out[l] = {r.x[l], r.y[l], r.z[l]};
}

}  // namespace

PixelVector<Vec3> vertex_normals(const PixelVector<Vec3>& p, int w, int h) {
  PixelVector<Vec3> n = pixel_vector<Vec3>(p.size());
  tbb::parallel_for(0, h, [&](int j) {
    Vec3* row = &n[size_t(j) * w];
    int i = 0;
    if (j > 0 && j < h - 1) {  // interior rows: the edge vertices alone, the rest four at a time
      row[0] = vertex_normal(p, w, h, 0, j);
      for (i = 1; i + 4 <= w - 1; i += 4) vertex_normals4(p, w, i, j, row + i);
    }
    for (; i < w; ++i) row[i] = vertex_normal(p, w, h, i, j);
  });
  return n;
}

namespace {

// The bend of the base along the view axis, shared by the surface and the framing points.
struct Bend {
  Vec2 f, l;  // view axis and its right
  double cx, cy, dx, dy, umin;
  BaseBend bend;
  Bend(const Terrain& t, const SurfaceOptions& o) {
    const int w = t.height.width(), h = t.height.height();
    const double hd = deg2rad(o.heading_deg);
    f = {float(std::sin(hd)), float(std::cos(hd))};
    l = {f.y, -f.x};
    cx = (w - 1) / 2.0;
    cy = (h - 1) / 2.0;
    dx = t.dx;
    dy = t.dy;
    double umax = -1e300;
    umin = 1e300;
    for (int j : {0, h - 1})
      for (int i : {0, w - 1}) {
        double u = dot(plan(i, j), f);
        umin = std::min(umin, u);
        umax = std::max(umax, u);
      }
    bend = BaseBend::from_angle(o.curvature_deg, umax - umin);
  }
  Vec2 plan(int i, int j) const { return {float((i - cx) * dx), float((cy - j) * dy)}; }
  // The arc length from the near edge at grid vertex (i, j).
  double arc(int i, int j) const { return dot(plan(i, j), f) - umin; }
  // Position of grid vertex (i, j) at exaggerated elevation e on the base at `b`.
  Vec3 position(int i, int j, double e, const BaseBend::At& b) const {
    const double v = dot(plan(i, j), l);
    // Base point (along, up) = (X, aX^2); base normal N = (-sin, cos).
    const double along = umin + b.X - e * b.sin;
    const double up = bend.a * b.X * b.X + e * b.cos;
    return {float(f.x * along + l.x * v), float(f.y * along + l.y * v), float(up)};
  }
};

}  // namespace

std::vector<Vec3> framing_points(const Terrain& t, const SurfaceOptions& o, int step) {
  const Bend b(t, o);
  const Exaggeration ex{t.min_height, t.max_height, o.exaggeration_low, o.exaggeration_high};
  const int w = t.height.width(), h = t.height.height();
  std::vector<Vec3> pts;
  auto add = [&](int i, int j) {
    if (t.state(i, j) != CellState::outside) {
      const double s = b.arc(i, j);
      pts.push_back(b.position(i, j, ex(t.height(i, j)), b.bend.at(s, s)));
    }
  };
  for (int j = 0; j < h; j += step)
    for (int i = 0; i < w; i += step) add(i, j);
  for (int j = 0; j < h; ++j) {
    add(0, j);
    add(w - 1, j);
  }
  for (int i = 0; i < w; ++i) {
    add(i, 0);
    add(i, h - 1);
  }
  return pts;
}

Surface build_surface(const Terrain& t, const SurfaceOptions& o) {
  Surface s;
  const int w = t.height.width(), h = t.height.height();
  PANOMAP_CHECK(w >= 2 && h >= 2);
  s.width = w;
  s.height = h;
  s.dx = t.dx;
  s.dy = t.dy;
  s.classes = t.classes;
  s.tree_cover = t.tree_cover;
  s.imagery = t.imagery;
  s.state = t.state;

  Exaggeration ex{t.min_height, t.max_height, o.exaggeration_low, o.exaggeration_high};
  s.elevation = pixel_vector<float>(size_t(w) * h);
  tbb::parallel_for(0, h, [&](int j) {
    for (size_t k = size_t(j) * w; k < size_t(j + 1) * w; ++k)
      s.elevation[k] = float(ex(t.height[k]));
  });

  const Bend b(t, o);
  const Vec2 f = b.f, l = b.l;
  s.forward = f;
  s.near_u = b.umin;
  s.bend = b.bend;

  s.position = pixel_vector<Vec3>(s.elevation.size());
  s.gradient = pixel_vector<Vec3>(s.elevation.size());
  tbb::parallel_for(0, h, [&](int j) {
    // Along a row the arc length moves a little from vertex to vertex: Newton starts from the
    // last vertex's X carried by the Taylor step dX/ds = cos, d2X/ds2 = -sin * kappa, and ends
    // in one step where from X = s it took 2-4 (each an asinh). Rows are whole tasks, so the
    // start never depends on the threads.
    const double s0 = b.arc(0, j);
    BaseBend::At last = b.bend.at(s0, s0);
    double last_s = s0;
    for (int i = 0; i < w; ++i) {
      const size_t k = s.index(i, j);
      const double e = s.elevation[k];
      const double arc = b.arc(i, j), ds = arc - last_s;
      const BaseBend::At at =
          b.bend.at(arc, last.X + ds * last.cos - 0.5 * ds * ds * last.sin * last.kappa);
      last_s = arc;
      last = at;
      s.position[k] = b.position(i, j, e, at);
      const double ct = at.cos, st = at.sin, kap = at.kappa;
      // Exact Jacobian of (s, v, h') -> P: R(theta) * diag(1 - h'kappa, 1, 1) (notes §1.3).
      const Vec3 g = flat_gradient(s.elevation, w, h, t.dx, t.dy, i, j);  // never stored
      const double gu = g.x * f.x + g.y * f.y, gv = g.x * l.x + g.y * l.y, gz = g.z;
      const double ga = gu * (1 - e * kap);
      const double g_along = ga * ct - gz * st;
      const double g_up = ga * st + gz * ct;
      s.gradient[k] = {float(f.x * g_along + l.x * gv), float(f.y * g_along + l.y * gv),
                       float(g_up)};
    }
  });
  s.normal = vertex_normals(s.position, w, h);
  return s;
}

void declare_keys(Keys& keys, SurfaceOptions& o) {
  // terrain (§4.1)
  keys.real("terrain.exaggeration_low", o.exaggeration_low, 0.1, 20, "x", "4.1",
            "vertical exaggeration at the lowest terrain (paper: 1.5 to 5 typical)");
  keys.real("terrain.exaggeration_high", o.exaggeration_high, 0.1, 20, "x", "4.1",
            "vertical exaggeration at the highest terrain; blended linearly as a local scale");
  keys.real("terrain.curvature", o.curvature_deg, 0, 60, "deg", "4.1",
            "bend of the base plane at the far edge (y = a x^2, arc length kept); 0 = flat");
}

}  // namespace panomap
