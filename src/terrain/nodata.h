// Nodata in a DEM: the raster's frame (left out) and its voids (filled). Used by load_dem.
#pragma once
#include <cstdint>

#include "core/image.h"
#include "terrain/terrain.h"

namespace panomap {

// Nodata outside the convex hull of the valid cells is the frame (outside); inside it, a void
// (filled), even on the raster's edge.
Image<CellState> classify_nodata(const Image<uint8_t>& valid);

// Every cell where `valid` is 0 gets a height: GDAL's inverse-distance fill with smoothing
// near the data (the voids, and the frame's first rings, which shape the edge normals); frame
// cells beyond that take the lowest height.
void fill_nodata(Image<float>& z, const Image<uint8_t>& valid, const Image<CellState>& state);

}  // namespace panomap
