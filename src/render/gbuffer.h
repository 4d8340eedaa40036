// The preliminary terrain image (paper §4.1): a G-buffer of named per-pixel channels.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/image.h"
#include "render/camera.h"
#include "render/light.h"
#include "render/scene.h"

namespace panomap {

enum GFlag : uint8_t {
  kShade = 1,   // in shade: facing away from the light or its shadow ray is blocked
  kSky = 2,     // no terrain along the primary ray
  kFilled = 4,  // terrain from a filled DEM void
};

// A depth step of more than this many pixel footprints between neighbours is a silhouette.
constexpr double kDepthJumpFootprints = 40;

// 38 bytes per pixel.
struct GBuffer {
  int width = 0, height = 0;
  Image<float> luminance;  // n.l in light, ambient * AO in shade, reflection on water
  Image<Vec3> normal;      // interpolated vertex normal at the hit
  Image<Vec2> gradient;    // unit image-plane direction of -g (downhill); (0,0) where flat
  Image<float> distance;   // ray distance from the eye, metres; +inf for sky
  Image<float> elevation;  // exaggerated elevation h' at the hit (orders fall lines)
  Image<float> facing;     // dot(-ray, n): how squarely the surface faces the viewer
  Image<Class> classes;    // land-cover class of the nearest grid vertex
  Image<uint8_t> flags;    // GFlag bits
  // Depth continuity: neighbours `sep` pixels apart lie on one surface when their distances
  // differ by less than jump_per_px * distance * sep (a pixel's footprint times a margin
  // for grazing slopes). Silhouettes, smoothing and fall lines all use this one rule.
  float jump_per_px = 0.003f;
  bool continuous(size_t a, size_t b, float sep = 1) const {
    float ta = distance[a], tb = distance[b];
    return std::abs(ta - tb) <= jump_per_px * std::min(ta, tb) * sep;
  }
  bool is_terrain(size_t i) const { return !(flags[i] & kSky); }
  bool in_shade(size_t i) const { return flags[i] & kShade; }
};

struct RenderOptions {
  int ao_samples = 16;                  // cosine-weighted rays per DEM vertex in shade
  double ao_distance_m = 2000;          // AO rays stop here
  double ambient = 0.35;                // shade luminance = ambient * AO (notes A7)
  double reflection_lowering_deg = 12;  // water: angle to the normal increased by this
  double sky_luminance = 0.85;          // what a reflection ray that escapes sees
  uint64_t seed = 1;
};

GBuffer render(const TerrainScene& scene, const Camera& camera, const Light& light,
               const RenderOptions& options);

// Principle 7 and Imhof: from the front-left, diagonal to the dominant ridge direction, with a
// good balance of light and shade as seen from the camera (probed at low resolution).
struct LightChoice {
  Light light;
  double shade_fraction = 0;  // of the probe
};
LightChoice choose_light(const TerrainScene& scene, const Camera& camera,
                         const LightOptions& options);

// Share of terrain pixels in shade.
double shade_fraction(const GBuffer& g);

}  // namespace panomap
