#include "render/render.h"
#include "render/scene.h"
#include "view/camera.h"
#include "view/light.h"

#include <gtest/gtest.h>

#include <tbb/global_control.h>
#include <thread>

#include "synthetic.h"

namespace panomap {
using namespace test;

namespace {

struct Rig {
  Surface surface;
  std::unique_ptr<TerrainScene> scene;
  Camera camera;
};

Rig rig(const Terrain& t, double heading, double tilt, int w = 160, int h = 120,
        double distance_factor = 3) {
  Rig r;
  r.surface = build_surface(t, flat_options(heading));
  r.scene = std::make_unique<TerrainScene>(r.surface);
  CameraOptions co;
  co.heading_deg = heading;
  co.tilt_deg = tilt;
  co.distance_factor = distance_factor;
  co.sky_band = 0;
  r.camera = make_camera(r.surface, w, h, co);
  return r;
}

void expect_same_channels(const GBuffer& a, const GBuffer& b) {
  EXPECT_EQ(a.luminance, b.luminance);
  EXPECT_EQ(a.flags, b.flags);
  EXPECT_EQ(a.gradient, b.gradient);
  EXPECT_EQ(a.distance, b.distance);
  EXPECT_EQ(a.classes, b.classes);
}

Vec3 hit_point(const Camera& c, const GBuffer& g, int x, int y) {
  Vec3d d = c.ray(x + 0.5, y + 0.5);
  return to_f(c.eye + d * double(g.distance(x, y)));
}

}  // namespace

TEST(GBuffer, ProjectedGradientOnAConeFromAboveIsRadial) {
  Terrain cone = synthetic_terrain(
      121, 121, 20, [](double x, double y) { return 2000 - 0.7 * std::hypot(x, y); });
  Rig r = rig(cone, 0, 89.5, 200, 200);
  GBuffer g = render(*r.scene, r.surface, r.camera, Light{225, 40}, RenderOptions{}, 1);
  double apex_x, apex_y;
  ASSERT_TRUE(r.camera.project(Vec3d{0, 0, 2000}, apex_x, apex_y));
  double sum = 0;
  int n = 0;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x) {
      size_t i = g.flags.index(x, y);
      double dx = x + 0.5 - apex_x, dy = y + 0.5 - apex_y;
      double rr = std::hypot(dx, dy);
      if (!g.is_terrain(i) || rr < 8 || rr > 80) continue;
      Vec2 d = g.gradient[i];
      double c = (d.x * dx + d.y * dy) / rr;
      sum += rad2deg(std::acos(std::clamp(c, -1.0, 1.0)));
      ++n;
    }
  ASSERT_GT(n, 1000);
  EXPECT_LT(sum / n, 2.0);
}

TEST(GBuffer, ProjectedGradientOnATiltedPlaneAtThirtyDegrees) {
  // z = x: a 45-degree slope rising to the east, seen from the south at 30 degrees tilt.
  // Downhill w = -(1, 0, 1); orthographic image direction (-1, cos 30) (notes §1.2), not the
  // plan-view (-1, 0).
  Terrain plane = synthetic_terrain(101, 101, 10, [](double x, double) { return 1000 + x; });
  Rig r = rig(plane, 0, 30, 200, 200, 40);
  GBuffer g = render(*r.scene, r.surface, r.camera, Light{225, 40}, RenderOptions{}, 1);
  const Vec2 d = g.gradient(100, 100);
  ASSERT_TRUE(g.is_terrain(g.flags.index(100, 100)));
  const double expected = rad2deg(std::atan2(std::cos(deg2rad(30)), -1.0));
  const double got = rad2deg(std::atan2(d.y, d.x));
  EXPECT_NEAR(got, expected, 1.0);
}

TEST(GBuffer, WallCastsAShadowWhereGeometrySays) {
  // A 300 m north-south wall at x = 0; light from the west at 20 degrees: shadow 824 m long.
  Terrain t = synthetic_terrain(161, 161, 20,
                                [](double x, double) { return std::abs(x) < 30 ? 300.0 : 0.0; });
  Rig r = rig(t, 0, 60, 240, 240);
  GBuffer g = render(*r.scene, r.surface, r.camera, Light{270, 20}, RenderOptions{}, 1);
  const double len = 300 / std::tan(deg2rad(20));
  int shade_in = 0, in = 0, lit_out = 0, out = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 240; ++x) {
      size_t i = g.flags.index(x, y);
      if (!g.is_terrain(i)) continue;
      Vec3 p = hit_point(r.camera, g, x, y);
      if (p.z > 1 || std::abs(p.y) > 1200) continue;
      if (p.x > 80 && p.x < 0.8 * len) {
        ++in;
        shade_in += g.in_shade(i);
      }
      if (p.x > 1.2 * len || p.x < -80) {
        ++out;
        lit_out += !g.in_shade(i);
      }
    }
  ASSERT_GT(in, 100);
  ASSERT_GT(out, 100);
  EXPECT_GT(double(shade_in) / in, 0.97);
  EXPECT_GT(double(lit_out) / out, 0.97);
}

TEST(GBuffer, AmbientOcclusionOpenPlaneVersusValley) {
  RenderOptions o;
  o.ambient = 1.0;
  o.ao_distance_m = 5000;
  const Light below{0, -30};  // everything in shade: luminance is AO
  Terrain plane = synthetic_terrain(81, 81, 25, [](double, double) { return 100.0; });
  Rig rp = rig(plane, 0, 50);
  GBuffer gp = render(*rp.scene, rp.surface, rp.camera, below, o, 1);
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < gp.flags.size(); ++i)
    if (gp.is_terrain(i)) {
      sum += gp.luminance[i];
      ++n;
    }
  ASSERT_GT(n, 100);
  EXPECT_GT(sum / n, 0.97);
  Terrain valley =
      synthetic_terrain(81, 81, 25, [](double x, double) { return 100 + std::abs(x); });
  Rig rv = rig(valley, 0, 50);
  GBuffer gv = render(*rv.scene, rv.surface, rv.camera, below, o, 1);
  double vsum = 0;
  int vn = 0;
  for (int y = 0; y < gv.height; ++y)
    for (int x = 0; x < gv.width; ++x) {
      size_t i = gv.flags.index(x, y);
      if (!gv.is_terrain(i)) continue;
      Vec3 p = hit_point(rv.camera, gv, x, y);
      if (std::abs(p.x) < 200 && std::abs(p.y) < 600) {
        vsum += gv.luminance[i];
        ++vn;
      }
    }
  ASSERT_GT(vn, 20);
  EXPECT_LT(vsum / vn, 0.8);
}

// AO on every other vertex, interpolated between (issue 44): about as close to the converged
// AO (256 rays at every vertex) as 16 rays traced at every vertex are, on a terrain of ridges
// and gullies a few cells wide; and the same values whether filled ahead or lazily.
TEST(GBuffer, LatticeAmbientOcclusionIsAsCloseAsTracingEveryVertex) {
  RenderOptions truth, every, lattice;
  truth.ambient = every.ambient = lattice.ambient = 1.0;
  truth.ao_refine = every.ao_refine = 0;
  truth.ao_samples = 256;
  const Light below{0, -30};  // everything in shade: luminance is AO
  Terrain t = synthetic_terrain(121, 121, 25, [](double x, double y) {
    return 500 + 120 * std::sin(x / 60) * std::cos(y / 90) + 40 * std::sin((x + 2 * y) / 50);
  });
  Rig r = rig(t, 30, 45, 240, 180);
  const GBuffer c = render(*r.scene, r.surface, r.camera, below, truth, 3);
  const GBuffer a = render(*r.scene, r.surface, r.camera, below, every, 3);
  const GBuffer b = render(*r.scene, r.surface, r.camera, below, lattice, 3);
  double err_every = 0, err_lattice = 0, spread = 0, mean = 0;
  int n = 0;
  for (size_t i = 0; i < c.flags.size(); ++i)
    if (c.is_terrain(i)) {
      err_every += std::abs(a.luminance[i] - c.luminance[i]);
      err_lattice += std::abs(b.luminance[i] - c.luminance[i]);
      mean += c.luminance[i];
      ++n;
    }
  ASSERT_GT(n, 1000);
  mean /= n;
  for (size_t i = 0; i < c.flags.size(); ++i)
    if (c.is_terrain(i)) spread += std::abs(c.luminance[i] - mean);
  EXPECT_GT(spread / n, 0.05) << "the terrain's AO varies";
  // Within a fifth of the error of 16 rays at every vertex (1.15x here; with no vertex traced
  // between the lattice, ao_refine 1, it is 1.4x).
  EXPECT_LT(err_lattice, 1.2 * err_every) << "the lattice is about as close to the converged AO";
  AmbientCache filled;
  fill_ambient(*r.scene, r.surface, lattice, 3, filled);
  AmbientCache lazy;
  (void)render(*r.scene, r.surface, r.camera, {0, 0, 240, 180}, below, lattice, 3, &lazy);
  for (size_t v = 0; v < lazy.ao.size(); ++v) {
    if (lazy.ao[v] < 0) continue;
    ASSERT_EQ(lazy.ao[v], filled.ao[v]) << "vertex " << v;
  }
}

TEST(GBuffer, SameSceneOneAndTwoThreadsIdentical) {
  Terrain t = synthetic_terrain(90, 90, 30, [](double x, double y) {
    return 800 + 300 * std::sin(x / 300) * std::cos(y / 400) + 0.2 * x;
  });
  Rig r = rig(t, 20, 35);
  GBuffer a, b;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    a = render(*r.scene, r.surface, r.camera, Light{240, 25}, RenderOptions{}, 1);
  }
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    b = render(*r.scene, r.surface, r.camera, Light{240, 25}, RenderOptions{}, 1);
  }
  expect_same_channels(a, b);
}

// Kept primary hits lit by another light give render()'s G-buffer exactly (issue 41: serve's
// previews that change only the light): every channel, in the whole picture and in a window,
// with cast shadows, shade facing away, water's reflections and AO.
TEST(GBuffer, KeptPrimaryHitsLitAgainAreRendersGBuffer) {
  Terrain t = synthetic_terrain(120, 120, 30, [](double x, double y) {
    return std::abs(x - 300) < 40 ? 600.0 : 500 + 250 * std::sin(x / 350) * std::cos(y / 300);
  });
  for (int j = 0; j < 120; ++j)
    for (int i = 0; i < 120; ++i)
      if (t.height(i, j) < 330) {
        t.height(i, j) = 330;
        t.classes(i, j) = Class::water;
      }
  Rig r = rig(t, 20, 35, 150, 100);
  RenderOptions o;
  o.ao_samples = 8;
  int water = 0, shade = 0;
  for (const PixelWindow w : {PixelWindow{0, 0, 150, 100}, PixelWindow{37, 21, 70, 45}}) {
    PrimaryHits hits;  // kept from a render under a third light
    render(*r.scene, r.surface, r.camera, w, Light{300, 40}, o, 7, nullptr, &hits);
    for (const Light light : {Light{240, 25}, Light{80, 12}})
      for (const bool normals : {true, false}) {
        o.normal_channel = normals;
        const GBuffer a = render(*r.scene, r.surface, r.camera, w, light, o, 7);
        const GBuffer b = render(hits, *r.scene, r.surface, r.camera, light, o, 7);
        expect_same_channels(a, b);
        EXPECT_EQ(a.normal, b.normal);
        EXPECT_EQ(a.elevation, b.elevation);
        EXPECT_EQ(a.facing, b.facing);
        EXPECT_EQ(a.window, b.window);
        EXPECT_EQ(normals, !b.normal.empty());
        for (size_t i = 0; i < a.flags.size(); ++i) {
          water += a.is_terrain(i) && a.classes[i] == Class::water;
          shade += a.is_terrain(i) && a.in_shade(i);
        }
      }
  }
  EXPECT_GT(water, 100);  // the test sees water, shade and light
  EXPECT_GT(shade, 100);
}

TEST(Light, AutomaticLightBalancesShade) {
  Terrain t = synthetic_terrain(120, 120, 50, [](double x, double y) {
    return 1500 + 600 * std::sin(x / 700 + y / 1400);  // ridges running diagonal-ish
  });
  Rig r = rig(t, 0, 35);
  LightOptions lo;
  LightChoice c = choose_light(*r.scene, r.surface, r.camera, lo);
  EXPECT_GT(c.shade_fraction, 0.1);
  EXPECT_LT(c.shade_fraction, 0.5);
  // From the viewer's left (heading 0: the west half of the compass).
  EXPECT_GT(c.light.azimuth_deg, 180);
  EXPECT_LT(c.light.azimuth_deg, 360);
}

// The light's direction in the picture: looking north, a light from the west lies to the left
// and one from the east to the right, mirrored, and up the picture, as it is above the horizon.
TEST(Light, DirectionInThePictureIsOnTheLightsSide) {
  Terrain t = synthetic_terrain(40, 40, 50, [](double, double) { return 1000.0; });
  const Rig r = rig(t, 0, 35);
  const Vec2 west = light_in_picture(Light{270, 35}, r.camera);
  const Vec2 east = light_in_picture(Light{90, 35}, r.camera);
  EXPECT_NEAR(length(west), 1, 1e-5);
  EXPECT_LT(west.x, -0.5);
  EXPECT_GT(east.x, 0.5);
  EXPECT_LT(west.y, 0);  // up the picture (y down)
  EXPECT_NEAR(west.x, -east.x, 1e-5);
  EXPECT_LT(light_in_picture(Light{315, 35}, r.camera).x, 0);
  // Turned to face east, the light from the north is on the left.
  EXPECT_LT(light_in_picture(Light{0, 35}, rig(t, 90, 35).camera).x, -0.5);
}

}  // namespace panomap

namespace panomap {
using namespace test;

// The scene is built from tiles of 128 cells: a ray straight down onto any vertex, in any
// tile (clean or along the data's outline), reports that vertex's grid coordinates, and rays
// pass through outside cells however the tiles fall.
TEST(TerrainScene, TilesReportGridCoordinatesAndLetRaysThroughOutsideCells) {
  Terrain t =
      synthetic_terrain(300, 170, 10, [](double x, double y) { return 100 + 0.02 * x + 0.01 * y; });
  for (int y = 0; y < 170; ++y)
    for (int x = 0; x < 300; ++x)
      if (x >= 200 && y >= 100) t.state(x, y) = CellState::outside;
  const Surface s = build_surface(t, flat_options());
  const TerrainScene scene(s);
  for (auto [i, j] : {std::pair{3, 4},
                      {127, 50},
                      {128, 128},
                      {129, 60},
                      {250, 20},
                      {150, 160},
                      {190, 99},
                      {299, 0}}) {
    const Vec3 p = s.position[size_t(j) * 300 + size_t(i)];
    // A hair towards the grid's centre (rows run north to south), so edge vertices hit too.
    const Vec3 in{i < 150 ? 0.01f : -0.01f, j < 85 ? -0.01f : 0.01f, 50};
    const GridHit h = scene.intersect(p + in, Vec3{0, 0, -1});
    ASSERT_GE(h.t, 0) << i << "," << j;
    EXPECT_NEAR(h.gx, float(i), 0.01f) << i << "," << j;
    EXPECT_NEAR(h.gy, float(j), 0.01f) << i << "," << j;
  }
  for (auto [i, j] : {std::pair{230, 130}, {299, 169}, {260, 101}}) {
    const Vec3 p = s.position[size_t(j) * 300 + size_t(i)];
    EXPECT_LT(scene.intersect(p + Vec3{0, 0, 50}, Vec3{0, 0, -1}).t, 0) << i << "," << j;
    EXPECT_FALSE(scene.occluded(p + Vec3{0, 0, 50}, Vec3{0, 0, -1})) << i << "," << j;
  }
}

// The scene owns what it reads: it still answers, outside cells included, after the Surface
// it was built from is gone (under ASan a dangling reference would fail here).
TEST(TerrainScene, OutlivesTheSurfaceItWasBuiltFrom) {
  Terrain t = synthetic_terrain(60, 60, 10, [](double, double) { return 500.0; });
  for (int y = 0; y < 60; ++y)
    for (int x = 40; x < 60; ++x) t.state(x, y) = CellState::outside;
  std::unique_ptr<TerrainScene> scene;
  Vec3 inside, outside;
  {
    const Surface s = build_surface(t, flat_options());
    scene = std::make_unique<TerrainScene>(s);
    inside = s.position[size_t(30) * 60 + 10];
    outside = s.position[size_t(30) * 60 + 50];
  }
  EXPECT_GE(scene->intersect(inside + Vec3{0, 0, 50}, Vec3{0, 0, -1}).t, 0);
  EXPECT_LT(scene->intersect(outside + Vec3{0, 0, 50}, Vec3{0, 0, -1}).t, 0);
  EXPECT_EQ(scene->grid_width(), 60);
  EXPECT_NO_THROW(scene->check_device("the test"));
}

// An Embree error on another thread than the caller's is not lost (issue 43): Embree keeps its
// error code per thread, and the ray loops run on TBB's workers.
TEST(TerrainScene, ErrorsOnAWorkerThreadAreReported) {
  Terrain t = synthetic_terrain(16, 16, 10, [](double, double) { return 100.0; });
  const Surface s = build_surface(t, flat_options());
  const TerrainScene scene(s);
  std::thread worker([&] {
    // An invalid geometry type: Embree raises RTC_ERROR_INVALID_ARGUMENT on this thread.
    RTCGeometry g = rtcNewGeometry(scene.device(), RTCGeometryType(9999));
    if (g) rtcReleaseGeometry(g);
  });
  worker.join();
  EXPECT_THROW(scene.check_device("the test"), InternalError);
  EXPECT_NO_THROW(scene.check_device("the test")) << "reported once";
}

// The surface is closed: a ray aimed exactly at an edge two triangles share, from any side,
// hits it, the edges between the scene's 128-cell tiles included. Embree's fast traversal
// let 14 % of these rays through; in the painting that was 50-220 pinholes of sky at 1600 x
// 1000 on each shared DEM. (Aimed exactly at a vertex, a ray may still slip through.)
TEST(TerrainScene, RaysAtSharedEdgesHitTheSurface) {
  // Slopes under 20 degrees and rays above 25: a ray that reaches the surface crosses it,
  // never merely grazes a ridge.
  Terrain t = synthetic_terrain(260, 140, 30, [](double x, double y) {
    return 800 + 40 * std::sin(x * 0.003) * std::cos(y * 0.0025) +
           5 * std::sin(x * 0.02 + y * 0.015);
  });
  const Surface s = build_surface(t, flat_options());
  const TerrainScene scene(s);
  const auto at = [&](int i, int j) { return s.position[size_t(j) * 260 + size_t(i)]; };
  const Vec3 from[] = {normalize(Vec3{0.3f, -0.8f, 0.45f}), normalize(Vec3{-0.7f, 0.2f, 0.4f}),
                       normalize(Vec3{0.05f, 0.6f, 0.8f}), normalize(Vec3{0.5f, 0.5f, 0.45f})};
  int rays = 0, missed = 0;
  for (int j = 2; j < 138; ++j)
    for (int i = 2; i < 258; ++i) {
      const Vec3 p = at(i, j);
      // The midpoints of the cell's two axis edges and of its two diagonals (one of them is
      // the edge between its triangles, the other lies inside one).
      for (const Vec3 target :
           {(p + at(i + 1, j)) * 0.5f, (p + at(i, j + 1)) * 0.5f, (p + at(i + 1, j + 1)) * 0.5f,
            (at(i + 1, j) + at(i, j + 1)) * 0.5f})
        for (const Vec3 d : from) {
          ++rays;
          // It may hit nearer terrain in front, never nothing.
          missed += scene.intersect(target + d * 3000.0f, d * -1.0f).t < 0;
        }
    }
  EXPECT_EQ(missed, 0) << "of " << rays << " rays";
}

}  // namespace panomap
