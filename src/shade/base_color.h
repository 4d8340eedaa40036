// Base shading (paper §4.2): each pixel gets its tone's colour, blended near-to-far by
// distance, with aerial perspective; a sky composited underneath; silhouettes (principle 4).
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/keys.h"
#include "render/camera.h"
#include "render/gbuffer.h"
#include "shade/local_colour.h"
#include "shade/palette.h"
#include "shade/shore.h"

namespace panomap {

enum class SilhouetteMode { none, halo, line };
struct SilhouetteOptions {
  SilhouetteMode mode = SilhouetteMode::halo;
  double width_px = 6;  // at the 5284-px reference width, scaled by the caller
  double strength = 0.45;
  Rgb line_color{0.25f, 0.22f, 0.2f};
};

// What lies beyond the terrain below its skyline (only a whole-terrain view, camera.fill < 1,
// shows any): the paper of a printed map, or the sky continued (never a flat grey).
enum class Outside { paper, sky };

struct SkyOptions {
  Rgb horizon{0.86f, 0.89f, 0.92f};  // also the aerial-perspective haze colour
  Rgb zenith{0.42f, 0.58f, 0.80f};
  Outside outside = Outside::paper;
  Rgb paper{0.953f, 0.937f, 0.894f};
  double gradient_deg = 25;  // elevation above the horizon where zenith is reached
  std::string image;         // optional sky image, fitted to the picture
};

struct BaseOptions {
  std::array<Palette, kClassCount> colors{};
  double tone_blend_px = 6;  // soft tone boundaries (soften_tone_edges); 0 = hard bins
  // The ground between the trees of an open forest (a canopy cover under 100 %, issue 40):
  // its colours show through in the share the canopy leaves open.
  Class open_ground = Class::grass;
  AerialOptions aerial;
  SilhouetteOptions silhouette;
  SkyOptions sky;
  ShoreOptions coast;
  double imagery_strength = 0.7;  // --imagery: how far the palettes lean to its colours (0-1)
  Haze haze() const { return {aerial, sky.horizon}; }
};

// The terrain's ray distances in view, 1st to 99th percentile (a picture's, shared by its
// tiles, issue 18).
struct DepthRange {
  float lo = 0, hi = 0;
  bool any = false;  // false: no terrain in view
};
DepthRange depth_range(const GBuffer& g);
// Distance normalised over the range, so near and far really differ under a far camera
// (notes A5, A6). 0 near, 1 far; sky gets 1.
Image<float> normalised_distance(const GBuffer& g, DepthRange range);
inline Image<float> normalised_distance(const GBuffer& g) {
  return normalised_distance(g, depth_range(g));
}

// Base colour layer: terrain pixels opaque, sky transparent; `shift` leans each class's
// palette towards the place's colours (issue 45; none by default).
Image<Rgba8> base_color(const GBuffer& g, const Image<Class>& classes, const Image<uint8_t>& tone,
                        const Image<float>& depth01, const BaseOptions& options,
                        const PaletteShift& shift = {});

// The same base colours unquantised (alpha 0 where base_color leaves a pixel empty), for the
// 16-bit TIFF painting.
Image<RgbaF> base_color_exact(const GBuffer& g, const Image<Class>& classes,
                              const Image<uint8_t>& tone, const Image<float>& depth01,
                              const BaseOptions& options, const PaletteShift& shift = {});

// Silhouette strength per pixel in [0, 1] (0 = none): where depth jumps between overlapping
// ridges, on the far side (halo) or on the near crest (line).
Image<float> silhouettes(const GBuffer& g, const SilhouetteOptions& options, double width_px);

// Sky layer, opaque everywhere: a gradient from the horizon colour at `horizon_row` (the top
// of the terrain in the picture) to the zenith colour at the top edge, or the user's image
// resized to cover the picture. The view looks down, so rows, not ray elevations, carry it.
// Where `beyond` is set it is `options.outside`: paper, or the gradient mirrored (an empty
// `beyond`: nothing lies beyond the terrain). Painted for `window` of the picture that
// `camera` sees (a tile, issue 18); horizon_row is the picture's, beyond the window's.
Image<Rgba8> sky(const Camera& camera, PixelWindow window, const SkyOptions& options,
                 double horizon_row, const Image<uint8_t>& beyond);
inline Image<Rgba8> sky(const Camera& camera, const SkyOptions& options, double horizon_row,
                        const Image<uint8_t>& beyond) {
  return sky(camera, {0, 0, camera.width, camera.height}, options, horizon_row, beyond);
}

// The sky's gradient, unquantised: its colour at a row, or the outside colour beyond the
// terrain. sky() paints it; the 16-bit painting reads it directly.
struct SkyGradient {
  Rgb horizon, zenith, paper;
  Outside outside = Outside::paper;
  double horizon_row = 0, span = 1;
  Rgb at(int y, bool beyond) const;  // y: the picture's row
};
SkyGradient sky_gradient(const SkyOptions& options, double horizon_row);

// The picture beyond the terrain, not sky: pixels with no terrain below the horizon row that
// reach the left, right or bottom edge that way (a notch in the skyline stays sky).
Image<uint8_t> beyond_terrain(const GBuffer& g, double horizon_row);

// Each column's first terrain row (the picture's height where it shows no terrain).
std::vector<int> skyline(const GBuffer& g);

// The row where the terrain meets the sky: the median over columns of the first terrain row.
double horizon_row(const std::vector<int>& skyline);

// Scene keys of the base shading: colors.*, aerial.*, sky.*, silhouette.*.
void declare_keys(Keys& keys, BaseOptions& o);

}  // namespace panomap
