// The DEM's grid (issue "Foundation"): where the heights are read from, in ground metres.
#pragma once
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <array>
#include <string>

#include "terrain/gdal_util.h"
#include "terrain/terrain.h"

namespace panomap {

// "name (AUTHORITY:CODE)", or "none".
std::string crs_display_name(const OGRSpatialReference* srs);

// The metric, north-up grid the heights are read from: the source itself, or a warp of it
// (and of the tiles' coverage onto the same grid).
struct Grid {
  DatasetPtr work, coverage_work;  // owned warps, when there are any
  GDALDataset* heights = nullptr;
  GDALDataset* coverage = nullptr;
  std::array<double, 6> gt{};
};

// No georeference: square cells of --pixel-size metres, averaged down to --dem-max.
Grid pixel_size_grid(GDALDataset* src, GDALDataset* coverage, Terrain& t, const DemOptions& options,
                     const std::string& path);

// Georeferenced: warped to metric square cells when it is lat/lon or Mercator, rotated,
// cropped or downsampled (--dem-max bounds the longer side of the prepared grid); otherwise as
// it is. Sets t's cell size, centre and CRS.
Grid metric_grid(GDALDataset* src, GDALDataset* coverage, const double gt[6],
                 const OGRSpatialReference* srs, Terrain& t, const DemOptions& options,
                 const std::string& path);

}  // namespace panomap
