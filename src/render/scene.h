// Embree behind a small RAII wrapper: one device (with one error callback), one scene holding
// the terrain as a grid geometry (RTC_GEOMETRY_TYPE_GRID: fast to build, small), built once.
#pragma once
#include <embree3/rtcore.h>

#include "terrain/surface.h"

namespace panomap {

// Where a ray met the terrain: grid coordinates (fractional vertex indices) and t.
struct GridHit {
  float gx = 0, gy = 0;  // 0..width-1, 0..height-1
  float t = -1;          // < 0: no hit
  Vec3 ng;               // geometric normal (unnormalised)
};

class TerrainScene {
 public:
  explicit TerrainScene(const Surface& surface);
  ~TerrainScene();
  TerrainScene(const TerrainScene&) = delete;
  TerrainScene& operator=(const TerrainScene&) = delete;

  RTCScene handle() const { return scene_; }
  const Surface& surface() const { return surface_; }
  // Single-ray helpers for the incoherent few (reflections, probes).
  GridHit intersect(Vec3 origin, Vec3 dir, float tfar = 1e30f) const;
  bool occluded(Vec3 origin, Vec3 dir, float tfar = 1e30f) const;
  // The grid hit u, v (Embree's [0,1] across the whole grid) as vertex coordinates.
  void grid_coords(float u, float v, float& gx, float& gy) const {
    gx = u * float(surface_.width - 1);
    gy = v * float(surface_.height - 1);
  }

 private:
  static void filter_outside(const struct RTCFilterFunctionNArguments* args);
  const Surface& surface_;
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

}  // namespace panomap
