// Vector land cover (issue 40): OpenStreetMap areas by their tags, glacier outlines as ice, any
// polygons by a class field, in any CRS, burnt onto the DEM grid; and its bad inputs.
#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <ogrsf_frmts.h>

#include "cli_util.h"
#include "gdal_fixtures.h"
#include "synthetic.h"
#include "terrain/terrain.h"

namespace panomap {
using namespace test;
namespace {

std::pair<int, int> cell_of(const Terrain& t, double lon, double lat) {
  return grid_cell(t, lon, lat);
}

Class class_at(const Image<Class>& c, const Terrain& t, double lon, double lat) {
  const auto [i, j] = cell_of(t, lon, lat);
  return c.contains(i, j) ? c(i, j) : Class::none;
}

// A closed OSM way around a lon/lat box, with its tags.
struct OsmArea {
  double lon0, lat0, lon1, lat1;
  std::vector<std::pair<std::string, std::string>> tags;
};

// An .osm XML file (GDAL's OSM driver reads it, as it reads .pbf) of closed ways.
std::string osm_file(const std::string& name, const std::vector<OsmArea>& areas) {
  std::string nodes, ways;
  int id = 1;
  for (size_t a = 0; a < areas.size(); ++a) {
    const OsmArea& r = areas[a];
    const double pts[4][2] = {
        {r.lon0, r.lat0}, {r.lon1, r.lat0}, {r.lon1, r.lat1}, {r.lon0, r.lat1}};
    std::string refs;
    const int first = id;
    for (const auto& p : pts) {
      nodes += "  <node id=\"" + std::to_string(id) + "\" lat=\"" + std::to_string(p[1]) +
               "\" lon=\"" + std::to_string(p[0]) + "\" version=\"1\"/>\n";
      refs += "    <nd ref=\"" + std::to_string(id++) + "\"/>\n";
    }
    refs += "    <nd ref=\"" + std::to_string(first) + "\"/>\n";
    std::string tags;
    for (const auto& [k, v] : r.tags) tags += "    <tag k=\"" + k + "\" v=\"" + v + "\"/>\n";
    ways += "  <way id=\"" + std::to_string(1000 + a) + "\" version=\"1\">\n" + refs + tags +
            "  </way>\n";
  }
  return write_text_file(name, "<?xml version='1.0' encoding='UTF-8'?>\n<osm version=\"0.6\">\n" +
                                   nodes + ways + "</osm>\n");
}

// A GeoJSON of lon/lat boxes with one property.
std::string geojson_boxes(const std::string& name, const std::string& field,
                          const std::vector<std::pair<std::array<double, 4>, std::string>>& boxes) {
  std::string f;
  for (const auto& [b, v] : boxes) {
    if (!f.empty()) f += ",";
    f += R"({"type":"Feature","properties":{")" + field + R"(":)" + v +
         R"(},"geometry":{"type":"Polygon","coordinates":[[[)" + std::to_string(b[0]) + "," +
         std::to_string(b[1]) + "],[" + std::to_string(b[2]) + "," + std::to_string(b[1]) + "],[" +
         std::to_string(b[2]) + "," + std::to_string(b[3]) + "],[" + std::to_string(b[0]) + "," +
         std::to_string(b[3]) + "],[" + std::to_string(b[0]) + "," + std::to_string(b[1]) + "]]]}}";
  }
  return write_text_file(name, R"({"type":"FeatureCollection","features":[)" + f + "]}");
}

const Terrain& zion() {
  static const Terrain t = load_dem(repo_data("zion_srtm.tif"), DemOptions{});
  return t;
}

}  // namespace

// OSM areas by their tags: a lake in a forest (the smaller polygon wins), broadleaved trees,
// bare rock; untagged ground says nothing, and points and lines are not land cover.
TEST(VectorLandcover, OpenStreetMapAreasByTheirTags) {
  const std::string osm = osm_file(
      "lc.osm",
      {{-113.10, 37.20, -113.00, 37.30, {{"landuse", "forest"}}},
       {-113.07, 37.23, -113.03, 37.27, {{"natural", "water"}, {"water", "lake"}}},
       {-112.98, 37.20, -112.93, 37.25, {{"natural", "wood"}, {"leaf_type", "broadleaved"}}},
       {-112.98, 37.30, -112.93, 37.35, {{"natural", "bare_rock"}}},
       {-112.90, 37.40, -112.88, 37.42, {{"building", "yes"}}}});
  const LandcoverResult r = load_vector_landcover(osm, zion(), LandcoverTable{});
  EXPECT_EQ(r.legend, "osm");
  EXPECT_EQ(class_at(r.classes, zion(), -113.09, 37.21), Class::evergreen);  // unknown leaf type
  EXPECT_EQ(class_at(r.classes, zion(), -113.05, 37.25), Class::water) << "nested lake wins";
  EXPECT_EQ(class_at(r.classes, zion(), -112.955, 37.225), Class::deciduous);
  EXPECT_EQ(class_at(r.classes, zion(), -112.955, 37.325), Class::rock);
  EXPECT_EQ(class_at(r.classes, zion(), -112.89, 37.41), Class::none) << "a building says nothing";
  EXPECT_EQ(class_at(r.classes, zion(), -113.2, 37.45), Class::none) << "outside every polygon";
  EXPECT_GT(r.coverage, 0.05);
  EXPECT_LT(r.coverage, 0.3);
}

// Only cells whose centre lies inside a polygon take its class (not every cell it touches):
// a box exactly 4 x 3 cells on the grid's own lines covers 12 cells.
TEST(VectorLandcover, CellsTakeAPolygonWhereTheirCentreLies) {
  const Terrain& t = zion();
  const auto& gt = t.georef.geotransform;
  OGRSpatialReference grid, wgs;
  grid.importFromWkt(t.georef.crs_wkt.c_str());
  wgs.SetWellKnownGeogCS("WGS84");
  // A GeoJSON in the grid's own CRS, on its cell lines: x 100..104, y 200..203.
  const double x0 = gt[0] + 100 * gt[1], x1 = gt[0] + 104 * gt[1];
  const double y0 = gt[3] + 203 * gt[5], y1 = gt[3] + 200 * gt[5];
  char* wkt = nullptr;
  grid.exportToWkt(&wkt);
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GPKG");
  const std::string path = temp_dir() + "/grid_box.gpkg";
  std::filesystem::remove(path);
  GDALDataset* ds = drv->Create(path.c_str(), 0, 0, 0, GDT_Unknown, nullptr);
  OGRLayer* l = ds->CreateLayer("boxes", &grid, wkbPolygon, nullptr);
  OGRFieldDefn fd("class", OFTString);
  l->CreateField(&fd);
  OGRFeature f(l->GetLayerDefn());
  f.SetField("class", "snow");
  OGRPolygon poly;
  OGRLinearRing ring;
  ring.addPoint(x0, y0);
  ring.addPoint(x1, y0);
  ring.addPoint(x1, y1);
  ring.addPoint(x0, y1);
  ring.closeRings();
  poly.addRing(&ring);
  f.SetGeometry(&poly);
  EXPECT_EQ(l->CreateFeature(&f), OGRERR_NONE);
  GDALClose(ds);
  CPLFree(wkt);
  LandcoverTable table;
  table.field = "class";
  const LandcoverResult r = load_vector_landcover(path, t, table);
  int64_t n = 0;
  for (int y = 0; y < r.classes.height(); ++y)
    for (int x = 0; x < r.classes.width(); ++x)
      if (r.classes(x, y) == Class::snow) {
        ++n;
        EXPECT_TRUE(x >= 100 && x < 104 && y >= 200 && y < 203) << x << "," << y;
      }
  EXPECT_EQ(n, 12);
}

// Any polygons with a class field: numbers through the legend, text through the scene's text
// codes, or class names themselves.
TEST(VectorLandcover, ClassFieldThroughTheCodes) {
  const std::string path = geojson_boxes("field.geojson", "lc",
                                         {{{-113.10, 37.20, -113.05, 37.25}, "\"bosque\""},
                                          {{-113.00, 37.20, -112.95, 37.25}, "11"},
                                          {{-112.90, 37.20, -112.87, 37.25}, "\"shrub\""}});
  LandcoverTable table = nlcd_table();
  table.field = "lc";
  table.names["bosque"] = Class::deciduous;
  const LandcoverResult r = load_vector_landcover(path, zion(), table);
  EXPECT_EQ(r.legend, "field:lc");
  EXPECT_EQ(class_at(r.classes, zion(), -113.07, 37.22), Class::deciduous);
  EXPECT_EQ(class_at(r.classes, zion(), -112.97, 37.22), Class::water);  // NLCD 11
  EXPECT_EQ(class_at(r.classes, zion(), -112.88, 37.22), Class::shrub);
}

// Real RGI 6.0 outlines over the Everest tile are ice, and tell where the inventory was
// surveyed.
TEST(VectorLandcover, GlacierInventoryIsIce) {
  const Terrain t = load_dem(repo_data("mt_everest_srtm3.tif"), DemOptions{});
  const LandcoverResult r =
      load_vector_landcover(repo_data("everest_rgi60_glacier_outlines.gpkg"), t, LandcoverTable{});
  EXPECT_EQ(r.legend, "glaciers");
  // Khumbu glacier (RGI60-15.03733), at its centre point in the inventory.
  EXPECT_EQ(class_at(r.classes, t, 86.9032, 27.9747), Class::snow);
  int64_t ice = 0;
  for (size_t i = 0; i < r.classes.size(); ++i) ice += r.classes[i] == Class::snow;
  EXPECT_GT(ice, 1000);
  ASSERT_FALSE(r.glaciers_known.empty());
  const auto [i, j] = cell_of(t, 86.9032, 27.9747);
  EXPECT_EQ(r.glaciers_known(i, j), 1);
  const auto [i2, j2] = cell_of(t, 86.2, 27.2);
  EXPECT_EQ(r.glaciers_known(i2, j2), 0) << "far from the outlines";
}

// Bad vector input: one line naming the file and what is wrong.
TEST(VectorLandcover, BadFilesNameWhatIsWrong) {
  auto message = [](const std::string& path, const LandcoverTable& table) {
    try {
      load_vector_landcover(path, zion(), table);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string points = write_text_file(
      "points.geojson",
      R"({"type":"FeatureCollection","features":[{"type":"Feature","properties":{"natural":"peak"},"geometry":{"type":"Point","coordinates":[-113,37.3]}}]})");
  EXPECT_NE(message(points, {}).find("no polygons"), std::string::npos) << message(points, {});
  LandcoverTable field;
  field.field = "kind";
  const std::string boxes =
      geojson_boxes("kind.geojson", "lc", {{{-113.1, 37.2, -113.0, 37.3}, "\"x\""}});
  const std::string m = message(boxes, field);
  EXPECT_NE(m.find("'kind' is not a field"), std::string::npos) << m;
  EXPECT_NE(m.find("lc"), std::string::npos) << "names the fields there are: " << m;
  field.field = "lc";
  const std::string code = message(boxes, field);
  EXPECT_NE(code.find("value 'x' has no class"), std::string::npos) << code;
  const std::string far = geojson_boxes("far.geojson", "lc", {{{10, 50, 10.1, 50.1}, "\"snow\""}});
  const std::string f = message(far, field);
  EXPECT_NE(f.find("overlaps the DEM"), std::string::npos) << f;
  const std::string untagged =
      geojson_boxes("untagged.geojson", "name", {{{-113.1, 37.2, -113.0, 37.3}, "\"x\""}});
  EXPECT_NE(message(untagged, {}).find("set landcover.field"), std::string::npos);
  for (const std::string& p : {points, boxes, far, untagged}) EXPECT_TRUE(is_vector_source(p)) << p;
  EXPECT_FALSE(is_vector_source(repo_data("zion_nlcd2011.tif")));
}

}  // namespace panomap
