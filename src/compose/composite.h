// Compositing (paper §4.4): layers, bottom to top, with the straight-alpha "over" operator.
#pragma once
#include <vector>

#include "core/color.h"
#include "core/image.h"

namespace panomap {

// Composites the layers in order (first = bottom) into an opaque image.
Image<Rgba8> composite(const std::vector<const Image<Rgba8>*>& layers);
// The same, over `bottom` in place (no fresh 76 MB image when the layers are not kept).
void composite_over(Image<Rgba8>& bottom, const std::vector<const Image<Rgba8>*>& layers);

// Mixes a per-pixel strength into a layer's colour: towards `color` by strength * amount
// (used for silhouette halos and lines on the base layer).
void tint(Image<Rgba8>& layer, const Image<float>& strength, Rgb color, float amount);
void tint(Image<RgbaF>& layer, const Image<float>& strength, Rgb color, float amount);

// The painting in 16 bits a channel: `bottom` (sky and base, unquantised, opaque) with the
// 8-bit layers over it, blended in float, so smooth areas (the sky's gradient, the haze) keep
// levels between the 8-bit steps.
Image<Rgb16> composite16(const Image<RgbaF>& bottom,
                         const std::vector<const Image<Rgba8>*>& layers);

}  // namespace panomap
