#include "render/render.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "core/check.h"
#include "core/hash.h"
#include "render/hits.h"
#include "render/scene.h"

namespace panomap {
namespace {

// Orthonormal basis around n, for cosine-weighted hemisphere samples.
void basis(Vec3 n, Vec3& t, Vec3& b) {
  Vec3 a = std::abs(n.z) < 0.9f ? Vec3{0, 0, 1} : Vec3{1, 0, 0};
  t = normalize(cross(a, n));
  b = cross(n, t);
}

// Ambient occlusion at one vertex: the cosine-weighted unoccluded fraction of the hemisphere
// (stratified, jittered by hash(seed, vertex), so independent of thread count).
float vertex_ao(const TerrainScene& scene, const Surface& s, size_t v, const RenderOptions& o,
                uint64_t seed) {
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
      float u1 = (float(idx % strata) + hash_float(seed, v, uint64_t(2 * idx))) / strata;
      float u2 =
          (float((idx / strata) % strata) + hash_float(seed, v, uint64_t(2 * idx + 1))) / strata;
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

// AO is traced on the lattice of every other vertex (even column and row) and interpolated
// between, where the lattice values around a vertex agree within RenderOptions::ao_refine (4
// of 16 rays); where they do not, at a crease or a cliff's foot, the vertex is traced itself
// (issue 44). A third of the rays, and the shade's tones less salt-and-pepper (notes A7).

// The lattice vertices that vertex v's AO is the mean of: 2 or 4; 0 where v is on the
// lattice, or where one of them is off the grid or outside the data (v is traced itself).
int lattice_of(const Surface& s, size_t v, size_t out[4]) {
  const int i = int(v % size_t(s.width)), j = int(v / size_t(s.width));
  const int di = i & 1, dj = j & 1;
  if (!di && !dj) return 0;
  if (i + di >= s.width || j + dj >= s.height) return 0;
  int n = 0;
  // The two ends of a lattice edge, or the four corners of a lattice cell.
  for (int b = -dj; b <= dj; b += 2)
    for (int a = -di; a <= di; a += 2) out[n++] = s.index(i + a, j + b);
  for (int k = 0; k < n; ++k)
    if (s.state[out[k]] == CellState::outside) return 0;
  return n;
}

// Fills ao[v] (-1: not yet) for every vertex with need[v]: first the lattice vertices they are
// interpolated from, and those traced themselves; then the rest from the lattice. Each value
// depends on its vertex and the seed only, whoever needs it first.
void compute_ao(const TerrainScene& scene, const Surface& s, const RenderOptions& o, uint64_t seed,
                const std::vector<uint8_t>& need, std::vector<float>& ao) {
  std::vector<uint8_t> traced(need.size(), 0);
  for (size_t v = 0; v < need.size(); ++v) {
    if (!need[v] || ao[v] >= 0) continue;
    size_t from[4];
    // With no interpolation every needed vertex is traced, and no lattice vertex for it.
    const int n = o.ao_refine > 0 ? lattice_of(s, v, from) : 0;
    if (n == 0) traced[v] = 1;
    for (int k = 0; k < n; ++k) traced[from[k]] = 1;
  }
  auto each = [&](auto&& fn) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, need.size(), 1024),
                      [&](const tbb::blocked_range<size_t>& r) {
                        for (size_t v = r.begin(); v < r.end(); ++v) fn(v);
                      });
  };
  each([&](size_t v) {
    if (traced[v] && ao[v] < 0) ao[v] = vertex_ao(scene, s, v, o, seed);
  });
  each([&](size_t v) {
    if (!need[v] || ao[v] >= 0) return;
    size_t from[4];
    const int n = lattice_of(s, v, from);
    float lo = 1, hi = 0, sum = 0;
    for (int k = 0; k < n; ++k) {
      lo = std::min(lo, ao[from[k]]);
      hi = std::max(hi, ao[from[k]]);
      sum += ao[from[k]];
    }
    const bool traced_too = o.ao_refine <= 0 || hi - lo > float(o.ao_refine);
    ao[v] = traced_too ? vertex_ao(scene, s, v, o, seed) : sum / float(n);
  });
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

// Ambient occlusion per DEM vertex, only where shade needs it (notes A7): smooth, cheap and
// independent of the output size and thread count.
void ambient_pass(const TerrainScene& scene, const Surface& s, const RenderOptions& o,
                  uint64_t seed, const Image<Vec2>& grid_hit, GBuffer& g, AmbientCache* cache) {
  // Marked over the rows in parallel: every writer stores the same 1, as relaxed atomics.
  std::vector<uint8_t> need(s.position.size(), 0);
  tbb::parallel_for(0, g.height, [&](int y) {
    auto mark = [&](size_t v) {
      std::atomic_ref<uint8_t>(need[v]).store(1, std::memory_order_relaxed);
    };
    for (int x = 0; x < g.width; ++x) {
      const size_t i = g.flags.index(x, y);
      if ((g.flags[i] & (kShade | kSky)) != kShade) continue;
      const Interp c = cell_of(s, grid_hit[i].x, grid_hit[i].y);
      mark(s.index(c.i0, c.j0)), mark(s.index(c.i0 + 1, c.j0));
      mark(s.index(c.i0, c.j0 + 1)), mark(s.index(c.i0 + 1, c.j0 + 1));
    }
  });
  std::vector<float> own;
  if (cache && cache->ao.size() != s.position.size()) cache->ao.assign(s.position.size(), -1.0f);
  std::vector<float>& ao = cache ? cache->ao : (own = std::vector<float>(s.position.size(), -1.0f));
  compute_ao(scene, s, o, seed, need, ao);
  tbb::parallel_for(0, g.height, [&](int y) {
    for (int x = 0; x < g.width; ++x) {
      const size_t i = g.flags.index(x, y);
      if ((g.flags[i] & (kShade | kSky)) != kShade) continue;
      const Interp c = cell_of(s, grid_hit[i].x, grid_hit[i].y);
      g.luminance[i] = float(o.ambient) * bilerp<float>(s, c, [&](size_t v) { return ao[v]; });
    }
  });
}

// The base normal under a grid cell: water is level, so it reflects about this, not the
// interpolated terrain normal, which leans at the shore.
Vec3 base_normal(const Surface& s, const Interp& c) {
  const Vec2 f = s.forward;
  const double X = s.bend.x_of_arc(dot(Vec2{float((c.i0 - (s.width - 1) / 2.0) * s.dx),
                                            float(((s.height - 1) / 2.0 - c.j0) * s.dy)},
                                       f) -
                                   s.near_u);
  const double th = s.bend.angle(X);
  return normalize(
      Vec3{float(-f.x * std::sin(th)), float(-f.y * std::sin(th)), float(std::cos(th))});
}

// Water: the luminance of what the lowered reflection ray sees, terrain or sky (§4.1).
void water_pass(const TerrainScene& scene, const Surface& s, const Camera& cam, Vec3 L,
                const RenderOptions& o, const Image<Vec2>& grid_hit, GBuffer& g) {
  const Vec3 eye = to_f(cam.eye);
  tbb::parallel_for(0, g.height, [&](int y) {
    for (int x = 0; x < g.width; ++x) {
      const size_t i = g.flags.index(x, y);
      if ((g.flags[i] & kSky) || g.classes[i] != Class::water) continue;
      const Vec3 d = to_f(cam.ray(x + 0.5, y + 0.5));
      const Vec3 p = eye + d * g.distance[i];
      const Vec3 n = base_normal(s, cell_of(s, grid_hit[i].x, grid_hit[i].y));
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
}

}  // namespace

void fill_ambient(const TerrainScene& scene, const Surface& s, const RenderOptions& o,
                  uint64_t seed, AmbientCache& cache) {
  if (cache.ao.size() != s.position.size()) cache.ao.assign(s.position.size(), -1.0f);
  std::vector<uint8_t> need(cache.ao.size());
  for (size_t v = 0; v < need.size(); ++v) need[v] = s.state[v] != CellState::outside;
  compute_ao(scene, s, o, seed, need, cache.ao);
  scene.check_device("ambient occlusion");
}

namespace {
// An empty G-buffer for a window of the picture, with the surface's optional channels.
GBuffer window_gbuffer(const Surface& s, const Camera& picture, const Camera& cam,
                       PixelWindow window, bool normals) {
  GBuffer g = empty_gbuffer(cam.width, cam.height, cam.focal_px, normals);
  if (!s.tree_cover.empty()) g.tree_cover = Image<uint8_t>(cam.width, cam.height, 100);
  if (!s.imagery.empty()) g.local_colour = Image<Rgba8>(cam.width, cam.height);
  g.window = window;
  g.picture_width = picture.width;
  g.picture_height = picture.height;
  return g;
}
}  // namespace

GBuffer render(const TerrainScene& scene, const Surface& s, const Camera& picture,
               PixelWindow window, const Light& light, const RenderOptions& o, uint64_t seed,
               AmbientCache* ambient, PrimaryHits* keep) {
  PANOMAP_CHECK_EQ(scene.grid_width(), s.width);
  PANOMAP_CHECK_EQ(scene.grid_height(), s.height);
  const Camera cam = window_camera(picture, window);
  GBuffer g = window_gbuffer(s, picture, cam, window, o.normal_channel || keep);
  Image<Vec2> grid_hit(cam.width, cam.height);  // where each pixel met the grid
  // A kept buffer of the window's size is written again (its fresh pages would cost more than
  // the writes); only the hits' pixels are read back.
  Image<Vec3> geometric = keep ? std::move(keep->geometric) : Image<Vec3>();
  if (keep && (geometric.width() != cam.width || geometric.height() != cam.height))
    geometric = Image<Vec3>(cam.width, cam.height);
  const Vec3 L = to_f(light.direction());
  primary_pass(scene, s, cam, L, g, grid_hit, keep ? &geometric : nullptr);
  ambient_pass(scene, s, o, seed, grid_hit, g, ambient);
  water_pass(scene, s, cam, L, o, grid_hit, g);
  scene.check_device("rendering the G-buffer");
  if (keep) {
    // The light's channels go with it: another light rewrites every terrain pixel's. Copied
    // into the kept buffers where their sizes match.
    keep->g = g;
    keep->grid_hit = std::move(grid_hit);
    keep->geometric = std::move(geometric);
    if (!o.normal_channel) g.normal = {};
  }
  return g;
}

GBuffer render(const PrimaryHits& h, const TerrainScene& scene, const Surface& s,
               const Camera& picture, const Light& light, const RenderOptions& o, uint64_t seed,
               AmbientCache* ambient) {
  const Camera cam = window_camera(picture, h.g.window);
  PANOMAP_CHECK(cam.width == h.g.width && cam.height == h.g.height);
  GBuffer g = h.g;
  const Vec3 L = to_f(light.direction());
  shadow_pass(scene, cam, L, h.geometric, g);
  if (!o.normal_channel) g.normal = {};
  ambient_pass(scene, s, o, seed, h.grid_hit, g, ambient);
  water_pass(scene, s, cam, L, o, h.grid_hit, g);
  scene.check_device("rendering the G-buffer");
  return g;
}

double shade_fraction(const Image<uint8_t>& flags) {
  int64_t terrain = 0, shade = 0;
  for (size_t i = 0; i < flags.size(); ++i) {
    if (flags[i] & kSky) continue;
    ++terrain;
    if (flags[i] & kShade) ++shade;
  }
  return terrain ? double(shade) / double(terrain) : 0;
}

std::vector<SurfaceHit> probe_hits(const TerrainScene& scene, const Surface& s, const Camera& cam) {
  // Row by row in parallel, then joined in row order: the same list as one serial pass.
  std::vector<std::vector<SurfaceHit>> rows(size_t(std::max(0, cam.height)));
  const Vec3 eye = to_f(cam.eye);
  tbb::parallel_for(0, cam.height, [&](int y) {
    for (int x = 0; x < cam.width; ++x) {
      Vec3 d = to_f(cam.ray(x + 0.5, y + 0.5));
      GridHit h = scene.intersect(eye, d);
      if (h.t <= 0) continue;
      const Interp c = cell_of(s, h.gx, h.gy);
      Vec3 n = normalize(bilerp<Vec3>(s, c, [&](size_t v) { return s.normal[v]; }));
      Vec3 ng = normalize(h.ng);
      if (dot(ng, d) > 0) ng = -ng;
      rows[size_t(y)].push_back({eye + d * h.t, n, ng});
    }
  });
  std::vector<SurfaceHit> hits;
  for (const auto& r : rows) hits.insert(hits.end(), r.begin(), r.end());
  scene.check_device("probing the terrain");
  return hits;
}

bool terrain_at(const TerrainScene& scene, const Camera& camera, double x, double y) {
  return scene.intersect(to_f(camera.eye), to_f(camera.ray(x, y))).t > 0;
}

std::vector<double> probe_shade(const TerrainScene& scene, const std::vector<SurfaceHit>& hits,
                                Vec3d eye_d, const std::vector<Light>& lights) {
  std::vector<double> share(lights.size(), 0.0);
  if (hits.empty()) return share;
  std::vector<Vec3> Ls;
  for (const Light& l : lights) Ls.push_back(to_f(l.direction()));
  const Vec3 eye = to_f(eye_d);
  // Shadow rays in packets of 16 neighbouring hits (one direction: coherent), as the G-buffer's;
  // every light's in one pass over the hits, counted per chunk and summed.
  const size_t packets = (hits.size() + 15) / 16;
  using Counts = std::vector<int64_t>;
  const Counts shade = tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, packets, 16), Counts(lights.size(), 0),
      [&](const tbb::blocked_range<size_t>& r, Counts n) {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        for (size_t p = r.begin(); p < r.end(); ++p)
          for (size_t l = 0; l < Ls.size(); ++l) {
            const Vec3 L = Ls[l];
            alignas(64) RTCRay16 rays;
            alignas(64) int valid[16];
            for (int k = 0; k < 16; ++k) {
              const size_t i = p * 16 + size_t(k);
              valid[k] = 0;
              if (i >= hits.size()) continue;
              const SurfaceHit& q = hits[i];
              if (dot(q.n, L) <= 0) {
                ++n[l];  // facing away: in shade without a ray
                continue;
              }
              const float t = length(q.p - eye);
              valid[k] = -1;
              set_ray(rays, k, q.p + q.ng * (1e-4f * t + 0.05f), L,
                      std::numeric_limits<float>::infinity());
            }
            rtcOccluded16(valid, scene.handle(), &ctx, &rays);
            for (int k = 0; k < 16; ++k) n[l] += valid[k] && rays.tfar[k] < 0;
          }
        return n;
      },
      [](Counts a, const Counts& b) {
        for (size_t l = 0; l < a.size(); ++l) a[l] += b[l];
        return a;
      });
  scene.check_device("probing the light");
  for (size_t l = 0; l < lights.size(); ++l) share[l] = double(shade[l]) / double(hits.size());
  return share;
}

void declare_keys(Keys& keys, RenderOptions& o) {
  // render (§4.1)
  keys.integer("render.ao_samples", o.ao_samples, 1, 1024, "rays", "4.1",
               "ambient-occlusion rays per DEM vertex in shade");
  keys.real("render.ao_distance_m", o.ao_distance_m, 1, 1e7, "m", "4.1",
            "ambient-occlusion rays stop at this distance");
  keys.real("render.ao_refine", o.ao_refine, 0, 1, "", "4.1",
            "AO is traced on every other vertex and interpolated between where the traced "
            "values around agree within this; 0: every vertex traced");
  keys.real("render.ambient", o.ambient, 0, 1, "", "4.1", "shade luminance = ambient x AO");
  keys.real("render.reflection_lowering_deg", o.reflection_lowering_deg, 0, 45, "deg", "4.1",
            "water: reflection rays lowered by this angle (paper: 10-15)");
  keys.real("render.sky_luminance", o.sky_luminance, 0, 1, "", "4.1",
            "luminance of the sky seen in water reflections");
}

}  // namespace panomap
