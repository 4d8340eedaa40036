// Smoothing of classification boundaries in image space (paper §4.1 "Classification
// boundaries"): the DEM-resolution class raster, magnified by the projection, has staircase
// edges.
#pragma once
#include "render/gbuffer.h"

namespace panomap {

// The paper averages a 0/1 indicator per pair of bordering classes and thresholds at 0.5. We
// run the order-independent multi-class form (notes A9): each pixel takes the class with the
// largest share of its (2r+1)^2 box, counting only neighbours on the same depth-continuous
// surface; exact ties keep the original class. For two classes this is the paper's rule.
Image<Class> smooth_class_boundaries(const GBuffer& g, int radius);

}  // namespace panomap
