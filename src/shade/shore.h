// The coast (issue "Coasts and islands"): Berann and Niehues both paint a light line or a soft
// lift of value where land meets water. A painter's device, not the paper's; a style key.
#pragma once
#include "core/keys.h"
#include "render/gbuffer.h"
#include "shade/palette.h"
#include "terrain/classes.h"

namespace panomap {

struct ShoreOptions {
  double width_px = 5;    // at the 5284-px reference width, scaled by the caller
  double strength = 0.5;  // 0 = no shore line
  Rgb color{0.94f, 0.92f, 0.84f};
};

// Shore strength per pixel in [0, 1]: 1 on land pixels touching water on the same surface,
// falling off linearly over `width_px` pixels of land, measured along the surface in the image
// (a lake behind a ridge does not light the ridge's crest).
Image<float> shore_line(const GBuffer& g, const Image<Class>& classes, double width_px);

// Scene keys: coast.*.
void declare_keys(Keys& keys, ShoreOptions& o);

}  // namespace panomap
