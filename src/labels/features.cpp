#include "labels/features.h"

#include <cpl_vsi.h>
#include <fmt/format.h>
#include <ogr_api.h>
#include <ogr_geometry.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/check.h"
#include "core/fs.h"
#include "terrain/gdal_util.h"

namespace panomap {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The fields of one feature, by lower-case name, with an OSM `tags` object (as some
// exports nest the tags) merged under them.
std::map<std::string, std::string> feature_fields(OGRFeature& f) {
  std::map<std::string, std::string> out;
  for (int i = 0; i < f.GetFieldCount(); ++i) {
    if (!f.IsFieldSetAndNotNull(i)) continue;
    out[lower(f.GetFieldDefnRef(i)->GetNameRef())] = f.GetFieldAsString(i);
  }
  if (auto it = out.find("tags"); it != out.end()) {
    const nlohmann::json tags = nlohmann::json::parse(it->second, nullptr, false);
    if (tags.is_object())
      for (auto& [k, v] : tags.items())
        if (v.is_string()) out.emplace(lower(k), v.get<std::string>());
  }
  // OGR's OSM driver keeps the tags it has no column for as hstore text: "k"=>"v","k2"=>"v2".
  if (auto it = out.find("other_tags"); it != out.end()) {
    const std::string h = it->second;
    size_t i = 0;
    auto quoted = [&](std::string& into) {
      if ((i = h.find('"', i)) == std::string::npos) return false;
      into.clear();
      for (++i; i < h.size() && h[i] != '"'; ++i)
        into += h[i] == '\\' && i + 1 < h.size() ? h[++i] : h[i];
      return i++ < h.size();
    };
    for (std::string k, v; quoted(k) && quoted(v);) out.emplace(lower(k), v);
  }
  return out;
}

// Whether the feature comes from OpenStreetMap (an Overpass or osmtogeojson export, or OGR's
// OSM driver): there a feature with no tag we name (a road, a shop) is left out.
bool from_osm(const std::map<std::string, std::string>& fields) {
  return fields.count("osm_id") || fields.count("@id") || fields.count("other_tags") ||
         fields.count("tags") || fields.count("osm_type");
}

std::string field(const std::map<std::string, std::string>& fields, const std::string& key) {
  auto it = fields.find(key);
  return it == fields.end() ? std::string() : it->second;
}

// The kind a `kind` field names, with the words OSM and gazetteers use for it.
std::optional<LabelKind> kind_word(const std::string& word) {
  const std::string w = lower(word);
  if (auto k = label_kind_from_name(w)) return k;
  if (w == "summit" || w == "mountain" || w == "hill") return LabelKind::peak;
  if (w == "saddle" || w == "col") return LabelKind::pass;
  if (w == "water" || w == "reservoir" || w == "pond") return LabelKind::lake;
  if (w == "stream" || w == "creek") return LabelKind::river;
  if (w == "city" || w == "village" || w == "hamlet" || w == "locality" || w == "suburb")
    return LabelKind::town;
  return std::nullopt;
}

// The kind from the OSM tags (natural=peak|volcano|water, mountain_pass=yes, place=*).
std::optional<LabelKind> osm_kind(const std::map<std::string, std::string>& fields) {
  const std::string natural = field(fields, "natural");
  if (natural == "peak" || natural == "hill") return LabelKind::peak;
  if (natural == "volcano") return LabelKind::volcano;
  if (natural == "saddle" || field(fields, "mountain_pass") == "yes") return LabelKind::pass;
  if (natural == "water" || !field(fields, "water").empty()) return LabelKind::lake;
  if (const std::string w = field(fields, "waterway"); w == "river" || w == "stream")
    return LabelKind::river;
  if (!field(fields, "place").empty()) return LabelKind::town;
  return std::nullopt;
}

// A representative point of a geometry in its own CRS: the point, the middle of the longest
// line, a point on the largest polygon's surface.
std::optional<OGRPoint> representative_point(const OGRGeometry& g) {
  switch (wkbFlatten(g.getGeometryType())) {
    case wkbPoint:
      return *g.toPoint();
    case wkbMultiPoint:
      if (g.toMultiPoint()->getNumGeometries() > 0) return *g.toMultiPoint()->getGeometryRef(0);
      return std::nullopt;
    case wkbLineString:
    case wkbMultiLineString: {
      const OGRLineString* longest = nullptr;
      if (wkbFlatten(g.getGeometryType()) == wkbLineString) {
        longest = g.toLineString();
      } else {
        for (const OGRLineString* l : *g.toMultiLineString())
          if (!longest || l->get_Length() > longest->get_Length()) longest = l;
      }
      if (!longest || longest->getNumPoints() == 0) return std::nullopt;
      OGRPoint mid;
      longest->Value(longest->get_Length() / 2, &mid);
      return mid;
    }
    default: {
      if (g.IsEmpty()) return std::nullopt;
      OGRGeometryH h = OGR_G_PointOnSurface(OGRGeometry::ToHandle(const_cast<OGRGeometry*>(&g)));
      if (h) {
        const OGRPoint p = *OGRGeometry::FromHandle(h)->toPoint();
        OGR_G_DestroyGeometry(h);
        return p;
      }
      OGRPoint p;
      if (g.Centroid(&p) == OGRERR_NONE) return p;
      return std::nullopt;
    }
  }
}

using TransformPtr = std::unique_ptr<OGRCoordinateTransformation>;

// The file's CRS to the grid's, with lon/lat in that order whatever the CRS's axis order.
TransformPtr to_grid(const OGRSpatialReference* layer_srs, bool is_csv, const Georef& georef,
                     const std::string& path) {
  OGRSpatialReference from, to;
  if (layer_srs) {
    from = *layer_srs;
  } else if (is_csv) {
    from.SetWellKnownGeogCS("WGS84");  // lon/lat columns
  } else {
    throw InputError(path +
                     ": the file declares no CRS; add one (a .prj beside a shapefile) or "
                     "give the places as lon/lat GeoJSON or CSV");
  }
  if (to.importFromWkt(georef.crs_wkt.c_str()) != OGRERR_NONE)
    throw InternalError("the DEM's CRS does not parse: " + georef.crs_wkt);
  from.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  to.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  TransformPtr t(OGRCreateCoordinateTransformation(&from, &to));
  if (!t)
    throw InputError(fmt::format("{}: its CRS ({}) cannot be transformed to the DEM's: {}", path,
                                 from.GetName() ? from.GetName() : "unnamed", last_gdal_error()));
  return t;
}

// One feature's label, from its fields; nullopt for an OSM feature of no kind a map names.
std::optional<LabelFeature> label_of(const std::map<std::string, std::string>& fields, bool line,
                                     const LabelReadOptions& o, const std::string& path) {
  LabelFeature lf;
  lf.source = path;
  if (!o.lang.empty()) {
    lf.name = field(fields, "name:" + lower(o.lang));
    if (lf.name.empty()) lf.name = field(fields, "name_" + lower(o.lang));
  }
  if (lf.name.empty()) lf.name = field(fields, "name");
  std::string ele = field(fields, "ele");
  if (ele.empty()) ele = field(fields, "elevation");
  lf.ele_m = parse_elevation(ele);
  if (const std::string r = field(fields, "rank"); !r.empty()) {
    char* end = nullptr;
    const double v = std::strtod(r.c_str(), &end);
    if (end != r.c_str() && std::isfinite(v)) lf.rank = v;
  }
  std::optional<LabelKind> kind;
  if (const std::string k = field(fields, "kind"); !k.empty()) {
    kind = kind_word(k);
    if (!kind)
      throw InputError(
          fmt::format("--labels {}: kind '{}' (feature '{}'): expected peak, volcano, pass, "
                      "lake, river, town or poi",
                      path, k, lf.name));
  }
  if (!kind) kind = osm_kind(fields);
  if (!kind && from_osm(fields) && !(lf.ele_m && !line)) return std::nullopt;
  // A named height with no tag is a summit (an export of peaks with name and ele only).
  if (!kind) kind = lf.ele_m && !line ? LabelKind::peak : LabelKind::poi;
  lf.kind = *kind;
  return lf;
}

bool has_name_field(OGRLayer& layer, const LabelReadOptions& o) {
  OGRFeatureDefn* defn = layer.GetLayerDefn();
  for (int i = 0; i < defn->GetFieldCount(); ++i) {
    const std::string n = lower(defn->GetFieldDefn(i)->GetNameRef());
    if (n == "name" || n == "tags" || (!o.lang.empty() && n == "name:" + lower(o.lang)))
      return true;
  }
  return false;
}

std::string field_list(OGRLayer& layer) {
  OGRFeatureDefn* defn = layer.GetLayerDefn();
  std::string s;
  for (int i = 0; i < defn->GetFieldCount() && i < 12; ++i)
    s += (s.empty() ? "" : ", ") + std::string(defn->GetFieldDefn(i)->GetNameRef());
  return s.empty() ? "none" : s;
}

// GDAL's own osmconf.ini with `ele` no longer ignored (the default drops it), in memory, for the
// OSM driver's CONFIG_FILE: the heights of an OpenStreetMap export's peaks are kept.
std::string osm_config() {
  static const std::string path = [] {
    const char* conf = CPLFindFile("gdal", "osmconf.ini");
    std::string text;
    if (conf) {
      std::ifstream in(conf, std::ios::binary);
      text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    if (text.empty()) return std::string();
    for (size_t at; (at = text.find(",ele,")) != std::string::npos;) text.replace(at, 5, ",");
    const std::string p = "/vsimem/panomap_osmconf.ini";
    VSILFILE* f = VSIFOpenL(p.c_str(), "wb");
    if (!f) return std::string();
    VSIFWriteL(text.data(), 1, text.size(), f);
    VSIFCloseL(f);
    return p;
  }();
  return path;
}

// ", which covers lon A to B, lat C to D", for the message of a file with nothing inside.
std::string lonlat_extent(const Georef& georef, int width, int height) {
  OGRSpatialReference grid, wgs84;
  if (grid.importFromWkt(georef.crs_wkt.c_str()) != OGRERR_NONE) return "";
  wgs84.SetWellKnownGeogCS("WGS84");
  grid.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  TransformPtr t(OGRCreateCoordinateTransformation(&grid, &wgs84));
  const auto& g = georef.geotransform;
  const double x0 = g[0], x1 = g[0] + g[1] * width, y0 = g[3] + g[5] * height, y1 = g[3];
  double w = 0, s = 0, e = 0, n = 0;
  if (!t || !t->TransformBounds(std::min(x0, x1), std::min(y0, y1), std::max(x0, x1),
                                std::max(y0, y1), &w, &s, &e, &n, 21))
    return "";
  return fmt::format(", which covers lon {:.4f} to {:.4f}, lat {:.4f} to {:.4f}", w, e, s, n);
}

}  // namespace

std::optional<LabelKind> label_kind_from_name(const std::string& name) {
  for (size_t k = 0; k < std::size(kLabelKindNames); ++k)
    if (name == kLabelKindNames[k]) return LabelKind(k);
  return std::nullopt;
}

std::optional<double> parse_elevation(const std::string& text) {
  std::string t;
  for (char c : text)
    if (c != ',' && c != ' ') t += c;  // "14,411 ft"
  if (t.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end == t.c_str() || !std::isfinite(v)) return std::nullopt;
  const std::string unit = lower(end);
  if (unit.empty() || unit == "m") return v;
  if (unit == "ft" || unit == "'" || unit == "feet") return v * 0.3048;
  return std::nullopt;
}

std::vector<LabelFeature> read_label_features(const std::string& path, const Georef& georef,
                                              int width, int height, const LabelReadOptions& o) {
  gdal_init();
  if (!is_file(path)) throw InputError("--labels " + path + ": file not found");
  if (!georef.has_crs || georef.crs_wkt.empty())
    throw InputError("--labels " + path +
                     ": the DEM has no CRS, so its places cannot be located; use a "
                     "georeferenced DEM");
  const bool is_csv = lower(std::filesystem::path(path).extension().string()) == ".csv";
  const char* csv_options[] = {"X_POSSIBLE_NAMES=lon,longitude,lng,long,x",
                               "Y_POSSIBLE_NAMES=lat,latitude,y", "KEEP_GEOM_COLUMNS=NO",
                               "AUTODETECT_TYPE=YES", nullptr};
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  const std::string osm_option = "CONFIG_FILE=" + osm_config();
  const char* osm_options[] = {osm_option.c_str(), nullptr};
  const bool is_osm = (ext == ".osm" || ext == ".pbf") && !osm_config().empty();
  DatasetPtr ds(
      GDALDataset::FromHandle(GDALOpenEx(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr,
                                         is_csv   ? csv_options
                                         : is_osm ? osm_options
                                                  : nullptr,
                                         nullptr)));
  if (!ds || ds->GetLayerCount() == 0)
    throw InputError(
        fmt::format("--labels {}: not a vector file OGR reads (GeoJSON, GeoPackage, "
                    "shapefile, KML, CSV with lon/lat columns){}",
                    path, last_gdal_error().empty() ? "" : ": " + last_gdal_error()));
  double inv[6];
  if (!GDALInvGeoTransform(const_cast<double*>(georef.geotransform.data()), inv))
    throw InternalError("the DEM's geotransform is not invertible");
  std::vector<LabelFeature> out;
  bool named = false;
  size_t inside = 0;
  for (OGRLayer* layer : ds->GetLayers()) {
    if (!has_name_field(*layer, o)) continue;
    named = true;
    const TransformPtr t = to_grid(layer->GetSpatialRef(), is_csv, georef, "--labels " + path);
    for (auto& f : *layer) {
      const OGRGeometry* g = f->GetGeometryRef();
      const std::optional<OGRPoint> p = g ? representative_point(*g) : std::nullopt;
      if (!p) continue;
      const auto type = wkbFlatten(g->getGeometryType());
      std::optional<LabelFeature> one = label_of(
          feature_fields(*f), type == wkbLineString || type == wkbMultiLineString, o, path);
      if (!one) continue;
      LabelFeature& lf = *one;
      double x = p->getX(), y = p->getY();
      if (!t->Transform(1, &x, &y)) continue;
      // Pixel coordinates, then vertices: the surface's vertex (i, j) is cell (i, j)'s centre.
      lf.gx = inv[0] + inv[1] * x + inv[2] * y - 0.5;
      lf.gy = inv[3] + inv[4] * x + inv[5] * y - 0.5;
      if (lf.gx >= 0 && lf.gy >= 0 && lf.gx <= width - 1 && lf.gy <= height - 1) ++inside;
      out.push_back(std::move(*one));
    }
  }
  if (!named)
    throw InputError(
        fmt::format("--labels {}: no 'name' field (fields: {}); name each feature in "
                    "a 'name' field",
                    path, field_list(*ds->GetLayer(0))));
  if (inside == 0)
    throw InputError(
        fmt::format("--labels {}: none of its {} features lies inside the DEM{}; "
                    "give places within the DEM's extent",
                    path, out.size(), lonlat_extent(georef, width, height)));
  return out;
}

}  // namespace panomap
