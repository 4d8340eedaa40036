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

std::string wkt_of(const OGRSpatialReference& srs) {
  char* wkt = nullptr;
  srs.exportToWkt(&wkt);
  std::string out = wkt ? wkt : "";
  CPLFree(wkt);
  return out;
}

void gdal_init() {
  static std::once_flag once;
  std::call_once(once, [] {
    GDALAllRegister();
    CPLSetErrorHandler(CPLQuietErrorHandler);
    // Never try the network for a CRS grid or a remote file.
    CPLSetConfigOption("GDAL_HTTP_TIMEOUT", "1");
    CPLSetConfigOption("PROJ_NETWORK", "OFF");
    // Inputs are only read: no .properties index beside a gzipped raster, no .aux.xml.
    CPLSetConfigOption("CPL_VSIL_GZIP_WRITE_PROPERTIES", "NO");
    CPLSetConfigOption("GDAL_PAM_ENABLED", "NO");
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

namespace {

// A tile's window: its geotransform and size.
struct TileWindow {
  std::array<double, 6> gt;
  int w, h;
};

// Opens every tile and checks they can be mosaicked: each georeferenced, north-up, in the first
// tile's CRS and with its band count. vrt_nodata: what gaps between the tiles (and tiles
// without a nodata value of their own) read as, never a silent 0 m: the first tile's nodata
// value, or SRTM's.
std::vector<TileWindow> check_tiles(const std::vector<std::string>& paths, const char* what,
                                    std::string& vrt_nodata) {
  std::vector<TileWindow> tiles;
  OGRSpatialReference crs;
  int bands = 0;
  GDALDataType type = GDT_Unknown;
  vrt_nodata = "-32768";
  for (size_t k = 0; k < paths.size(); ++k) {
    const DatasetPtr tile = open_raster(paths[k], what);
    const OGRSpatialReference* c = tile->GetSpatialRef();
    TileWindow t{{}, tile->GetRasterXSize(), tile->GetRasterYSize()};
    if (!c || c->IsEmpty() || tile->GetGeoTransform(t.gt.data()) != CE_None)
      throw InputError(paths[k] + ": a " + what +
                       " tile has no georeference (CRS and geotransform); tiles are placed by "
                       "theirs, so each needs one");
    if (t.gt[2] != 0 || t.gt[4] != 0)
      throw InputError(paths[k] + ": a rotated " + what +
                       " tile; mosaic tiles must be north-up (gdalwarp it first)");
    const GDALDataType tile_type = tile->GetRasterBand(1)->GetRasterDataType();
    if (k == 0) {
      crs = *c;
      bands = tile->GetRasterCount();
      type = tile_type;
      int has_nodata = 0;
      const double nd = tile->GetRasterBand(1)->GetNoDataValue(&has_nodata);
      if (has_nodata) vrt_nodata = fmt::format("{}", nd);
    } else if (!c->IsSame(&crs)) {
      throw InputError(paths[k] + ": its CRS (" + std::string(c->GetName()) + ") differs from " +
                       paths[0] + "'s (" + crs.GetName() +
                       "); reproject the tiles to one CRS first (gdalwarp -t_srs)");
    } else if (tile_type != type) {
      // GDAL's VRT would leave the tile out without a word.
      throw InputError(fmt::format(
          "{}: its values are {} and {}'s are {}; tiles must share a sample type (gdal_translate "
          "-ot {} it first)",
          paths[k], GDALGetDataTypeName(tile_type), paths[0], GDALGetDataTypeName(type),
          GDALGetDataTypeName(type)));
    } else if (tile->GetRasterCount() != bands) {
      throw InputError(paths[k] + ": it has " + std::to_string(tile->GetRasterCount()) +
                       " bands and " + paths[0] + " has " + std::to_string(bands) +
                       "; tiles must match");
    }
    tiles.push_back(t);
  }
  return tiles;
}

// The tiles as one in-memory VRT at the finest tile resolution.
DatasetPtr build_vrt(const std::vector<std::string>& paths, const std::string& vrt_nodata) {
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
  return DatasetPtr(GDALDataset::FromHandle(out));
}

// Coverage: each tile's window on the mosaic's extent, on a grid of at most 16 M cells (tiles
// far apart in one CRS make a vast, mostly empty mosaic; load_dem then asks for --crop or
// --dem-max before reading it). A coarse cell that a tile touches counts as covered.
DatasetPtr coverage_of(const std::vector<TileWindow>& tiles, GDALDataset* raster) {
  const int W = raster->GetRasterXSize(), H = raster->GetRasterYSize();
  std::array<double, 6> vgt{};
  raster->GetGeoTransform(vgt.data());
  const double f = std::max(1.0, std::ceil(std::sqrt(double(W) * double(H) / 16e6)));
  const int cw = int(std::ceil(W / f)), ch = int(std::ceil(H / f));
  std::array<double, 6> cgt = vgt;  // the same extent in cw x ch cells
  cgt[1] = vgt[1] * W / cw;
  cgt[5] = vgt[5] * H / ch;
  std::vector<uint8_t> cover(size_t(cw) * size_t(ch), 0);
  for (const TileWindow& t : tiles) {
    const double ca = (t.gt[0] - cgt[0]) / cgt[1], cb = (t.gt[0] + t.w * t.gt[1] - cgt[0]) / cgt[1];
    const double ra = (t.gt[3] - cgt[3]) / cgt[5], rb = (t.gt[3] + t.h * t.gt[5] - cgt[3]) / cgt[5];
    // A hair inside, so a tile edge on a cell boundary does not claim the next cell.
    const int x0 = std::clamp(int(std::floor(std::min(ca, cb) + 1e-6)), 0, cw);
    const int x1 = std::clamp(int(std::ceil(std::max(ca, cb) - 1e-6)), 0, cw);
    const int y0 = std::clamp(int(std::floor(std::min(ra, rb) + 1e-6)), 0, ch);
    const int y1 = std::clamp(int(std::ceil(std::max(ra, rb) - 1e-6)), 0, ch);
    for (int y = y0; y < y1; ++y)
      std::fill_n(cover.begin() + long(size_t(y) * size_t(cw)) + x0, x1 - x0, uint8_t(1));
  }
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  DatasetPtr coverage(mem->Create("", cw, ch, 1, GDT_Byte, nullptr));
  PANOMAP_CHECK(coverage != nullptr);
  coverage->SetGeoTransform(cgt.data());
  coverage->SetSpatialRef(raster->GetSpatialRef());
  PANOMAP_CHECK(coverage->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, cw, ch, cover.data(), cw, ch,
                                                     GDT_Byte, 0, 0) == CE_None);
  return coverage;
}

}  // namespace

Mosaic mosaic(const std::vector<std::string>& paths, const char* what) {
  PANOMAP_CHECK(!paths.empty());
  std::string vrt_nodata;
  const std::vector<TileWindow> tiles = check_tiles(paths, what, vrt_nodata);
  Mosaic m;
  m.raster = build_vrt(paths, vrt_nodata);
  m.coverage = coverage_of(tiles, m.raster.get());
  return m;
}

DatasetPtr footprint(GDALDataset* raster) {
  TileWindow whole{{}, raster->GetRasterXSize(), raster->GetRasterYSize()};
  PANOMAP_CHECK(raster->GetGeoTransform(whole.gt.data()) == CE_None);
  return coverage_of({whole}, raster);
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

DatasetPtr with_nodata(GDALDataset* src, double nodata, const std::string& path) {
  std::vector<std::string> args = {
      "-of", "VRT",       "-b",
      "1",   "-a_nodata", std::isnan(nodata) ? "nan" : fmt::format("{:.17g}", nodata)};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  GDALTranslateOptions* opts = GDALTranslateOptionsNew(argv.data(), nullptr);
  PANOMAP_CHECK(opts);
  int usage_error = 0;
  CPLErrorReset();
  GDALDatasetH out = GDALTranslate("", GDALDataset::ToHandle(src), opts, &usage_error);
  GDALTranslateOptionsFree(opts);
  if (!out) throw InputError(path + ": could not set its nodata value (" + last_gdal_error() + ")");
  return DatasetPtr(GDALDataset::FromHandle(out));
}

}  // namespace panomap
