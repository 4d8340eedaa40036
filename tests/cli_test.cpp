// The command line end to end: bad input (one line, exit 2, no output file), the --stats
// schema, determinism across thread counts, layer files that composite to `final`, and a
// golden image.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "compose/composite.h"
#include "compose/image_io.h"
#include "gdal_fixtures.h"
#include "synthetic.h"

namespace panomap {
namespace fs = std::filesystem;
using namespace test;

namespace {

struct CliRun {
  int code = -1;
  std::vector<std::string> err;
  std::string out;
};

std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

CliRun run(const std::string& args) {
  const std::string dir = temp_dir();
  const std::string o = dir + "/stdout.txt", e = dir + "/stderr.txt";
  const std::string cmd = std::string(PANOMAP_BINARY) + " " + args + " >" + o + " 2>" + e + " </dev/null";
  int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(o);
  std::istringstream es(slurp(e));
  for (std::string line; std::getline(es, line);) r.err.push_back(line);
  return r;
}

std::string fresh_dir(const std::string& name) {
  fs::path d = fs::path(temp_dir()) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

std::string write_text_file(const std::string& name, const std::string& text) {
  std::string p = temp_dir() + "/" + name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

std::string truncated_copy(const std::string& src, const std::string& name, double keep) {
  std::string data = slurp(src);
  return write_text_file(name, data.substr(0, size_t(double(data.size()) * keep)));
}

std::string corrupt_copy(const std::string& src, const std::string& name) {
  std::string data = slurp(src);
  for (size_t i = 600; i < data.size(); i += 7) data[i] = char(i * 31);
  return write_text_file(name, data);
}

std::string huge_header() {
  gdal_init();
  std::string p = temp_dir() + "/huge.tif";
  char** opts = nullptr;
  opts = CSLSetNameValue(opts, "SPARSE_OK", "TRUE");
  opts = CSLSetNameValue(opts, "TILED", "YES");
  opts = CSLSetNameValue(opts, "BIGTIFF", "YES");
  GDALDataset* ds = GetGDALDriverManager()->GetDriverByName("GTiff")->Create(
      p.c_str(), 150000, 150000, 1, GDT_Int16, opts);
  CSLDestroy(opts);
  double gt[6] = {500000, 30, 0, 5200000, 0, -30};
  ds->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.importFromEPSG(32610);
  ds->SetSpatialRef(&srs);
  GDALClose(ds);
  return p;
}

const std::string kZion = shared_data("zion_srtm.tif");
const std::string kSmall = " --size 160x110 --quiet";

struct BadCase {
  std::string name;
  std::string args;     // after "render", before -o
  std::string mention;  // the file, key or value the message must name
};

}  // namespace

TEST(BadInput, OneLineExitTwoNoOutputFile) {
  TiffSpec plain;
  plain.georef = false;
  TiffSpec one;
  one.width = one.height = 1;
  one.values = {10};
  TiffSpec thin;
  thin.width = 2;
  thin.height = 40;
  TiffSpec nodata;
  nodata.nodata = -1;
  nodata.values.assign(64, -1.0f);
  auto with = [](float v) {
    TiffSpec s;
    s.values.assign(64, 500.0f);
    s.values[20] = v;
    return s;
  };
  TiffSpec far;
  far.epsg = 32645;
  far.values.assign(64, 42.0f);
  const std::string syntax = write_text_file("syntax.toml", "[camera\n");
  const std::string unknown = write_text_file("unknown.toml", "[camera]\nzoom = 3\n");
  const std::string wrong = write_text_file("wrong.toml", "[render]\nao_samples = \"lots\"\n");
  const std::string range = write_text_file("range.toml", "[render]\nwidth = -640\n");
  const std::string zero = write_text_file("zero.toml", "[fall_lines]\ntree_length_px = 0\n");
  const std::string brush = write_text_file("brush.toml", "[rock]\nbrushes = [\"no_such_brush.png\"]\n");
  const std::string skyimg = write_text_file("sky.toml", "[sky]\nimage = \"no_such_sky.png\"\n");
  const std::string text_tif = write_text_file("text.tif", "this is not a raster\n");
  const std::string empty = write_text_file("empty.tif", "");
  const std::string folder = fresh_dir("a_folder.png");

  const std::vector<BadCase> cases = {
      {"truncated GeoTIFF", truncated_copy(kZion, "trunc.tif", 0.4), "trunc.tif"},
      {"truncated header", truncated_copy(kZion, "trunc_head.tif", 0.001), "trunc_head.tif"},
      {"corrupt GeoTIFF", corrupt_copy(kZion, "corrupt.tif"), "corrupt.tif"},
      {"text file named .tif", text_tif, "text.tif"},
      {"empty file", empty, "empty.tif"},
      {"missing DEM", temp_dir() + "/nope.tif", "nope.tif"},
      {"no georeference", write_tiff("plain.tif", plain), "--pixel-size"},
      {"150000x150000 header", huge_header(), "--dem-max"},
      {"1x1 raster", write_tiff("one.tif", one), "one.tif"},
      {"2xN raster", write_tiff("thin.tif", thin), "thin.tif"},
      {"all nodata", write_tiff("allnd.tif", nodata), "nodata"},
      {"NaN heights", write_tiff("nan.tif", with(std::nanf(""))), "nan.tif"},
      {"+inf heights", write_tiff("pinf.tif", with(INFINITY)), "inf"},
      {"-inf heights", write_tiff("ninf.tif", with(-INFINITY)), "inf"},
      {"heights of 1e30", write_tiff("e30.tif", with(1e30f)), "1e+30"},
      {"land cover with no overlap", kZion + " --landcover " + write_tiff("far.tif", far), "far.tif"},
      {"TOML syntax error", kZion + " --scene " + syntax, "syntax.toml:1"},
      {"unknown key", kZion + " --scene " + unknown, "camera.zoom"},
      {"wrong type", kZion + " --scene " + wrong, "render.ao_samples"},
      {"negative size", kZion + " --scene " + range, "render.width"},
      {"zero path length", kZion + " --scene " + zero, "fall_lines.tree_length_px"},
      {"missing brush", kZion + " --scene " + brush, "no_such_brush.png"},
      {"missing sky image", kZion + " --scene " + skyimg, "no_such_sky.png"},
      {"bad --size", kZion + " --size 12by5", "--size"},
      {"unknown style", kZion + " --style picasso", "picasso"},
      {"bad --set", kZion + " --set camera.tilt_deg", "camera.tilt_deg"},
      {"unknown --set key", kZion + " --set camera.zoom=2", "camera.zoom"},
      {"out-of-range --set", kZion + " --set camera.tilt_deg=120", "camera.tilt_deg"},
      {"unknown flag", kZion + " --frobnicate", "frobnicate"},
      {"negative threads", kZion + " --threads -2", "--threads"},
      {"bad crop", kZion + " --crop 1,2,3", "--crop"},
  };
  const std::string out_dir = fresh_dir("bad_out");
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string out = out_dir + "/painting.png";
    std::string args = c.args.find(' ') == std::string::npos ? c.args : c.args;
    CliRun r = run("render " + args + kSmall + " -o " + out);
    EXPECT_EQ(r.code, 2);
    ASSERT_EQ(r.err.size(), 1u) << (r.err.empty() ? "" : r.err[0] + " / " + r.err.back());
    EXPECT_NE(r.err[0].find(c.mention), std::string::npos) << r.err[0];
    EXPECT_TRUE(fs::is_empty(out_dir)) << "left a file behind";
  }
  // Output paths.
  for (auto [name, out, mention] :
       {std::tuple{"missing output folder", temp_dir() + "/no/such/dir/p.png", std::string("does not exist")},
        std::tuple{"output is a folder", folder, std::string("folder")},
        std::tuple{"unsupported format", out_dir + "/p.jpg", std::string(".jpg")}}) {
    SCOPED_TRACE(name);
    CliRun r = run("render " + kZion + kSmall + " -o " + out);
    EXPECT_EQ(r.code, 2);
    ASSERT_EQ(r.err.size(), 1u);
    EXPECT_NE(r.err[0].find(mention), std::string::npos) << r.err[0];
  }
  EXPECT_TRUE(fs::is_empty(out_dir));
}

TEST(Cli, HelpAndVersionExitZero) {
  EXPECT_EQ(run("--version").code, 0);
  EXPECT_EQ(run("render --help").code, 0);
  EXPECT_EQ(run("info --help").code, 0);
}

TEST(Cli, FlatDemPaintsAndRotatedGeotransformIsWarped) {
  TiffSpec flat;
  flat.values.assign(64, 1500.0f);
  const std::string dir = fresh_dir("flat");
  CliRun r = run("render " + write_tiff("flat.tif", flat) + kSmall + " -o " + dir + "/flat.png");
  EXPECT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
  EXPECT_TRUE(fs::exists(dir + "/flat.png"));
  TiffSpec rot;
  rot.width = rot.height = 30;
  rot.gt = {500000, 25, 8, 5200000, 8, -25};
  CliRun rr = run("render " + write_tiff("rot.tif", rot) + kSmall + " -o " + dir + "/rot.png");
  EXPECT_EQ(rr.code, 0) << (rr.err.empty() ? "" : rr.err[0]);
}

TEST(Cli, UnknownLandcoverCodesWarnAndPaint) {
  TiffSpec lc;
  lc.gt = {-113.24, 0.004, 0, 37.51, 0, -0.004};
  lc.epsg = 4326;
  lc.width = lc.height = 100;
  lc.values.assign(10000, 42.0f);
  for (int i = 0; i < 500; ++i) lc.values[size_t(i)] = 77;  // not an NLCD code
  const std::string dir = fresh_dir("lc");
  CliRun r = run("render " + kZion + " --landcover " + write_tiff("lc.tif", lc) + " --size 160x110 -o " +
              dir + "/p.png --quiet");
  EXPECT_EQ(r.code, 0);
  ASSERT_EQ(r.err.size(), 1u);
  EXPECT_NE(r.err[0].find("77"), std::string::npos) << r.err[0];
}

TEST(Cli, StatsValidateAgainstTheSchema) {
  const std::string dir = fresh_dir("stats");
  CliRun r = run("render " + kZion + " --landcover " + shared_data("zion_nlcd2011.tif") +
              " --size 320x220 --quiet --stats " + dir + "/s.json -o " + dir + "/p.png");
  ASSERT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
  const std::string cmd = "/usr/bin/python3 -m jsonschema -i " + dir + "/s.json " +
                          std::string(PANOMAP_SOURCE_DIR) + "/docs/stats.schema.json 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  // A broken report must fail the same validation (the check can fail).
  std::ofstream(dir + "/bad.json") << "{\"input\": {\"width\": \"wide\"}}";
  const std::string bad = "/usr/bin/python3 -m jsonschema -i " + dir + "/bad.json " +
                          std::string(PANOMAP_SOURCE_DIR) + "/docs/stats.schema.json >/dev/null 2>&1";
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
  CliRun r = run("render " + shared_data("mt_rainier_srtm3.tif") + " --size 400x270 --quiet --layers " + dir +
              " -o " + dir + "/out.png");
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
  for (const char* n : {"luminance.png", "normal.png", "gradient.tif", "depth.tif", "class.tif", "shade.png",
                        "tone.png", "fall_lines.png", "fall_lines_id.tif", "facing.tif", "tree_seeds.csv"})
    EXPECT_TRUE(fs::exists(dir + "/" + n)) << n;
  EXPECT_EQ(slurp(dir + "/tree_seeds.csv").rfind("x,y,distance,facing,class,size\n", 0), 0u);
}

// Golden image of a small synthetic terrain. Tolerance: Embree and the compiler may move a
// hit by a ULP, which can flip a tone or a stroke at a boundary, so at most 1 % of the pixels
// may differ by more than 24/255 in a channel and the mean difference stays under 1.5/255.
// Regenerate with PANOMAP_UPDATE_GOLDEN=1 after an intended change, and look at it.
TEST(Cli, GoldenSyntheticTerrain) {
  TiffSpec s;
  s.width = s.height = 96;
  s.gt = {500000, 200, 0, 5200000, 0, -200};  // 19 km across, mountains up to 3.5 km
  s.values.clear();
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x) {
      double r = std::hypot(x - 40.0, y - 50.0);
      s.values.push_back(float(300 + 2200 * std::exp(-r * r / 500.0) + 400 * std::sin(x / 9.0) * std::cos(y / 13.0) + 600 * (1 - y / 96.0)));
    }
  const std::string dem = write_tiff("golden_dem.tif", s);
  const std::string dir = fresh_dir("golden");
  const std::string args = "render " + dem + " --size 320x220 --quiet --seed 3 -o ";
  ASSERT_EQ(run(args + dir + "/a.png").code, 0);
  ASSERT_EQ(run(args + dir + "/b.png").code, 0);
  EXPECT_EQ(slurp(dir + "/a.png"), slurp(dir + "/b.png")) << "same seed, same image";
  const std::string golden = std::string(PANOMAP_SOURCE_DIR) + "/tests/golden/synthetic.png";
  if (std::getenv("PANOMAP_UPDATE_GOLDEN")) fs::copy_file(dir + "/a.png", golden, fs::copy_options::overwrite_existing);
  Image<Rgba8> got = read_rgba(dir + "/a.png"), want = read_rgba(golden);
  ASSERT_EQ(got.width(), want.width());
  ASSERT_EQ(got.height(), want.height());
  double sum = 0;
  int64_t big = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    int d = std::max({std::abs(got[i].r - want[i].r), std::abs(got[i].g - want[i].g), std::abs(got[i].b - want[i].b)});
    sum += d;
    big += d > 24;
  }
  EXPECT_LT(sum / double(got.size()), 1.5);
  EXPECT_LE(double(big) / double(got.size()), 0.01);
}

TEST(Cli, InfoDescribesTheDem) {
  CliRun r = run("info " + shared_data("mt_st_helens_10m.dem") + " --quiet");
  ASSERT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("elevation"), std::string::npos);
  EXPECT_NE(r.out.find("light"), std::string::npos);
  EXPECT_NE(r.out.find("2.24 %"), std::string::npos) << r.out;
}

}  // namespace panomap
