// Tiled rendering (issue 18): the tile grid, and tiled paintings against untiled ones with
// tiny tiles, so that seams are everywhere.
#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app/tiles.h"
#include "cli_util.h"
#include "io/image_io.h"

namespace panomap {
namespace {
using namespace panomap::test;

TEST(TileGrid, CoversThePictureOnceOnWholeBlocks) {
  const TileGrid g = tile_grid(1000, 700, 300, 70, 64);
  EXPECT_EQ(g.tile_size, 320);  // rounded up to whole blocks
  EXPECT_EQ(g.halo, 128);
  Image<int> cover(1000, 700, 0);
  for (size_t k = 0; k < g.tiles.size(); ++k) {
    const PixelWindow t = g.tiles[k], w = g.window(k);
    EXPECT_EQ(t.x0 % 64, 0);
    EXPECT_EQ(t.y0 % 64, 0);
    EXPECT_EQ(w.x0 % 64, 0) << "a window starts on the blocks' grid";
    EXPECT_EQ(w.y0 % 64, 0);
    EXPECT_LE(w.x0, t.x0);
    EXPECT_LE(w.y0, t.y0);
    EXPECT_GE(w.x1(), t.x1());
    EXPECT_GE(w.y1(), t.y1());
    EXPECT_TRUE(w.x0 == 0 || t.x0 - w.x0 == 128);
    EXPECT_TRUE(w.x1() == 1000 || w.x1() - t.x1() == 128);
    for (int y = t.y0; y < t.y1(); ++y)
      for (int x = t.x0; x < t.x1(); ++x) cover(x, y)++;
  }
  for (size_t i = 0; i < cover.size(); ++i) ASSERT_EQ(cover[i], 1) << i;
}

TEST(TileGrid, SeamDifferenceSeparatesTheBands) {
  Image<Rgba8> a(64, 64, Rgba8{100, 100, 100, 255}), b = a;
  for (int y = 0; y < 64; ++y) b(31, y) = b(32, y) = Rgba8{130, 130, 130, 255};  // the seam
  b(10, 10) = Rgba8{103, 103, 103, 255};
  const SeamDifference s = seam_difference(a, b, tile_grid(64, 64, 32, 0, 1), 2);
  EXPECT_EQ(s.near_pixels, 64 * 4 * 2 - 16);  // the cross of the seams, 2 px on each side
  EXPECT_GT(s.near_seams, 10 * s.elsewhere);
  EXPECT_GT(s.elsewhere, 0);
}

const std::string kArgs = " --size 800x500 --seed 5 --quiet";

// One untiled and one tiled painting of Zion (with its land cover), rendered once.
struct Paintings {
  std::string dir = fresh_dir("tiles");
  std::string untiled = dir + "/untiled.png", tiled = dir + "/tiled.png";
  Paintings() {
    const std::string in = "render " + kZion + " --landcover " + repo_data("zion_nlcd2011.tif");
    EXPECT_EQ(run(in + kArgs + " --stats " + dir + "/untiled.json -o " + untiled).code, 0);
    EXPECT_EQ(run(in + kArgs + " --tile-size 128 --stats " + dir + "/tiled.json -o " + tiled).code,
              0);
  }
};
const Paintings& paintings() {
  static const Paintings p;
  return p;
}

TEST(Tiles, SeamsCannotBeSeen) {
  const Paintings& p = paintings();
  const Image<Rgba8> a = read_rgba(p.tiled), b = read_rgba(p.untiled);
  const SeamDifference s = seam_difference(a, b, tile_grid(800, 500, 128, 0, 1));
  // Within 16 px of a seam no worse than elsewhere (issue 18: 1.5 x); where the pictures are
  // all but identical, both are a fraction of a level.
  EXPECT_TRUE(s.near_seams <= 1.5 * s.elsewhere || s.near_seams < 0.25)
      << s.near_seams << " near the seams, " << s.elsewhere << " elsewhere";
  EXPECT_LT(s.elsewhere, 3.0) << "the tiles paint the same picture";
  RecordProperty("near_seams", std::to_string(s.near_seams));
  RecordProperty("elsewhere", std::to_string(s.elsewhere));
  std::printf("seams: %.3f near, %.3f elsewhere\n", s.near_seams, s.elsewhere);
}

TEST(Tiles, StatsListTheTiles) {
  const Paintings& p = paintings();
  const nlohmann::json j = nlohmann::json::parse(slurp(p.dir + "/tiled.json"));
  EXPECT_EQ(j["tile_size"], 128);
  ASSERT_EQ(j["tiles"].size(), 7u * 4u) << "800 x 500 in tiles of 128";
  EXPECT_EQ(j["tiles"][0], nlohmann::json({0, 0, 128, 128}));
  EXPECT_EQ(j["tiles"].back(), nlohmann::json({768, 384, 800, 500}));
  const std::string cmd = "/usr/bin/python3 -m jsonschema -i " + p.dir + "/tiled.json " +
                          std::string(PANOMAP_SOURCE_DIR) + "/docs/stats.schema.json 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

// The tiles' own counts add up to the picture's (issue 18: the tiled render passes the
// painting's own criteria). At this size the pre-pass is the picture, so the tones are the
// untiled ones exactly; strokes and trees near a seam may differ by a few.
TEST(Tiles, StatsAddUpToThePicturesCriteria) {
  const Paintings& p = paintings();
  const nlohmann::json t = nlohmann::json::parse(slurp(p.dir + "/tiled.json"));
  const nlohmann::json u = nlohmann::json::parse(slurp(p.dir + "/untiled.json"));
  ASSERT_TRUE(t.contains("tones") && t.contains("trees") && t.contains("strokes"));
  int sets = 0;
  for (const auto& [cls, v] : u["tones"].items())
    for (const char* sh : {"light", "shade"}) {
      const auto &a = t["tones"][cls][sh], &b = v[sh];
      EXPECT_EQ(a["count"], b["count"]) << cls << " " << sh;
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(a["fractions"][k].get<double>(), b["fractions"][k].get<double>(), 1e-5);
        if (b["count"].get<int64_t>() > 3000) {
          EXPECT_NEAR(a["fractions"][k].get<double>(), 1.0 / 3, 0.01) << cls << " thirds";
          ++sets;
        }
      }
    }
  EXPECT_GE(sets, 6) << "at least two sets big enough to show their thirds";
  auto near = [](const nlohmann::json& a, const nlohmann::json& b, double rel) {
    const double x = a.get<double>(), y = b.get<double>();
    return std::abs(x - y) <= rel * std::max(std::abs(y), 1e-9);
  };
  EXPECT_GT(u["trees"]["count"].get<int>(), 500);
  EXPECT_TRUE(near(t["trees"]["count"], u["trees"]["count"], 0.02)) << t["trees"];
  EXPECT_TRUE(near(t["trees"]["density_cv"], u["trees"]["density_cv"], 0.1)) << t["trees"];
  EXPECT_GT(t["trees"]["jittered_density_cv"].get<double>(), 0);
  EXPECT_TRUE(near(t["fall_lines"]["count"], u["fall_lines"]["count"], 0.02)) << t["fall_lines"];
  EXPECT_TRUE(near(t["fall_lines"]["mean_length_px"], u["fall_lines"]["mean_length_px"], 0.05));
  for (const char* l : {"rock", "water"}) {
    const auto &a = t["strokes"][l], &b = u["strokes"][l];
    EXPECT_GT(b["count"].get<int>(), 20) << l;
    EXPECT_TRUE(near(a["count"], b["count"], 0.05)) << l << " " << a << " vs " << b;
    EXPECT_NEAR(a["coverage"].get<double>(), b["coverage"].get<double>(), 0.02) << l;
    EXPECT_TRUE(near(a["mean_visible_length_px"], b["mean_visible_length_px"], 0.05)) << l;
  }
}

TEST(Tiles, SameForOneAndTwoThreads) {
  const std::string dir = fresh_dir("tiles_threads");
  const std::string in = "render " + kZion + kArgs + " --tile-size 192";
  ASSERT_EQ(run(in + " --threads 1 -o " + dir + "/a.png").code, 0);
  ASSERT_EQ(run(in + " --threads 2 -o " + dir + "/b.png").code, 0);
  EXPECT_EQ(slurp(dir + "/a.png"), slurp(dir + "/b.png"));
}

TEST(Tiles, TiffIsACloudOptimizedGeoTiff) {
  const std::string dir = fresh_dir("tiles_tif");
  ASSERT_EQ(
      run("render " + kZion + " --size 1200x800 --quiet --tile-size 512 -o " + dir + "/p.tif").code,
      0);
  GDALAllRegister();
  GDALDataset* ds = GDALDataset::Open((dir + "/p.tif").c_str(), GDAL_OF_RASTER);
  ASSERT_NE(ds, nullptr);
  EXPECT_EQ(ds->GetRasterXSize(), 1200);
  EXPECT_EQ(ds->GetRasterYSize(), 800);
  EXPECT_EQ(ds->GetRasterCount(), 3);
  EXPECT_GE(ds->GetRasterBand(1)->GetOverviewCount(), 1) << "overviews";
  const char* layout = ds->GetMetadataItem("LAYOUT", "IMAGE_STRUCTURE");
  EXPECT_STREQ(layout ? layout : "", "COG");
  GDALClose(ds);
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string()[0] == '.', false) << "no scratch file left";
}

TEST(Tiles, VectorOutputIsRefusedOneLine) {
  const std::string dir = fresh_dir("tiles_svg");
  const CliRun r = run("render " + kZion + " --size 400x300 --tile-size 128 -o " + dir + "/p.svg");
  EXPECT_EQ(r.code, 2);
  ASSERT_EQ(r.err.size(), 1u);
  EXPECT_NE(r.err[0].find("--tile-size"), std::string::npos) << r.err[0];
  EXPECT_FALSE(fs::exists(dir + "/p.svg"));
}

// Across machines: plan, each tile on its own, assemble; and the same on Dask. Both give the
// single-process tiled render's pixels.
TEST(Plan, TilesAndDaskGiveTheSingleProcessPixels) {
  const std::string dir = fresh_dir("plan");
  const std::string in = kZion + kArgs + " --tile-size 256";
  ASSERT_EQ(run("render " + in + " -o " + dir + "/single.png").code, 0);
  const CliRun p = run("plan " + in + " -o " + dir + "/plan.json");
  ASSERT_EQ(p.code, 0) << (p.err.empty() ? "" : p.err[0]);
  const nlohmann::json plan = nlohmann::json::parse(slurp(dir + "/plan.json"));
  ASSERT_EQ(plan["tiles"].size(), 8u);  // 800 x 500 in 256: 4 x 2
  for (int k = 0; k < 8; ++k) {
    const CliRun t = run("render --plan " + dir + "/plan.json --tile " + std::to_string(k));
    ASSERT_EQ(t.code, 0) << (t.err.empty() ? "" : t.err[0]);
  }
  ASSERT_EQ(run("assemble " + dir + "/plan.json -o " + dir + "/poster.png").code, 0);
  EXPECT_EQ(slurp(dir + "/poster.png"), slurp(dir + "/single.png"));
  const std::string dask = std::string(PANOMAP_SOURCE_DIR) + "/scripts/render-dask " + dir +
                           "/plan.json --tiles " + dir + "/dask --workers 1 --panomap " +
                           PANOMAP_BINARY + " -o " + dir + "/dask.png >/dev/null 2>&1";
  ASSERT_EQ(std::system(dask.c_str()), 0) << dask;
  EXPECT_EQ(slurp(dir + "/dask.png"), slurp(dir + "/single.png"));
}

TEST(Plan, BadPlansAndTilesGetOneLine) {
  const std::string dir = fresh_dir("plan_bad");
  const std::string junk = write_text_file("junk.json", "{ not json");
  CliRun r = run("render --plan " + junk + " --tile 0 -o " + dir + "/t.tif");
  EXPECT_EQ(r.code, 2);
  ASSERT_EQ(r.err.size(), 1u);
  EXPECT_NE(r.err[0].find("junk.json"), std::string::npos) << r.err[0];
  ASSERT_EQ(
      run("plan " + kZion + " --size 400x300 --tile-size 256 --quiet -o " + dir + "/plan.json")
          .code,
      0);
  r = run("render --plan " + dir + "/plan.json --tile 9 --quiet");
  EXPECT_EQ(r.code, 2);
  ASSERT_EQ(r.err.size(), 1u);
  EXPECT_NE(r.err[0].find("--tile 9"), std::string::npos) << r.err[0];
  r = run("render --plan " + dir + "/plan.json --quiet");
  EXPECT_EQ(r.code, 2) << "no --tile";
  r = run("assemble " + dir + "/plan.json -o " + dir + "/poster.tif");
  EXPECT_EQ(r.code, 2);
  ASSERT_EQ(r.err.size(), 1u);
  EXPECT_NE(r.err[0].find("tile_0.tif"), std::string::npos) << r.err[0];
  EXPECT_FALSE(fs::exists(dir + "/poster.tif"));
  // A damaged plan is the user's file: exit 2 and a line naming the file and the field, never
  // an internal error (issue 43).
  const nlohmann::json good = nlohmann::json::parse(slurp(dir + "/plan.json"));
  auto damaged = [&](const std::string& name, auto&& damage) -> std::string {
    nlohmann::json j = good;
    damage(j);
    const std::string p = write_text_file(name + ".json", j.dump());
    const CliRun d =
        run("render --plan " + p + " --tile 0 --quiet -o " + dir + "/" + name + ".tif");
    EXPECT_EQ(d.code, 2) << name;
    if (d.err.size() != 1u) {
      ADD_FAILURE() << name << ": " << d.err.size() << " lines";
      return {};
    }
    EXPECT_NE(d.err[0].find(name + ".json"), std::string::npos) << d.err[0];
    return d.err[0];
  };
  EXPECT_NE(damaged("cuts", [](auto& j) { j["stats"]["tone_cuts"].erase(0); }).find("\"stats\""),
            std::string::npos);
  EXPECT_NE(damaged("tile0", [](auto& j) { j["tile_size"] = 0; }).find("\"image\""),
            std::string::npos);
  EXPECT_NE(damaged("camera", [](auto& j) { j["camera"]["eye"] = "north"; }).find("\"camera\""),
            std::string::npos);
  EXPECT_NE(damaged("beyond",
                    [](auto& j) {
                      j["beyond"] = {{"width", 4}, {"height", 4}, {"runs", {{9, 0, 3}}}};
                    })
                .find("\"beyond\""),
            std::string::npos);
}

}  // namespace
}  // namespace panomap
