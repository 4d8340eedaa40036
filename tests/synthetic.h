// Synthetic inputs with known answers for the unit tests (cones, planes, walls, valleys).
#pragma once
#include <functional>
#include <string>

#include "render/gbuffer.h"
#include "terrain/surface.h"
#include "terrain/terrain.h"

namespace panomap::test {

// A w x h terrain with square cells; height(x, y) in metres with x east and y north of the
// grid centre.
inline Terrain synthetic_terrain(int w, int h, double cell,
                                 const std::function<double(double, double)>& height,
                                 Class cls = Class::rock) {
  Terrain t;
  t.height = Image<float>(w, h);
  t.state = Image<CellState>(w, h, CellState::valid);
  t.classes = Image<Class>(w, h, cls);
  t.dx = t.dy = cell;
  t.source_width = w;
  t.source_height = h;
  double lo = 1e30, hi = -1e30;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      double x = (i - (w - 1) / 2.0) * cell, y = ((h - 1) / 2.0 - j) * cell;
      double z = height(x, y);
      t.height(i, j) = float(z);
      lo = std::min(lo, z);
      hi = std::max(hi, z);
    }
  t.min_height = lo;
  t.max_height = hi;
  return t;
}

inline SurfaceOptions flat_options(double heading = 0) {
  SurfaceOptions o;
  o.exaggeration_low = o.exaggeration_high = 1;
  o.curvature_deg = 0;
  o.heading_deg = heading;
  return o;
}

inline double angle_deg(Vec3 a, Vec3 b) {
  double c = dot(normalize(a), normalize(b));
  return rad2deg(std::acos(std::clamp(c, -1.0, 1.0)));
}

// A G-buffer with terrain everywhere, in light, at 1000 m, facing the viewer, one class.
inline GBuffer blank_gbuffer(int w, int h, Class cls = Class::rock) {
  GBuffer g;
  g.width = w;
  g.height = h;
  g.luminance = Image<float>(w, h, 0.5f);
  g.normal = Image<Vec3>(w, h, Vec3{0, 0, 1});
  g.gradient = Image<Vec2>(w, h, Vec2{0, 1});
  g.distance = Image<float>(w, h, 1000.0f);
  g.elevation = Image<float>(w, h, 0.0f);
  g.facing = Image<float>(w, h, 1.0f);
  g.classes = Image<Class>(w, h, cls);
  g.flags = Image<uint8_t>(w, h, 0);
  g.jump_per_px = 0.01f;
  return g;
}

// Path of a real data file bundled with the repository: the sample in data/, the rest in
// data/test/ (provenance in data/README.md). St Helens is kept gzipped, as GDAL reads it.
inline std::string repo_data(const std::string& name) {
  const std::string root = std::string(PANOMAP_SOURCE_DIR) + "/data/";
  if (name == "mt_rainier_srtm3.tif") return root + name;
  if (name == "mt_st_helens_10m.dem") return "/vsigzip/" + root + "test/" + name + ".gz";
  return root + "test/" + name;
}

}  // namespace panomap::test
