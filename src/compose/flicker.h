// Temporal coherence of a fly-through (issue 19): how much the painting of a point of the
// terrain changes from one frame to the next.
#pragma once
#include "core/color.h"
#include "core/image.h"
#include "render/camera.h"

namespace panomap {

// A painted frame with what reprojection needs: each pixel's ray distance (+inf for sky).
struct FrameView {
  Image<Rgba8> picture;
  Image<float> distance;
  Camera camera;
};

// Flicker (issue 19): the mean absolute difference (over RGB, DN) between frame `next` and
// frame `prev` reprojected by next's depth and the two cameras, over the terrain pixels of
// `next` whose point `prev` sees too (its depth agrees there within `depth_tolerance` of the
// distance). prev is sampled bilinearly, over the neighbours that see the same surface. 0 when
// no pixel is seen in both.
struct Flicker {
  double mean = 0;
  int64_t pixels = 0;  // seen in both
};
// `error`, when given, gets each pixel's difference (0 where not seen in both).
Flicker flicker(const FrameView& prev, const FrameView& next, double depth_tolerance = 0.01,
                Image<uint8_t>* error = nullptr);

// The plain mean absolute difference of two pictures of one size (over RGB, DN).
double mean_difference(const Image<Rgba8>& a, const Image<Rgba8>& b);

}  // namespace panomap
