// The command line end to end: undeclared sentinels and --nodata, bad input (one line, exit 2, no
// output file), the --stats schema, determinism across thread counts, layer files that composite to
// `final`, and a golden image.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <OpenImageIO/imageio.h>
#include <gdal_utils.h>

#include <nlohmann/json.hpp>

#include "app/pipeline.h"
#include "cli_util.h"
#include "compose/composite.h"
#include "io/image_io.h"
#include "io/layers.h"

namespace panomap {
namespace fs = std::filesystem;
using namespace test;

TEST(Cli, HelpAndVersionExitZero) {
  const CliRun v = run("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_EQ(v.out.rfind(std::string("panomap ") + PANOMAP_VERSION + " (commit ", 0), 0u) << v.out;
  EXPECT_EQ(run("render --help").code, 0);
  EXPECT_EQ(run("info --help").code, 0);
}

// --version and --help read no data files, and a missing data folder is one line and exit 1,
// never an exception out of main (issue 43).
TEST(Cli, VersionAndHelpNeedNoDataFolder) {
  const std::string nowhere = "env PANOMAP_DATA_DIR=" + fresh_dir("no_data") + " " + PANOMAP_BINARY;
  EXPECT_EQ(run_binary(nowhere, "--version").code, 0);
  EXPECT_EQ(run_binary(nowhere, "render --help").code, 0);
  const CliRun r = run_binary(nowhere, "render " + kZion + kSmall + " -o " + temp_dir() + "/x.png");
  EXPECT_EQ(r.code, 1);
  ASSERT_EQ(r.err.size(), 1u);
  EXPECT_NE(r.err[0].find("PANOMAP_DATA_DIR"), std::string::npos) << r.err[0];
  EXPECT_EQ(r.err[0].find("terminate"), std::string::npos) << r.err[0];
}

TEST(Cli, FlatDemPaintsAndRotatedGeotransformIsWarped) {
  TiffSpec flat;  // the smallest DEM the CLI paints: 16 x 16
  flat.width = flat.height = 16;
  flat.values.assign(256, 1500.0f);
  const std::string dir = fresh_dir("flat");
  CliRun r = run("render " + write_tiff("flat.tif", flat) + kSmall + " -o " + dir + "/flat.png");
  ASSERT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
  const Image<Rgba8> f = read_rgba(dir + "/flat.png");
  int64_t lit = 0;  // the flat plain fills the lower part of the picture
  for (int x = 0; x < f.width(); ++x) lit += f(x, f.height() - 2).a == 255;
  EXPECT_EQ(lit, f.width());
  // A grid rotated by atan(8 / 25) = 17.7 degrees, cells of 26.25 m: warped north up onto
  // square cells of that size; the rotated square's corners leave 1 - 900 / 37.7^2 = 37 % of
  // the bounding grid outside the data, as frame.
  TiffSpec rot;
  rot.width = rot.height = 30;
  rot.gt = {500000, 25, 8, 5200000, 8, -25};
  CliRun rr = run("render " + write_tiff("rot.tif", rot) + kSmall + " --stats " + dir +
                  "/rot.json -o " + dir + "/rot.png");
  ASSERT_EQ(rr.code, 0) << (rr.err.empty() ? "" : rr.err[0]);
  const nlohmann::json in = nlohmann::json::parse(slurp(dir + "/rot.json"))["input"];
  EXPECT_NEAR(in["metres_per_pixel"].get<double>(), std::hypot(25.0, 8.0), 0.1);
  EXPECT_NEAR(in["grid_width"].get<int>(), 38, 1);
  EXPECT_EQ(in["grid_width"], in["grid_height"]);
  EXPECT_NEAR(in["nodata"]["frame"].get<double>(), 1 - 900 / (37.7 * 37.7), 0.03);
  EXPECT_DOUBLE_EQ(in["elevation_min_m"].get<double>(), 100);  // the ramp 100 + 3x + 2y
  EXPECT_DOUBLE_EQ(in["elevation_max_m"].get<double>(), 245);
}

// Zion cut into two tiles paints byte for byte like Zion in one file.
TEST(Cli, TilesPaintLikeTheWholeRaster) {
  gdal_init();
  const std::string dir = fresh_dir("tiles");
  auto cut = [&](const std::string& name, int x0, int w) {
    const std::string out = dir + "/" + name;
    std::vector<std::string> args = {"-srcwin", std::to_string(x0), "0", std::to_string(w), "457"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    GDALTranslateOptions* o = GDALTranslateOptionsNew(argv.data(), nullptr);
    GDALDatasetH src = GDALOpen(kZion.c_str(), GA_ReadOnly);
    GDALClose(GDALTranslate(out.c_str(), src, o, nullptr));
    GDALClose(src);
    GDALTranslateOptionsFree(o);
    return out;
  };
  const std::string west = cut("west.tif", 0, 250), east = cut("east.tif", 250, 215);
  CliRun a = run("render " + west + " " + east + kSmall + " -o " + dir + "/tiles.png");
  ASSERT_EQ(a.code, 0) << (a.err.empty() ? "" : a.err[0]);
  CliRun b = run("render " + kZion + kSmall + " -o " + dir + "/whole.png");
  ASSERT_EQ(b.code, 0);
  EXPECT_EQ(slurp(dir + "/tiles.png"), slurp(dir + "/whole.png"));
}

// An undeclared -9999 block paints with one warning naming the value and --nodata; with
// --nodata -9999 there is no warning and the same picture; the DEM is never written.
TEST(Cli, UndeclaredSentinelWarnsOnceAndNodataFlagAgrees) {
  TiffSpec s = golden_terrain();
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 30; ++x) s.values[size_t(y * 96 + x)] = -9999;
  const std::string dem = write_tiff("sentinel.tif", s), dir = fresh_dir("sentinel");
  const std::string before = slurp(dem);
  CliRun a = run("render " + dem + kSmall + " -o " + dir + "/a.png");
  EXPECT_EQ(a.code, 0);
  ASSERT_EQ(a.err.size(), 1u);
  EXPECT_NE(a.err[0].find("-9999"), std::string::npos) << a.err[0];
  EXPECT_NE(a.err[0].find("--nodata"), std::string::npos) << a.err[0];
  CliRun b = run("render " + dem + kSmall + " --nodata -9999 -o " + dir + "/b.png");
  EXPECT_EQ(b.code, 0);
  EXPECT_TRUE(b.err.empty()) << b.err[0];
  EXPECT_EQ(slurp(dir + "/a.png"), slurp(dir + "/b.png"));
  EXPECT_EQ(slurp(dem), before);
}

// --print sets the pixel size from paper at --dpi, and the file carries the resolution.
TEST(Cli, PrintSizeAndResolution) {
  const std::string dir = fresh_dir("print");
  ASSERT_EQ(run("render " + kZion + " --print 2x1.5in --dpi 100 --quiet -o " + dir + "/p.png").code,
            0);
  auto in = OIIO::ImageInput::open(dir + "/p.png");
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().width, 200);
  EXPECT_EQ(in->spec().height, 150);
  EXPECT_NEAR(in->spec().get_float_attribute("XResolution"), 100, 0.5);
  ASSERT_EQ(
      run("render " + kZion + " --print 50.8x38.1mm --dpi 100 --quiet -o " + dir + "/q.tif").code,
      0);
  auto tif = OIIO::ImageInput::open(dir + "/q.tif");
  ASSERT_TRUE(tif);
  EXPECT_EQ(tif->spec().width, 200);
  EXPECT_NEAR(tif->spec().get_float_attribute("XResolution"), 100, 0.01);
  EXPECT_EQ(tif->spec().get_string_attribute("ResolutionUnit"), "in");
}

// A .tif painting has real 16-bit values: levels between the 8-bit steps (its sky gradient
// has more distinct levels than the PNG's), and rounded to 8 bits it is the PNG within 1 DN.
TEST(Cli, TiffIsTrueSixteenBit) {
  const std::string dir = fresh_dir("tif16");
  const std::string args = "render " + kZion + " --size 200x400 --set camera.sky_band=0.6 --quiet";
  ASSERT_EQ(run(args + " -o " + dir + "/p.tif").code, 0);
  ASSERT_EQ(run(args + " -o " + dir + "/p.png").code, 0);
  auto in = OIIO::ImageInput::open(dir + "/p.tif");
  ASSERT_TRUE(in);
  ASSERT_EQ(in->spec().format, OIIO::TypeDesc::UINT16);
  std::vector<uint16_t> px(size_t(200) * 400 * 3);
  ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT16, px.data()));
  const Image<Rgba8> png = read_rgba(dir + "/p.png");
  std::set<uint16_t> levels16;
  std::set<uint8_t> levels8;
  int64_t off_step = 0;
  double diff = 0;
  for (int y = 0; y < 400; ++y)
    for (int x = 0; x < 200; ++x) {
      const size_t i = (size_t(y) * 200 + x) * 3;
      off_step += px[i + 2] % 257 != 0;
      diff += std::abs(px[i + 2] / 257.0 - png(x, y).b);
      if (x == 100 && y < 200) {
        levels16.insert(px[i + 2]);
        levels8.insert(png(x, y).b);
      }
    }
  EXPECT_GT(off_step, 200 * 400 / 2) << "mostly values between the 8-bit steps";
  EXPECT_GT(levels16.size(), levels8.size() + 20);
  EXPECT_LT(diff / (200 * 400), 1.0);
}

// The frame is filled on awkward DEMs too: a rotated geotransform, a wide shallow strip and two
// tiles with a gap between them. Frame fill as tools/figures.cpp measures it: the bottom row and
// the side columns below the horizon (the median first terrain row) show terrain.
// nth_element reorders `tops`, so each side's own top is found again.
TEST(Cli, FrameIsFilledOnAwkwardDems) {
  gdal_init();
  TiffSpec rot = golden_terrain();
  rot.gt = {500000, 190, 60, 5200000, 60, -190};
  TiffSpec wide = golden_terrain();  // 96 x 24 cells of 200 m
  wide.height = 24;
  wide.values.resize(96 * 24);
  TiffSpec left = golden_terrain(), right = golden_terrain();
  left.width = right.width = 40;
  left.values.clear();
  right.values.clear();
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 40; ++x) {
      left.values.push_back(golden_terrain().values[size_t(y * 96 + x)]);
      right.values.push_back(golden_terrain().values[size_t(y * 96 + x + 56)]);
    }
  right.gt[0] += 56 * 200;
  const std::string gap = write_tiff("gap_l.tif", left) + " " + write_tiff("gap_r.tif", right);
  for (auto [name, dem] : {std::pair{"rotated", write_tiff("frame_rot.tif", rot)},
                           std::pair{"wide", write_tiff("frame_wide.tif", wide)},
                           std::pair{"tiles with a gap", gap}}) {
    SCOPED_TRACE(name);
    const std::string dir = fresh_dir("frame");
    ASSERT_EQ(run("render " + dem + " --size 320x200 --quiet --layers " + dir).code, 0);
    auto in = OIIO::ImageInput::open(dir + "/depth.tif");
    ASSERT_TRUE(in);
    const int w = in->spec().width, h = in->spec().height;
    std::vector<float> d(size_t(w) * h);
    ASSERT_TRUE(in->read_image(0, 0, 0, 1, OIIO::TypeDesc::FLOAT, d.data()));
    auto terrain = [&](int x, int y) { return d[size_t(y) * w + x] > 0; };
    std::vector<int> tops;
    for (int x = 0; x < w; ++x) {
      int y = 0;
      while (y < h && !terrain(x, y)) ++y;
      tops.push_back(y);
    }
    std::nth_element(tops.begin(), tops.begin() + w / 2, tops.end());
    int border = 0, filled = 0;
    for (int x = 0; x < w; ++x) border += 1, filled += terrain(x, h - 1);
    const int horizon = tops[size_t(w / 2)];
    for (int x : {0, w - 1}) {  // a skyline sloping down at a side: from its own top, <= h/10
      int top = 0;
      while (top < h && !terrain(x, top)) ++top;
      for (int y = std::min(std::max(horizon, top), horizon + h / 10); y < h - 1; ++y)
        border += 1, filled += terrain(x, y);
    }
    EXPECT_GE(double(filled) / border, 0.99);
  }
}

TEST(Cli, UnknownLandcoverCodesWarnAndPaint) {
  TiffSpec lc;
  lc.gt = {-113.24, 0.004, 0, 37.51, 0, -0.004};
  lc.epsg = 4326;
  lc.width = lc.height = 100;
  lc.values.assign(10000, 42.0f);
  for (int i = 0; i < 500; ++i) lc.values[size_t(i)] = 77;  // not an NLCD code
  const std::string dir = fresh_dir("lc");
  CliRun r = run("render " + kZion + " --landcover " + write_tiff("lc.tif", lc) +
                 " --size 160x110 -o " + dir + "/p.png --quiet");
  EXPECT_EQ(r.code, 0);
  ASSERT_EQ(r.err.size(), 1u);
  EXPECT_NE(r.err[0].find("77"), std::string::npos) << r.err[0];
}

// An ESA WorldCover raster: with its legend named, its codes are classes (no warning, tree
// cover and shrubland where they lie); read as NLCD, the same codes are unknown and said so.
TEST(Cli, WorldCoverLegendMapsItsCodes) {
  TiffSpec lc;
  lc.gt = {-113.24, 0.004, 0, 37.51, 0, -0.004};
  lc.epsg = 4326;
  lc.width = lc.height = 100;
  lc.values.assign(10000, 10.0f);  // tree cover, then shrubland and a patch of bare ground
  for (int y = 0; y < 100; ++y)
    for (int x = 50; x < 100; ++x)
      lc.values[size_t(y * 100 + x)] = x < 60 && y > 40 && y < 60 ? 60 : 20;
  const std::string dir = fresh_dir("worldcover"), path = write_tiff("wc.tif", lc);
  CliRun r = run("render " + kZion + " --landcover " + path +
                 " --set landcover.legend=worldcover --set classify.cliff_slope_deg=90 --size "
                 "160x110 --stats " +
                 dir + "/s.json -o " + dir + "/p.png --quiet");
  ASSERT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
  EXPECT_TRUE(r.err.empty()) << r.err[0];
  const auto j = nlohmann::json::parse(slurp(dir + "/s.json"));
  EXPECT_GT(j["classes"]["evergreen"].get<double>(), 0.4);
  EXPECT_GT(j["classes"]["shrub"].get<double>(), 0.4);
  r = run("render " + kZion + " --landcover " + path + " --size 160x110 -o " + dir +
          "/q.png --quiet");
  EXPECT_EQ(r.code, 0);
  ASSERT_EQ(r.err.size(), 1u);
  EXPECT_NE(r.err[0].find("landcover.codes"), std::string::npos) << r.err[0];
  // The warning names the legend whose codes these all are (60 is not a CORINE grid code).
  EXPECT_NE(r.err[0].find("landcover.legend = \"worldcover\""), std::string::npos) << r.err[0];
}

TEST(Cli, StatsValidateAgainstTheSchema) {
  const std::string dir = fresh_dir("stats");
  // With imagery, so that its report is checked too.
  CliRun r = run("render " + kZion + " --landcover " + repo_data("zion_nlcd2011.tif") +
                 " --imagery " + repo_data("zion_landsat8_rgb_90m.tif") +
                 " --size 320x220 --quiet --stats " + dir + "/s.json -o " + dir + "/p.png");
  ASSERT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
  const std::string cmd = "/usr/bin/python3 -m jsonschema -i " + dir + "/s.json " +
                          std::string(PANOMAP_SOURCE_DIR) + "/docs/stats.schema.json 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  // A broken report must fail the same validation (the check can fail).
  std::ofstream(dir + "/bad.json") << "{\"input\": {\"width\": \"wide\"}}";
  const std::string bad = "/usr/bin/python3 -m jsonschema -i " + dir + "/bad.json " +
                          std::string(PANOMAP_SOURCE_DIR) +
                          "/docs/stats.schema.json >/dev/null 2>&1";
  EXPECT_NE(std::system(bad.c_str()), 0);
}

TEST(Cli, IdenticalForOneAndTwoThreads) {
  const std::string dir = fresh_dir("threads");
  const std::string base = "render " + kZion + " --size 400x260 --quiet ";
  ASSERT_EQ(run(base + "--seed 7 --threads 1 -o " + dir + "/a.png").code, 0);
  ASSERT_EQ(run(base + "--seed 7 --threads 2 -o " + dir + "/b.png").code, 0);
  EXPECT_EQ(slurp(dir + "/a.png"), slurp(dir + "/b.png"));
  ASSERT_EQ(run(base + "--threads 2 --seed 8 -o " + dir + "/c.png").code, 0);
  EXPECT_NE(slurp(dir + "/a.png"), slurp(dir + "/c.png"));
}

TEST(Cli, LayerFilesCompositeToFinal) {
  const std::string dir = fresh_dir("layers");
  CliRun r =
      run("render " + repo_data("mt_rainier_srtm3.tif") + " --size 400x270 --quiet --layers " +
          dir + " --stats " + dir + "/s.json -o " + dir + "/out.png");
  ASSERT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
  std::vector<Image<Rgba8>> layers;
  for (const char* n : {"sky", "base", "water", "rock", "snow", "trees"})
    layers.push_back(read_rgba(dir + "/" + n + ".png"));
  std::vector<const Image<Rgba8>*> ptrs;
  for (auto& l : layers) ptrs.push_back(&l);
  Image<Rgba8> mine = composite(ptrs);
  Image<Rgba8> fin = read_rgba(dir + "/final.png");
  int worst = 0;
  for (size_t i = 0; i < fin.size(); ++i)
    worst = std::max({worst, std::abs(mine[i].r - fin[i].r), std::abs(mine[i].g - fin[i].g),
                      std::abs(mine[i].b - fin[i].b)});
  EXPECT_LE(worst, 1);
  // Each channel file is the picture's size and holds what its name says.
  auto spec_of = [&](const std::string& n) {
    auto in = OIIO::ImageInput::open(dir + "/" + n);
    EXPECT_TRUE(in) << n;
    return in ? in->spec() : OIIO::ImageSpec();
  };
  for (const char* n :
       {"luminance.png", "normal.png", "gradient.tif", "depth.tif", "class.tif", "shade.png",
        "tone.png", "fall_lines.png", "fall_lines_id.tif", "facing.tif", "gbuffer.exr"}) {
    const OIIO::ImageSpec sp = spec_of(n);
    EXPECT_EQ(sp.width, 400) << n;
    EXPECT_EQ(sp.height, 270) << n;
  }
  EXPECT_EQ(spec_of("gradient.tif").nchannels, 2);
  EXPECT_EQ(spec_of("normal.png").nchannels, 3);
  const OIIO::ImageSpec exr = spec_of("gbuffer.exr");
  for (const char* ch : {"Y", "N.X", "gradient.X", "gradient.Y", "Z", "elevation", "class"})
    EXPECT_GE(exr.channelindex(ch), 0) << ch;
  // The classes are codes of the report's class_codes, sky included; the tones are 0, 1, 2.
  const nlohmann::json st = nlohmann::json::parse(slurp(dir + "/s.json"));
  std::set<int> codes, seen;
  for (const auto& [name, code] : st["class_codes"].items()) codes.insert(code.get<int>());
  {
    auto in = OIIO::ImageInput::open(dir + "/class.tif");
    std::vector<uint8_t> px(size_t(400 * 270));
    ASSERT_TRUE(in->read_image(0, 0, 0, 1, OIIO::TypeDesc::UINT8, px.data()));
    for (uint8_t v : px) seen.insert(v);
  }
  for (int v : seen) EXPECT_TRUE(codes.count(v)) << "class code " << v;
  EXPECT_GE(seen.size(), 3u) << "sky, forest and snow at least";
  // One row per tree, as many as the report counts.
  const std::string csv = slurp(dir + "/tree_seeds.csv");
  EXPECT_EQ(csv.rfind("x,y,distance,facing,class,size\n", 0), 0u);
  EXPECT_EQ(int64_t(std::count(csv.begin(), csv.end(), '\n')) - 1,
            st["trees"]["count"].get<int64_t>());
  // Every file --layers writes is one the clash check knows of.
  const auto& names = layer_file_names();
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n == "out.png" || n == "s.json") continue;
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
}

// Golden image of a small synthetic terrain. Tolerance: Embree and the compiler may move a
// hit by a ULP, which can flip a tone or a stroke at a boundary, so at most 1 % of the pixels
// may differ by more than 24/255 in a channel and the mean difference stays under 1.5/255.
// Regenerate with PANOMAP_UPDATE_GOLDEN=1 after an intended change, and look at it.
TEST(Cli, GoldenSyntheticTerrain) {
  const std::string dem = write_tiff("golden_dem.tif", golden_terrain());
  const std::string dir = fresh_dir("golden");
  const std::string args = "render " + dem + " --size 320x220 --quiet --seed 3 -o ";
  ASSERT_EQ(run(args + dir + "/a.png").code, 0);
  ASSERT_EQ(run(args + dir + "/b.png").code, 0);
  EXPECT_EQ(slurp(dir + "/a.png"), slurp(dir + "/b.png")) << "same seed, same image";
  const std::string golden = std::string(PANOMAP_SOURCE_DIR) + "/tests/golden/synthetic.png";
  if (std::getenv("PANOMAP_UPDATE_GOLDEN"))
    fs::copy_file(dir + "/a.png", golden, fs::copy_options::overwrite_existing);
  Image<Rgba8> got = read_rgba(dir + "/a.png"), want = read_rgba(golden);
  ASSERT_EQ(got.width(), want.width());
  ASSERT_EQ(got.height(), want.height());
  double sum = 0;
  int64_t big = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    int d = std::max({std::abs(got[i].r - want[i].r), std::abs(got[i].g - want[i].g),
                      std::abs(got[i].b - want[i].b)});
    sum += d;
    big += d > 24;
  }
  EXPECT_LT(sum / double(got.size()), 1.5);
  EXPECT_LE(double(big) / double(got.size()), 0.01);
}

TEST(Cli, InfoDescribesTheDem) {
  CliRun r = run("info " + repo_data("mt_st_helens_10m.dem") + " --quiet");
  ASSERT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("elevation"), std::string::npos);
  EXPECT_NE(r.out.find("light"), std::string::npos);
  EXPECT_NE(r.out.find("2.24 %"), std::string::npos) << r.out;
}

TEST(Cli, TransferSubcommandAndColorTarget) {
  const std::string dir = fresh_dir("transfer");
  ASSERT_EQ(run("render " + kZion + " --size 200x140 --quiet -o " + dir + "/src.png").code, 0);
  Image<Rgba8> warm(64, 64);
  for (size_t i = 0; i < warm.size(); ++i)
    warm[i] = {uint8_t(180 + i % 60), uint8_t(90 + i % 40), 40, 255};
  write_rgba(dir + "/target.png", warm, false);
  CliRun t = run("transfer " + dir + "/src.png " + dir + "/target.png -o " + dir + "/out.png");
  ASSERT_EQ(t.code, 0) << (t.err.empty() ? "" : t.err[0]);
  Image<Rgba8> src = read_rgba(dir + "/src.png"), out = read_rgba(dir + "/out.png");
  double rs = 0, ro = 0, bs = 0, bo = 0;
  for (size_t i = 0; i < src.size(); ++i) {
    rs += src[i].r;
    ro += out[i].r;
    bs += src[i].b;
    bo += out[i].b;
  }
  EXPECT_GT(ro, rs);  // redder
  EXPECT_LT(bo, bs);  // less blue
  CliRun r = run("render " + kZion + " --size 200x140 --quiet --color-target " + dir +
                 "/target.png -o " + dir + "/ct.png");
  ASSERT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
  Image<Rgba8> ct = read_rgba(dir + "/ct.png");
  double rc = 0;
  for (size_t i = 0; i < ct.size(); ++i) rc += ct[i].r;
  EXPECT_GT(rc, rs);
}

TEST(Cli, CropPreviewAndMemoryGuard) {
  const std::string dir = fresh_dir("crop");
  // A window of the Rainier tile around the mountain, in lon/lat.
  CliRun r = run("render " + repo_data("mt_rainier_srtm3.tif") +
                 " --crop -121.9,46.7,-121.6,46.95 --size 240x160 --quiet --stats " + dir +
                 "/s.json -o " + dir + "/c.png");
  ASSERT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
  // The crop is a window of the 1201 x 1201 tile: the prepared grid is smaller.
  const nlohmann::json stats = nlohmann::json::parse(slurp(dir + "/s.json"));
  EXPECT_GT(stats["input"]["grid_width"].get<int>(), 100);
  EXPECT_LT(stats["input"]["grid_width"].get<int>(), 1201);
  CliRun p = run("render " + kZion + " --preview --quiet -o " + dir + "/p.png");
  ASSERT_EQ(p.code, 0);
  EXPECT_EQ(read_rgba(dir + "/p.png").width(), 1280);
  // Too big for memory even in tiles: refused, one line.
  CliRun m =
      run("render " + kZion + " --size 8000x6000 --max-memory 0.1 --quiet -o " + dir + "/m.png");
  EXPECT_EQ(m.code, 2);
  ASSERT_EQ(m.err.size(), 1u);
  EXPECT_NE(m.err[0].find("GB"), std::string::npos) << m.err[0];
  EXPECT_NE(m.err[0].find("--size"), std::string::npos) << m.err[0];
  EXPECT_FALSE(fs::exists(dir + "/m.png"));
}

// --max-memory never changes the picture (issue 43): the same command with a limit it fits
// in paints the same pixels; a limit it does not fit in is refused, naming --max-memory and
// --tile-size, with nothing written; in tiles it fits.
TEST(Cli, MaxMemoryOnlyRefuses) {
  const std::string dir = fresh_dir("max_memory");
  const std::string in = "render " + kZion + " --size 2600x1800 --quiet";
  ASSERT_EQ(run(in + " -o " + dir + "/a.png").code, 0);
  ASSERT_EQ(run(in + " --max-memory 50 -o " + dir + "/b.png").code, 0);
  const Image<Rgba8> a = read_rgba(dir + "/a.png");
  EXPECT_TRUE(pixel_difference(a, read_rgba(dir + "/b.png")).same());
  const CliRun refused = run(in + " --max-memory 0.4 -o " + dir + "/c.png");
  EXPECT_EQ(refused.code, 2);
  ASSERT_EQ(refused.err.size(), 1u);
  EXPECT_NE(refused.err[0].find("--max-memory 0.4"), std::string::npos) << refused.err[0];
  EXPECT_NE(refused.err[0].find("--tile-size"), std::string::npos) << refused.err[0];
  EXPECT_FALSE(fs::exists(dir + "/c.png"));
  const CliRun tiled =
      run(in + " --max-memory 0.4 --tile-size 512 --stats " + dir + "/s.json -o " + dir + "/d.png");
  ASSERT_EQ(tiled.code, 0) << (tiled.err.empty() ? "" : tiled.err[0]);
  EXPECT_GT(nlohmann::json::parse(slurp(dir + "/s.json"))["tiles"].size(), 1u);
  // In tiles the statistics are the very same (the pre-pass); only a stroke whose occupancy
  // pass differs across a seam can differ (README: "Tiled and untiled").
  const PixelDifference d = pixel_difference(a, read_rgba(dir + "/d.png"));
  EXPECT_LT(d.mean, 0.5) << d.pixels << " pixels differ, by up to " << d.max << " DN";
  EXPECT_LT(double(d.pixels), 0.05 * double(a.size()));
}

}  // namespace panomap
