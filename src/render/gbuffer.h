// The preliminary terrain image (paper §4.1): a G-buffer of named per-pixel channels. Plain
// data: it knows nothing of the ray tracer that fills it.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include "core/color.h"
#include "core/image.h"
#include "core/vec.h"
#include "terrain/classes.h"

namespace panomap {

enum GFlag : uint8_t {
  kShade = 1,   // in shade: facing away from the light or its shadow ray is blocked
  kSky = 2,     // no terrain along the primary ray
  kFilled = 4,  // terrain from a filled DEM void
};

// A depth step of more than this many pixel footprints between neighbours is a silhouette.
constexpr double kDepthJumpFootprints = 40;

// 38 bytes per pixel (42 with --imagery).
struct GBuffer {
  int width = 0, height = 0;
  // The picture's pixels it holds: its pixel (x, y) is the picture's (window.x0 + x,
  // window.y0 + y), in a picture picture_width x picture_height (a tile with its halo, issue
  // 18; otherwise the whole picture). Ids keyed to picture pixels agree across tiles.
  PixelWindow window;
  int picture_width = 0, picture_height = 0;  // 0: the G-buffer is the whole picture
  uint64_t picture_index(size_t i) const {
    const uint64_t pw = uint64_t(picture_width ? picture_width : width);
    return uint64_t(window.y0 + int(i / size_t(width))) * pw +
           uint64_t(window.x0 + int(i % size_t(width)));
  }
  Image<float> luminance;     // n.l in light, ambient * AO in shade, reflection on water
  Image<Vec3> normal;         // interpolated vertex normal at the hit
  Image<Vec2> gradient;       // unit image-plane direction of -g (downhill); (0,0) where flat
  Image<float> distance;      // ray distance from the eye, metres; +inf for sky
  Image<float> elevation;     // exaggerated elevation h' at the hit (orders fall lines)
  Image<float> facing;        // dot(-ray, n): how squarely the surface faces the viewer
  Image<Class> classes;       // land-cover class of the nearest grid vertex (not smoothed)
  Image<uint8_t> flags;       // GFlag bits
  Image<uint8_t> tree_cover;  // canopy cover of the nearest vertex, 0-100 %; empty: full
  // The image's local colour of the nearest vertex's class, and its weight (alpha); empty
  // without --imagery (issue 45).
  Image<Rgba8> local_colour;
  // Depth continuity: neighbours `sep` pixels apart lie on one surface when their distances
  // differ by less than jump_per_px * distance * sep (a pixel's footprint times a margin
  // for grazing slopes). Silhouettes, smoothing and fall lines all use this one rule.
  float jump_per_px = 0.003f;
  bool continuous(size_t a, size_t b, float sep = 1) const {
    float ta = distance[a], tb = distance[b];
    return std::abs(ta - tb) <= jump_per_px * std::min(ta, tb) * sep;
  }
  bool is_terrain(size_t i) const { return !(flags[i] & kSky); }
  // The channels a later stage consumes, handed on visibly (issue 43): after a take the
  // channel is empty, and a stage that still needs it fails its size check at once.
  Image<Vec2> take_gradient() { return std::exchange(gradient, {}); }
  Image<float> take_elevation() { return std::exchange(elevation, {}); }
  Image<Vec3> take_normal() { return std::exchange(normal, {}); }
  Image<float> take_distance() { return std::exchange(distance, {}); }
  bool in_shade(size_t i) const { return flags[i] & kShade; }
};

// Share of terrain pixels in shade.
double shade_fraction(const Image<uint8_t>& flags);

}  // namespace panomap
