// Land cover from several sources (issue 40), end to end: a raster, then OpenStreetMap water,
// then a class field, each over the ones before it; what the report and info say of them; the
// class grid as GIS data; and a bad vector source's one line.
#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <cstdlib>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_util.h"

namespace panomap {
namespace {
using namespace test;

// A GeoJSON of one lon/lat box with properties.
std::string box(const std::string& name, const std::string& props, double lon0, double lat0,
                double lon1, double lat1) {
  auto p = [](double x, double y) {
    // Appended: GCC 12 warns (-Wrestrict, a false positive) on "[" + std::string.
    return std::string(1, '[')
        .append(std::to_string(x))
        .append(",")
        .append(std::to_string(y))
        .append("]");
  };
  return write_text_file(
      name, R"({"type":"FeatureCollection","features":[{"type":"Feature","properties":)" + props +
                R"(,"geometry":{"type":"Polygon","coordinates":[[)" + p(lon0, lat0) + "," +
                p(lon1, lat0) + "," + p(lon1, lat1) + "," + p(lon0, lat1) + "," + p(lon0, lat0) +
                "]]}}]}");
}

// A Byte raster of one value over the Zion box, 30 m cells in UTM 12N (its first row another
// value when `first_row` is 0-255).
std::string over_zion(const std::string& name, float value, float first_row = -1) {
  TiffSpec s;
  s.epsg = 32612;
  s.width = 1130;
  s.height = 1430;
  s.gt = {301900, 30, 0, 4154100, 0, -30};
  s.type = GDT_Byte;
  s.values.assign(size_t(s.width) * size_t(s.height), value);
  if (first_row >= 0) std::fill(s.values.begin(), s.values.begin() + s.width, first_row);
  return write_tiff(name, s);
}

}  // namespace

TEST(LandcoverSources, LaterSourcesOverrideEarlierOnesAndAreReported) {
  const std::string dir = fresh_dir("lc_sources");
  const std::string water =
      box("osm_water.geojson", R"({"natural":"water"})", -113.10, 37.20, -113.02, 37.26);
  const std::string rock =
      box("rock.geojson", R"({"kind":"rock"})", -113.06, 37.22, -113.04, 37.24);
  const std::string args = "render " + kZion + " --landcover " + repo_data("zion_nlcd2011.tif") +
                           " --landcover " + water + " --landcover " + rock +
                           " --set landcover.field=kind";
  // landcover.field names rock.geojson's field; the OSM file is read by its tags all the same.
  const CliRun r = run(args + " --size 400x270 --quiet --layers " + dir + " --stats " + dir +
                       "/s.json -o " + dir + "/p.png");
  ASSERT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
  const nlohmann::json j = nlohmann::json::parse(slurp(dir + "/s.json"));
  const auto& src = j["landcover"]["sources"];
  ASSERT_EQ(src.size(), 3u);
  EXPECT_EQ(src[0]["kind"], "raster");
  EXPECT_EQ(src[0]["legend"], "nlcd");
  EXPECT_EQ(src[1]["kind"], "vector");
  EXPECT_EQ(src[1]["legend"], "osm");
  EXPECT_EQ(src[2]["legend"], "field:kind");
  const double a = src[0]["share"], b = src[1]["share"], r2 = src[2]["share"];
  const double c = j["landcover"]["classifier_share"];
  EXPECT_GT(b, 0.01) << "the lake";
  EXPECT_GT(r2, 0.001) << "the rock box, over the lake";
  EXPECT_LT(r2, b) << "it covers a part of the lake";
  EXPECT_GT(a, 0.8);
  EXPECT_NEAR(a + b + r2 + c, 1.0, 1e-6);
  EXPECT_GT(j["classes"]["water"].get<double>(), 0.01);
  EXPECT_EQ(j["classify"]["rule"], "climate");
  EXPECT_NEAR(j["classify"]["snowline_m"].get<double>(), 5000, 100);  // 37.3 N
  // The class grid as GIS data: georeferenced, its classes named.
  gdal_init();
  CPLSetThreadLocalConfigOption("GDAL_PAM_ENABLED", "YES");  // the names are in its .aux.xml
  GDALDataset* ds =
      static_cast<GDALDataset*>(GDALOpen((dir + "/landcover.tif").c_str(), GA_ReadOnly));
  ASSERT_NE(ds, nullptr);
  double gt[6];
  EXPECT_EQ(ds->GetGeoTransform(gt), CE_None);
  EXPECT_NE(std::string(ds->GetProjectionRef()).find("transverse Mercator"), std::string::npos);
  GDALRasterBand* band = ds->GetRasterBand(1);
  ASSERT_NE(band->GetColorTable(), nullptr);
  char** names = band->GetCategoryNames();
  ASSERT_NE(names, nullptr);
  EXPECT_STREQ(names[1], "water");
  EXPECT_STREQ(names[7], "shrub");
  EXPECT_EQ(ds->GetRasterXSize(), j["input"]["grid_width"].get<int>());
  GDALClose(ds);
  CPLSetThreadLocalConfigOption("GDAL_PAM_ENABLED", nullptr);
  // info prints the sources and the rule.
  const CliRun info = run("info " + kZion + " --landcover " + repo_data("zion_nlcd2011.tif") +
                          " --landcover " + water);
  EXPECT_NE(info.out.find("osm_water.geojson (vector osm)"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("by the climate rule"), std::string::npos) << info.out;
}

// A bad vector source is one line naming it, even after good ones, and nothing is written.
TEST(LandcoverSources, ABadVectorSourceIsOneLineNamingIt) {
  const std::string dir = fresh_dir("lc_bad");
  const std::string points = write_text_file(
      "only_points.geojson",
      R"({"type":"FeatureCollection","features":[{"type":"Feature","properties":{"natural":"peak"},"geometry":{"type":"Point","coordinates":[-113,37.3]}}]})");
  const CliRun r = run("render " + kZion + " --landcover " + repo_data("zion_nlcd2011.tif") +
                       " --landcover " + points + kSmall + " -o " + dir + "/p.png");
  EXPECT_EQ(r.code, 2);
  ASSERT_EQ(r.err.size(), 1u);
  EXPECT_NE(r.err[0].find("only_points.geojson"), std::string::npos) << r.err[0];
  EXPECT_NE(r.err[0].find("no polygons"), std::string::npos) << r.err[0];
  EXPECT_TRUE(fs::is_empty(dir));
}

// Open woodland (issue 40): a canopy cover of 20 % keeps about a fifth of the forest's trees,
// the same ones for a seed, and grows scattered ones on the shrub; NLCD Tree Canopy Cover's
// 255 (no data) keeps them all; a cover that misses the DEM is one line.
TEST(LandcoverSources, TreeCoverScalesTheTreesDensity) {
  const std::string dir = fresh_dir("tree_cover");
  auto cover = [&](const std::string& name, float value, float first_row = -1) {
    return over_zion(name, value, first_row);
  };
  const std::string args = "render " + kZion + " --landcover " + repo_data("zion_nlcd2011.tif") +
                           " --size 400x270 --quiet --stats ";
  auto trees = [&](const std::string& extra, const std::string& name) {
    const CliRun r = run(args + dir + "/" + name + ".json -o " + dir + "/" + name + ".png" + extra);
    EXPECT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
    return nlohmann::json::parse(slurp(dir + "/" + name + ".json"))["trees"]["count"].get<double>();
  };
  const double full = trees("", "full");
  const double fifth = trees(" --tree-cover " + cover("c20.tif", 20), "fifth");
  // The report names the canopy cover, and what the forest has of it.
  const nlohmann::json tc = nlohmann::json::parse(slurp(dir + "/fifth.json"))["landcover"];
  EXPECT_FALSE(
      nlohmann::json::parse(slurp(dir + "/full.json"))["landcover"].contains("tree_cover"));
  ASSERT_TRUE(tc.contains("tree_cover")) << tc.dump();
  EXPECT_NE(tc["tree_cover"]["path"].get<std::string>().find("c20.tif"), std::string::npos);
  EXPECT_NEAR(tc["tree_cover"]["forest_mean_percent"].get<double>(), 20, 2);  // edge cells mix
  const std::string valid = "/usr/bin/python3 -m jsonschema -i " + dir + "/fifth.json " +
                            std::string(PANOMAP_SOURCE_DIR) + "/docs/stats.schema.json 2>&1";
  EXPECT_EQ(std::system(valid.c_str()), 0) << valid;
  // 255 (no data) but for the northern edge's row: the trees all stay, but for that row's.
  const double unknown = trees(" --tree-cover " + cover("c255.tif", 255, 0), "unknown");
  ASSERT_GT(full, 1000);
  // A fifth of the forest's trees, and on Zion's shrub (37 % of it) scattered trees at a fifth
  // of a forest's density, where there were none.
  EXPECT_GT(fifth / full, 0.2);
  EXPECT_LT(fifth / full, 0.32);
  EXPECT_LE(unknown, full);
  EXPECT_GT(unknown, 0.97 * full);
  EXPECT_EQ(trees(" --tree-cover " + cover("c20.tif", 20), "again"), fifth);
  TiffSpec far;
  far.epsg = 32645;
  const CliRun bad = run(args + dir + "/bad.json -o " + dir + "/bad.png --tree-cover " +
                         write_tiff("far_cover.tif", far));
  EXPECT_EQ(bad.code, 2);
  ASSERT_EQ(bad.err.size(), 1u);
  EXPECT_NE(bad.err[0].find("far_cover.tif"), std::string::npos) << bad.err[0];
}

// Dry ground reads as ground (issue 45): Zion's shrub takes a light stipple of bushes, in the
// still and from surface seeds alike, none when the density is 0, and the grass none ever.
TEST(LandcoverSources, ShrubIsStippledWithBushes) {
  const std::string dir = fresh_dir("bushes");
  auto bushes = [&](const std::string& lc, const std::string& extra) {
    const CliRun r = run("render " + kZion + " --landcover " + lc + extra +
                         " --size 400x270 --quiet --stats " + dir + "/s.json -o " + dir + "/p.png");
    EXPECT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
    return nlohmann::json::parse(slurp(dir + "/s.json"))["trees"]["bushes"].get<double>();
  };
  const std::string nlcd = repo_data("zion_nlcd2011.tif");
  EXPECT_GT(bushes(nlcd, ""), 1000);
  EXPECT_GT(bushes(nlcd, " --coherent"), 1000);
  EXPECT_EQ(bushes(nlcd, " --set trees.bush_density=0"), 0);
  EXPECT_EQ(bushes(over_zion("wc30b.tif", 30), " --set landcover.legend=worldcover"), 0);
  // With a canopy cover the shrub grows scattered trees instead.
  EXPECT_EQ(bushes(nlcd, " --tree-cover " + over_zion("c20b.tif", 20)), 0);
  // A style with no bush brushes paints no bushes, and counts none, still or coherent.
  std::string style = slurp(std::string(PANOMAP_SOURCE_DIR) + "/styles/berann.toml"), kept;
  std::istringstream lines(style);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("shrub_brushes", 0) != 0) kept.append(line).append("\n");
  std::string brushes(1, '"');  // appended: GCC 12 warns (-Wrestrict) on "\"" + std::string
  brushes.append(PANOMAP_SOURCE_DIR).append("/brushes/");
  for (size_t at; (at = kept.find("\"../brushes/")) != std::string::npos;)
    kept.replace(at, 12, brushes);
  std::ofstream(dir + "/bare.toml") << kept;
  EXPECT_EQ(bushes(nlcd, " --style " + dir + "/bare.toml"), 0);
  EXPECT_EQ(bushes(nlcd, " --coherent --style " + dir + "/bare.toml"), 0);
}

// A legend's sparse class (issue 40): WorldCover's shrubland (20) is shrub with scattered
// trees, CORINE's transitional woodland-shrub (324) likewise; its grassland (30) has none.
TEST(LandcoverSources, SparseClassesAreShrubWithScatteredTrees) {
  const std::string dir = fresh_dir("sparse");
  auto raster = [&](const std::string& name, float code) { return over_zion(name, code); };
  auto painted = [&](const std::string& lc, const std::string& legend) {
    const CliRun r =
        run("render " + kZion + " --landcover " + lc + " --set landcover.legend=" + legend +
            " --set classify.cliff_slope_deg=90 --size 400x270 --quiet " + "--stats " + dir +
            "/s.json -o " + dir + "/p.png");
    EXPECT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
    return nlohmann::json::parse(slurp(dir + "/s.json"));
  };
  const nlohmann::json shrubland = painted(raster("wc20.tif", 20), "worldcover");
  EXPECT_GT(shrubland["classes"]["shrub"].get<double>(), 0.9);
  const double scattered = shrubland["trees"]["count"];
  EXPECT_GT(scattered, 50) << "scattered trees on the shrub";
  // From surface seeds, as a fly-through paints (--coherent), the shrub grows them too.
  const nlohmann::json coherent = painted(raster("wc20.tif", 20) + " --coherent", "worldcover");
  EXPECT_GT(coherent["trees"]["count"].get<double>(), 0.5 * scattered) << "coherent: scattered";
  const nlohmann::json grassland = painted(raster("wc30.tif", 30), "worldcover");
  EXPECT_EQ(grassland["trees"]["count"].get<double>(), 0);
  const nlohmann::json transitional = painted(raster("clc324.tif", 29), "corine");
  EXPECT_GT(transitional["classes"]["shrub"].get<double>(), 0.9) << "grid code 29 is 324";
  EXPECT_GT(transitional["trees"]["count"].get<double>(), 1.5 * scattered) << "30 % against 15 %";
}

}  // namespace panomap
