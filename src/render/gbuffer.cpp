#include "render/gbuffer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <vector>

#include "core/check.h"
#include "core/hash.h"

namespace panomap {
namespace {

constexpr int kTile = 4;  // 4x4 pixel packets for rtcIntersect16

struct Interp {
  int i0, j0;
  float a, b;  // fractions within the cell
};
Interp cell_of(const Surface& s, float gx, float gy) {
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

// Orthonormal basis around n, for cosine-weighted hemisphere samples.
void basis(Vec3 n, Vec3& t, Vec3& b) {
  Vec3 a = std::abs(n.z) < 0.9f ? Vec3{0, 0, 1} : Vec3{1, 0, 0};
  t = normalize(cross(a, n));
  b = cross(n, t);
}

// Ambient occlusion at one vertex: the cosine-weighted unoccluded fraction of the hemisphere
// (stratified, jittered by hash(seed, vertex), so independent of thread count).
float vertex_ao(const TerrainScene& scene, size_t v, const RenderOptions& o) {
  const Surface& s = scene.surface();
  const Vec3 n = s.normal[v];
  Vec3 t, b;
  basis(n, t, b);
  const Vec3 origin = s.position[v] + n * float(0.02 * std::min(s.dx, s.dy));
  const int total = std::max(1, o.ao_samples);
  const int strata = std::max(1, int(std::sqrt(double(total))));
  int open = 0;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  for (int base = 0; base < total; base += 16) {
    alignas(64) RTCRay16 rays;
    alignas(64) int valid[16];
    for (int k = 0; k < 16; ++k) {
      int idx = base + k;
      valid[k] = idx < total ? -1 : 0;
      float u1 = (float(idx % strata) + hash_float(o.seed, v, uint64_t(2 * idx))) / strata;
      float u2 =
          (float((idx / strata) % strata) + hash_float(o.seed, v, uint64_t(2 * idx + 1))) / strata;
      float r = std::sqrt(u1), phi = float(2 * kPi) * u2;
      Vec3 d = normalize(t * (r * std::cos(phi)) + b * (r * std::sin(phi)) +
                         n * std::sqrt(std::max(0.0f, 1 - u1)));
      set_ray(rays, k, origin, d, float(o.ao_distance_m));
    }
    rtcOccluded16(valid, scene.handle(), &ctx, &rays);
    for (int k = 0; k < 16; ++k)
      if (valid[k] && rays.tfar[k] >= 0) ++open;
  }
  return float(open) / float(total);
}

// Rotates the reflected direction r away from n by `lower` radians in the plane of n and r
// (the paper's "lowered" reflection, §4.1), clamped at 89 degrees from the normal.
Vec3 lowered_reflection(Vec3 d, Vec3 n, double lower) {
  Vec3 r = d - n * (2 * dot(d, n));
  float c = std::clamp(dot(r, n), -1.0f, 1.0f);
  double th = std::min(std::acos(double(c)) + lower, deg2rad(89.0));
  Vec3 tang = r - n * c;
  if (length(tang) < 1e-6f) tang = d - n * dot(d, n);
  tang = normalize(tang);
  return normalize(n * float(std::cos(th)) + tang * float(std::sin(th)));
}

}  // namespace

GBuffer render(const TerrainScene& scene, const Camera& cam, const Light& light,
               const RenderOptions& o) {
  const Surface& s = scene.surface();
  const int W = cam.width, H = cam.height;
  GBuffer g;
  g.width = W;
  g.height = H;
  g.luminance = Image<float>(W, H, 0);
  g.normal = Image<Vec3>(W, H);
  g.gradient = Image<Vec2>(W, H);
  g.distance = Image<float>(W, H, std::numeric_limits<float>::infinity());
  g.elevation = Image<float>(W, H, 0);
  g.facing = Image<float>(W, H, 0);
  g.classes = Image<Class>(W, H, Class::none);
  g.flags = Image<uint8_t>(W, H, kSky);
  g.jump_per_px = float(kDepthJumpFootprints / cam.focal_px);
  Image<Vec2> grid_hit(W, H);  // transient: where each pixel met the grid, for AO
  const Vec3 L = to_f(light.direction());
  const Vec3 eye = to_f(cam.eye);
  const int tiles_x = (W + kTile - 1) / kTile, tiles_y = (H + kTile - 1) / kTile;

  tbb::parallel_for(tbb::blocked_range<int>(0, tiles_y), [&](const tbb::blocked_range<int>& r) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    RTCIntersectContext sctx;
    rtcInitIntersectContext(&sctx);
    for (int ty = r.begin(); ty < r.end(); ++ty)
      for (int tx = 0; tx < tiles_x; ++tx) {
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

        alignas(64) RTCRay16 sh;
        alignas(64) int svalid[16];
        for (int k = 0; k < 16; ++k) {
          svalid[k] = 0;
          if (!valid[k] || rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
          const size_t i = g.flags.index(px[k], py[k]);
          const float t = rh.ray.tfar[k];
          const Vec3 d{rh.ray.dir_x[k], rh.ray.dir_y[k], rh.ray.dir_z[k]};
          const Vec3 p = eye + d * t;
          float gx, gy;
          scene.grid_coords(rh.hit.geomID[k], rh.hit.primID[k], rh.hit.u[k], rh.hit.v[k], gx, gy);
          grid_hit[i] = {gx, gy};
          const Interp c = cell_of(s, gx, gy);
          Vec3 n = normalize(bilerp<Vec3>(s, c, [&](size_t v) { return s.normal[v]; }));
          const Vec3 gr = bilerp<Vec3>(s, c, [&](size_t v) { return s.gradient[v]; });
          const int ni = std::clamp(int(gx + 0.5f), 0, s.width - 1);
          const int nj = std::clamp(int(gy + 0.5f), 0, s.height - 1);
          g.classes[i] = s.classes(ni, nj);
          g.flags[i] = s.state(ni, nj) == CellState::filled ? kFilled : 0;
          g.distance[i] = t;
          g.elevation[i] = bilerp<float>(s, c, [&](size_t v) { return s.elevation[v]; });
          g.normal[i] = n;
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
          Vec3 ng = normalize(Vec3{rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k]});
          if (dot(ng, d) > 0) ng = -ng;
          if (ndl <= 0) {
            g.flags[i] |= kShade;
            continue;
          }
          const Vec3 so = p + ng * (1e-4f * t + 0.05f);
          svalid[k] = -1;
          set_ray(sh, k, so, L, std::numeric_limits<float>::infinity());
        }
        bool any = false;
        for (int k = 0; k < 16; ++k) any |= svalid[k] != 0;
        if (!any) continue;
        rtcOccluded16(svalid, scene.handle(), &sctx, &sh);
        for (int k = 0; k < 16; ++k)
          if (svalid[k] && sh.tfar[k] < 0) g.flags(px[k], py[k]) |= kShade;
      }
  });

  // Ambient occlusion per DEM vertex, only where shade needs it (notes A7): smooth, cheap and
  // independent of the output size and thread count.
  std::vector<uint8_t> need(s.position.size(), 0);
  for (size_t i = 0; i < g.flags.size(); ++i) {
    if ((g.flags[i] & (kShade | kSky)) != kShade) continue;
    const Interp c = cell_of(s, grid_hit[i].x, grid_hit[i].y);
    need[s.index(c.i0, c.j0)] = need[s.index(c.i0 + 1, c.j0)] = 1;
    need[s.index(c.i0, c.j0 + 1)] = need[s.index(c.i0 + 1, c.j0 + 1)] = 1;
  }
  std::vector<float> ao(s.position.size(), 1.0f);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, need.size(), 1024),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t v = r.begin(); v < r.end(); ++v)
                        if (need[v]) ao[v] = vertex_ao(scene, v, o);
                    });
  tbb::parallel_for(0, H, [&](int y) {
    for (int x = 0; x < W; ++x) {
      const size_t i = g.flags.index(x, y);
      if ((g.flags[i] & (kShade | kSky)) != kShade) continue;
      const Interp c = cell_of(s, grid_hit[i].x, grid_hit[i].y);
      g.luminance[i] = float(o.ambient) * bilerp<float>(s, c, [&](size_t v) { return ao[v]; });
    }
  });

  // Water: the luminance of what the lowered reflection ray sees, terrain or sky (§4.1).
  tbb::parallel_for(0, H, [&](int y) {
    for (int x = 0; x < W; ++x) {
      const size_t i = g.flags.index(x, y);
      if ((g.flags[i] & kSky) || g.classes[i] != Class::water) continue;
      const Vec3 d = to_f(cam.ray(x + 0.5, y + 0.5));
      const Vec3 p = eye + d * g.distance[i];
      // Water is level: reflect about the base normal under it, not the interpolated
      // terrain normal, which leans at the shore.
      const Interp c = cell_of(s, grid_hit[i].x, grid_hit[i].y);
      Vec3 n = g.normal[i];
      {
        const Vec2 f = s.forward;
        const double X = s.bend.x_of_arc(dot(Vec2{float((c.i0 - (s.width - 1) / 2.0) * s.dx),
                                                  float(((s.height - 1) / 2.0 - c.j0) * s.dy)},
                                             f) -
                                         s.near_u);
        const double th = s.bend.angle(X);
        n = normalize(
            Vec3{float(-f.x * std::sin(th)), float(-f.y * std::sin(th)), float(std::cos(th))});
      }
      const Vec3 r = lowered_reflection(d, n, deg2rad(o.reflection_lowering_deg));
      const Vec3 origin = p + n * (1e-4f * g.distance[i] + 0.5f);
      const GridHit h = scene.intersect(origin, r);
      float lum = float(o.sky_luminance);
      if (h.t > 0) {
        const Interp hc = cell_of(s, h.gx, h.gy);
        const Vec3 hn = normalize(bilerp<Vec3>(s, hc, [&](size_t v) { return s.normal[v]; }));
        const Vec3 hp = origin + r * h.t;
        float ndl = dot(hn, L);
        bool lit = ndl > 0 && !scene.occluded(hp + hn * (1e-4f * h.t + 0.5f), L);
        lum = lit ? ndl : float(o.ambient) * 0.7f;
      }
      g.luminance[i] = lum;
    }
  });
  return g;
}

double shade_fraction(const GBuffer& g) {
  int64_t terrain = 0, shade = 0;
  for (size_t i = 0; i < g.flags.size(); ++i) {
    if (g.flags[i] & kSky) continue;
    ++terrain;
    if (g.flags[i] & kShade) ++shade;
  }
  return terrain ? double(shade) / double(terrain) : 0;
}

LightChoice choose_light(const TerrainScene& scene, const Camera& camera, const LightOptions& o) {
  const Surface& s = scene.surface();
  // Dominant gradient direction from the structure tensor of the plan gradients; ridges and
  // valleys run across it.
  double jxx = 0, jxy = 0, jyy = 0;
  for (size_t k = 0; k < s.gradient.size(); k += 7) {
    double gx = s.gradient[k].x, gy = s.gradient[k].y;
    jxx += gx * gx;
    jxy += gx * gy;
    jyy += gy * gy;
  }
  const double grad_angle = 0.5 * std::atan2(2 * jxy, jxx - jyy);  // from +x (east)
  const double grad_az = 90 - rad2deg(grad_angle);                 // as a compass azimuth
  const double anisotropy =
      std::sqrt((jxx - jyy) * (jxx - jyy) + 4 * jxy * jxy) / std::max(1e-12, jxx + jyy);

  // Low-resolution probe: primary hits once, then one shadow ray per candidate light.
  const int pw = 192;
  const double sx = double(pw) / camera.width;
  const int ph = std::max(16, int(std::lround(camera.height * sx)));
  Camera pc = camera;
  pc.width = pw;
  pc.height = ph;
  pc.focal_px *= sx;
  pc.cx *= sx;
  pc.cy *= sx;
  struct Probe {
    Vec3 p, n, ng;
  };
  std::vector<Probe> probes;
  const Vec3 eye = to_f(pc.eye);
  for (int y = 0; y < ph; ++y)
    for (int x = 0; x < pw; ++x) {
      Vec3 d = to_f(pc.ray(x + 0.5, y + 0.5));
      GridHit h = scene.intersect(eye, d);
      if (h.t <= 0) continue;
      const Interp c = cell_of(s, h.gx, h.gy);
      Vec3 n = normalize(bilerp<Vec3>(s, c, [&](size_t v) { return s.normal[v]; }));
      Vec3 ng = normalize(h.ng);
      if (dot(ng, d) > 0) ng = -ng;
      probes.push_back({eye + d * h.t, n, ng});
    }
  auto probe_shade = [&](const Light& l) {
    if (probes.empty()) return 0.0;
    const Vec3 L = to_f(l.direction());
    std::atomic<int> shade{0};
    tbb::parallel_for(size_t(0), probes.size(), [&](size_t k) {
      const Probe& q = probes[k];
      float t = length(q.p - eye);
      if (dot(q.n, L) <= 0 || scene.occluded(q.p + q.ng * (1e-4f * t + 0.05f), L)) ++shade;
    });
    return double(shade) / double(probes.size());
  };

  std::vector<double> azimuths, altitudes;
  if (o.azimuth_deg)
    azimuths = {*o.azimuth_deg};
  else
    // Front-left of the viewer: from the left (-90) turning towards the viewer's side, which
    // lights the slopes that face the viewer and keeps a share of them in shade.
    for (double phi : {0.0, 15.0, 30.0, 45.0, 60.0})
      azimuths.push_back(std::fmod(camera.heading_deg - 90 - phi + 720, 360));
  if (o.altitude_deg)
    altitudes = {*o.altitude_deg};
  else
    altitudes = {20, 30, 40, 50};

  LightChoice best;
  double best_score = 1e300;
  for (double az : azimuths)
    for (double alt : altitudes) {
      Light l{az, alt};
      double sf = probe_shade(l);
      // Imhof: diagonal to the dominant direction, weighted by how dominant it is.
      double diag = std::abs(std::cos(2 * deg2rad(az - grad_az))) * std::min(1.0, 4 * anisotropy);
      double score = std::abs(sf - o.target_shade) / std::max(0.05, o.target_shade) + 0.5 * diag;
      if (score < best_score) {
        best_score = score;
        best = {l, sf};
      }
    }
  return best;
}

}  // namespace panomap
