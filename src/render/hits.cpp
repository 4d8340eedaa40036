#include "render/hits.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>

namespace panomap {

// Lane k of a 16-wide ray packet.
void set_ray(RTCRay16& r, int k, Vec3 o, Vec3 d, float tfar) {
  r.org_x[k] = o.x;
  r.org_y[k] = o.y;
  r.org_z[k] = o.z;
  r.dir_x[k] = d.x;
  r.dir_y[k] = d.y;
  r.dir_z[k] = d.z;
  r.tnear[k] = 0;
  r.tfar[k] = tfar;
  r.mask[k] = ~0u;
  r.time[k] = 0;
  r.id[k] = unsigned(k);
  r.flags[k] = 0;
}

GBuffer empty_gbuffer(int W, int H, double focal_px, bool normals) {
  GBuffer g;
  g.width = W;
  g.height = H;
  g.luminance = Image<float>(W, H, 0);
  if (normals) g.normal = Image<Vec3>(W, H);
  g.gradient = Image<Vec2>(W, H);
  g.distance = Image<float>(W, H, std::numeric_limits<float>::infinity());
  g.elevation = Image<float>(W, H, 0);
  g.facing = Image<float>(W, H, 0);
  g.classes = Image<Class>(W, H, Class::none);
  g.flags = Image<uint8_t>(W, H, kSky);
  g.jump_per_px = float(kDepthJumpFootprints / focal_px);
  return g;
}

namespace {

// One primary hit: every channel of pixel i. Returns false where the pixel faces away from
// the light (in shade without a shadow ray).
bool record_hit(const Surface& s, const Camera& cam, Vec3 eye, Vec3 L, Vec3 d, float t, Vec2 grid,
                size_t i, GBuffer& g) {
  const Vec3 p = eye + d * t;
  const Interp c = cell_of(s, grid.x, grid.y);
  const Vec3 n = normalize(bilerp<Vec3>(s, c, [&](size_t v) { return s.normal[v]; }));
  const Vec3 gr = bilerp<Vec3>(s, c, [&](size_t v) { return s.gradient[v]; });
  const int ni = std::clamp(int(grid.x + 0.5f), 0, s.width - 1);
  const int nj = std::clamp(int(grid.y + 0.5f), 0, s.height - 1);
  g.classes[i] = s.classes(ni, nj);
  if (!g.tree_cover.empty()) g.tree_cover[i] = s.tree_cover(ni, nj);
  if (!g.local_colour.empty()) g.local_colour[i] = s.imagery.cells(ni, nj);
  g.flags[i] = s.state(ni, nj) == CellState::filled ? kFilled : 0;
  g.distance[i] = t;
  g.elevation[i] = bilerp<float>(s, c, [&](size_t v) { return s.elevation[v]; });
  if (!g.normal.empty()) g.normal[i] = n;
  g.facing[i] = -dot(d, n);
  // Projected negative gradient through the camera Jacobian at the hit (notes §1.2).
  // g's horizontal length is the slope; below 1e-4 the downhill direction is noise.
  const float slope = std::sqrt(gr.x * gr.x + gr.y * gr.y + gr.z * gr.z);
  if (slope > 1e-4f) {
    Vec2 dir = cam.project_direction(to_d(p), to_d(-gr));
    float len = length(dir);
    if (len > 0) g.gradient[i] = dir * (1.0f / len);
  }
  const float ndl = dot(n, L);
  g.luminance[i] = std::max(0.0f, ndl);
  if (ndl <= 0) g.flags[i] |= kShade;
  return ndl > 0;
}

// The shadow rays of a packet's lit hits (one direction: coherent), traced together; a
// blocked one marks its pixel in shade.
struct ShadowPacket {
  alignas(64) RTCRay16 rays;
  alignas(64) int valid[16] = {};
  size_t pixel[16] = {};
  bool any = false;
  void add(int k, size_t i, Vec3 origin, Vec3 L) {
    valid[k] = -1;
    pixel[k] = i;
    any = true;
    set_ray(rays, k, origin, L, std::numeric_limits<float>::infinity());
  }
  void trace(const TerrainScene& scene, RTCIntersectContext& ctx, GBuffer& g) {
    if (!any) return;
    rtcOccluded16(valid, scene.handle(), &ctx, &rays);
    for (int k = 0; k < 16; ++k)
      if (valid[k] && rays.tfar[k] < 0) g.flags[pixel[k]] |= kShade;
  }
};

// The picture in 4x4 packets (kTile square), rows of packets over the threads: f(tx, ty).
template <typename F>
void for_each_packet(int W, int H, const F& f) {
  const int tiles_x = (W + kTile - 1) / kTile, tiles_y = (H + kTile - 1) / kTile;
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles_y), [&](const tbb::blocked_range<int>& r) {
    for (int ty = r.begin(); ty < r.end(); ++ty)
      for (int tx = 0; tx < tiles_x; ++tx) f(tx, ty);
  });
}

}  // namespace

void primary_pass(const TerrainScene& scene, const Surface& s, const Camera& cam, Vec3 L,
                  GBuffer& g, Image<Vec2>& grid_hit, Image<Vec3>* geometric) {
  const int W = cam.width, H = cam.height;
  const Vec3 eye = to_f(cam.eye);
  for_each_packet(W, H, [&](int tx, int ty) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    RTCIntersectContext sctx;
    rtcInitIntersectContext(&sctx);
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    int px[16], py[16];
    for (int k = 0; k < 16; ++k) {
      px[k] = tx * kTile + k % kTile;
      py[k] = ty * kTile + k / kTile;
      valid[k] = (px[k] < W && py[k] < H) ? -1 : 0;
      Vec3 d = to_f(cam.ray(px[k] + 0.5, py[k] + 0.5));
      set_ray(rh.ray, k, eye, d, std::numeric_limits<float>::infinity());
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, scene.handle(), &ctx, &rh);

    // Where the 16 rays met the grid, and the surface's vertices there asked for at once: the
    // hits' reads of the per-vertex channels are the pass's own cost, and mostly misses.
    Vec2 grid[16];
    for (int k = 0; k < 16; ++k) {
      if (!valid[k] || rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
      scene.grid_coords(rh.hit.geomID[k], rh.hit.primID[k], rh.hit.u[k], rh.hit.v[k], grid[k].x,
                        grid[k].y);
      const Interp c = cell_of(s, grid[k].x, grid[k].y);
      for (int row = 0; row < 2; ++row) {
        const size_t v = s.index(c.i0, c.j0 + row);
        __builtin_prefetch(&s.normal[v]);
        __builtin_prefetch(&s.gradient[v]);
        __builtin_prefetch(&s.elevation[v]);
        __builtin_prefetch(&s.classes[v]);
        __builtin_prefetch(&s.state[v]);
      }
    }
    ShadowPacket sh;
    for (int k = 0; k < 16; ++k) {
      if (!valid[k] || rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
      const size_t i = g.flags.index(px[k], py[k]);
      const float t = rh.ray.tfar[k];
      const Vec3 d{rh.ray.dir_x[k], rh.ray.dir_y[k], rh.ray.dir_z[k]};
      const float gx = grid[k].x, gy = grid[k].y;
      grid_hit[i] = {gx, gy};
      const bool lit = record_hit(s, cam, eye, L, d, t, {gx, gy}, i, g);
      Vec3 ng = normalize(Vec3{rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k]});
      if (dot(ng, d) > 0) ng = -ng;
      if (geometric) (*geometric)[i] = ng;
      if (lit) sh.add(k, i, eye + d * t + ng * (1e-4f * t + 0.05f), L);
    }
    sh.trace(scene, sctx, g);
  });
}

void shadow_pass(const TerrainScene& scene, const Camera& cam, Vec3 L, const Image<Vec3>& geometric,
                 GBuffer& g) {
  const int W = cam.width, H = cam.height;
  const Vec3 eye = to_f(cam.eye);
  for_each_packet(W, H, [&](int tx, int ty) {
    RTCIntersectContext sctx;
    rtcInitIntersectContext(&sctx);
    ShadowPacket sh;
    for (int k = 0; k < 16; ++k) {
      const int x = tx * kTile + k % kTile, y = ty * kTile + k / kTile;
      if (x >= W || y >= H) continue;
      const size_t i = g.flags.index(x, y);
      if (!g.is_terrain(i)) continue;
      // As record_hit() and primary_pass() with the light.
      const float ndl = dot(g.normal[i], L);
      g.luminance[i] = std::max(0.0f, ndl);
      g.flags[i] = uint8_t((g.flags[i] & ~kShade) | (ndl <= 0 ? kShade : 0));
      if (ndl <= 0) continue;
      const Vec3 d = to_f(cam.ray(x + 0.5, y + 0.5));
      const float t = g.distance[i];
      sh.add(k, i, eye + d * t + geometric[i] * (1e-4f * t + 0.05f), L);
    }
    sh.trace(scene, sctx, g);
  });
}

}  // namespace panomap
