// Painters: stroke and tree records (records.h) into raster layers. Each is deterministic for
// any thread count; the vector writers draw the same records as paths and symbols.
#pragma once
#include <array>
#include <vector>

#include "core/color.h"
#include "core/image.h"
#include "strokes/brush.h"
#include "strokes/records.h"

namespace panomap {

// Skeletal strokes (Hsu et al. 1993, paper §4.3): the brush's u runs along the whole path's
// arc length and v across its width, bent along the path; only the visible runs are painted.
// A stroke's alpha is accumulated as a max (it never double-blends itself), then it is
// composited over the layer, stroke after stroke in record order.
Image<Rgba8> paint_strokes(const std::vector<Stroke>& strokes, const std::vector<Brush>& brushes,
                           int width, int height);

// Water strokes: horizontal bars with tapered ends and a soft edge across, clipped to `water`
// (1 where a pixel is water terrain).
Image<Rgba8> paint_water(const std::vector<Stroke>& strokes, const Image<uint8_t>& water);

// Tree brushes, upright, anchored bottom-centre, in record order (back to front), the brush's
// grey tone shading the tree's colour. Row bands are painted in parallel, each compositing
// in the same order every tree that reaches into it, so the layer is the serial one.
Image<Rgba8> paint_trees(const std::vector<Tree>& trees,
                         const std::array<std::vector<Brush>, kClassCount>& brushes, int width,
                         int height);

// 1 where a pixel is terrain of class `cls`.
Image<uint8_t> class_mask(const Image<uint8_t>& gflags, const Image<Class>& classes, Class cls);
// Share of the mask's pixels that a layer covers (alpha >= 64).
double coverage(const Image<Rgba8>& layer, const Image<uint8_t>& mask);

}  // namespace panomap
