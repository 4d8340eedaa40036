// Nodata in a DEM: the raster's frame (left out) and its voids (filled). Used by load_dem.
#pragma once
#include <cstdint>
#include <optional>

#include "core/image.h"
#include "terrain/terrain.h"

namespace panomap {

// What each nodata region is (issue "Coasts and islands"). A region whose rim lies mostly at
// sea level is the sea. Otherwise, outside the convex hull of the valid cells (or in a gap
// between tiles, `covered` 0; or off the raster's footprint, `covered` 2) it is the frame,
// left out; inside, a void, filled, even where it touches the raster's edge (SRTM voids on
// high peaks do).
// `nodata_m` is the value that marked the missing cells, in metres, when one did: a region
// stored at sea level needs less of its rim at sea level to be the sea.
Image<CellState> classify_nodata(const Image<uint8_t>& valid, const Image<uint8_t>& covered,
                                 const Image<float>& z, const SeaRule& sea,
                                 std::optional<double> nodata_m = std::nullopt);

// Every cell where `valid` is 0 gets a height: the sea its level; the rest GDAL's
// inverse-distance fill with smoothing near the data (the voids, and the frame's first rings,
// which shape the edge normals); frame cells beyond that take the lowest height.
void fill_nodata(Image<float>& z, const Image<uint8_t>& valid, const Image<CellState>& state,
                 double sea_level_m);

}  // namespace panomap
