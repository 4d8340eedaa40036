// Names on the map, end to end (issue "Names on the map"): the bundled places on Rainier, a
// name hidden behind a ridge, the labels layer's determinism, and the stats entries.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "compose/composite.h"
#include "io/image_io.h"

namespace panomap {
using namespace test;

namespace {

nlohmann::json read_json(const std::string& path) {
  return nlohmann::json::parse(slurp(path));
}

bool overlap(const nlohmann::json& a, const nlohmann::json& b) {
  return a[0].get<double>() < b[2].get<double>() && b[0].get<double>() < a[2].get<double>() &&
         a[1].get<double>() < b[3].get<double>() && b[1].get<double>() < a[3].get<double>();
}

// 121 x 121 cells of 30 m (UTM 10N), flat at 100 m but for an east-west ridge 800 m high along
// row 60.
std::string ridge_dem() {
  TiffSpec s;
  s.width = s.height = 121;
  for (int j = 0; j < 121; ++j)
    for (int i = 0; i < 121; ++i) {
      const double y = (j - 60) * 30.0;
      s.values.push_back(float(100 + 800 * std::exp(-y * y / (2 * 150.0 * 150.0)) + 0.01 * i));
    }
  return write_tiff("ridge.tif", s);
}

// A GeoJSON point in UTM 10N (the GeoJSON 2008 crs member) at the centre of cell (i, j).
std::string utm_point(const std::string& name, int i, int j) {
  return fmt::format(
      R"({{"type": "Feature", "properties": {{"name": "{}", "kind": "town"}},
          "geometry": {{"type": "Point", "coordinates": [{}, {}]}}}})",
      name, 500000 + 30 * (i + 0.5), 5200000 - 30 * (j + 0.5));
}

}  // namespace

TEST(Cli, LabelsOnRainierArePlacedApartInsideThePicture) {
  const std::string dir = fresh_dir("labels_rainier");
  const int W = 800, H = 500;
  CliRun r = run("render " + repo_data("mt_rainier_srtm3.tif") + " --size 800x500 --quiet " +
                 "--labels " + repo_data("rainier_places.geojson") + " --labels auto --layers " +
                 dir + " --stats " + dir + "/s.json -o " + dir + "/p.png");
  ASSERT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
  const nlohmann::json labels = read_json(dir + "/s.json")["labels"];
  ASSERT_GE(labels.size(), 9u);  // the 8 places and at least one automatic summit
  std::vector<nlohmann::json> boxes;
  std::set<std::string> names;
  int automatic = 0;
  for (const auto& l : labels) {
    names.insert(l["name"].get<std::string>());
    automatic += l["source"] == "auto";
    EXPECT_EQ(l["placed"].get<bool>(), l["reason"] == "placed");
    if (!l["placed"].get<bool>()) continue;
    const auto& b = l["box_px"];
    EXPECT_GE(b[0].get<double>(), 0);
    EXPECT_GE(b[1].get<double>(), 0);
    EXPECT_LE(b[2].get<double>(), W);
    EXPECT_LE(b[3].get<double>(), H);
    for (const auto& o : boxes) EXPECT_FALSE(overlap(b, o)) << l["name"];
    boxes.push_back(b);
  }
  EXPECT_GT(automatic, 0);
  for (const char* n : {"Mount Rainier", "Mount Adams", "White Pass", "Packwood"})
    EXPECT_TRUE(names.count(n)) << n;
  // Rainier is named; its automatic summit (the same place) is not named twice.
  const auto rainier = std::find_if(labels.begin(), labels.end(),
                                    [](const auto& l) { return l["name"] == "Mount Rainier"; });
  EXPECT_TRUE((*rainier)["placed"].get<bool>());
  EXPECT_GT((*rainier)["prominence_m"].get<double>(), 3000);
  // The labels layer holds ink in every placed box, and composites last onto the painting.
  const Image<Rgba8> layer = read_rgba(dir + "/labels.png");
  for (const auto& b : boxes) {
    int ink = 0;
    for (int y = int(b[1].get<double>()); y < int(b[3].get<double>()); ++y)
      for (int x = int(b[0].get<double>()); x < int(b[2].get<double>()); ++x)
        ink += layer(x, y).a > 128;
    EXPECT_GT(ink, 10);
  }
  std::vector<Image<Rgba8>> layers;
  for (const char* n : {"sky", "base", "water", "rock", "snow", "trees", "labels"})
    layers.push_back(read_rgba(dir + "/" + n + ".png"));
  std::vector<const Image<Rgba8>*> ptrs;
  for (auto& l : layers) ptrs.push_back(&l);
  const Image<Rgba8> mine = composite(ptrs), fin = read_rgba(dir + "/final.png");
  int worst = 0;
  for (size_t i = 0; i < fin.size(); ++i)
    worst = std::max({worst, std::abs(mine[i].r - fin[i].r), std::abs(mine[i].g - fin[i].g)});
  EXPECT_LE(worst, 1);
  // The report with names still validates.
  const std::string cmd = "/usr/bin/python3 -m jsonschema -i " + dir + "/s.json " +
                          std::string(PANOMAP_SOURCE_DIR) + "/docs/stats.schema.json 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

TEST(Cli, ANameBehindARidgeIsOccludedAndNotDrawn) {
  const std::string dir = fresh_dir("labels_ridge");
  const std::string places = write_text_file(
      "ridge_places.geojson",
      R"({"type": "FeatureCollection", "crs": {"type": "name", "properties": {"name":
          "urn:ogc:def:crs:EPSG::32610"}}, "features": [)" +
          utm_point("Behind", 60, 42) + ", " + utm_point("Before", 60, 90) + ", " +
          utm_point("Twin", 60, 90) + "]}");
  // Looking north across the ridge, the whole grid in view.
  CliRun r = run("render " + ridge_dem() + " --size 400x300 --quiet --set camera.heading_deg=0 " +
                 "--set camera.fill=0 --labels " + places + " --layers " + dir + " --stats " + dir +
                 "/s.json -o " + dir + "/p.png");
  ASSERT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
  const nlohmann::json labels = read_json(dir + "/s.json")["labels"];
  ASSERT_EQ(labels.size(), 3u);
  EXPECT_EQ(labels[0]["reason"], "occluded");
  EXPECT_FALSE(labels[0]["placed"].get<bool>());
  EXPECT_EQ(labels[1]["reason"], "placed");
  EXPECT_EQ(labels[2]["reason"], "duplicate");  // two features at one spot: one label
  // Nothing is drawn around the hidden anchor; something is around the visible one.
  const Image<Rgba8> layer = read_rgba(dir + "/labels.png");
  auto ink_near = [&](const nlohmann::json& a) {
    int ink = 0;
    const int ax = int(a[0].get<double>()), ay = int(a[1].get<double>());
    for (int y = std::max(0, ay - 25); y < std::min(300, ay + 25); ++y)
      for (int x = std::max(0, ax - 40); x < std::min(400, ax + 40); ++x) ink += layer(x, y).a > 0;
    return ink;
  };
  EXPECT_EQ(ink_near(labels[0]["anchor_px"]), 0);
  EXPECT_GT(ink_near(labels[1]["anchor_px"]), 20);
}

TEST(Cli, TheSameSeedGivesTheSameLabelsLayer) {
  const std::string a = fresh_dir("labels_a"), b = fresh_dir("labels_b");
  const std::string args = "render " + repo_data("mt_rainier_srtm3.tif") +
                           " --size 480x300 --quiet --seed 3 --labels auto --labels " +
                           repo_data("rainier_places.geojson");
  ASSERT_EQ(run(args + " --threads 1 --layers " + a + " -o " + a + "/p.png").code, 0);
  ASSERT_EQ(run(args + " --threads 2 --layers " + b + " -o " + b + "/p.png").code, 0);
  EXPECT_EQ(slurp(a + "/labels.png"), slurp(b + "/labels.png"));
  EXPECT_EQ(slurp(a + "/p.png"), slurp(b + "/p.png"));
  // Without --labels there is no labels layer, and the painting has no names.
  const std::string c = fresh_dir("labels_c");
  ASSERT_EQ(run("render " + repo_data("mt_rainier_srtm3.tif") +
                " --size 480x300 --quiet --seed 3 --layers " + c + " -o " + c + "/p.png")
                .code,
            0);
  EXPECT_FALSE(fs::exists(c + "/labels.png"));
  EXPECT_NE(slurp(a + "/p.png"), slurp(c + "/p.png"));
}

}  // namespace panomap
