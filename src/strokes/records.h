// Strokes as data (paper §4.3): what the stroke stages decide, before any pixel is painted.
// The painters (painters.h) turn these records into the raster layers; vector output, tiles
// and animation read the same records. Every random choice is keyed to the record's id.
#pragma once
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/color.h"
#include "core/vec.h"
#include "terrain/classes.h"

namespace panomap {

// One rock, snow or water stroke.
struct Stroke {
  // The picture index of the path's origin (rock/snow) or start (water): the key of its random
  // choices, the same in every tile (issue 18).
  uint64_t id = 0;
  Class cls = Class::none;
  std::vector<Vec2> path;  // centre line, pixels (pixel centres at +0.5)
  // Visible runs [first, last) of path points, in order: occupancy and the dropped specks
  // leave the rest of the path undrawn, but the brush still spans the whole path.
  std::vector<std::pair<uint32_t, uint32_t>> runs;
  float width = 1;     // across the path, pixels
  float opacity = 1;   // times the brush's alpha
  float taper_px = 0;  // water: fade at each end, pixels; 0 = the brush's own shape
  uint16_t brush = 0;  // index into the class's brushes (unused for water)
  // Painted with the brush's mean tone across its width: its rim would be under half a pixel,
  // which no renderer draws alike, and reads as a darker stroke, not as a rim.
  bool rimless = false;
  // Which rim is lit, and how much (StrokeOptions::lit_rim): > 0 the rim on the side of the
  // path's normal (-t.y, t.x) for its direction t (the brush's v > 1/2), < 0 the other; its
  // tone is lifted by |lit_side| (lit_tone, 0..2). 0: both rims dark.
  float lit_side = 0;
  // Painted colour = color x the brush's tone + lift (aerial_split), as for a tree: a far
  // stroke's rim fades into the haze with its core instead of staying a dark outline (§4.2).
  Rgb color{};
  Rgb lift{};
};
// The tone of a lit rim where the brush has tone t and its core `core`: t raised by `lift`
// times its depth below the core (0: t itself, 1: the core's tone, 2: as far above the core as
// t was below it). The core and anything lighter keep their tone.
inline float lit_tone(float t, float core, float lift) {
  return t + lift * std::max(0.0f, core - t);
}
// A stroke's paint where its brush has this tone. A lit rim's tone may pass 1: its paint stops
// at white.
inline Rgb painted(const Stroke& st, float tone) {
  const Rgb c = st.color * tone + st.lift;
  return {std::min(1.0f, c.r), std::min(1.0f, c.g), std::min(1.0f, c.b)};
}

// An accepted occupancy footprint: a disc of radius r around (x, y), owned by stroke `id`
// (the stroke's index in its set, 1-based).
struct Footprint {
  float x, y, r;
  uint32_t id;
};

struct StrokeSet {
  std::vector<Stroke> strokes;        // in painting order
  std::vector<Footprint> footprints;  // rock and snow only
};

// One tree (Algorithm 2's seed, with its brush and colour chosen).
struct Tree {
  uint64_t id = 0;     // its seed's picture index
  float x = 0, y = 0;  // where the brush stands, bottom-centre (the seed pixel's centre)
  float width = 1;     // brush width, pixels; its height follows the brush's aspect
  float distance = 0;  // ray distance, metres
  Class cls = Class::none;
  uint16_t brush = 0;  // index into the class's brushes
  // The brush flipped left to right. Tree brushes are drawn lit from the left; a tree whose
  // light comes from the right in the picture is mirrored (tree_records).
  bool mirrored = false;
  // Painted colour = color x the brush's tone + lift (aerial_split): the brush's shading fades
  // with distance too, not only its colour (§4.2).
  Rgb color{};
  Rgb lift{};
};

}  // namespace panomap
