// DEM input (issue "Foundation"): any GDAL raster -> metric, north-up, void-free Terrain.
#include <gdal_alg.h>
#include <ogr_spatialref.h>
#include <spdlog/spdlog.h>
#include <tbb/task_arena.h>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/check.h"
#include "core/vec.h"
#include "terrain/gdal_util.h"
#include "terrain/terrain.h"

namespace panomap {
namespace {

constexpr double kMaxAbsHeight = 12000;  // metres; beyond this a value is not an elevation
constexpr double kEarthRadius = 6371008.8;

bool is_feet(std::string unit) {
  std::transform(unit.begin(), unit.end(), unit.begin(), ::tolower);
  return unit == "ft" || unit == "foot" || unit == "feet" || unit == "us survey foot" ||
         unit == "us_survey_foot" || unit == "ftus" || unit == "us-ft";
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

// Nodata outside the convex hull of the valid cells is the raster's frame (ragged quadrangle
// edges, the margins of a warp): it is left out of the picture. Nodata inside the hull is a
// void, even where it touches the edge (SRTM voids on high peaks do), and is filled.
Image<CellState> classify_nodata(const Image<uint8_t>& valid) {
  const int w = valid.width(), h = valid.height();
  // Boundary points: the leftmost and rightmost valid cell of each row.
  std::vector<std::pair<double, double>> pts;
  for (int y = 0; y < h; ++y) {
    int l = -1, r = -1;
    for (int x = 0; x < w; ++x)
      if (valid(x, y)) {
        if (l < 0) l = x;
        r = x;
      }
    if (l >= 0) {
      pts.emplace_back(l - 0.5, y);
      pts.emplace_back(r + 0.5, y);
    }
  }
  // Andrew's monotone chain.
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  auto cross = [](auto o, auto a, auto b) {
    return (a.first - o.first) * (b.second - o.second) -
           (a.second - o.second) * (b.first - o.first);
  };
  std::vector<std::pair<double, double>> hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k > 0 ? k - 1 : 0);
  Image<CellState> state(w, h, CellState::valid);
  for (int y = 0; y < h; ++y) {
    // The hull's extent along this row.
    double lo = 1e300, hi = -1e300;
    for (size_t i = 0; i < hull.size(); ++i) {
      auto a = hull[i], b = hull[(i + 1) % hull.size()];
      if ((a.second - y) * (b.second - y) > 0) continue;
      if (a.second == b.second) {
        lo = std::min({lo, a.first, b.first});
        hi = std::max({hi, a.first, b.first});
      } else {
        double x = a.first + (y - a.second) / (b.second - a.second) * (b.first - a.first);
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    }
    for (int x = 0; x < w; ++x) {
      if (valid(x, y)) continue;
      state(x, y) = (x >= lo - 0.01 && x <= hi + 0.01) ? CellState::filled : CellState::outside;
    }
  }
  return state;
}

// Reads the source band row by row: its nodata share, and refuses values that cannot be
// heights (NaN, infinities, beyond +-12 km) before any resampling mixes them in.
double scan_source(GDALRasterBand* band, double vertical_factor, const std::string& path) {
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
      if (!std::isfinite(v))
        throw InputError(
            fmt::format("{}: height {} at cell ({}, {}) is not a number; declare "
                        "it as the raster's nodata value or fix the file",
                        path, v, x, y));
      if (std::abs(v * vertical_factor) > kMaxAbsHeight)
        throw InputError(fmt::format(
            "{}: height {:g} m at cell ({}, {}) is outside +-{} m; if it marks missing data, "
            "declare it as the raster's nodata value",
            path, v * vertical_factor, x, y, kMaxAbsHeight));
    }
  }
  if (missing == int64_t(w) * h) throw InputError(path + ": every cell of the DEM is nodata");
  return double(missing) / (double(w) * h);
}

}  // namespace

Terrain load_dem(const std::string& path, const DemOptions& options) {
  return load_dem(std::vector<std::string>{path}, options);
}

Terrain load_dem(const std::vector<std::string>& paths, const DemOptions& options) {
  PANOMAP_CHECK(!paths.empty());
  DatasetPtr src, coverage;  // coverage: where a mosaic's tiles lie (none for one raster)
  if (paths.size() == 1) {
    src = open_raster(paths[0], "DEM");
  } else {
    Mosaic m = mosaic(paths, "DEM");
    src = std::move(m.raster);
    coverage = std::move(m.coverage);
  }
  // What messages call the input: the file, or the first tile and how many more.
  const std::string path =
      paths.size() == 1 ? paths[0] : fmt::format("{} (+{} more tiles)", paths[0], paths.size() - 1);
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
  double vertical_factor = is_feet(band->GetUnitType()) ? 0.3048 : 1.0;
  const bool scanned = source_cells <= options.max_cells;
  if (scanned) t.nodata_fraction = scan_source(band, vertical_factor, path);

  DatasetPtr work;  // what we read heights from, after any warp
  GDALDataset* read_from = src.get();
  DatasetPtr coverage_work;  // the coverage on the same grid
  GDALDataset* coverage_from = coverage.get();
  std::array<double, 6> out_gt{};

  if (!georeferenced) {
    if (!options.pixel_size_m)
      throw InputError(path +
                       ": the raster has no georeference (no CRS or geotransform); "
                       "give its cell size with --pixel-size METRES");
    if (!(*options.pixel_size_m > 0) || !std::isfinite(*options.pixel_size_m))
      throw InputError(fmt::format("--pixel-size {}: expected a positive number of metres",
                                   *options.pixel_size_m));
    t.dx = t.dy = *options.pixel_size_m;
    out_gt = {0, t.dx, 0, 0, 0, -t.dy};
    if (options.dem_max > 0 && std::max(t.source_width, t.source_height) > options.dem_max) {
      double f = double(std::max(t.source_width, t.source_height)) / options.dem_max;
      int ow = std::max(3, int(std::lround(t.source_width / f)));
      int oh = std::max(3, int(std::lround(t.source_height / f)));
      work = warp_to_memory(src.get(),
                            {"-of", "MEM", "-ot", "Float32", "-r", "average", "-ts",
                             std::to_string(ow), std::to_string(oh), "-dstnodata", "nan"},
                            path);
      read_from = work.get();
      t.dx *= double(t.source_width) / ow;
      t.dy *= double(t.source_height) / oh;
      out_gt = {0, t.dx, 0, 0, 0, -t.dy};
    }
  } else {
    // A degenerate geotransform (zero, infinite or NaN cell sizes) cannot place a cell.
    const double sx = std::hypot(gt[1], gt[4]), sy = std::hypot(gt[2], gt[5]);
    const bool finite = std::all_of(gt, gt + 6, [](double v) { return std::isfinite(v); });
    if (!finite || !(sx > 0) || !(sy > 0) || std::abs(gt[1] * gt[5] - gt[2] * gt[4]) <= 0)
      throw InputError(
          fmt::format("{}: the geotransform ({:g}, {:g}, {:g}, {:g}, {:g}, {:g}) is "
                      "degenerate; expected finite, non-zero cell sizes",
                      path, gt[0], gt[1], gt[2], gt[3], gt[4], gt[5]));
    const bool geographic = srs->IsGeographic();
    const bool rotated = gt[2] != 0 || gt[4] != 0;
    // Centre of the raster in lon/lat, for the local projection and the classifier.
    OGRSpatialReference wgs84;
    wgs84.SetWellKnownGeogCS("WGS84");
    wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    double cx = gt[0] + gt[1] * t.source_width / 2 + gt[2] * t.source_height / 2;
    double cy = gt[3] + gt[4] * t.source_width / 2 + gt[5] * t.source_height / 2;
    {
      OGRSpatialReference s(*srs);
      s.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
      std::unique_ptr<OGRCoordinateTransformation> ct(
          OGRCreateCoordinateTransformation(&s, &wgs84));
      double lx = cx, ly = cy;
      if (ct && ct->Transform(1, &lx, &ly)) {
        t.georef.center_lon = lx;
        t.georef.center_lat = ly;
      }
    }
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
    OGRSpatialReference target(*srs);
    double res_m = 0;  // target cell size in metres
    double linear = 1;
    bool warp = rotated;
    if (geographic) {
      // A local transverse Mercator on the raster's own datum: square metric cells, the least
      // distortion for an area of a few degrees.
      target.Clear();
      target.CopyGeogCSFrom(srs);
      target.SetProjCS("local transverse Mercator (panomap)");
      target.SetTM(t.georef.center_lat, t.georef.center_lon, 1.0, 0, 0);
      target.SetLinearUnits(SRS_UL_METER, 1.0);
      double ddx = std::hypot(gt[1], gt[4]) * kPi / 180 * kEarthRadius *
                   std::cos(deg2rad(t.georef.center_lat));
      double ddy = std::hypot(gt[2], gt[5]) * kPi / 180 * kEarthRadius;
      res_m = std::sqrt(ddx * ddy);  // square cells, about the source's cell area
      warp = true;
    } else {
      linear = srs->GetLinearUnits();
      res_m = std::sqrt(std::hypot(gt[1], gt[4]) * std::hypot(gt[2], gt[5])) * linear;
    }
    // --dem-max bounds the longer side of the *prepared* grid: the source's extent in metres
    // over N cells (a lat/lon tile changes its aspect when it becomes metric).
    double ext_x = 0, ext_y = 0;
    if (geographic) {
      ext_x = t.source_width * std::hypot(gt[1], gt[4]) * kPi / 180 * kEarthRadius *
              std::cos(deg2rad(t.georef.center_lat));
      ext_y = t.source_height * std::hypot(gt[2], gt[5]) * kPi / 180 * kEarthRadius;
    } else {
      ext_x = t.source_width * std::hypot(gt[1], gt[4]) * linear;
      ext_y = t.source_height * std::hypot(gt[2], gt[5]) * linear;
    }
    const double max_res = options.dem_max > 0 ? std::max(ext_x, ext_y) / options.dem_max : 0;
    if (options.dem_max > 0 && max_res > res_m * 1.0001) {
      res_m = max_res;
      warp = true;
      args.insert(args.end(), {"-r", "average"});
    } else {
      args.insert(args.end(), {"-r", "bilinear"});
    }
    if (options.crop) {
      const auto& c = *options.crop;
      args.insert(args.end(), {"-te", fmt::format("{:.10g}", c[0]), fmt::format("{:.10g}", c[1]),
                               fmt::format("{:.10g}", c[2]), fmt::format("{:.10g}", c[3])});
      if (options.crop_lonlat)
        args.insert(args.end(), {"-te_srs", "EPSG:4326"});
      else {
        char* wkt = nullptr;
        srs->exportToWkt(&wkt);
        args.insert(args.end(), {"-te_srs", wkt});
        CPLFree(wkt);
      }
      warp = true;
    }
    if (!std::isfinite(res_m) || !(res_m > 0))
      throw InputError(
          fmt::format("{}: the cell size works out to {:g} m; expected a positive "
                      "size (check the CRS units and geotransform)",
                      path, res_m));
    if (warp) {
      char* wkt = nullptr;
      target.exportToWkt(&wkt);
      std::string target_wkt = wkt;
      CPLFree(wkt);
      double res_units = res_m / (geographic ? 1.0 : linear);
      args.insert(args.end(), {"-t_srs", target_wkt, "-tr", fmt::format("{:.10g}", res_units),
                               fmt::format("{:.10g}", res_units)});
      work = warp_to_memory(src.get(), args, path);
      read_from = work.get();
      if (coverage) {
        // Onto exactly the heights' grid, nearest neighbour; 2 off the mosaic's extent, where
        // the heights are nodata anyway (so only true gaps, 0, count).
        double hg[6];
        read_from->GetGeoTransform(hg);
        const int ow = read_from->GetRasterXSize(), oh = read_from->GetRasterYSize();
        auto num = [](double v) { return fmt::format("{:.17g}", v); };
        const std::vector<std::string> cargs = {"-of",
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
                                                std::to_string(oh)};
        coverage_work = warp_to_memory(coverage.get(), cargs, path);
        coverage_from = coverage_work.get();
      }
      read_from->GetGeoTransform(out_gt.data());
      t.dx = std::abs(out_gt[1]) * (geographic ? 1.0 : linear);
      t.dy = std::abs(out_gt[5]) * (geographic ? 1.0 : linear);
    } else {
      std::copy(gt, gt + 6, out_gt.begin());
      t.dx = std::abs(gt[1]) * linear;
      t.dy = std::abs(gt[5]) * linear;
    }
    char* wkt = nullptr;
    target.exportToWkt(&wkt);
    t.georef.crs_wkt = wkt;
    CPLFree(wkt);
    t.georef.crs_name = crs_display_name(&target);
    t.georef.has_crs = true;
    // The grid must run north-up: rows from north to south.
    if (out_gt[5] > 0)
      throw InputError(path +
                       ": the raster runs south-up (positive row spacing); "
                       "expected a north-up raster");
  }
  t.georef.geotransform = out_gt;

  const int w = read_from->GetRasterXSize(), h = read_from->GetRasterYSize();
  if (int64_t(w) * h > options.max_cells)
    throw InputError(
        fmt::format("{}: the prepared DEM would be {}x{} cells, more than {}; use --dem-max N",
                    path, w, h, options.max_cells));
  Image<float> z(w, h);
  GDALRasterBand* rb = read_from->GetRasterBand(1);
  if (rb->RasterIO(GF_Read, 0, 0, w, h, z.data(), w, h, GDT_Float32, 0, 0) != CE_None)
    throw InputError(path + ": could not read the heights (" + last_gdal_error() +
                     "); the file may be truncated or corrupt");

  // Gaps between mosaic tiles: nodata, and left out below however they lie.
  Image<uint8_t> covered(w, h, 1);
  // (Unwarped, the coverage may be coarser than the heights: read its whole extent into w x h.)
  if (coverage_from &&
      coverage_from->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, coverage_from->GetRasterXSize(),
                                                coverage_from->GetRasterYSize(), covered.data(), w,
                                                h, GDT_Byte, 0, 0) != CE_None)
    throw InternalError(path + ": could not read the tiles' coverage");

  // Nodata: the source's declared value (when not warped) and NaN (our warp's nodata).
  int has_nodata = 0;
  double nodata = rb->GetNoDataValue(&has_nodata);
  Image<uint8_t> valid(w, h, 1);
  int64_t n_valid = 0;
  const bool native_nodata = read_from == src.get() && has_nodata;
  const float nd = float(nodata);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float v = z(x, y);
      if (covered(x, y) == 0) {
        valid(x, y) = 0;
        continue;
      }
      bool is_nd = (native_nodata && (v == nd || (std::isnan(nd) && std::isnan(v)))) ||
                   (read_from != src.get() && std::isnan(v));
      if (is_nd) {
        valid(x, y) = 0;
        continue;
      }
      if (!std::isfinite(v))
        throw InputError(
            fmt::format("{}: height {} at cell ({}, {}) is not a number; declare "
                        "it as the raster's nodata value or fix the file",
                        path, v, x, y));
      double m = v * vertical_factor;
      if (std::abs(m) > kMaxAbsHeight)
        throw InputError(fmt::format(
            "{}: height {:g} m at cell ({}, {}) is outside +-{} m; if it marks missing data, "
            "declare it as the raster's nodata value",
            path, m, x, y, kMaxAbsHeight));
      z(x, y) = float(m);
      ++n_valid;
    }
  if (n_valid == 0) throw InputError(path + ": every cell of the DEM is nodata");
  if (n_valid < 9)
    throw InputError(
        fmt::format("{}: only {} cells of the DEM hold data; at least 9 (3x3) are "
                    "needed",
                    path, n_valid));
  if (!scanned) t.nodata_fraction = 1.0 - double(n_valid) / (double(w) * h);

  // Crop to the bounding box of valid cells, so nodata margins never enter the picture.
  int x0 = w, x1 = -1, y0 = h, y1 = -1;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (valid(x, y)) {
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
      zc(x, y) = z(x + x0, y + y0);
      vc(x, y) = valid(x + x0, y + y0);
    }
  t.georef.geotransform[0] += x0 * out_gt[1] + y0 * out_gt[2];
  t.georef.geotransform[3] += x0 * out_gt[4] + y0 * out_gt[5];
  t.state = classify_nodata(vc);
  // Not a void but a gap between tiles: outside, not filled in.
  for (int y = 0; y < ch; ++y)
    for (int x = 0; x < cw; ++x)
      if (covered(x + x0, y + y0) == 0) t.state(x, y) = CellState::outside;

  // Fill every nodata cell (voids and the excluded margin, whose heights only shape normals at
  // the edge) with GDAL's inverse-distance fill plus smoothing. Its cost grows with the search
  // distance, and only the margin's first few rings matter, so it searches kFillReach cells
  // unless a void holds a cell farther than that from data (then as far as it takes); margin
  // cells beyond the reach, never seen and never part of a normal, take the lowest height.
  bool any_missing =
      std::any_of(vc.pixels().begin(), vc.pixels().end(), [](uint8_t v) { return v == 0; });
  if (any_missing) {
    constexpr int kFillReach = 64;
    // Chessboard distance to the nearest valid cell, capped (two-pass chamfer).
    constexpr int kFar = kFillReach + 1;
    Image<uint8_t> dist(cw, ch, uint8_t(kFar));
    for (size_t i = 0; i < vc.size(); ++i)
      if (vc[i]) dist[i] = 0;
    auto relax = [&](int x, int y, int dx, int dy) {
      if (!dist.contains(x + dx, y + dy)) return;
      dist(x, y) = uint8_t(std::min<int>(dist(x, y), dist(x + dx, y + dy) + 1));
    };
    for (int y = 0; y < ch; ++y)
      for (int x = 0; x < cw; ++x)
        for (auto [dx, dy] : {std::pair{-1, -1}, {0, -1}, {1, -1}, {-1, 0}}) relax(x, y, dx, dy);
    for (int y = ch - 1; y >= 0; --y)
      for (int x = cw - 1; x >= 0; --x)
        for (auto [dx, dy] : {std::pair{1, 1}, {0, 1}, {-1, 1}, {1, 0}}) relax(x, y, dx, dy);
    bool deep_void = false;
    for (size_t i = 0; i < dist.size() && !deep_void; ++i)
      deep_void = dist[i] >= kFar && t.state[i] == CellState::filled;
    float lowest = std::numeric_limits<float>::infinity();
    for (size_t i = 0; i < zc.size(); ++i)
      if (vc[i]) lowest = std::min(lowest, zc[i]);

    GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
    DatasetPtr tmp(mem->Create("", cw, ch, 2, GDT_Float32, nullptr));
    PANOMAP_CHECK(tmp != nullptr);
    GDALRasterBand* hb = tmp->GetRasterBand(1);
    GDALRasterBand* mb = tmp->GetRasterBand(2);
    for (size_t i = 0; i < zc.size(); ++i)
      if (!vc[i]) zc[i] = 0;
    Image<float> maskf(cw, ch);
    for (size_t i = 0; i < vc.size(); ++i) maskf[i] = vc[i] ? 1.0f : 0.0f;
    PANOMAP_CHECK(hb->RasterIO(GF_Write, 0, 0, cw, ch, zc.data(), cw, ch, GDT_Float32, 0, 0) ==
                  CE_None);
    PANOMAP_CHECK(mb->RasterIO(GF_Write, 0, 0, cw, ch, maskf.data(), cw, ch, GDT_Float32, 0, 0) ==
                  CE_None);
    // Work rasters in memory: by default GDAL puts them as files in the current folder.
    char** fill_opts = CSLSetNameValue(nullptr, "TEMP_FILE_DRIVER", "MEM");
    const double reach = deep_void ? double(std::max(cw, ch)) : double(kFillReach);
    CPLErr err = GDALFillNodata(GDALRasterBand::ToHandle(hb), GDALRasterBand::ToHandle(mb), reach,
                                0, 2, fill_opts, nullptr, nullptr);
    CSLDestroy(fill_opts);
    PANOMAP_CHECK_MSG(err == CE_None, last_gdal_error());
    PANOMAP_CHECK(hb->RasterIO(GF_Read, 0, 0, cw, ch, zc.data(), cw, ch, GDT_Float32, 0, 0) ==
                  CE_None);
    if (!deep_void)
      for (size_t i = 0; i < zc.size(); ++i)
        if (dist[i] >= kFar) zc[i] = lowest;
  }
  t.height = std::move(zc);
  t.classes = Image<Class>(cw, ch, Class::none);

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
