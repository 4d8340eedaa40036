// A painting written tile by tile (issue 18): each tile's pixels go straight into a tiled
// BigTIFF on disk, so memory holds one tile, never the picture; at the end the BigTIFF becomes
// the output, a Cloud Optimized GeoTIFF with overviews (.tif) or a PNG (GDAL copies it row by
// row), under a temporary name renamed into place.
#pragma once
#include <string>

#include "core/color.h"
#include "core/image.h"
#include "terrain/gdal_util.h"

namespace panomap {

class TiledOutput {
 public:
  // `path`: the final .png or .tif; nothing is written there until finish().
  TiledOutput(const std::string& path, int width, int height, double dpi);
  ~TiledOutput();
  TiledOutput(const TiledOutput&) = delete;
  TiledOutput& operator=(const TiledOutput&) = delete;
  // The pixels of `img` at picture position (x0, y0) (RGB; alpha is dropped: the painting is
  // opaque).
  void write(const Image<Rgba8>& img, int x0, int y0);
  void finish();

 private:
  std::string path_, scratch_;
  double dpi_ = 0;
  DatasetPtr ds_;
};

// The RGB of `img` into a 3-band Byte raster at (x0, y0); InternalError naming `path`.
void write_rgb(GDALDataset* ds, const Image<Rgba8>& img, int x0, int y0, const std::string& path);

// The poster from a raster of it (the tiles' BigTIFF, or a VRT of tile files): a COG with
// overviews (.tif) or a PNG, written under a temporary name and renamed.
void write_poster(GDALDataset* src, const std::string& path, double dpi);

}  // namespace panomap
