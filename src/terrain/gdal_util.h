// Small RAII helpers around GDAL handles, shared by the DEM and land-cover readers.
#pragma once
#include <gdal.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <memory>
#include <string>
#include <vector>

namespace panomap {

struct Terrain;

struct DatasetCloser {
  void operator()(GDALDataset* ds) const {
    if (ds) GDALClose(GDALDataset::ToHandle(ds));
  }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;

// Registers drivers once and keeps GDAL from printing to stderr: its messages are folded
// into our own one-line errors instead.
void gdal_init();

// A CRS as WKT text.
std::string wkt_of(const OGRSpatialReference& srs);

// Opens a raster or throws InputError naming the file.
DatasetPtr open_raster(const std::string& path, const char* what);

// Several rasters (DEM tiles) as one: an in-memory VRT mosaic at the finest tile resolution.
// Every tile must open and share the first one's CRS and band count, or InputError names the
// tile and what would be right. Gaps between the tiles read as nodata, and `coverage` (a Byte
// raster on the mosaic's grid) is 1 where a tile lies and 0 in the gaps, so the gaps can be
// left out instead of filled like voids.
struct Mosaic {
  DatasetPtr raster;
  DatasetPtr coverage;
};
Mosaic mosaic(const std::vector<std::string>& paths, const char* what);

// One raster's coverage as mosaic() gives it (1 on the raster), so that after a warp the cells
// off the raster's footprint (the warp's margin) are known from its own nodata.
DatasetPtr footprint(GDALDataset* raster);

// Runs GDALWarp with gdalwarp-style arguments into a MEM dataset; throws InputError with
// GDAL's reason on failure.
DatasetPtr warp_to_memory(GDALDataset* src, const std::vector<std::string>& args,
                          const std::string& path);

// The raster as it is, but with `nodata` as its first band's nodata value (an in-memory VRT:
// the file itself is never touched). For --nodata and undeclared sentinels.
DatasetPtr with_nodata(GDALDataset* src, double nodata, const std::string& path);

// gdalwarp's arguments that put a raster onto the terrain's grid in memory, as `type`, by
// `resampling`, -1 where it has no data.
std::vector<std::string> onto_grid_args(const Terrain& terrain, const char* type,
                                        const char* resampling);

std::string last_gdal_error();

}  // namespace panomap
