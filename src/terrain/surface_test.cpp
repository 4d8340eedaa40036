#include "terrain/surface.h"

#include <gtest/gtest.h>

#include "synthetic.h"

namespace panomap {
using namespace test;

TEST(Exaggeration, MonotoneForAnyPositiveScales) {
  for (auto [lo, hi] : {std::pair{5.0, 1.5}, {1.5, 5.0}, {0.2, 8.0}, {8.0, 0.2}}) {
    Exaggeration e{263, 4371, lo, hi};
    double prev = -1e30;
    for (double h = 200; h <= 4500; h += 7) {
      double v = e(h);
      ASSERT_GT(v, prev) << "scales " << lo << " " << hi << " at " << h;
      prev = v;
    }
  }
}

TEST(Exaggeration, EqualScalesArePlainScaling) {
  Exaggeration e{100, 3000, 2.5, 2.5};
  for (double h : {100.0, 555.0, 2999.0, 3000.0}) EXPECT_NEAR(e(h), 2.5 * h, 1e-9);
}

TEST(Gradients, TangentOnPlanesAndCones) {
  // A tilted plane and a cone: g . n = 0 at every interior vertex.
  for (int shape = 0; shape < 2; ++shape) {
    Terrain t = synthetic_terrain(41, 41, 30, [&](double x, double y) {
      return shape == 0 ? 1000 + 0.3 * x - 0.2 * y : 3000 - 0.6 * std::hypot(x, y);
    });
    Surface s = build_surface(t, flat_options());
    for (int j = 2; j < 39; ++j)
      for (int i = 2; i < 39; ++i) {
        if (shape == 1 && std::hypot(i - 20, j - 20) < 3) continue;  // apex: fans straddle it
        size_t k = s.index(i, j);
        double c = dot(normalize(s.gradient[k]), s.normal[k]);
        ASSERT_NEAR(c, 0, shape == 0 ? 1e-5 : 0.02) << i << "," << j;
      }
  }
}

TEST(Normals, PlaneIsExact) {
  Terrain t = synthetic_terrain(21, 21, 10, [](double x, double y) { return 0.5 * x + 0.25 * y; });
  Surface s = build_surface(t, flat_options());
  Vec3 analytic = normalize(Vec3{-0.5f, -0.25f, 1});
  for (size_t k = 0; k < s.normal.size(); ++k) ASSERT_LT(angle_deg(s.normal[k], analytic), 1e-3);
}

TEST(Normals, SphereCapAndCone) {
  const double R = 5000;
  Terrain cap = synthetic_terrain(
      61, 61, 20, [&](double x, double y) { return std::sqrt(R * R - x * x - y * y) - 4000; });
  Surface s = build_surface(cap, flat_options());
  double worst = 0;
  for (int j = 1; j < 60; ++j)
    for (int i = 1; i < 60; ++i) {
      Vec3 p = s.position[s.index(i, j)];
      Vec3 analytic = normalize(Vec3{p.x, p.y, p.z + 4000});
      worst = std::max(worst, angle_deg(s.normal[s.index(i, j)], analytic));
    }
  EXPECT_LT(worst, 0.2);
  Terrain cone = synthetic_terrain(
      61, 61, 20, [](double x, double y) { return 2000 - 0.5 * std::hypot(x, y); });
  Surface c = build_surface(cone, flat_options());
  worst = 0;
  for (int j = 1; j < 60; ++j)
    for (int i = 1; i < 60; ++i) {
      if (std::abs(i - 30) <= 1 && std::abs(j - 30) <= 1) continue;
      Vec3 p = c.position[c.index(i, j)];
      float r = std::hypot(p.x, p.y);
      Vec3 analytic = normalize(Vec3{0.5f * p.x / r, 0.5f * p.y / r, 1});
      worst = std::max(worst, angle_deg(c.normal[c.index(i, j)], analytic));
    }
  EXPECT_LT(worst, 3.0);  // 8-triangle fans on a cone: the error is at the grid diagonals
}

// The interior normals are taken four at a time in lanes (surface.cpp): each is still the
// average of its 8 fan triangles' unit normals, one vertex at a time, to the bit. Widths 5 to 12
// put the last lanes at every distance from the edge.
TEST(Normals, FourAtATimeAreTheSameBitsAsOneAtATime) {
  static const int di[8] = {1, 1, 0, -1, -1, -1, 0, 1};
  static const int dj[8] = {0, -1, -1, -1, 0, 1, 1, 1};
  for (int w : {2, 5, 6, 7, 8, 12, 61}) {
    Terrain t = synthetic_terrain(w, 9, 30, [](double x, double y) {
      return 900 + 300 * std::sin(x / 41) * std::cos(y / 37) + 0.01 * x * y;
    });
    SurfaceOptions o;
    o.curvature_deg = 20;
    o.heading_deg = 31;
    const Surface s = build_surface(t, o);
    for (int j = 0; j < s.height; ++j)
      for (int i = 0; i < s.width; ++i) {
        const Vec3 c = s.position[s.index(i, j)];
        Vec3 sum{0, 0, 0};
        for (int k = 0; k < 8; ++k) {
          const int i0 = i + di[k], j0 = j + dj[k], i1 = i + di[(k + 1) % 8],
                    j1 = j + dj[(k + 1) % 8];
          if (std::min({i0, j0, i1, j1}) < 0 || std::max(i0, i1) >= s.width ||
              std::max(j0, j1) >= s.height)
            continue;
          sum += normalize(cross(s.position[s.index(i0, j0)] - c, s.position[s.index(i1, j1)] - c));
        }
        const Vec3 want = normalize(sum), got = s.normal[s.index(i, j)];
        ASSERT_TRUE(got.x == want.x && got.y == want.y && got.z == want.z)
            << "w " << w << " vertex " << i << "," << j;
      }
  }
}

TEST(Curving, ZeroIsIdentity) {
  Terrain t = synthetic_terrain(11, 13, 50,
                                [](double x, double y) { return 100 + x * 0.1 + y * y * 1e-4; });
  Surface s = build_surface(t, flat_options(30));
  for (int j = 0; j < 13; ++j)
    for (int i = 0; i < 11; ++i) {
      Vec3 p = s.position[s.index(i, j)];
      EXPECT_NEAR(p.x, (i - 5) * 50, 1e-3);
      EXPECT_NEAR(p.y, (6 - j) * 50, 1e-3);
      EXPECT_NEAR(p.z, t.height(i, j), 1e-3);
    }
}

TEST(Curving, KeepsArcLengthAndLiftsTheFarSide) {
  Terrain t = synthetic_terrain(5, 401, 250, [](double, double) { return 0.0; });
  SurfaceOptions o = flat_options(0);
  o.curvature_deg = 30;
  Surface s = build_surface(t, o);
  double arc = 0;
  for (int j = 399; j >= 0; --j)
    arc += length(s.position[s.index(2, j)] - s.position[s.index(2, j + 1)]);
  const double straight = 400 * 250;
  EXPECT_NEAR(arc / straight, 1.0, 1e-3);
  EXPECT_GT(s.position[s.index(2, 0)].z, 1000);  // far (north) edge lifted
  EXPECT_NEAR(s.position[s.index(2, 400)].z, 0, 1e-3);
  // Bend angle at the far edge.
  Vec3 d = s.position[s.index(2, 0)] - s.position[s.index(2, 1)];
  EXPECT_NEAR(rad2deg(std::atan2(d.z, d.y)), 30, 0.2);
}

TEST(Curving, CarriedGradientsStayTangent) {
  // Rough terrain, strong bend, big exaggeration: the full Jacobian keeps g tangent.
  Terrain t = synthetic_terrain(81, 81, 400, [](double x, double y) {
    return 3000 + 1500 * std::sin(x / 3000) * std::cos(y / 2500);
  });
  SurfaceOptions o;
  o.exaggeration_low = o.exaggeration_high = 2;
  o.curvature_deg = 40;
  o.heading_deg = 20;
  Surface s = build_surface(t, o);
  double worst = 0;
  for (int j = 2; j < 79; ++j)
    for (int i = 2; i < 79; ++i) {
      size_t k = s.index(i, j);
      // Tangent check against the mesh: g must be orthogonal to the finite-difference normal
      // of the curved surface, i.e. lie in the span of its two grid tangents.
      Vec3 tu = s.position[s.index(i + 1, j)] - s.position[s.index(i - 1, j)];
      Vec3 tv = s.position[s.index(i, j - 1)] - s.position[s.index(i, j + 1)];
      Vec3 n = normalize(cross(tu, tv));
      Vec3 g = s.gradient[k];
      if (length(g) < 1e-3f) continue;
      double off = rad2deg(std::asin(std::abs(dot(normalize(g), n))));
      worst = std::max(worst, off);
    }
  EXPECT_LT(worst, 0.1);
}

// Newton along a row starts from the last vertex's base (surface.cpp): each vertex still lies
// where the base's closed form puts it, X from Newton started at X = s, the angle from atan.
TEST(Curving, NewtonFromTheLastVertexFindsTheSameBase) {
  Terrain t = synthetic_terrain(201, 161, 500, [](double x, double y) {
    return 2000 + 900 * std::sin(x / 7000) * std::cos(y / 5000);
  });
  SurfaceOptions o;
  o.exaggeration_low = 1.5;
  o.exaggeration_high = 3;
  o.curvature_deg = 55;
  o.heading_deg = 37;  // the arc length changes along rows and columns
  const Surface s = build_surface(t, o);
  ASSERT_GT(s.bend.a, 0);
  const Vec2 f = s.forward, l{f.y, -f.x};
  double worst = 0;
  for (int j = 0; j < s.height; ++j)
    for (int i = 0; i < s.width; ++i) {
      const Vec2 q{float((i - (s.width - 1) / 2.0) * s.dx),
                   float(((s.height - 1) / 2.0 - j) * s.dy)};
      const double X = s.bend.x_of_arc(dot(q, f) - s.near_u), th = s.bend.angle(X);
      const double e = s.elevation[s.index(i, j)], v = dot(q, l);
      const double along = s.near_u + X - e * std::sin(th),
                   up = s.bend.a * X * X + e * std::cos(th);
      const Vec3 want{float(f.x * along + l.x * v), float(f.y * along + l.y * v), float(up)};
      worst = std::max(worst, double(length(s.position[s.index(i, j)] - want)));
    }
  EXPECT_LT(worst, 0.02);  // metres, on a 100 km base: a float's rounding at most
  // From any start near the answer, the same X.
  for (double arc : {0.0, 1e3, 4e4, 9e4})
    for (double x0 : {arc, 0.9 * arc, arc + 50})
      EXPECT_NEAR(s.bend.x_of_arc(arc, x0), s.bend.x_of_arc(arc), 1e-6) << arc << " " << x0;
}

}  // namespace panomap
