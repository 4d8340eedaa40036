// The automatic camera heading (paper §4.1 leaves the viewpoint to the artist; Berann and
// Niehues put the main range across the back).
#pragma once
#include "terrain/surface.h"
#include "terrain/terrain.h"
#include "view/camera.h"

namespace panomap {

// 0, 90, 270 or 180 degrees: the compass view that fills a width x height picture best with
// the high ground in the background.
double choose_heading(const Terrain& terrain, const SurfaceOptions& surface,
                      const CameraOptions& camera, int width, int height);

}  // namespace panomap
