#include "terrain/dem_grid.h"
#include "terrain/gdal_util.h"

#include <tbb/task_arena.h>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <memory>
#include <string_view>
#include <vector>

#include "core/check.h"
#include "core/vec.h"

namespace panomap {
namespace {

constexpr double kEarthRadius = 6371008.8;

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

// --crop must overlap the DEM by more than a cell; otherwise one line naming --crop and the
// DEM's extent in the crop's CRS (lon/lat or the raster's own), so the user sees the fix.
void check_crop(const DemOptions& options, const double gt[6], const OGRSpatialReference* srs,
                const Terrain& t, const std::string& path) {
  const auto& c = *options.crop;
  double lo_x = 1e300, lo_y = 1e300, hi_x = -1e300, hi_y = -1e300;
  for (auto [i, j] : {std::pair{0, 0},
                      {t.source_width, 0},
                      {0, t.source_height},
                      {t.source_width, t.source_height}}) {
    const double x = gt[0] + gt[1] * i + gt[2] * j, y = gt[3] + gt[4] * i + gt[5] * j;
    lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x);
    lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
  }
  const double cell = std::min(std::hypot(gt[1], gt[4]), std::hypot(gt[2], gt[5]));
  double ex[4] = {lo_x, lo_y, hi_x, hi_y};
  double cell_c = cell;  // a cell in the crop's units
  std::string crs = "its own CRS, " + crs_display_name(srs) + ",";
  if (options.crop_lonlat && !srs->IsGeographic()) {
    OGRSpatialReference wgs84, s(*srs);
    wgs84.SetWellKnownGeogCS("WGS84");
    wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    s.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&s, &wgs84));
    if (!ct || !ct->TransformBounds(lo_x, lo_y, hi_x, hi_y, &ex[0], &ex[1], &ex[2], &ex[3], 21))
      return;  // GDAL's warp will say what is wrong
    cell_c = cell * srs->GetLinearUnits() / 111320.0;
  }
  if (options.crop_lonlat) crs = "lon/lat";
  const double ix = std::min(c[2], ex[2]) - std::max(c[0], ex[0]);
  const double iy = std::min(c[3], ex[3]) - std::max(c[1], ex[1]);
  if (ix > cell_c && iy > cell_c) return;
  throw InputError(fmt::format(
      "--crop {:.10g},{:.10g},{:.10g},{:.10g}: {} the DEM {}, whose extent in {} is "
      "{:.10g},{:.10g},{:.10g},{:.10g}{}",
      c[0], c[1], c[2], c[3], ix > 0 && iy > 0 ? "overlaps less than a cell of" : "lies outside",
      path, crs, ex[0], ex[1], ex[2], ex[3],
      options.crop_lonlat ? " (use --crop-crs native for the DEM's own coordinates)" : ""));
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

}  // namespace

std::string crs_display_name(const OGRSpatialReference* srs) {
  if (!srs) return "none";
  const char* name = srs->GetName();
  std::string out = name ? name : "unnamed";
  const char* auth = srs->GetAuthorityName(nullptr);
  const char* code = srs->GetAuthorityCode(nullptr);
  if (auth && code) out += fmt::format(" ({}:{})", auth, code);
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
    check_crop(options, gt, srs, t, path);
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

}  // namespace panomap
