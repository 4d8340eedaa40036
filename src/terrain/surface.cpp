#include "terrain/surface.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "core/check.h"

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
  if (a <= 0) return s;
  double x = s;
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

PixelVector<Vec3> flat_gradients(const PixelVector<float>& e, int w, int h, double dx, double dy) {
  PixelVector<Vec3> g = pixel_vector<Vec3>(e.size());
  tbb::parallel_for(0, h, [&](int j) {
    for (int i = 0; i < w; ++i) g[size_t(j) * w + i] = flat_gradient(e, w, h, dx, dy, i, j);
  });
  return g;
}

PixelVector<Vec3> vertex_normals(const PixelVector<Vec3>& p, int w, int h) {
  // Neighbours counter-clockwise seen from above (grid j runs south).
  static const int di[8] = {1, 1, 0, -1, -1, -1, 0, 1};
  static const int dj[8] = {0, -1, -1, -1, 0, 1, 1, 1};
  PixelVector<Vec3> n = pixel_vector<Vec3>(p.size());
  tbb::parallel_for(0, h, [&](int j) {
    for (int i = 0; i < w; ++i) {
      const Vec3 c = p[size_t(j) * w + i];
      Vec3 sum{0, 0, 0};
      for (int k = 0; k < 8; ++k) {
        int i0 = i + di[k], j0 = j + dj[k], i1 = i + di[(k + 1) % 8], j1 = j + dj[(k + 1) % 8];
        if (i0 < 0 || j0 < 0 || i0 >= w || j0 >= h || i1 < 0 || j1 < 0 || i1 >= w || j1 >= h)
          continue;
        Vec3 t = cross(p[size_t(j0) * w + i0] - c, p[size_t(j1) * w + i1] - c);
        sum += normalize(t);
      }
      n[size_t(j) * w + i] = normalize(sum);
    }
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
  // Position of grid vertex (i, j) at exaggerated elevation e; also the bend angle and
  // curvature there.
  Vec3 position(int i, int j, double e, double& th, double& kap) const {
    const Vec2 q = plan(i, j);
    const double u = dot(q, f), v = dot(q, l);
    const double X = bend.x_of_arc(u - umin);
    th = bend.angle(X);
    kap = bend.curvature(X);
    // Base point (along, up) = (X, aX^2); base normal N = (-sin, cos).
    const double along = umin + X - e * std::sin(th);
    const double up = bend.a * X * X + e * std::cos(th);
    return {float(f.x * along + l.x * v), float(f.y * along + l.y * v), float(up)};
  }
};

}  // namespace

std::vector<Vec3> framing_points(const Terrain& t, const SurfaceOptions& o, int step) {
  const Bend b(t, o);
  const Exaggeration ex{t.min_height, t.max_height, o.exaggeration_low, o.exaggeration_high};
  const int w = t.height.width(), h = t.height.height();
  std::vector<Vec3> pts;
  double th, kap;
  auto add = [&](int i, int j) {
    if (t.state(i, j) != CellState::outside)
      pts.push_back(b.position(i, j, ex(t.height(i, j)), th, kap));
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
  for (size_t k = 0; k < s.elevation.size(); ++k) s.elevation[k] = float(ex(t.height[k]));
  const PixelVector<Vec3> g_flat = flat_gradients(s.elevation, w, h, t.dx, t.dy);

  const Bend b(t, o);
  const Vec2 f = b.f, l = b.l;
  s.forward = f;
  s.near_u = b.umin;
  s.bend = b.bend;

  s.position = pixel_vector<Vec3>(s.elevation.size());
  s.gradient = pixel_vector<Vec3>(s.elevation.size());
  tbb::parallel_for(0, h, [&](int j) {
    for (int i = 0; i < w; ++i) {
      const size_t k = s.index(i, j);
      const double e = s.elevation[k];
      double th, kap;
      s.position[k] = b.position(i, j, e, th, kap);
      const double ct = std::cos(th), st = std::sin(th);
      // Exact Jacobian of (s, v, h') -> P: R(theta) * diag(1 - h'kappa, 1, 1) (notes §1.3).
      const Vec3 g = g_flat[k];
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
