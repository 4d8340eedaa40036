// DEM input (issue "Foundation"): any GDAL raster -> metric, north-up, void-free Terrain.
#include <gdal_alg.h>
#include <ogr_spatialref.h>
#include <spdlog/spdlog.h>
#include <tbb/task_arena.h>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>

#include "core/check.h"
#include "core/vec.h"
#include "terrain/gdal_util.h"
#include "terrain/nodata.h"
#include "terrain/terrain.h"

namespace panomap {
namespace {

constexpr double kMaxAbsHeight = 12000;  // metres; beyond this a value is not an elevation
constexpr double kEarthRadius = 6371008.8;

// Stored values to metres: the band's scale and offset (GDAL's value = raw * scale + offset),
// then its unit type.
struct HeightScale {
  double scale = 1, offset = 0, unit = 1;
  bool affine = false;  // scale or offset other than 1 and 0
  double metres(double raw) const { return affine ? (raw * scale + offset) * unit : raw * unit; }
};

// Metres per unit of a band's unit type; 0 where the unit is not a length panomap knows.
double unit_in_metres(std::string unit) {
  std::transform(unit.begin(), unit.end(), unit.begin(), ::tolower);
  if (unit.empty() || unit == "m" || unit == "metre" || unit == "meter" || unit == "metres" ||
      unit == "meters")
    return 1;
  if (unit == "ft" || unit == "foot" || unit == "feet" || unit == "international foot")
    return 0.3048;
  if (unit == "us survey foot" || unit == "us_survey_foot" || unit == "ftus" || unit == "us-ft")
    return 1200.0 / 3937.0;
  if (unit == "cm" || unit == "centimetre" || unit == "centimeter") return 0.01;
  if (unit == "dm" || unit == "decimetre" || unit == "decimeter") return 0.1;
  if (unit == "mm" || unit == "millimetre" || unit == "millimeter") return 0.001;
  if (unit == "km" || unit == "kilometre" || unit == "kilometer") return 1000;
  return 0;
}

HeightScale height_scale(GDALRasterBand* band, const std::string& path, Terrain& t) {
  HeightScale h;
  int has_scale = 0, has_offset = 0;
  const double scale = band->GetScale(&has_scale), offset = band->GetOffset(&has_offset);
  if (has_scale && std::isfinite(scale) && scale != 0) h.scale = scale;
  if (has_offset && std::isfinite(offset)) h.offset = offset;
  h.affine = h.scale != 1 || h.offset != 0;
  const std::string unit = band->GetUnitType() ? band->GetUnitType() : "";
  h.unit = unit_in_metres(unit);
  if (h.unit == 0)
    throw InputError(fmt::format(
        "{}: the heights' unit type is '{}'; expected m, ft, US survey foot, cm, dm, mm or km "
        "(set the band's unit, e.g. gdal_edit.py -units m)",
        path, unit));
  t.height_units = unit.empty() ? "m" : unit;
  if (h.unit != 1) t.height_units += fmt::format(" (x {:g} to metres)", h.unit);
  if (h.affine) t.height_units += fmt::format(", stored x {:g} + {:g}", h.scale, h.offset);
  return h;
}

std::string crs_display_name(const OGRSpatialReference* srs) {
  if (!srs) return "none";
  const char* name = srs->GetName();
  std::string out = name ? name : "unnamed";
  const char* auth = srs->GetAuthorityName(nullptr);
  const char* code = srs->GetAuthorityCode(nullptr);
  if (auth && code) out += fmt::format(" ({}:{})", auth, code);
  return out;
}

// A value that cannot be a height (NaN, infinities, beyond +-12 km once in metres) is an
// error naming the cell, unless the raster declares it as nodata.
void check_height(double v, const HeightScale& hs, const std::string& path, int x, int y) {
  if (!std::isfinite(v))
    throw InputError(
        fmt::format("{}: height {} at cell ({}, {}) is not a number; declare "
                    "it as the raster's nodata value or fix the file",
                    path, v, x, y));
  if (std::abs(hs.metres(v)) > kMaxAbsHeight)
    throw InputError(fmt::format(
        "{}: height {:g} m at cell ({}, {}) is outside +-{} m; if it marks missing data, "
        "declare it as the raster's nodata value",
        path, hs.metres(v), x, y, kMaxAbsHeight));
}

// Reads the source band row by row: its nodata share, and refuses values that cannot be
// heights (NaN, infinities, beyond +-12 km) before any resampling mixes them in.
double scan_source(GDALRasterBand* band, const HeightScale& hs, const std::string& path) {
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  const int w = band->GetXSize(), h = band->GetYSize();
  std::vector<double> row(static_cast<size_t>(w), 0.0);
  int64_t missing = 0;
  for (int y = 0; y < h; ++y) {
    if (band->RasterIO(GF_Read, 0, y, w, 1, row.data(), w, 1, GDT_Float64, 0, 0) != CE_None)
      throw InputError(path + ": could not read the heights (" + last_gdal_error() +
                       "); the file may be truncated or corrupt");
    for (int x = 0; x < w; ++x) {
      double v = row[size_t(x)];
      if (has_nodata && (v == nodata || (std::isnan(nodata) && std::isnan(v)))) {
        ++missing;
        continue;
      }
      check_height(v, hs, path, x, y);
    }
  }
  if (missing == int64_t(w) * h) throw InputError(path + ": every cell of the DEM is nodata");
  return double(missing) / (double(w) * h);
}

// The input: one raster, or tiles mosaicked into one (with where the tiles lie).
struct Source {
  DatasetPtr raster, coverage;  // coverage: none for one raster
  std::string path;             // what messages call it
};

Source open_source(const std::vector<std::string>& paths) {
  PANOMAP_CHECK(!paths.empty());
  Source s;
  if (paths.size() == 1) {
    s.raster = open_raster(paths[0], "DEM");
  } else {
    Mosaic m = mosaic(paths, "DEM");
    s.raster = std::move(m.raster);
    s.coverage = std::move(m.coverage);
  }
  s.path =
      paths.size() == 1 ? paths[0] : fmt::format("{} (+{} more tiles)", paths[0], paths.size() - 1);
  return s;
}

// The metric, north-up grid the heights are read from: the source itself, or a warp of it
// (and of the tiles' coverage onto the same grid).
struct Grid {
  DatasetPtr work, coverage_work;  // owned warps, when there are any
  GDALDataset* heights = nullptr;
  GDALDataset* coverage = nullptr;
  std::array<double, 6> gt{};
};

std::string wkt_of(const OGRSpatialReference& srs) {
  char* wkt = nullptr;
  srs.exportToWkt(&wkt);
  std::string out = wkt ? wkt : "";
  CPLFree(wkt);
  return out;
}

// No georeference: square cells of --pixel-size metres, averaged down to --dem-max.
Grid pixel_size_grid(GDALDataset* src, GDALDataset* coverage, Terrain& t, const DemOptions& options,
                     const std::string& path) {
  if (!options.pixel_size_m)
    throw InputError(path +
                     ": the raster has no georeference (no CRS or geotransform); "
                     "give its cell size with --pixel-size METRES");
  if (!(*options.pixel_size_m > 0) || !std::isfinite(*options.pixel_size_m))
    throw InputError(fmt::format("--pixel-size {}: expected a positive number of metres",
                                 *options.pixel_size_m));
  Grid grid;
  grid.heights = src;
  grid.coverage = coverage;
  t.dx = t.dy = *options.pixel_size_m;
  grid.gt = {0, t.dx, 0, 0, 0, -t.dy};
  if (options.dem_max > 0 && std::max(t.source_width, t.source_height) > options.dem_max) {
    double f = double(std::max(t.source_width, t.source_height)) / options.dem_max;
    int ow = std::max(3, int(std::lround(t.source_width / f)));
    int oh = std::max(3, int(std::lround(t.source_height / f)));
    grid.work = warp_to_memory(src,
                               {"-of", "MEM", "-ot", "Float32", "-r", "average", "-to",
                                "SRC_METHOD=NO_GEOTRANSFORM", "-to", "DST_METHOD=NO_GEOTRANSFORM",
                                "-ts", std::to_string(ow), std::to_string(oh), "-dstnodata", "nan"},
                               path);
    grid.heights = grid.work.get();
    t.dx *= double(t.source_width) / ow;
    t.dy *= double(t.source_height) / oh;
    grid.gt = {0, t.dx, 0, 0, 0, -t.dy};
  }
  return grid;
}

// A degenerate geotransform (zero, infinite or NaN cell sizes) cannot place a cell.
void check_geotransform(const double gt[6], const std::string& path) {
  const double sx = std::hypot(gt[1], gt[4]), sy = std::hypot(gt[2], gt[5]);
  const bool finite = std::all_of(gt, gt + 6, [](double v) { return std::isfinite(v); });
  if (!finite || !(sx > 0) || !(sy > 0) || std::abs(gt[1] * gt[5] - gt[2] * gt[4]) <= 0)
    throw InputError(
        fmt::format("{}: the geotransform ({:g}, {:g}, {:g}, {:g}, {:g}, {:g}) is "
                    "degenerate; expected finite, non-zero cell sizes",
                    path, gt[0], gt[1], gt[2], gt[3], gt[4], gt[5]));
}

// Centre of the raster in lon/lat, for the local projection and the classifier.
void find_centre(const double gt[6], const OGRSpatialReference* srs, Terrain& t) {
  OGRSpatialReference wgs84;
  wgs84.SetWellKnownGeogCS("WGS84");
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  double lx = gt[0] + gt[1] * t.source_width / 2 + gt[2] * t.source_height / 2;
  double ly = gt[3] + gt[4] * t.source_width / 2 + gt[5] * t.source_height / 2;
  OGRSpatialReference s(*srs);
  s.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&s, &wgs84));
  if (ct && ct->Transform(1, &lx, &ly)) {
    t.georef.center_lon = lx;
    t.georef.center_lat = ly;
  }
}

// Where the raster goes: its own CRS, or a local transverse Mercator on its own datum (square
// metric cells, the least distortion for an area of a few degrees) for lat/lon and for
// Mercator, whose CRS metres are 1/cos(latitude) ground metres (Web Mercator DEMs from tile
// services); the cell size in ground metres (about the source's cell area) and the extent.
struct Target {
  OGRSpatialReference srs;
  double res_m = 0, linear = 1, ext_x = 0, ext_y = 0;
  bool geographic = false;
  bool local_tm = false;  // reprojected to the local transverse Mercator (in metres)
};

bool is_mercator(const OGRSpatialReference* srs) {
  const char* proj = srs->GetAttrValue("PROJECTION");
  return proj && std::string_view(proj).rfind("Mercator", 0) == 0;  // not Transverse_Mercator
}

void set_local_tm(Target& g, const OGRSpatialReference* srs, const Terrain& t) {
  g.srs.Clear();
  g.srs.CopyGeogCSFrom(srs);
  g.srs.SetProjCS("local transverse Mercator (panomap)");
  g.srs.SetTM(t.georef.center_lat, t.georef.center_lon, 1.0, 0, 0);
  g.srs.SetLinearUnits(SRS_UL_METER, 1.0);
  g.local_tm = true;
}

Target target_grid(const double gt[6], const OGRSpatialReference* srs, const Terrain& t) {
  Target g;
  g.srs = *srs;
  g.geographic = srs->IsGeographic();
  const double cell_x = std::hypot(gt[1], gt[4]), cell_y = std::hypot(gt[2], gt[5]);
  if (g.geographic) {
    set_local_tm(g, srs, t);
    const double ddx = cell_x * kPi / 180 * kEarthRadius * std::cos(deg2rad(t.georef.center_lat));
    const double ddy = cell_y * kPi / 180 * kEarthRadius;
    g.res_m = std::sqrt(ddx * ddy);
    // (The extent in the same order of operations as ever, so --dem-max grids stay the same.)
    g.ext_x =
        t.source_width * cell_x * kPi / 180 * kEarthRadius * std::cos(deg2rad(t.georef.center_lat));
    g.ext_y = t.source_height * cell_y * kPi / 180 * kEarthRadius;
    return g;
  }
  g.linear = srs->GetLinearUnits();
  // Ground metres per CRS unit at the centre: Mercator stretches both axes by 1/cos(lat).
  const double ground = is_mercator(srs) ? std::cos(deg2rad(t.georef.center_lat)) : 1.0;
  if (ground != 1.0) set_local_tm(g, srs, t);
  g.res_m = std::sqrt(cell_x * cell_y) * g.linear * ground;
  g.ext_x = t.source_width * cell_x * g.linear * ground;
  g.ext_y = t.source_height * cell_y * g.linear * ground;
  return g;
}

// --crop as gdalwarp's target extent, in lon/lat or the raster's own CRS.
void add_crop(std::vector<std::string>& args, const DemOptions& options,
              const OGRSpatialReference* srs) {
  const auto& c = *options.crop;
  args.insert(args.end(), {"-te", fmt::format("{:.10g}", c[0]), fmt::format("{:.10g}", c[1]),
                           fmt::format("{:.10g}", c[2]), fmt::format("{:.10g}", c[3])});
  if (options.crop_lonlat)
    args.insert(args.end(), {"-te_srs", "EPSG:4326"});
  else
    args.insert(args.end(), {"-te_srs", wkt_of(*srs)});
}

// The tiles' coverage onto exactly the heights' grid, nearest neighbour; 2 off the mosaic's
// extent, where the heights are nodata anyway (so only true gaps, 0, count).
DatasetPtr warp_coverage(GDALDataset* coverage, GDALDataset* heights, const std::string& target_wkt,
                         const std::string& path) {
  double hg[6];
  heights->GetGeoTransform(hg);
  const int ow = heights->GetRasterXSize(), oh = heights->GetRasterYSize();
  auto num = [](double v) { return fmt::format("{:.17g}", v); };
  return warp_to_memory(coverage,
                        {"-of",
                         "MEM",
                         "-ot",
                         "Byte",
                         "-dstnodata",
                         "2",
                         "-wo",
                         "INIT_DEST=NO_DATA",
                         "-r",
                         "near",
                         "-t_srs",
                         target_wkt,
                         "-te",
                         num(hg[0]),
                         num(hg[3] + oh * hg[5]),
                         num(hg[0] + ow * hg[1]),
                         num(hg[3]),
                         "-ts",
                         std::to_string(ow),
                         std::to_string(oh)},
                        path);
}

// Georeferenced: warped to metric square cells when it is lat/lon, rotated, cropped or
// downsampled (--dem-max bounds the longer side of the prepared grid); otherwise as it is.
Grid metric_grid(GDALDataset* src, GDALDataset* coverage, const double gt[6],
                 const OGRSpatialReference* srs, Terrain& t, const DemOptions& options,
                 const std::string& path) {
  check_geotransform(gt, path);
  find_centre(gt, srs, t);
  Target target = target_grid(gt, srs, t);
  // The warp on as many threads as the run allows (--threads): GDAL computes each output
  // chunk on its own, so the result does not depend on the count.
  std::vector<std::string> args = {
      "-of",
      "MEM",
      "-ot",
      "Float32",
      "-dstnodata",
      "nan",
      "-wo",
      "INIT_DEST=NO_DATA",
      "-multi",
      "-wo",
      fmt::format("NUM_THREADS={}", tbb::this_task_arena::max_concurrency())};
  bool warp = gt[2] != 0 || gt[4] != 0 || target.local_tm;
  const double max_res =
      options.dem_max > 0 ? std::max(target.ext_x, target.ext_y) / options.dem_max : 0;
  if (options.dem_max > 0 && max_res > target.res_m * 1.0001) {
    target.res_m = max_res;
    warp = true;
    args.insert(args.end(), {"-r", "average"});
  } else {
    args.insert(args.end(), {"-r", "bilinear"});
  }
  if (options.crop) {
    add_crop(args, options, srs);
    warp = true;
  }
  if (!std::isfinite(target.res_m) || !(target.res_m > 0))
    throw InputError(
        fmt::format("{}: the cell size works out to {:g} m; expected a positive "
                    "size (check the CRS units and geotransform)",
                    path, target.res_m));
  Grid grid;
  grid.heights = src;
  grid.coverage = coverage;
  const std::string target_wkt = wkt_of(target.srs);
  const double unit = target.local_tm ? 1.0 : target.linear;
  if (warp) {
    const double res_units = target.res_m / unit;
    args.insert(args.end(), {"-t_srs", target_wkt, "-tr", fmt::format("{:.10g}", res_units),
                             fmt::format("{:.10g}", res_units)});
    grid.work = warp_to_memory(src, args, path);
    grid.heights = grid.work.get();
    if (coverage) {
      grid.coverage_work = warp_coverage(coverage, grid.heights, target_wkt, path);
      grid.coverage = grid.coverage_work.get();
    }
    grid.heights->GetGeoTransform(grid.gt.data());
  } else {
    std::copy(gt, gt + 6, grid.gt.begin());
  }
  t.dx = std::abs(grid.gt[1]) * unit;
  t.dy = std::abs(grid.gt[5]) * unit;
  t.georef.crs_wkt = target_wkt;
  t.georef.crs_name = crs_display_name(&target.srs);
  t.georef.has_crs = true;
  // The grid must run north-up: rows from north to south.
  if (grid.gt[5] > 0)
    throw InputError(path +
                     ": the raster runs south-up (positive row spacing); "
                     "expected a north-up raster");
  return grid;
}

// The heights in metres on the grid, with which cells hold data.
struct Heights {
  Image<float> z;
  Image<uint8_t> valid, covered;  // covered: 0 in gaps between mosaic tiles
  int64_t n_valid = 0;
};

Heights read_heights(const Grid& grid, const GDALDataset* src, const HeightScale& hs,
                     const DemOptions& options, const std::string& path) {
  const int w = grid.heights->GetRasterXSize(), h = grid.heights->GetRasterYSize();
  if (int64_t(w) * h > options.max_cells)
    throw InputError(
        fmt::format("{}: the prepared DEM would be {}x{} cells, more than {}; use --dem-max N",
                    path, w, h, options.max_cells));
  Heights r{Image<float>(w, h), Image<uint8_t>(w, h, 1), Image<uint8_t>(w, h, 1), 0};
  GDALRasterBand* rb = grid.heights->GetRasterBand(1);
  if (rb->RasterIO(GF_Read, 0, 0, w, h, r.z.data(), w, h, GDT_Float32, 0, 0) != CE_None)
    throw InputError(path + ": could not read the heights (" + last_gdal_error() +
                     "); the file may be truncated or corrupt");
  // (Unwarped, the coverage may be coarser than the heights: read its whole extent into w x h.)
  if (grid.coverage &&
      grid.coverage->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, grid.coverage->GetRasterXSize(),
                                                grid.coverage->GetRasterYSize(), r.covered.data(),
                                                w, h, GDT_Byte, 0, 0) != CE_None)
    throw InternalError(path + ": could not read the tiles' coverage");
  // Nodata: the source's declared value (when not warped) and NaN (our warp's nodata).
  int has_nodata = 0;
  const double nodata = rb->GetNoDataValue(&has_nodata);
  const bool warped = grid.heights != src;
  const bool native_nodata = !warped && has_nodata;
  const float nd = float(nodata);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float v = r.z(x, y);
      const bool is_nd = (native_nodata && (v == nd || (std::isnan(nd) && std::isnan(v)))) ||
                         (warped && std::isnan(v));
      if (r.covered(x, y) == 0 || is_nd) {
        r.valid(x, y) = 0;
        continue;
      }
      check_height(v, hs, path, x, y);
      r.z(x, y) = float(hs.metres(v));
      ++r.n_valid;
    }
  if (r.n_valid == 0) throw InputError(path + ": every cell of the DEM is nodata");
  if (r.n_valid < 9)
    throw InputError(fmt::format(
        "{}: only {} cells of the DEM hold data; at least 9 (3x3) are needed", path, r.n_valid));
  return r;
}

// Crops to the bounding box of the valid cells, so nodata margins never enter the picture;
// classifies the nodata left (frame or void; gaps between tiles are outside) and fills it.
void crop_and_fill(const Heights& hs, const std::array<double, 6>& gt, Terrain& t,
                   const std::string& path) {
  const int w = hs.z.width(), h = hs.z.height();
  int x0 = w, x1 = -1, y0 = h, y1 = -1;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (hs.valid(x, y)) {
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
  const int cw = x1 - x0 + 1, ch = y1 - y0 + 1;
  if (cw < 3 || ch < 3)
    throw InputError(
        fmt::format("{}: the valid cells span only {}x{}; at least 3x3 are needed", path, cw, ch));
  Image<float> zc(cw, ch);
  Image<uint8_t> vc(cw, ch);
  for (int y = 0; y < ch; ++y)
    for (int x = 0; x < cw; ++x) {
      zc(x, y) = hs.z(x + x0, y + y0);
      vc(x, y) = hs.valid(x + x0, y + y0);
    }
  t.georef.geotransform = gt;
  t.georef.geotransform[0] += x0 * gt[1] + y0 * gt[2];
  t.georef.geotransform[3] += x0 * gt[4] + y0 * gt[5];
  t.state = classify_nodata(vc);
  for (int y = 0; y < ch; ++y)
    for (int x = 0; x < cw; ++x)
      if (hs.covered(x + x0, y + y0) == 0) t.state(x, y) = CellState::outside;
  fill_nodata(zc, vc, t.state);
  t.height = std::move(zc);
  t.classes = Image<Class>(cw, ch, Class::none);
}

}  // namespace

Terrain load_dem(const std::string& path, const DemOptions& options) {
  return load_dem(std::vector<std::string>{path}, options);
}

Terrain load_dem(const std::vector<std::string>& paths, const DemOptions& options) {
  const Source in = open_source(paths);
  const std::string& path = in.path;
  GDALDataset* src = in.raster.get();
  Terrain t;
  t.source_width = src->GetRasterXSize();
  t.source_height = src->GetRasterYSize();
  const int64_t source_cells = int64_t(t.source_width) * t.source_height;
  if (t.source_width < 3 || t.source_height < 3)
    throw InputError(fmt::format("{}: the DEM is {}x{} cells; at least 3x3 are needed", path,
                                 t.source_width, t.source_height));
  if (source_cells > options.max_cells && options.dem_max <= 0)
    throw InputError(fmt::format(
        "{}: the DEM is {}x{} cells, more than the {} this run allows; use --dem-max N to "
        "downsample or --crop to take part of it",
        path, t.source_width, t.source_height, options.max_cells));
  double gt[6];
  const bool has_gt = src->GetGeoTransform(gt) == CE_None;
  const OGRSpatialReference* srs = src->GetSpatialRef();
  const bool georeferenced = has_gt && srs && !srs->IsEmpty();
  t.source_crs_name = crs_display_name(georeferenced ? srs : nullptr);
  GDALRasterBand* band = src->GetRasterBand(1);
  // A photo or a scanned map is not a DEM: its values are colours.
  if (band->GetColorTable() ||
      (src->GetRasterCount() >= 3 && band->GetRasterDataType() == GDT_Byte))
    throw InputError(fmt::format(
        "{}: a colour image ({} band{} of 8-bit{}), not an elevation raster; give a DEM "
        "(GeoTIFF, .hgt, .dem, ...) of heights",
        path, src->GetRasterCount(), src->GetRasterCount() == 1 ? "" : "s",
        band->GetColorTable() ? " with a palette" : ""));
  const HeightScale vertical = height_scale(band, path, t);
  const bool scanned = source_cells <= options.max_cells;
  if (scanned) t.nodata_fraction = scan_source(band, vertical, path);

  const Grid grid = georeferenced ? metric_grid(src, in.coverage.get(), gt, srs, t, options, path)
                                  : pixel_size_grid(src, in.coverage.get(), t, options, path);
  const Heights hs = read_heights(grid, src, vertical, options, path);
  if (!scanned) t.nodata_fraction = 1.0 - double(hs.n_valid) / double(hs.z.size());
  crop_and_fill(hs, grid.gt, t, path);
  double lo = 1e30, hi = -1e30;
  for (size_t i = 0; i < t.height.size(); ++i)
    if (t.state[i] != CellState::outside) {
      lo = std::min(lo, double(t.height[i]));
      hi = std::max(hi, double(t.height[i]));
    }
  t.min_height = lo;
  t.max_height = hi;
  if (t.nodata_fraction > 0)
    spdlog::info("{}: {:.2f}% of the cells were nodata; interior voids filled, edges left out",
                 path, 100 * t.nodata_fraction);
  return t;
}

}  // namespace panomap
