// Embree behind a small RAII wrapper: one device (with one error callback), one scene holding
// the terrain as grid geometry (RTC_GEOMETRY_TYPE_GRID: fast to build, small), built once.
#pragma once
#include <embree3/rtcore.h>

#include <array>
#include <atomic>
#include <vector>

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
  int grid_width() const { return width_; }
  int grid_height() const { return height_; }
  // Embree reports errors to a callback, on the thread that failed; this turns the first one
  // raised on any thread since the last call into an InternalError naming `what` (ray
  // queries return no status of their own).
  void check_device(const char* what) const;
  RTCDevice device() const { return device_; }
  // Single-ray helpers for the incoherent few (reflections, probes).
  GridHit intersect(Vec3 origin, Vec3 dir, float tfar = 1e30f) const;
  bool occluded(Vec3 origin, Vec3 dir, float tfar = 1e30f) const;
  // A hit's u, v (Embree's [0,1] across the tile it hit) as vertex coordinates.
  void grid_coords(unsigned geom, unsigned prim, float u, float v, float& gx, float& gy) const {
    const Tile& t = tiles_[geom][prim];
    gx = float(t.x0) + u * float(t.w - 1);
    gy = float(t.y0) + v * float(t.h - 1);
  }

 private:
  // The grid in tiles of kTileCells x kTileCells cells (sharing their border vertices): tiles
  // wholly outside the data are left out, tiles wholly inside need no filter, and only the
  // few along the data's outline run the per-hit filter that lets rays through outside cells.
  static constexpr int kTileCells = 128;
  struct Tile {
    int x0, y0, w, h;  // first vertex, size in vertices
  };
  static void filter_outside(const struct RTCFilterFunctionNArguments* args);
  unsigned add_tiles(const std::vector<Tile>& tiles, bool filtered);
  bool outside(int x, int y) const { return outside_[size_t(y) * size_t(width_) + size_t(x)]; }
  // The scene owns what its filter reads: it may outlive the Surface it was built from.
  int width_ = 0, height_ = 0;
  std::vector<uint8_t> outside_;            // per vertex: left out of the picture
  std::array<std::vector<Tile>, 2> tiles_;  // by geometry ID
  PixelVector<Vec3> vertices_;              // the surface's positions, padded for Embree
  mutable std::atomic<int> first_error_{RTC_ERROR_NONE};  // set by the error callback
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

}  // namespace panomap
