#include "render/scene.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "core/check.h"

namespace panomap {
namespace {

// Embree keeps its error code per thread: a ray query that fails on a TBB worker would leave
// its code where the calling thread never reads it. The callback runs on the failing thread
// and records the first error of any thread, atomically (issue 43).
void device_error(void* user, RTCError code, const char* str) {
  spdlog::error("embree error {}: {}", int(code), str ? str : "");
  auto* first = static_cast<std::atomic<int>*>(user);
  int none = RTC_ERROR_NONE;
  first->compare_exchange_strong(none, int(code));
}

}  // namespace

// Cells of nodata on the raster's edge are filled for normals but left out of the picture:
// rays pass through them as if they were not there.
void TerrainScene::filter_outside(const RTCFilterFunctionNArguments* args) {
  const auto* self = static_cast<const TerrainScene*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    float gx, gy;
    self->grid_coords(RTCHitN_geomID(args->hit, args->N, i), RTCHitN_primID(args->hit, args->N, i),
                      RTCHitN_u(args->hit, args->N, i), RTCHitN_v(args->hit, args->N, i), gx, gy);
    int x = std::clamp(int(gx + 0.5f), 0, self->width_ - 1);
    int y = std::clamp(int(gy + 0.5f), 0, self->height_ - 1);
    if (self->outside(x, y)) args->valid[i] = 0;
  }
}

unsigned TerrainScene::add_tiles(const std::vector<Tile>& tiles, bool filtered) {
  RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_GRID);
  // Every geometry shares the one vertex buffer of the whole surface.
  rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, vertices_.data(),
                             0, sizeof(Vec3), vertices_.size() - 2);
  auto* grid = static_cast<RTCGrid*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_GRID, 0, RTC_FORMAT_GRID, sizeof(RTCGrid), tiles.size()));
  PANOMAP_CHECK(grid != nullptr);
  for (size_t k = 0; k < tiles.size(); ++k) {
    const Tile& t = tiles[k];
    grid[k].startVertexID = unsigned(size_t(t.y0) * size_t(width_) + size_t(t.x0));
    grid[k].stride = unsigned(width_);
    grid[k].width = uint16_t(t.w);
    grid[k].height = uint16_t(t.h);
  }
  if (filtered) {
    rtcSetGeometryUserData(geom, this);
    rtcSetGeometryIntersectFilterFunction(geom, filter_outside);
    rtcSetGeometryOccludedFilterFunction(geom, filter_outside);
  }
  rtcCommitGeometry(geom);
  const unsigned id = rtcAttachGeometry(scene_, geom);
  rtcReleaseGeometry(geom);
  return id;
}

TerrainScene::TerrainScene(const Surface& s) : width_(s.width), height_(s.height) {
  PANOMAP_CHECK(s.width >= 2 && s.height >= 2 && s.width <= 32767 && s.height <= 32767);
  outside_.resize(s.state.size());
  for (size_t i = 0; i < s.state.size(); ++i) outside_[i] = s.state[i] == CellState::outside;
  device_ = rtcNewDevice(nullptr);
  PANOMAP_CHECK_MSG(device_ != nullptr, "could not create an Embree device");
  rtcSetDeviceErrorFunction(device_, device_error, &first_error_);
  scene_ = rtcNewScene(device_);
  // Robust traversal: the fast one lets rays through the edges two triangles share, which
  // left 50-220 pinholes of sky in a 1600 x 1000 painting of each shared DEM. It costs the
  // G-buffer 2-4 % (BM_SceneAndGBuffer A/B, 2.79 -> 2.89 s).
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_MEDIUM);
  // Embree may read 16 bytes from the last vertex: pad the shared buffer.
  vertices_ = pixel_vector<Vec3>(s.position.size() + 2);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, s.position.size(), size_t(1) << 16),
                    [&](const tbb::blocked_range<size_t>& r) {
                      std::copy(s.position.begin() + long(r.begin()),
                                s.position.begin() + long(r.end()),
                                vertices_.begin() + long(r.begin()));
                    });
  std::vector<Tile> clean, mixed;
  for (int y0 = 0; y0 < s.height - 1; y0 += kTileCells)
    for (int x0 = 0; x0 < s.width - 1; x0 += kTileCells) {
      const Tile t{x0, y0, std::min(kTileCells, s.width - 1 - x0) + 1,
                   std::min(kTileCells, s.height - 1 - y0) + 1};
      int outside = 0;
      for (int y = y0; y < y0 + t.h; ++y)
        for (int x = x0; x < x0 + t.w; ++x) outside += s.state(x, y) == CellState::outside;
      if (outside == t.w * t.h) continue;  // nothing of it is in the picture
      (outside ? mixed : clean).push_back(t);
    }
  for (const auto* set : {&clean, &mixed}) {
    if (set->empty()) continue;
    const unsigned id = add_tiles(*set, set == &mixed);
    PANOMAP_CHECK_LT(id, tiles_.size());
    tiles_[id] = *set;
  }
  rtcCommitScene(scene_);
  PANOMAP_CHECK_MSG(first_error_.load() == RTC_ERROR_NONE, "embree scene build failed");
}

void TerrainScene::check_device(const char* what) const {
  const int e = first_error_.exchange(RTC_ERROR_NONE);
  if (e != RTC_ERROR_NONE) throw InternalError(fmt::format("Embree error {} while {}", e, what));
}

TerrainScene::~TerrainScene() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

GridHit TerrainScene::intersect(Vec3 o, Vec3 d, float tfar) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh{};
  rh.ray.org_x = o.x;
  rh.ray.org_y = o.y;
  rh.ray.org_z = o.z;
  rh.ray.dir_x = d.x;
  rh.ray.dir_y = d.y;
  rh.ray.dir_z = d.z;
  rh.ray.tnear = 0;
  rh.ray.tfar = tfar;
  rh.ray.mask = ~0u;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &ctx, &rh);
  GridHit h;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
  grid_coords(rh.hit.geomID, rh.hit.primID, rh.hit.u, rh.hit.v, h.gx, h.gy);
  h.t = rh.ray.tfar;
  h.ng = {rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z};
  return h;
}

bool TerrainScene::occluded(Vec3 o, Vec3 d, float tfar) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r{};
  r.org_x = o.x;
  r.org_y = o.y;
  r.org_z = o.z;
  r.dir_x = d.x;
  r.dir_y = d.y;
  r.dir_z = d.z;
  r.tnear = 0;
  r.tfar = tfar;
  r.mask = ~0u;
  rtcOccluded1(scene_, &ctx, &r);
  return r.tfar < 0;
}

}  // namespace panomap
