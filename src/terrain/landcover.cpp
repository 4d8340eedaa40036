// Land cover (issue "Foundation"): any categorical raster on any grid and CRS, warped onto the
// DEM grid (the majority class where it is finer, else nearest neighbour), codes mapped
// through a legend's table.
#include <fmt/format.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/check.h"
#include "terrain/gdal_util.h"
#include "terrain/terrain.h"

namespace panomap {

namespace {

LandcoverTable nlcd() {
  LandcoverTable t;
  t.legend = Legend::nlcd;
  t.codes[11] = Class::water;
  t.codes[12] = Class::snow;
  t.codes[31] = Class::rock;
  t.codes[41] = Class::deciduous;
  t.codes[42] = Class::evergreen;
  t.codes[43] = Class::deciduous;  // mixed forest: painted as deciduous (its broadleaf part
                                   // is what sets it apart from pure evergreen stands)
  t.codes[52] = Class::shrub;      // shrub/scrub: the desert's dry open ground, not a meadow
  for (int c : {71, 81, 82, 90, 95}) t.codes[c] = Class::grass;
  for (int c : {21, 22, 23, 24})
    t.codes[c] = Class::grass;  // developed: open ground at map
                                // scale, painted as grass
  return t;
}

// ESA WorldCover (v100, v200). Its one tree class has no leaf type: evergreen, the forest
// Berann paints (Niehues users split it with landcover.codes or a leaf-type layer of their own).
LandcoverTable worldcover() {
  LandcoverTable t;
  t.legend = Legend::worldcover;
  t.codes[10] = Class::evergreen;  // tree cover
  t.codes[20] = Class::shrub;      // shrubland, with scattered trees
  t.cover[20] = 15;
  t.codes[30] = Class::grass;      // grassland
  t.codes[40] = Class::grass;      // cropland
  t.codes[50] = Class::grass;      // built-up: open ground at map scale, as NLCD's developed
  t.codes[60] = Class::rock;       // bare / sparse vegetation
  t.codes[70] = Class::snow;       // snow and ice
  t.codes[80] = Class::water;      // permanent water bodies
  t.codes[90] = Class::grass;      // herbaceous wetland
  t.codes[95] = Class::evergreen;  // mangroves
  t.codes[100] = Class::alpine;    // moss and lichen: tundra, open ground above the trees
  return t;
}

// CORINE Land Cover, its 44 level-3 classes: the raster products' grid codes 1-44 and the
// level-3 codes (111-523) of its vector products, which do not overlap.
LandcoverTable corine() {
  LandcoverTable t;
  t.legend = Legend::corine;
  // Artificial surfaces are open ground at map scale, as NLCD's developed, and mines are rock.
  // Orchards and agro-forestry are broadleaf trees, olive groves the dry scrub they look like
  // from above. Mixed forest is deciduous, as NLCD 43. Moors, heath, maquis, transitional scrub
  // and sands are shrub; bare rock and scree are rock; wetlands are grass.
  for (int c : {111, 112, 121, 122, 123, 124, 132, 133, 141, 142, 211, 212, 213,
                221, 231, 241, 242, 243, 321, 334, 411, 412, 421, 422, 423})
    t.codes[c] = Class::grass;
  for (int c : {222, 244, 311, 313}) t.codes[c] = Class::deciduous;
  t.codes[312] = Class::evergreen;
  for (int c : {223, 322, 323, 324, 331}) t.codes[c] = Class::shrub;
  for (int c : {131, 332, 333}) t.codes[c] = Class::rock;
  t.codes[335] = Class::snow;
  for (int c : {511, 512, 521, 522, 523}) t.codes[c] = Class::water;
  // The raster's grid code is the class's place in the level-3 codes' order, 1 to 44.
  std::vector<int> level3;
  for (const auto& kv : t.codes) level3.push_back(kv.first);
  PANOMAP_CHECK_EQ(level3.size(), size_t(44));
  for (size_t i = 0; i < level3.size(); ++i) t.codes[int(i) + 1] = t.codes.at(level3[i]);
  // Transitional woodland-shrub: scrub with scattered young trees.
  const auto at324 = std::find(level3.begin(), level3.end(), 324);
  t.cover[324] = t.cover[int(at324 - level3.begin()) + 1] = 30;
  return t;
}

}  // namespace

LandcoverTable legend_table(Legend legend) {
  switch (legend) {
    case Legend::nlcd:
      return nlcd();
    case Legend::worldcover:
      return worldcover();
    case Legend::corine:
      return corine();
    case Legend::none:
      break;
  }
  LandcoverTable t;
  t.legend = Legend::none;
  return t;
}

LandcoverTable nlcd_table() {
  return legend_table(Legend::nlcd);
}

namespace {
// How a scene names each legend: the one list for landcover.legend and for messages.
constexpr std::pair<const char*, Legend> kLegendNames[] = {{"nlcd", Legend::nlcd},
                                                           {"worldcover", Legend::worldcover},
                                                           {"corine", Legend::corine},
                                                           {"none", Legend::none}};
}  // namespace

const char* legend_name(Legend legend) {
  for (const auto& [name, l] : kLegendNames)
    if (l == legend) return name;
  return "none";
}

std::optional<Legend> matching_legend(const std::map<int, int64_t>& codes, Legend current) {
  auto has_all = [&](Legend l) {
    const LandcoverTable t = legend_table(l);
    for (const auto& kv : codes)
      if (!t.codes.count(kv.first)) return false;
    return true;
  };
  if (codes.empty() || (current != Legend::none && has_all(current))) return std::nullopt;
  std::optional<Legend> found;
  for (Legend l : {Legend::nlcd, Legend::worldcover, Legend::corine}) {
    if (l == current || !has_all(l)) continue;
    if (found) return std::nullopt;  // more than one fits: no guess
    found = l;
  }
  return found;
}

namespace {

// How many of the land cover's pixels span one DEM cell, the fewer of across and down, at the
// DEM's centre (0 where it cannot be told).
double pixels_per_cell(GDALDataset* src, const Terrain& terrain) {
  OGRSpatialReference dem, lc(*src->GetSpatialRef());
  if (dem.importFromWkt(terrain.georef.crs_wkt.c_str()) != OGRERR_NONE) return 0;
  dem.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  lc.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&dem, &lc));
  double sgt[6];
  if (!ct || src->GetGeoTransform(sgt) != CE_None) return 0;
  const auto& g = terrain.georef.geotransform;
  const double cx = g[0] + g[1] * terrain.height.width() / 2.0;
  const double cy = g[3] + g[5] * terrain.height.height() / 2.0;
  double x[3] = {cx, cx + g[1], cx}, y[3] = {cy, cy, cy + g[5]};
  if (!ct->Transform(3, x, y)) return 0;
  const double across = std::hypot(x[1] - x[0], y[1] - y[0]) / std::hypot(sgt[1], sgt[4]);
  const double down = std::hypot(x[2] - x[0], y[2] - y[0]) / std::hypot(sgt[2], sgt[5]);
  return std::min(across, down);
}

// The land cover's codes on the DEM's grid (-1 where it has none) from any CRS: each cell the
// class most of its land cover is (GDAL's mode) where the land cover is twice as fine or more,
// a WorldCover at 10 m on a 90 m DEM, so one stray pixel under a cell's centre does not decide
// it; nearest neighbour otherwise, where a mode of one to four pixels would break its ties
// towards the lowest code. For a DEM with no georeference, a raster of exactly its size.
Image<int32_t> codes_on_grid(GDALDataset* src, const Terrain& terrain, const std::string& path) {
  const int w = terrain.height.width(), h = terrain.height.height();
  Image<int32_t> codes(w, h, -1);
  if (!terrain.georef.has_crs) {
    // A plain heightmap: the land cover must be on the same grid.
    if (src->GetRasterXSize() != terrain.source_width ||
        src->GetRasterYSize() != terrain.source_height || w != terrain.source_width)
      throw InputError(fmt::format(
          "{}: the DEM has no georeference, so the land cover must have its exact size {}x{} "
          "(it is {}x{})",
          path, terrain.source_width, terrain.source_height, src->GetRasterXSize(),
          src->GetRasterYSize()));
    if (src->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, w, h, codes.data(), w, h, GDT_Int32, 0, 0) !=
        CE_None)
      throw InputError(path + ": could not read the land cover (" + last_gdal_error() + ")");
  } else {
    double gt[6];
    if (src->GetGeoTransform(gt) != CE_None || !src->GetSpatialRef())
      throw InputError(path +
                       ": the land cover has no georeference; it needs a CRS and a "
                       "geotransform to be placed on the DEM");
    const std::vector<std::string> args =
        onto_grid_args(terrain, "Int32", pixels_per_cell(src, terrain) >= 2 ? "mode" : "near");
    DatasetPtr warped;
    try {
      warped = warp_to_memory(src, args, path);
    } catch (const InputError&) {
      throw InputError(path +
                       ": the land cover does not overlap the DEM (it could not be "
                       "placed on the DEM's grid); expected a land cover of the same area");
    }
    if (warped->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, w, h, codes.data(), w, h, GDT_Int32, 0,
                                           0) != CE_None)
      throw InputError(path + ": could not read the land cover (" + last_gdal_error() + ")");
  }
  return codes;
}

// The raster with every value above 100 (or below 0) as nodata, in a VRT over it: what a
// canopy cover in percent marks as no data (NLCD's 254 and 255).
DatasetPtr percent_only(GDALDataset* src, const std::string& path) {
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  const int w = src->GetRasterXSize(), h = src->GetRasterYSize();
  DatasetPtr out(mem->Create("", w, h, 1, GDT_Float32, nullptr));
  double gt[6];
  src->GetGeoTransform(gt);
  out->SetGeoTransform(gt);
  out->SetSpatialRef(src->GetSpatialRef());
  std::vector<float> v(size_t(w) * size_t(h));
  if (src->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, w, h, v.data(), w, h, GDT_Float32, 0, 0) !=
      CE_None)
    throw InputError(path + ": could not read the tree cover (" + last_gdal_error() + ")");
  int has = 0;
  const double nd = src->GetRasterBand(1)->GetNoDataValue(&has);
  for (float& x : v)
    if (!(x >= 0 && x <= 100) || (has && x == float(nd))) x = -1;
  out->GetRasterBand(1)->SetNoDataValue(-1);
  if (out->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, w, h, v.data(), w, h, GDT_Float32, 0, 0) !=
      CE_None)
    throw InternalError(path + ": the tree cover could not be copied (" + last_gdal_error() + ")");
  return out;
}

}  // namespace

LandcoverResult load_landcover(const std::string& path, const Terrain& terrain,
                               const LandcoverTable& table) {
  DatasetPtr src = open_raster(path, "land cover");
  const int w = terrain.height.width(), h = terrain.height.height();
  LandcoverResult r;
  r.classes = Image<Class>(w, h, Class::none);
  const Image<int32_t> codes = codes_on_grid(src.get(), terrain, path);
  int64_t covered = 0, cells = 0;
  std::vector<int64_t> small(1024, 0);  // cells of each code below 1024, without a map lookup
  for (size_t i = 0; i < codes.size(); ++i) {
    if (terrain.state[i] == CellState::outside) continue;
    ++cells;
    int c = codes[i];
    if (c < 0) continue;
    ++covered;
    if (c < int(small.size()))
      ++small[size_t(c)];
    else
      ++r.codes[c];
    auto it = table.codes.find(c);
    if (it != table.codes.end()) {
      r.classes[i] = it->second;
    } else {
      r.classes[i] = table.default_class.value_or(Class::none);
    }
    if (auto cv = table.cover.find(c); cv != table.cover.end()) {
      if (r.tree_cover.empty()) r.tree_cover = Image<uint8_t>(w, h, 255);
      r.tree_cover[i] = uint8_t(cv->second);
    }
  }
  for (size_t c = 0; c < small.size(); ++c)
    if (small[c]) r.codes[int(c)] = small[c];
  for (const auto& [code, cells_of] : r.codes)
    if (!table.codes.count(code)) r.unknown[code] = cells_of;
  r.coverage = cells ? double(covered) / double(cells) : 0;
  if (covered == 0)
    throw InputError(path +
                     ": the land cover does not overlap the DEM; expected a land cover "
                     "of the same area");
  return r;
}

// gdalwarp's arguments that put a raster onto the terrain's grid in memory, as `type`, by
// `resampling`, -1 where it has no data.
std::vector<std::string> onto_grid_args(const Terrain& terrain, const char* type,
                                        const char* resampling) {
  const auto& g = terrain.georef.geotransform;
  const int w = terrain.height.width(), h = terrain.height.height();
  return {"-of",
          "MEM",
          "-ot",
          type,
          "-r",
          resampling,
          "-dstnodata",
          "-1",
          "-wo",
          "INIT_DEST=NO_DATA",
          "-t_srs",
          terrain.georef.crs_wkt,
          "-te",
          fmt::format("{:.10g}", g[0]),
          fmt::format("{:.10g}", g[3] + g[5] * h),
          fmt::format("{:.10g}", g[0] + g[1] * w),
          fmt::format("{:.10g}", g[3]),
          "-ts",
          std::to_string(w),
          std::to_string(h)};
}

Image<uint8_t> load_tree_cover(const std::string& path, const Terrain& terrain) {
  DatasetPtr src = open_raster(path, "tree cover");
  if (!terrain.georef.has_crs)
    throw InputError(path + ": the DEM has no georeference, so a tree cover cannot be placed");
  double gt[6];
  if (src->GetGeoTransform(gt) != CE_None || !src->GetSpatialRef())
    throw InputError(path + ": the tree cover has no georeference; it needs a CRS");
  const int w = terrain.height.width(), h = terrain.height.height();
  // Values above 100 (NLCD's 254 and 255) are no data; the rest averaged over each cell.
  DatasetPtr pct = percent_only(src.get(), path);
  const std::vector<std::string> args = onto_grid_args(terrain, "Float32", "average");
  DatasetPtr warped;
  try {
    warped = warp_to_memory(pct.get(), args, path);
  } catch (const InputError&) {
    throw InputError(path + ": the tree cover does not overlap the DEM");
  }
  std::vector<float> v(size_t(w) * size_t(h));
  if (warped->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, w, h, v.data(), w, h, GDT_Float32, 0, 0) !=
      CE_None)
    throw InputError(path + ": could not read the tree cover (" + last_gdal_error() + ")");
  Image<uint8_t> cover(w, h, 100);
  int64_t known = 0;
  for (size_t i = 0; i < v.size(); ++i)
    if (v[i] >= 0 && terrain.state[i] != CellState::outside) {
      cover[i] = uint8_t(std::lround(std::clamp(v[i], 0.0f, 100.0f)));
      ++known;
    }
  if (known == 0)
    throw InputError(path +
                     ": the tree cover has no percentages (0-100) over the DEM; expected a "
                     "canopy-cover raster of the same area");
  return cover;
}

void extend_landcover(Image<Class>& classes, const Image<CellState>& state, int max_cells) {
  const int w = classes.width(), h = classes.height();
  std::vector<uint32_t> frontier, next;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (classes(x, y) != Class::none) frontier.push_back(uint32_t(classes.index(x, y)));
  for (int ring = 0; ring < max_cells && !frontier.empty(); ++ring) {
    next.clear();
    // Claims within a ring go in frontier order, so the result is deterministic.
    for (uint32_t i : frontier) {
      const int x = int(i % uint32_t(w)), y = int(i / uint32_t(w));
      const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
      for (int k = 0; k < 4; ++k) {
        if (!classes.contains(nx[k], ny[k])) continue;
        const size_t j = classes.index(nx[k], ny[k]);
        if (classes[j] != Class::none || state[j] == CellState::outside) continue;
        classes[j] = classes[i];
        next.push_back(uint32_t(j));
      }
    }
    frontier.swap(next);
  }
}

void declare_keys(Keys& keys, LandcoverTable& o) {
  // land cover
  std::vector<std::pair<std::string, Legend>> legends;
  for (const auto& [name, l] : kLegendNames) legends.emplace_back(name, l);
  keys.choice("landcover.legend", o.legend, legends, "4.1",
              "the land cover's product, whose codes map to classes; landcover.codes amend it "
              "(none: only landcover.codes)");
  std::vector<std::pair<std::string, std::optional<Class>>> classes = {{"auto", std::nullopt}};
  for (int k = 1; k < kClassCount; ++k)
    classes.emplace_back(std::string(kClassNames[size_t(k)]), Class(k));
  keys.choice("landcover.default", o.default_class, classes, "4.1",
              "class for land-cover codes not in landcover.codes (auto = classifier)");
  keys.text("landcover.field", o.field, "4.1",
            "a vector land cover's field that names each polygon's class (its values mapped "
            "by landcover.codes, text or numbers, or class names); empty: OpenStreetMap tags "
            "or a glacier inventory");
}

}  // namespace panomap
