// Soft transitions between the tone colours (issue "Brushwork that reads": no posterised blobs
// at tone boundaries). The three tones of §4.2 stay; only their boundaries are blended.
#pragma once
#include "core/color.h"
#include "core/image.h"
#include "render/gbuffer.h"
#include "terrain/classes.h"

namespace panomap {

// Each terrain pixel within radius_px of another tone of its own class and light/shade set takes
// the mean colour of the same-set pixels in the (2r + 1)^2 box around it (two separable passes),
// so a tone boundary becomes a ramp about 2r + 1 pixels wide. Pixels away from a boundary, other
// classes' pixels, light/shade edges (the form) and water (one tone) are left as they are.
// radius_px < 0.5 changes nothing (the paper's hard bins).
void soften_tone_edges(Image<Rgba8>& base, const GBuffer& g, const Image<Class>& classes,
                       const Image<uint8_t>& tone, double radius_px);
void soften_tone_edges(Image<RgbaF>& base, const GBuffer& g, const Image<Class>& classes,
                       const Image<uint8_t>& tone, double radius_px);

}  // namespace panomap
