// --imagery end to end (issue 45): Zion with its land cover and a Landsat 8 image of the same
// ground. The rock and shrub turn to the image's colours, in the painter's tones; the report
// says what the palettes were and became; tiles agree; bad input is one line and no file.
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/tiles.h"
#include "cli_util.h"
#include "io/image_io.h"
#include "terrain/gdal_util.h"

namespace panomap {
namespace {
using namespace test;

const std::string kImage = repo_data("zion_landsat8_rgb_90m.tif");
const std::string kZionArgs =
    "render " + kZion + " --landcover " + repo_data("zion_nlcd2011.tif") + " --size 480x300";

struct Painted {
  std::string dir;
  nlohmann::json stats;
  Image<Rgba8> final;
  std::vector<uint8_t> classes;
};

Painted paint(const std::string& name, const std::string& extra) {
  Painted p;
  p.dir = fresh_dir(name);
  const CliRun r = run(kZionArgs + extra + " --quiet --layers " + p.dir + " --stats " + p.dir +
                       "/s.json -o " + p.dir + "/p.png");
  EXPECT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
  p.stats = nlohmann::json::parse(slurp(p.dir + "/s.json"));
  p.final = read_rgba(p.dir + "/p.png");
  gdal_init();
  GDALDataset* ds = GDALDataset::Open((p.dir + "/class.tif").c_str(), GDAL_OF_RASTER);
  if (!ds) {
    ADD_FAILURE() << "no class.tif in " << p.dir;
    return p;
  }
  p.classes.resize(p.final.size());
  EXPECT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, p.final.width(), p.final.height(),
                                           p.classes.data(), p.final.width(), p.final.height(),
                                           GDT_Byte, 0, 0),
            CE_None);
  GDALClose(ds);
  return p;
}

// The CIELAB mean (a*, b*) of a class's pixels in the painting.
std::pair<double, double> mean_ab(const Painted& p, Class k) {
  double a = 0, b = 0;
  int64_t n = 0;
  for (size_t i = 0; i < p.final.size(); ++i)
    if (p.classes[i] == uint8_t(k)) {
      const Lab l = to_lab(to_rgb(p.final[i]));
      a += l.a, b += l.b, ++n;
    }
  return {a / double(n), b / double(n)};
}

double hue_gap_deg(std::pair<double, double> ab, double hue_deg) {
  double d = std::abs(std::atan2(ab.second, ab.first) * 180 / M_PI - hue_deg);
  d = std::fmod(d, 360.0);
  return std::min(d, 360 - d);
}

const Painted& plain() {
  static const Painted p = paint("imagery_plain", "");
  return p;
}
const Painted& leaning() {
  static const Painted p = paint("imagery_leaning", " --imagery " + kImage);
  return p;
}

TEST(ImageryCli, RockAndShrubTurnToTheImagesColours) {
  const Painted &a = plain(), &b = leaning();
  const auto& classes = b.stats["palettes"]["classes"];
  const auto& im = b.stats["palettes"]["imagery"];
  EXPECT_EQ(im["stretch"], "8-bit, haze subtracted");
  EXPECT_GT(im["coverage"].get<double>(), 0.95);
  EXPECT_FALSE(a.stats["palettes"]["classes"]["rock"].contains("image"));
  for (Class k : {Class::rock, Class::shrub}) {
    const auto& c = classes[std::string(class_name(k))];
    ASSERT_TRUE(c.contains("image_in_view")) << class_name(k);
    const double want = c["image_in_view"]["hue_deg"];
    // Closer to the image's hue than the style's own palette is, and near it: within 20
    // degrees at this size and with the 90 m image (the issue's 15 degrees is measured at
    // 1600 x 1000 with the 30 m one, tools/imagery-figures.sh), where the haze of the far
    // ground turns some of the hue.
    EXPECT_LT(hue_gap_deg(mean_ab(b, k), want), hue_gap_deg(mean_ab(a, k), want)) << class_name(k);
    EXPECT_LT(hue_gap_deg(mean_ab(b, k), want), 20) << class_name(k);
    EXPECT_TRUE(c.contains("with_imagery"));
    // Snow and water keep the painter's colours.
    EXPECT_FALSE(classes["water"].contains("with_imagery"));
  }
}

TEST(ImageryCli, TheTonesKeepTheirThirds) {
  const auto& tones = leaning().stats["tones"];
  for (const char* k : {"rock", "shrub", "evergreen"})
    for (const char* set : {"light", "shade"}) {
      const auto& s = tones[k][set];
      if (s["count"].get<int64_t>() < 300) continue;
      for (int t = 0; t < 3; ++t)
        EXPECT_NEAR(s["fractions"][t].get<double>(), 1.0 / 3, 0.02) << k << " " << set;
    }
}

TEST(ImageryCli, TilesPaintTheSameColours) {
  const std::string dir = fresh_dir("imagery_tiles");
  const std::string args = kZionArgs + " --imagery " + kImage + " --seed 3 --quiet";
  ASSERT_EQ(run(args + " -o " + dir + "/whole.png").code, 0);
  ASSERT_EQ(run(args + " --tile-size 128 -o " + dir + "/tiled.png").code, 0);
  const SeamDifference s = seam_difference(
      read_rgba(dir + "/tiled.png"), read_rgba(dir + "/whole.png"), tile_grid(480, 300, 128, 0, 1));
  EXPECT_TRUE(s.near_seams <= 1.5 * s.elsewhere || s.near_seams < 0.25) << s.near_seams;
  EXPECT_LT(s.elsewhere, 3.0);
}

TEST(ImageryCli, InfoSaysWhatTheImageGave) {
  const CliRun r = run("info " + kZion + " --landcover " + repo_data("zion_nlcd2011.tif") +
                       " --imagery " + kImage);
  ASSERT_EQ(r.code, 0);
  const size_t at = r.out.find("imagery         ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::string line = r.out.substr(at, r.out.find('\n', at) - at);
  EXPECT_NE(line.find("haze subtracted"), std::string::npos) << line;
  EXPECT_NE(line.find("rock #"), std::string::npos) << line;
  EXPECT_EQ(line.find("water #"), std::string::npos) << line;  // water keeps the painter's
}

// Debris-covered ice (issue 40), on real ground: the RGI outlines the Khumbu Glacier's tongue as
// ice, and the Landsat 7 image shows the rubble on it. With the image, the tongue below
// Lobuche is rock and the Western Cwm stays snow; with imagery.debris_on_ice off,
// both are snow, as the inventory says.
TEST(ImageryCli, TheKhumbuTonguesRubbleIsRockItsCleanIceSnow) {
  auto classes_at = [](const std::string& dir, std::vector<std::pair<double, double>> lonlat) {
    gdal_init();
    GDALDataset* ds =
        static_cast<GDALDataset*>(GDALOpen((dir + "/landcover.tif").c_str(), GA_ReadOnly));
    std::vector<int> out;
    if (!ds) return out;
    double gt[6];
    ds->GetGeoTransform(gt);
    OGRSpatialReference grid, wgs;
    grid.importFromWkt(ds->GetProjectionRef());
    wgs.SetWellKnownGeogCS("WGS84");
    grid.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    wgs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&wgs, &grid));
    for (auto [x, y] : lonlat) {
      ct->Transform(1, &x, &y);
      const int px = int((x - gt[0]) / gt[1]), py = int((y - gt[3]) / gt[5]);
      // The class most of the 3 x 3 cells around it have.
      std::vector<uint8_t> v(9);
      if (ds->GetRasterBand(1)->RasterIO(GF_Read, px - 1, py - 1, 3, 3, v.data(), 3, 3, GDT_Byte, 0,
                                         0) != CE_None)
        ADD_FAILURE() << "the point " << x << ", " << y << " is off landcover.tif";
      std::array<int, 256> n{};
      for (uint8_t c : v) ++n[c];
      out.push_back(int(std::max_element(n.begin(), n.end()) - n.begin()));
    }
    GDALClose(ds);
    return out;
  };
  const std::vector<std::pair<double, double>> points = {{86.8222, 27.9577}, {86.90, 27.975}};
  const std::string args = "render " + repo_data("mt_everest_srtm3.tif") +
                           " --crop 86.75,27.9,87.0,28.0 --landcover " +
                           repo_data("everest_rgi60_glacier_outlines.gpkg") + " --imagery " +
                           repo_data("everest_landsat7_rgb_khumbu.tif") + " --size 320x200 --quiet";
  for (const bool on : {true, false}) {
    const std::string dir = fresh_dir(on ? "debris_on" : "debris_off");
    const CliRun r = run(args + " --set imagery.debris_on_ice=" + (on ? "true" : "false") +
                         " --layers " + dir + " --stats " + dir + "/s.json -o " + dir + "/p.png");
    ASSERT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
    const double share =
        nlohmann::json::parse(slurp(dir + "/s.json"))["palettes"]["imagery"]["debris_share"];
    const std::vector<int> k = classes_at(dir, points);
    ASSERT_EQ(k.size(), 2u);
    EXPECT_EQ(k[0], on ? int(Class::rock) : int(Class::snow)) << "the tongue below Lobuche";
    EXPECT_EQ(k[1], int(Class::snow)) << "the Western Cwm";
    if (on) {
      EXPECT_GT(share, 0.02);
      EXPECT_LT(share, 0.3);
    } else {
      EXPECT_EQ(share, 0.0);
    }
  }
}

TEST(ImageryCli, BadImageryIsOneLineAndNoFile) {
  const std::string dir = fresh_dir("imagery_bad");
  const std::string out = dir + "/p.png";
  struct Case {
    std::string extra, says;
  };
  const std::vector<Case> cases = {
      {" --imagery " + dir + "/nope.tif", "nope.tif"},
      {" --imagery " + kImage + " --set imagery.bands=1,2", "imagery.bands"},
      {" --imagery " + kImage + " --set imagery.strength=2", "imagery.strength"},
      {" --imagery " + repo_data("zion_srtm.tif"), "imagery.bands"},  // one band
      {" --imagery " + repo_data("mt_rainier_srtm3.tif"), "imagery.bands"},
  };
  for (const Case& c : cases) {
    const CliRun r = run(kZionArgs + c.extra + " --quiet -o " + out);
    EXPECT_EQ(r.code, 2) << c.extra;
    ASSERT_EQ(r.err.size(), 1u) << c.extra;
    EXPECT_NE(r.err[0].find(c.says), std::string::npos) << r.err[0];
    EXPECT_FALSE(std::filesystem::exists(out)) << c.extra;
  }
  // An image of other ground.
  const std::string far = "render " + repo_data("mt_rainier_srtm3.tif") + " --imagery " + kImage +
                          " --size 160x100 --quiet -o " + out;
  const CliRun r = run(far);
  EXPECT_EQ(r.code, 2);
  ASSERT_EQ(r.err.size(), 1u);
  EXPECT_NE(r.err[0].find("same ground"), std::string::npos) << r.err[0];
}

}  // namespace
}  // namespace panomap
