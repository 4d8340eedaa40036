// DEM input (issue "Foundation"): any GDAL raster -> metric, north-up, void-free Terrain.
#include <gdal_alg.h>
#include <ogr_spatialref.h>
#include <spdlog/spdlog.h>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string_view>

#include "core/check.h"
#include "core/vec.h"
#include "terrain/dem_grid.h"
#include "terrain/gdal_util.h"
#include "terrain/nodata.h"
#include "terrain/terrain.h"

namespace panomap {

namespace {

constexpr double kMaxAbsHeight = 12000;  // metres; beyond this a value is not an elevation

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

// Values that mark missing data in common products when a file forgets to declare it.
constexpr double kSentinels[] = {
    -9999, -32767, -32768, 32767, -3.4028234663852886e38, 3.4028234663852886e38};

// What a row-by-row read of the source band found: its nodata share, the first value that
// cannot be a height, and how often each undeclared sentinel occurs (0 only along the edge).
struct SourceScan {
  int64_t missing = 0, cells = 0;
  std::optional<std::pair<int, int>> bad;  // the first cell that cannot be a height
  double bad_value = 0;
  std::array<int64_t, std::size(kSentinels)> sentinel{};
  int64_t zeros = 0, edge_zeros = 0, edge_cells = 0;
};

SourceScan scan_source(GDALRasterBand* band, const HeightScale& hs, const std::string& path) {
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  const int w = band->GetXSize(), h = band->GetYSize();
  std::vector<double> row(static_cast<size_t>(w), 0.0);
  SourceScan sc;
  sc.cells = int64_t(w) * h;
  for (int y = 0; y < h; ++y) {
    if (band->RasterIO(GF_Read, 0, y, w, 1, row.data(), w, 1, GDT_Float64, 0, 0) != CE_None)
      throw InputError(path + ": could not read the heights (" + last_gdal_error() +
                       "); the file may be truncated or corrupt");
    for (int x = 0; x < w; ++x) {
      const double v = row[size_t(x)];
      if (has_nodata && (v == nodata || (std::isnan(nodata) && std::isnan(v)))) {
        ++sc.missing;
        continue;
      }
      // Sentinels are looked for only where the file declares no nodata value.
      bool sentinel = false;
      if (!has_nodata) {
        const bool edge = x == 0 || y == 0 || x == w - 1 || y == h - 1;
        sc.edge_cells += edge;
        if (v == 0) {
          ++sc.zeros;
          sc.edge_zeros += edge;
        }
        for (size_t k = 0; k < std::size(kSentinels); ++k)
          if (float(v) == float(kSentinels[k])) {
            ++sc.sentinel[k];
            sentinel = true;
          }
      }
      if (!sentinel && !sc.bad && (!std::isfinite(v) || std::abs(hs.metres(v)) > kMaxAbsHeight)) {
        sc.bad = {x, y};
        sc.bad_value = v;
      }
    }
  }
  if (sc.missing == sc.cells) throw InputError(path + ": every cell of the DEM is nodata");
  return sc;
}

// An undeclared nodata value: the most frequent sentinel, or 0 when a constant block of it
// lines the raster's edge (a quarter of the edge and 1 % of the cells: padding, or a sea
// stored as 0, which the nodata rim then calls sea).
std::optional<double> undeclared_nodata(const SourceScan& sc) {
  size_t best = 0;
  for (size_t k = 1; k < std::size(kSentinels); ++k)
    if (sc.sentinel[k] > sc.sentinel[best]) best = k;
  if (sc.sentinel[best] > 0) return kSentinels[best];
  if (sc.edge_cells > 0 && sc.edge_zeros * 4 >= sc.edge_cells && sc.zeros * 100 >= sc.cells &&
      sc.zeros < sc.cells)
    return 0.0;
  return {};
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
    double gt[6];
    const OGRSpatialReference* srs = s.raster->GetSpatialRef();
    if (s.raster->GetGeoTransform(gt) == CE_None && srs && !srs->IsEmpty())
      s.coverage = footprint(s.raster.get());
  } else {
    Mosaic m = mosaic(paths, "DEM");
    s.raster = std::move(m.raster);
    s.coverage = std::move(m.coverage);
  }
  s.path =
      paths.size() == 1 ? paths[0] : fmt::format("{} (+{} more tiles)", paths[0], paths.size() - 1);
  return s;
}

// The heights in metres on the grid, with which cells hold data.
struct Heights {
  Image<float> z;
  Image<uint8_t> valid, covered;  // covered: 0 in gaps between tiles, 2 off the footprint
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

// Decides what each nodata region is (sea, void or frame) on the whole grid, then crops to the
// bounding box of the valid cells and the sea, so frame margins never enter the picture, and
// fills what is left.
void crop_and_fill(const Heights& hs, const std::array<double, 6>& gt, const DemOptions& options,
                   int min_side, std::optional<double> nodata_m, Terrain& t,
                   const std::string& path) {
  const int w = hs.z.width(), h = hs.z.height();
  const Image<CellState> state = classify_nodata(hs.valid, hs.covered, hs.z, options.sea, nodata_m);
  int x0 = w, x1 = -1, y0 = h, y1 = -1;
  int64_t n_sea = 0, n_void = 0, n_frame = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const CellState s = state(x, y);
      n_sea += s == CellState::sea;
      n_void += s == CellState::filled;
      n_frame += s == CellState::outside;
      if (s == CellState::valid || s == CellState::sea) {
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
    }
  const double cells = double(w) * double(h);
  t.sea_fraction = double(n_sea) / cells;
  t.void_fraction = double(n_void) / cells;
  t.frame_fraction = double(n_frame) / cells;
  const int cw = x1 - x0 + 1, ch = y1 - y0 + 1;
  if (cw < min_side || ch < min_side)
    throw InputError(fmt::format(
        "{}: the valid cells span only {}x{}; at least {} on each side are needed to paint "
        "a terrain",
        path, cw, ch, min_side));
  Image<float> zc(cw, ch);
  Image<uint8_t> vc(cw, ch);
  t.state = Image<CellState>(cw, ch);
  for (int y = 0; y < ch; ++y)
    for (int x = 0; x < cw; ++x) {
      zc(x, y) = hs.z(x + x0, y + y0);
      vc(x, y) = hs.valid(x + x0, y + y0);
      t.state(x, y) = state(x + x0, y + y0);
    }
  t.georef.geotransform = gt;
  t.georef.geotransform[0] += x0 * gt[1] + y0 * gt[2];
  t.georef.geotransform[3] += x0 * gt[4] + y0 * gt[5];
  fill_nodata(zc, vc, t.state, options.sea.level_m);
  t.height = std::move(zc);
  t.classes = Image<Class>(cw, ch, Class::none);
}

// Which value is nodata: --nodata over what the file declares; with neither, an undeclared
// sentinel, taken with one warning. Either way through an in-memory VRT (`keep` holds it): the
// file is never written. When `scanned`, the source's nodata share and the first value that
// cannot be a height are checked here, before any resampling mixes them in.
GDALDataset* settle_nodata(GDALDataset* src, const HeightScale& vertical, const DemOptions& options,
                           bool scanned, const std::string& path, Terrain& t, DatasetPtr& keep) {
  auto set_nodata = [&](double v, const char* origin) {
    t.nodata_value = fmt::format("{:g} ({})", v, origin);
    keep = with_nodata(src, v, path);
    src = keep.get();
  };
  int declared = 0;
  const double v = src->GetRasterBand(1)->GetNoDataValue(&declared);
  if (declared) t.nodata_value = fmt::format("{:g} (declared)", v);
  if (options.nodata) set_nodata(*options.nodata, "--nodata");
  if (!scanned) return src;
  SourceScan sc = scan_source(src->GetRasterBand(1), vertical, path);
  src->GetRasterBand(1)->GetNoDataValue(&declared);
  if (const auto sentinel = declared ? std::nullopt : undeclared_nodata(sc)) {
    spdlog::warn(
        "{}: the raster declares no nodata value and {} taken as nodata (give --nodata VALUE if "
        "another value marks missing data)",
        path,
        *sentinel == 0 ? fmt::format("a block of 0 lines its edge; 0 is")
                       : fmt::format("holds {:g}; it is", *sentinel));
    set_nodata(*sentinel, "undeclared sentinel");
    sc = scan_source(src->GetRasterBand(1), vertical, path);
  }
  if (sc.bad) check_height(sc.bad_value, vertical, path, sc.bad->first, sc.bad->second);
  t.nodata_fraction = double(sc.missing) / double(sc.cells);
  return src;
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
  const int min_side = std::max(3, options.min_side);
  if (t.source_width < min_side || t.source_height < min_side)
    throw InputError(fmt::format(
        "{}: the DEM is {}x{} cells; at least {} on each side are needed to paint a terrain", path,
        t.source_width, t.source_height, min_side));
  // More cells than a run holds (a mosaic of a whole range, up to 16 times as many: the Alps
  // at 30 m): read decimated, so its longer side keeps the grid within max_cells (issue 18).
  // GDAL reads the source block by block. Beyond that, or with a crop, --dem-max says how.
  constexpr int64_t kAutoDecimation = 16;
  if (source_cells > options.max_cells &&
      (source_cells > kAutoDecimation * options.max_cells || options.crop) && options.dem_max <= 0)
    throw InputError(fmt::format(
        "{}: the DEM is {}x{} cells, more than the {} this run allows; use --dem-max N to "
        "downsample or --crop to take part of it",
        path, t.source_width, t.source_height, options.max_cells));
  DemOptions opts = options;
  if (source_cells > options.max_cells && options.dem_max <= 0) {
    const double keep = std::sqrt(0.95 * double(options.max_cells) / double(source_cells));
    opts.dem_max = std::max(min_side, int(keep * std::max(t.source_width, t.source_height)));
    spdlog::info(
        "{}: the DEM is {}x{} cells, more than {}; read decimated to {} cells on its "
        "longer side (--dem-max N to choose)",
        path, t.source_width, t.source_height, options.max_cells, opts.dem_max);
  }
  double gt[6];
  const bool has_gt = src->GetGeoTransform(gt) == CE_None;
  const OGRSpatialReference* srs = src->GetSpatialRef();
  const bool georeferenced = has_gt && srs && !srs->IsEmpty();
  t.source_crs_name = crs_display_name(georeferenced ? srs : nullptr);
  if (georeferenced)
    t.source_crs_wkt = wkt_of(*srs);  // kept for what is written back in it (issue 42)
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
  DatasetPtr renodata;  // the source with its nodata value set, when it needed one
  const bool scanned = source_cells <= options.max_cells;
  src = settle_nodata(src, vertical, opts, scanned, path, t, renodata);

  const Grid grid = georeferenced ? metric_grid(src, in.coverage.get(), gt, srs, t, opts, path)
                                  : pixel_size_grid(src, in.coverage.get(), t, opts, path);
  const Heights hs = read_heights(grid, src, vertical, opts, path);
  if (!scanned) t.nodata_fraction = 1.0 - double(hs.n_valid) / double(hs.z.size());
  int has_nodata = 0;
  const double nodata = src->GetRasterBand(1)->GetNoDataValue(&has_nodata);
  const std::optional<double> nodata_m = has_nodata && std::isfinite(nodata)
                                             ? std::optional<double>(vertical.metres(nodata))
                                             : std::nullopt;
  crop_and_fill(hs, grid.gt, opts, min_side, nodata_m, t, path);
  double lo = 1e30, hi = -1e30;
  for (size_t i = 0; i < t.height.size(); ++i)
    if (t.state[i] != CellState::outside) {
      lo = std::min(lo, double(t.height[i]));
      hi = std::max(hi, double(t.height[i]));
    }
  t.min_height = lo;
  t.max_height = hi;
  if (t.nodata_fraction > 0)
    spdlog::info(
        "{}: {:.2f}% of the cells were nodata: sea {:.2f}%, voids filled {:.2f}%, frame left "
        "out {:.2f}%",
        path, 100 * t.nodata_fraction, 100 * t.sea_fraction, 100 * t.void_fraction,
        100 * t.frame_fraction);
  return t;
}

}  // namespace panomap
