// The ray tracer's entry points (paper §4.1): the G-buffer, and the few single rays that the
// automatic light probes with. Only render/ sees Embree; callers pass the scene through.
#pragma once
#include <cstdint>
#include <vector>

#include "core/keys.h"
#include "render/camera.h"
#include "render/gbuffer.h"
#include "render/light.h"
#include "terrain/surface.h"

namespace panomap {

class TerrainScene;

struct RenderOptions {
  int ao_samples = 16;                  // cosine-weighted rays per DEM vertex in shade
  double ao_distance_m = 2000;          // AO rays stop here
  double ao_refine = 0.2;               // interpolated between lattice vertices within this
  double ambient = 0.35;                // shade luminance = ambient * AO (notes A7)
  double reflection_lowering_deg = 12;  // water: angle to the normal increased by this
  double sky_luminance = 0.85;          // what a reflection ray that escapes sees
  bool normal_channel = true;           // keep the normals (only layer files read them)
};

// The AO of the DEM vertices computed so far (-1: not yet), kept across the frames of an
// animation (issue 19): AO depends on the vertex and the seed only, never on the view.
struct AmbientCache {
  std::vector<float> ao;
};

// The AO of every vertex in the picture's data, ahead of any view (panomap serve's load,
// issue 41): the very values render() computes lazily, so the pixels do not change.
void fill_ambient(const TerrainScene& scene, const Surface& surface, const RenderOptions& options,
                  uint64_t seed, AmbientCache& cache);

// The part of a window's G-buffer that no light changes (issue 41): its primary hits, with
// their normals. panomap serve keeps them while only the light, colours, strokes or names change.
struct PrimaryHits {
  GBuffer g;  // every channel, normals too; the light's (luminance, shade flag) are rewritten
  Image<Vec2> grid_hit;   // where each pixel met the grid
  Image<Vec3> geometric;  // the hit's geometric normal, towards the eye
};

// Primary rays in 4x4 packets, shadow rays, AO per DEM vertex in shade, lowered reflections
// on water. Randomness (AO directions) is hash(seed, vertex): independent of the threads.
// `window` is the part of the picture rendered (a tile and its halo, issue 18): its pixels get
// the very rays, and so the very values, they get in the whole picture.
// `keep`, if given, gets the window's primary hits, for render(const PrimaryHits&, ...).
GBuffer render(const TerrainScene& scene, const Surface& surface, const Camera& camera,
               PixelWindow window, const Light& light, const RenderOptions& options, uint64_t seed,
               AmbientCache* ambient = nullptr, PrimaryHits* keep = nullptr);
inline GBuffer render(const TerrainScene& scene, const Surface& surface, const Camera& camera,
                      const Light& light, const RenderOptions& options, uint64_t seed) {
  return render(scene, surface, camera, {0, 0, camera.width, camera.height}, light, options, seed);
}

// The G-buffer render() gives, from kept primary hits of the same camera and window under
// another light: the very values, pixel for pixel.
GBuffer render(const PrimaryHits& hits, const TerrainScene& scene, const Surface& surface,
               const Camera& camera, const Light& light, const RenderOptions& options,
               uint64_t seed, AmbientCache* ambient = nullptr);

// A primary hit of a probe camera: position, interpolated and geometric normal.
struct SurfaceHit {
  Vec3 p, n, ng;
};
std::vector<SurfaceHit> probe_hits(const TerrainScene& scene, const Surface& surface,
                                   const Camera& camera);
// Whether the primary ray through pixel position (x, y) of `camera` hits the terrain (the
// framing's probe).
bool terrain_at(const TerrainScene& scene, const Camera& camera, double x, double y);

// Share of the hits in shade under each light (facing away, or a blocked shadow ray).
std::vector<double> probe_shade(const TerrainScene& scene, const std::vector<SurfaceHit>& hits,
                                Vec3d eye, const std::vector<Light>& lights);

// Scene keys of the ray tracer (render.*).
void declare_keys(Keys& keys, RenderOptions& o);

}  // namespace panomap
