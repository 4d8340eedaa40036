#include "terrain/gdal_util.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal_utils.h>

#include <cpl_vsi.h>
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
