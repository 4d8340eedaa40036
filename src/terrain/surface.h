// The preliminary stage's geometry (paper §4.1): vertical exaggeration, first-order
// derivatives, the curved base plane, per-vertex normals. Value in, value out.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/keys.h"
#include "core/vec.h"
#include "terrain/terrain.h"

namespace panomap {

struct SurfaceOptions {
  double exaggeration_low = 2.0;   // scale at the lowest terrain (paper: 1.5 to 5)
  double exaggeration_high = 1.5;  // scale at the highest terrain
  double curvature_deg = 30;       // bend angle of the base at the far edge (0 = flat)
  double heading_deg = 0;          // compass direction the viewer looks toward
};

// Exaggeration by a *local* scale s(h) blended linearly between the lowest and highest
// terrain: h' = h_min*s_low + integral_{h_min}^{h} s(t) dt (notes §1.5). Monotone for any
// positive scales (the paper's literal h*s(h) folds when s_low > s_high), and equal to plain
// scaling when both scales are equal.
struct Exaggeration {
  double h_min = 0, h_max = 1, s_low = 1, s_high = 1;
  double operator()(double h) const;
  double local_scale(double h) const;
};

// The bend y = a*x^2 of the base along the horizontal view axis, keeping arc length
// (§4.1 "Geometry curving", Fig. 13). x is measured from the near edge; the far side lifts.
struct BaseBend {
  double a = 0;       // parabola coefficient, 1/m (0 = flat)
  double length = 0;  // arc length S of the base along the view axis, m
  // Along-axis position X for arc length s (Newton on s(X) = X*sqrt(1+4a^2X^2)/2 +
  // asinh(2aX)/(4a)).
  double x_of_arc(double s) const;
  double x_of_arc(double s, double x0) const;  // Newton started at x0 (a nearby vertex's X)
  double angle(double x) const { return std::atan(2 * a * x); }
  // Where the base lies at arc length s (X from Newton, started at x0), with its angle's cosine
  // and sine and its curvature: tan(th) = 2aX, so cos = 1/sqrt(1 + 4a^2X^2) and kappa =
  // 2a cos^3, without atan, sin and cos (equal to a double's rounding, which no float position
  // shows: test Curving.NewtonFromTheLastVertexFindsTheSameBase).
  struct At {
    double X, cos, sin, kappa;
  };
  At at(double s, double x0) const {
    const double X = x_of_arc(s, x0), t = 2 * a * X;
    const double c = 1 / std::sqrt(1 + t * t);
    return {X, c, t * c, 2 * a * c * c * c};
  }
  static BaseBend from_angle(double far_angle_deg, double length);
};

struct Surface {
  int width = 0, height = 0;     // grid vertices
  double dx = 1, dy = 1;         // metres
  PixelVector<Vec3> position;    // curved, exaggerated, world (x east, y north, z up)
  PixelVector<Vec3> normal;      // unit, from the 8 triangles around each vertex
  PixelVector<Vec3> gradient;    // g = (h'x, h'y, |grad h'|^2), carried through the bend
  PixelVector<float> elevation;  // h', exaggerated metres (orders fall lines upstream-first)
  Image<Class> classes;
  Image<uint8_t> tree_cover;  // canopy cover per vertex, 0-100 %; empty: full
  LocalColours imagery;       // the image's local colours per vertex (issue 45); empty: none
  Image<CellState> state;
  Vec2 forward{0, 1};  // horizontal view axis the base is bent along
  BaseBend bend;
  double near_u = 0;  // along-axis coordinate of the near edge
  size_t index(int i, int j) const { return size_t(j) * size_t(width) + size_t(i); }
};

Surface build_surface(const Terrain& terrain, const SurfaceOptions& options);

// Curved, exaggerated positions of every step-th vertex that is in the picture: enough to
// frame a view without building the whole surface (used to choose the heading).
std::vector<Vec3> framing_points(const Terrain& terrain, const SurfaceOptions& options, int step);

// A point of the grid (vertex coordinates) as its cell and the fractions within it, clamped
// to the grid; bilerp interpolates a per-vertex value `at(vertex index)` there.
struct Interp {
  int i0, j0;
  float a, b;  // fractions within the cell
};
inline Interp cell_of(const Surface& s, float gx, float gy) {
  int i0 = std::clamp(int(std::floor(gx)), 0, s.width - 2);
  int j0 = std::clamp(int(std::floor(gy)), 0, s.height - 2);
  return {i0, j0, std::clamp(gx - float(i0), 0.0f, 1.0f), std::clamp(gy - float(j0), 0.0f, 1.0f)};
}
template <typename T, typename F>
T bilerp(const Surface& s, const Interp& c, F&& at) {
  T v00 = at(s.index(c.i0, c.j0)), v10 = at(s.index(c.i0 + 1, c.j0));
  T v01 = at(s.index(c.i0, c.j0 + 1)), v11 = at(s.index(c.i0 + 1, c.j0 + 1));
  return (v00 * (1 - c.a) + v10 * c.a) * (1 - c.b) + (v01 * (1 - c.a) + v11 * c.a) * c.b;
}

// The paper's first-order derivatives at vertex (i, j): central differences (one-sided at the
// edges) in metres per metre on the exaggerated heights, g = (h'x, h'y, h'x^2 + h'y^2), the
// uphill tangent (notes §1.1); +y is north, so -j.
Vec3 flat_gradient(const PixelVector<float>& elevation, int width, int height, double dx, double dy,
                   int i, int j);
// Per-vertex normals: the average of the unit normals of the 8 triangles around each vertex.
PixelVector<Vec3> vertex_normals(const PixelVector<Vec3>& position, int width, int height);

// Scene keys of the surface stage (terrain.*).
void declare_keys(Keys& keys, SurfaceOptions& o);

}  // namespace panomap
