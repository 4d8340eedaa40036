// Land cover from vector data (issue 40): OGR polygons in any CRS burnt onto the DEM grid with
// GDAL's rasteriser. OpenStreetMap (its tags), a glacier inventory (every outline is ice) or
// any layer with a class field (landcover.field, mapped through landcover.codes).
#include <fmt/format.h>
#include <gdal_alg.h>
#include <gdal_priv.h>
#include <ogr_geometry.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "terrain/gdal_util.h"
#include "terrain/terrain.h"

namespace panomap {
namespace {

// What a layer's features say, and how it is read.
enum class VectorKind { osm_tags, glaciers, field };

// An OSM hstore ("key"=>"value","key2"=>"value2") as a lookup of one key.
std::string hstore_value(const std::string& tags, const std::string& key) {
  const std::string k = "\"" + key + "\"=>\"";
  const size_t at = tags.find(k);
  if (at == std::string::npos) return {};
  const size_t from = at + k.size(), to = tags.find('"', from);
  return to == std::string::npos ? std::string() : tags.substr(from, to - from);
}

std::string field_text(OGRFeature& f, const char* name) {
  const int i = f.GetFieldIndex(name);
  return i >= 0 && f.IsFieldSetAndNotNull(i) ? std::string(f.GetFieldAsString(i)) : std::string();
}

// The class OpenStreetMap's tags give an area, or none: forests by leaf_type (unknown ones as
// the evergreen Berann paints), water of every kind, glaciers, rock and scree, scrub and
// heath, grass, farmland and built-up land (open ground at map scale).
Class osm_class(OGRFeature& f) {
  const std::string natural = field_text(f, "natural"), landuse = field_text(f, "landuse");
  std::string other = field_text(f, "other_tags");
  auto tag = [&](const char* key) {
    const std::string direct = field_text(f, key);
    return direct.empty() ? hstore_value(other, key) : direct;
  };
  if (natural == "water" || landuse == "reservoir" || landuse == "basin" || !tag("water").empty() ||
      tag("waterway") == "riverbank")
    return Class::water;
  if (natural == "glacier") return Class::snow;
  if (natural == "wood" || landuse == "forest") {
    const std::string leaf = tag("leaf_type");
    return leaf == "broadleaved" || leaf == "mixed" ? Class::deciduous : Class::evergreen;
  }
  if (natural == "bare_rock" || natural == "scree" || natural == "shingle" || natural == "cliff")
    return Class::rock;
  if (natural == "scrub" || natural == "heath" || natural == "sand" || natural == "beach")
    return Class::shrub;
  if (landuse == "orchard" || landuse == "vineyard") return Class::deciduous;
  if (natural == "grassland" || natural == "wetland" || natural == "fell" || natural == "tundra")
    return natural == "fell" || natural == "tundra" ? Class::alpine : Class::grass;
  for (const char* open : {"meadow", "grass", "farmland", "farmyard", "residential", "commercial",
                           "industrial", "retail", "allotments", "cemetery", "recreation_ground",
                           "village_green", "greenfield", "brownfield"})
    if (landuse == open) return Class::grass;
  return Class::none;
}

// A class field's value: a whole number through the legend's codes, a text through the
// scene's text codes, or a class name itself.
std::optional<Class> field_class(const std::string& value, const LandcoverTable& table) {
  char* end = nullptr;
  const long code = std::strtol(value.c_str(), &end, 10);
  if (!value.empty() && end && *end == '\0') {
    if (auto it = table.codes.find(int(code)); it != table.codes.end()) return it->second;
  } else if (auto it = table.names.find(value); it != table.names.end()) {
    return it->second;
  } else if (auto c = class_from_name(value)) {
    return c;
  }
  return table.default_class;
}

bool is_polygon_layer(OGRLayer& l) {
  const OGRwkbGeometryType t = wkbFlatten(l.GetGeomType());
  return t == wkbPolygon || t == wkbMultiPolygon || t == wkbCurvePolygon || t == wkbMultiSurface ||
         t == wkbUnknown;
}

bool has_field(OGRLayer& l, const char* name) {
  return l.GetLayerDefn()->GetFieldIndex(name) >= 0;
}

std::string field_names(OGRLayer& l) {
  std::string s;
  for (int i = 0; i < l.GetLayerDefn()->GetFieldCount(); ++i)
    s += (i ? ", " : "") + std::string(l.GetLayerDefn()->GetFieldDefn(i)->GetNameRef());
  return s.empty() ? "none" : s;
}

// How a layer is read: by landcover.field where it has that field, else by its OpenStreetMap
// tags, else as a glacier inventory; a layer that is none of these is an InputError.
VectorKind kind_of(GDALDataset& ds, OGRLayer& l, const LandcoverTable& table,
                   const std::string& path) {
  if (!table.field.empty() && has_field(l, table.field.c_str())) return VectorKind::field;
  const std::string driver = ds.GetDriver() ? ds.GetDriver()->GetDescription() : "";
  if (driver == "OSM" || has_field(l, "natural") || has_field(l, "landuse"))
    return VectorKind::osm_tags;
  if (has_field(l, "RGIId") || has_field(l, "glac_id") || has_field(l, "GLIMSId"))
    return VectorKind::glaciers;
  if (!table.field.empty())
    throw InputError(
        fmt::format("{}: landcover.field '{}' is not a field of layer '{}'; its fields are {}",
                    path, table.field, l.GetName(), field_names(l)));
  throw InputError(fmt::format(
      "{}: layer '{}' has no OpenStreetMap tags and is no glacier inventory; set "
      "landcover.field to the field that names each polygon's class (its fields are {})",
      path, l.GetName(), field_names(l)));
}

const char* legend_of(VectorKind k) {
  return k == VectorKind::osm_tags ? "osm" : k == VectorKind::glaciers ? "glaciers" : "field";
}

// One polygon to burn: its class and its area (larger ones first, so nested smaller ones, a
// lake in a forest, are burnt over them), in the DEM's CRS.
struct Burn {
  std::unique_ptr<OGRGeometry> geom;
  Class cls;
  double area;
  size_t order;
};

// The DEM grid's extent in its CRS: [minx, miny, maxx, maxy].
std::array<double, 4> grid_extent(const Terrain& t) {
  const auto& g = t.georef.geotransform;
  const double x0 = g[0], x1 = g[0] + g[1] * t.height.width();
  const double y0 = g[3], y1 = g[3] + g[5] * t.height.height();
  return {std::min(x0, x1), std::min(y0, y1), std::max(x0, x1), std::max(y0, y1)};
}

// The polygons of one layer that reach the grid, in the DEM's CRS, with their classes.
void collect(OGRLayer& l, VectorKind kind, const LandcoverTable& table, const Terrain& t,
             const std::string& path, std::vector<Burn>& out, int64_t& polygons) {
  OGRSpatialReference dem;
  dem.importFromWkt(t.georef.crs_wkt.c_str());
  dem.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  const OGRSpatialReference* src = l.GetSpatialRef();
  std::unique_ptr<OGRCoordinateTransformation> ct;
  if (src && !src->IsSame(&dem)) {
    OGRSpatialReference s(*src);
    s.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    ct.reset(OGRCreateCoordinateTransformation(&s, &dem));
    if (!ct)
      throw InputError(fmt::format("{}: its CRS cannot be transformed to the DEM's ({})", path,
                                   last_gdal_error()));
  }
  const auto e = grid_extent(t);
  OGREnvelope grid;
  grid.MinX = e[0], grid.MinY = e[1], grid.MaxX = e[2], grid.MaxY = e[3];
  l.ResetReading();
  for (auto& f : l) {
    OGRGeometry* g0 = f->GetGeometryRef();
    if (!g0) continue;
    const OGRwkbGeometryType gt = wkbFlatten(g0->getGeometryType());
    if (gt != wkbPolygon && gt != wkbMultiPolygon && gt != wkbCurvePolygon && gt != wkbMultiSurface)
      continue;
    ++polygons;
    Class cls = Class::none;
    if (kind == VectorKind::glaciers) {
      cls = Class::snow;
    } else if (kind == VectorKind::osm_tags) {
      cls = osm_class(*f);
    } else {
      const std::string v = field_text(*f, table.field.c_str());
      const std::optional<Class> c = field_class(v, table);
      if (!c)
        throw InputError(fmt::format(
            "{}: landcover.field '{}' value '{}' has no class; map it in [landcover.codes] "
            "(\"{}\" = one of {})",
            path, table.field, v, v, class_name_list()));
      cls = *c;
    }
    if (cls == Class::none) continue;
    std::unique_ptr<OGRGeometry> g(g0->clone());
    if (ct && g->transform(ct.get()) != OGRERR_NONE) continue;
    OGREnvelope env;
    g->getEnvelope(&env);
    if (!env.Intersects(grid)) continue;
    // OGR_G_Area measures polygons and multipolygons alike (a multipolygon is no OGRSurface).
    const double area = OGR_G_Area(OGRGeometry::ToHandle(g.get()));
    out.push_back({std::move(g), cls, area, out.size()});
  }
}

// The cells within the envelope of an inventory's outlines that reach the grid: where the
// inventory was surveyed.
Image<uint8_t> inventory_extent(const std::vector<Burn>& burns, const Terrain& t) {
  OGREnvelope all;
  for (const Burn& b : burns) {
    OGREnvelope e;
    b.geom->getEnvelope(&e);
    all.Merge(e);
  }
  const auto& g = t.georef.geotransform;
  const int w = t.height.width(), h = t.height.height();
  Image<uint8_t> known(w, h, 0);
  const int x0 = std::max(0, int(std::floor((all.MinX - g[0]) / g[1])));
  const int x1 = std::min(w - 1, int(std::ceil((all.MaxX - g[0]) / g[1])));
  const int y0 = std::max(0, int(std::floor((all.MaxY - g[3]) / g[5])));
  const int y1 = std::min(h - 1, int(std::ceil((all.MinY - g[3]) / g[5])));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) known(x, y) = 1;
  return known;
}

}  // namespace

bool is_vector_source(const std::string& path) {
  GDALDataset* ds = static_cast<GDALDataset*>(
      GDALOpenEx(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
  if (!ds) return false;
  const bool vector = ds->GetLayerCount() > 0 && ds->GetRasterCount() == 0;
  GDALClose(ds);
  return vector;
}

LandcoverResult load_vector_landcover(const std::string& path, const Terrain& t,
                                      const LandcoverTable& table) {
  gdal_init();
  if (!t.georef.has_crs)
    throw InputError(path + ": the DEM has no CRS, so vector land cover cannot be placed on it");
  std::unique_ptr<GDALDataset> ds(static_cast<GDALDataset*>(
      GDALOpenEx(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
  if (!ds) throw InputError(path + ": not a vector file GDAL can read (" + last_gdal_error() + ")");
  std::vector<Burn> burns;
  int64_t polygons = 0;
  std::string legend;
  for (OGRLayer* l : ds->GetLayers()) {
    // The OSM driver's areas are its multipolygons layer; its points and lines are not land.
    if (std::string(ds->GetDriver()->GetDescription()) == "OSM" &&
        std::string(l->GetName()) != "multipolygons")
      continue;
    if (!is_polygon_layer(*l)) continue;
    const VectorKind kind = kind_of(*ds, *l, table, path);
    legend = kind == VectorKind::field ? "field:" + table.field : legend_of(kind);
    collect(*l, kind, table, t, path, burns, polygons);
  }
  if (polygons == 0)
    throw InputError(path +
                     ": holds no polygons (only points or lines); expected land-cover areas "
                     "(OpenStreetMap, a glacier inventory, or polygons with a class field)");
  if (burns.empty())
    throw InputError(fmt::format(
        "{}: none of its {} polygons with a class overlaps the DEM; expected land cover of the "
        "same area",
        path, polygons));
  std::stable_sort(burns.begin(), burns.end(),
                   [](const Burn& a, const Burn& b) { return a.area > b.area; });
  const int w = t.height.width(), h = t.height.height();
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  std::unique_ptr<GDALDataset> grid(mem->Create("", w, h, 1, GDT_Byte, nullptr));
  double gt[6];
  std::copy(t.georef.geotransform.begin(), t.georef.geotransform.end(), gt);
  grid->SetGeoTransform(gt);
  grid->SetProjection(t.georef.crs_wkt.c_str());
  std::vector<OGRGeometryH> geoms;
  std::vector<double> values;
  for (const Burn& b : burns) {
    geoms.push_back(OGRGeometry::ToHandle(b.geom.get()));
    values.push_back(double(int(b.cls)));
  }
  int band = 1;
  // A cell takes a polygon's class when its centre lies inside it (GDAL's default, not
  // ALL_TOUCHED): a 90 m cell half in a lake is not a lake.
  if (GDALRasterizeGeometries(grid.get(), 1, &band, int(geoms.size()), geoms.data(), nullptr,
                              nullptr, values.data(), nullptr, nullptr, nullptr) != CE_None)
    throw InputError(path + ": could not rasterise its polygons (" + last_gdal_error() + ")");
  LandcoverResult r;
  r.classes = Image<Class>(w, h, Class::none);
  if (grid->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, w, h, r.classes.data(), w, h, GDT_Byte, 0,
                                       0) != CE_None)
    throw InputError(path + ": could not read the rasterised land cover");
  int64_t covered = 0, cells = 0;
  for (size_t i = 0; i < r.classes.size(); ++i) {
    if (t.state[i] == CellState::outside) {
      r.classes[i] = Class::none;
      continue;
    }
    ++cells;
    covered += r.classes[i] != Class::none;
  }
  if (covered == 0)
    throw InputError(fmt::format(
        "{}: none of its polygons covers a cell of the DEM (the {} that reach its extent "
        "miss every cell centre); expected land cover of the same area",
        path, burns.size()));
  r.coverage = cells ? double(covered) / double(cells) : 0;
  r.legend = legend;
  if (legend == "glaciers") r.glaciers_known = inventory_extent(burns, t);
  return r;
}

}  // namespace panomap
