#include "terrain/gdal_util.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal_utils.h>

#include <cpl_vsi.h>
#include <fmt/format.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>

#include "core/check.h"

namespace panomap {

void gdal_init() {
  static std::once_flag once;
  std::call_once(once, [] {
    GDALAllRegister();
    CPLSetErrorHandler(CPLQuietErrorHandler);
    // Never try the network for a CRS grid or a remote file.
    CPLSetConfigOption("GDAL_HTTP_TIMEOUT", "1");
    CPLSetConfigOption("PROJ_NETWORK", "OFF");
  });
}

std::string last_gdal_error() {
  std::string msg = CPLGetLastErrorMsg();
  for (char& c : msg)
    if (c == '\n' || c == '\r') c = ' ';
  return msg;
}

DatasetPtr open_raster(const std::string& path, const char* what) {
  gdal_init();
  // VSIStat, not std::filesystem, so GDAL's virtual paths (/vsimem/, /vsizip/) work too.
  VSIStatBufL st;
  if (VSIStatL(path.c_str(), &st) != 0) throw InputError(path + ": " + what + " file not found");
  if (VSI_ISDIR(st.st_mode))
    throw InputError(path + ": " + what + " is a folder; expected a raster file");
  if (st.st_size == 0)
    throw InputError(path + ": " + what +
                     " file is empty; expected a raster (GeoTIFF, .dem, .hgt, .asc, ...)");
  CPLErrorReset();
  GDALDataset* ds = GDALDataset::FromHandle(
      GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
  if (!ds) {
    std::string why = last_gdal_error();
    throw InputError(path + ": not a raster GDAL can read" + (why.empty() ? "" : " (" + why + ")") +
                     "; expected a GeoTIFF, USGS .dem, SRTM .hgt, ESRI ASCII grid or similar");
  }
  if (ds->GetRasterCount() < 1) {
    GDALClose(GDALDataset::ToHandle(ds));
    throw InputError(path + ": the file has no raster band");
  }
  return DatasetPtr(ds);
}

Mosaic mosaic(const std::vector<std::string>& paths, const char* what) {
  PANOMAP_CHECK(!paths.empty());
  struct Tile {
    std::array<double, 6> gt;
    int w, h;
  };
  std::vector<Tile> tiles;
  OGRSpatialReference crs;
  int bands = 0;
  for (size_t k = 0; k < paths.size(); ++k) {
    const DatasetPtr tile = open_raster(paths[k], what);
    const OGRSpatialReference* c = tile->GetSpatialRef();
    Tile t{{}, tile->GetRasterXSize(), tile->GetRasterYSize()};
    if (!c || c->IsEmpty() || tile->GetGeoTransform(t.gt.data()) != CE_None)
      throw InputError(paths[k] + ": a " + what +
                       " tile has no georeference (CRS and geotransform); tiles are placed by "
                       "theirs, so each needs one");
    if (t.gt[2] != 0 || t.gt[4] != 0)
      throw InputError(paths[k] + ": a rotated " + what +
                       " tile; mosaic tiles must be north-up (gdalwarp it first)");
    if (k == 0) {
      crs = *c;
      bands = tile->GetRasterCount();
    } else if (!c->IsSame(&crs)) {
      throw InputError(paths[k] + ": its CRS (" + std::string(c->GetName()) + ") differs from " +
                       paths[0] + "'s (" + crs.GetName() +
                       "); reproject the tiles to one CRS first (gdalwarp -t_srs)");
    } else if (tile->GetRasterCount() != bands) {
      throw InputError(paths[k] + ": it has " + std::to_string(tile->GetRasterCount()) +
                       " bands and " + paths[0] + " has " + std::to_string(bands) +
                       "; tiles must match");
    }
    tiles.push_back(t);
  }
  // Gaps between the tiles (and tiles without a nodata value of their own) read as nodata,
  // never as a silent 0 m.
  std::string vrt_nodata = "-32768";
  {
    const DatasetPtr first = open_raster(paths[0], what);
    int has_nodata = 0;
    const double nd = first->GetRasterBand(1)->GetNoDataValue(&has_nodata);
    if (has_nodata) vrt_nodata = fmt::format("{}", nd);
  }
  std::vector<std::string> args = {"-resolution", "highest", "-vrtnodata", vrt_nodata};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  GDALBuildVRTOptions* opts = GDALBuildVRTOptionsNew(argv.data(), nullptr);
  PANOMAP_CHECK(opts);
  std::vector<const char*> names;
  for (const auto& p : paths) names.push_back(p.c_str());
  int usage_error = 0;
  CPLErrorReset();
  GDALDatasetH out = GDALBuildVRT("", int(names.size()), nullptr, names.data(), opts, &usage_error);
  GDALBuildVRTOptionsFree(opts);
  if (!out)
    throw InputError(paths[0] + " and " + std::to_string(paths.size() - 1) +
                     " more: could not mosaic the tiles (" + last_gdal_error() + ")");
  Mosaic m;
  m.raster = DatasetPtr(GDALDataset::FromHandle(out));

  // Coverage: each tile's window on the mosaic's grid.
  const int W = m.raster->GetRasterXSize(), H = m.raster->GetRasterYSize();
  std::array<double, 6> vgt{};
  m.raster->GetGeoTransform(vgt.data());
  std::vector<uint8_t> cover(size_t(W) * size_t(H), 0);
  for (const Tile& t : tiles) {
    auto col = [&](double x) { return std::clamp(int(std::lround((x - vgt[0]) / vgt[1])), 0, W); };
    auto row = [&](double y) { return std::clamp(int(std::lround((y - vgt[3]) / vgt[5])), 0, H); };
    const int x0 = col(t.gt[0]), x1 = col(t.gt[0] + t.w * t.gt[1]);
    const int y0 = row(t.gt[3]), y1 = row(t.gt[3] + t.h * t.gt[5]);
    for (int y = std::min(y0, y1); y < std::max(y0, y1); ++y)
      std::fill_n(cover.begin() + long(size_t(y) * size_t(W)) + std::min(x0, x1), std::abs(x1 - x0),
                  uint8_t(1));
  }
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  m.coverage = DatasetPtr(mem->Create("", W, H, 1, GDT_Byte, nullptr));
  PANOMAP_CHECK(m.coverage != nullptr);
  m.coverage->SetGeoTransform(vgt.data());
  m.coverage->SetSpatialRef(m.raster->GetSpatialRef());
  PANOMAP_CHECK(m.coverage->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, W, H, cover.data(), W, H,
                                                       GDT_Byte, 0, 0) == CE_None);
  return m;
}

DatasetPtr warp_to_memory(GDALDataset* src, const std::vector<std::string>& args,
                          const std::string& path) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  GDALWarpAppOptions* opts = GDALWarpAppOptionsNew(argv.data(), nullptr);
  if (!opts)  // the options come from the raster's own georeference
    throw InputError(path + ": could not set up the warp (" + last_gdal_error() + ")");
  GDALDatasetH src_h = GDALDataset::ToHandle(src);
  int usage_error = 0;
  CPLErrorReset();
  GDALDatasetH out = GDALWarp("", nullptr, 1, &src_h, opts, &usage_error);
  GDALWarpAppOptionsFree(opts);
  if (!out) throw InputError(path + ": could not warp the raster (" + last_gdal_error() + ")");
  return DatasetPtr(GDALDataset::FromHandle(out));
}

}  // namespace panomap
