// tests/bad_input (issue "Robustness"): each bad input gets exactly one line on stderr naming
// the file, key or value, exit status 2, and leaves no output file, not even a partial one.
#include <gtest/gtest.h>

#include <ogrsf_frmts.h>

#include "cli_util.h"

namespace panomap {
using namespace test;

namespace {
// A 3-band 8-bit image, as a photo or a screenshot of a map would be.
std::string rgb_photo() {
  gdal_init();
  const std::string path = temp_dir() + "/photo.tif";
  GDALDataset* ds = GetGDALDriverManager()->GetDriverByName("GTiff")->Create(path.c_str(), 32, 32,
                                                                             3, GDT_Byte, nullptr);
  double gt[6] = {500000, 30, 0, 5200000, 0, -30};
  ds->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.importFromEPSG(32610);
  ds->SetSpatialRef(&srs);
  std::vector<uint8_t> px(32 * 32, 128);
  for (int b = 1; b <= 3; ++b) {
    const CPLErr e =
        ds->GetRasterBand(b)->RasterIO(GF_Write, 0, 0, 32, 32, px.data(), 32, 32, GDT_Byte, 0, 0);
    EXPECT_EQ(e, CE_None);
  }
  GDALClose(ds);
  return path;
}
// A point shapefile with a name field but no .prj: its CRS is unknown.
std::string shapefile_without_crs() {
  gdal_init();
  const std::string path = temp_dir() + "/nocrs.shp";
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("ESRI Shapefile");
  GDALDataset* ds = drv->Create(path.c_str(), 0, 0, 0, GDT_Unknown, nullptr);
  OGRLayer* layer = ds->CreateLayer("nocrs", nullptr, wkbPoint, nullptr);
  OGRFieldDefn name("name", OFTString);
  EXPECT_EQ(layer->CreateField(&name), OGRERR_NONE);
  OGRFeature f(layer->GetLayerDefn());
  f.SetField("name", "Zion");
  OGRPoint p(-113.0, 37.3);
  f.SetGeometry(&p);
  EXPECT_EQ(layer->CreateFeature(&f), OGRERR_NONE);
  GDALClose(ds);
  return path;
}

std::string places(const std::string& name, const std::string& properties, double lon, double lat) {
  return write_text_file(name, R"({"type": "FeatureCollection", "features": [{"type": "Feature",
      "properties": )" + properties +
                                   R"(, "geometry": {"type": "Point", "coordinates": [)" +
                                   std::to_string(lon) + ", " + std::to_string(lat) + "]}}]}");
}
}  // namespace

// 16 x 16 rasters: the smallest the CLI paints, so each case meets its own error first.
TiffSpec square() {
  TiffSpec s;
  s.width = s.height = 16;
  return s;
}

// Each case: exit 2, one line naming what is wrong, no file written, the input unchanged.
void expect_one_line(const std::vector<BadCase>& cases) {
  const std::string out_dir = fresh_dir("bad_out");
  const std::string zion_before = slurp(kZion);
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string out = out_dir + "/painting.png";
    std::string args = c.args.find(' ') == std::string::npos ? c.args : c.args;
    CliRun r = run("render " + args + kSmall + " -o " + out);
    EXPECT_EQ(r.code, 2);
    ASSERT_EQ(r.err.size(), 1u) << (r.err.empty() ? "" : r.err[0] + " / " + r.err.back());
    EXPECT_NE(r.err[0].find(c.mention), std::string::npos) << r.err[0];
    EXPECT_TRUE(fs::is_empty(out_dir)) << "left a file behind";
    EXPECT_EQ(slurp(kZion), zion_before) << "an input changed";
  }
}

TEST(BadInput, BadRastersGetOneLine) {
  const TiffSpec sq = square();
  TiffSpec plain = sq;
  plain.georef = false;
  TiffSpec one;
  one.width = one.height = 1;
  one.values = {10};
  TiffSpec thin;
  thin.width = 2;
  thin.height = 40;
  TiffSpec nodata = sq;
  nodata.nodata = -1;
  nodata.values.assign(256, -1.0f);
  auto with = [&](float v) {
    TiffSpec s = sq;
    s.values.assign(256, 500.0f);
    s.values[20] = v;
    return s;
  };
  TiffSpec u16a = sq, f32b = sq;  // side by side, UInt16 then Float32
  u16a.type = GDT_UInt16;
  f32b.gt[0] += 16 * 30;
  TiffSpec furlong = sq;
  furlong.unit = "furlong";
  TiffSpec far = sq;
  far.epsg = 32645;
  far.values.assign(256, 42.0f);
  TiffSpec strip;  // 10000 x 3: no visible terrain
  strip.width = 10000;
  strip.height = 3;
  const std::string text_tif = write_text_file("text.tif", "this is not a raster\n");
  const std::string empty = write_text_file("empty.tif", "");
  expect_one_line({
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
      {"10000x3 strip", write_tiff("strip.tif", strip), "10000x3"},
      {"all nodata", write_tiff("allnd.tif", nodata), "nodata"},
      {"NaN heights", write_tiff("nan.tif", with(std::nanf(""))), "nan.tif"},
      {"+inf heights", write_tiff("pinf.tif", with(INFINITY)), "inf"},
      {"-inf heights", write_tiff("ninf.tif", with(-INFINITY)), "inf"},
      {"heights of 1e30", write_tiff("e30.tif", with(1e30f)), "1e+30"},
      {"land cover with no overlap", kZion + " --landcover " + write_tiff("far.tif", far),
       "far.tif"},
      {"unknown height unit", write_tiff("furlong.tif", furlong), "furlong"},
      {"RGB photo as a DEM", rgb_photo(), "colour image"},
      {"tiles of two sample types",
       write_tiff("u16a.tif", u16a) + " " + write_tiff("f32b.tif", f32b), "f32b.tif"},
      {"tiles in two CRSs", kZion + " " + write_tiff("utm.tif", sq), "utm.tif"},
      {"missing tile", kZion + " " + temp_dir() + "/no_tile.tif", "no_tile.tif"},
  });
}

TEST(BadInput, BadOptionsGetOneLine) {
  const std::string syntax = write_text_file("syntax.toml", "[camera\n");
  const std::string unknown = write_text_file("unknown.toml", "[camera]\nzoom = 3\n");
  const std::string wrong = write_text_file("wrong.toml", "[render]\nao_samples = \"lots\"\n");
  const std::string range = write_text_file("range.toml", "[render]\nwidth = -640\n");
  const std::string zero = write_text_file("zero.toml", "[fall_lines]\ntree_length_px = 0\n");
  const std::string brush =
      write_text_file("brush.toml", "[rock]\nbrushes = [\"no_such_brush.png\"]\n");
  const std::string skyimg = write_text_file("sky.toml", "[sky]\nimage = \"no_such_sky.png\"\n");
  expect_one_line({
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
      {"negative threads", kZion + " --threads -2", "--threads -2"},
      {"fractional threads", kZion + " --threads 2.5", "--threads 2.5"},
      {"a million threads", kZion + " --threads 1000000", "--threads 1000000"},
      {"--dem-max over int", kZion + " --dem-max 99999999999", "--dem-max 99999999999"},
      {"--dem-max below 16", kZion + " --dem-max 4", "--dem-max 4"},
      {"NaN --pixel-size", kZion + " --pixel-size nan", "--pixel-size nan"},
      {"infinite --pixel-size", kZion + " --pixel-size inf", "--pixel-size inf"},
      {"NaN --max-memory", kZion + " --max-memory nan", "--max-memory nan"},
      {"bad --nodata", kZion + " --nodata lots", "--nodata lots"},
      {"--print and --size", kZion + " --print 2x2in", "not both"},
      {"zero --dpi", kZion + " --dpi 0", "--dpi 0"},
      {"--png-level 0", kZion + " --png-level 0", "--png-level 0: expected a whole number from 1"},
      {"--png-level 13", kZion + " --png-level 13", "--png-level 13"},
      {"--png-level 2.5", kZion + " --png-level 2.5", "--png-level 2.5"},
      {"bad crop", kZion + " --crop 1,2,3", "--crop"},
      {"--crop outside the DEM", kZion + " --crop 10,10,11,11", "extent in lon/lat is -113.2"},
      {"--crop under a cell", kZion + " --crop -113,37.3,-112.99999,37.30001", "less than a cell"},
      {"--crop in the wrong CRS", kZion + " --crop 320000,4130000,330000,4140000",
       "--crop-crs native"},
      {"negative seed", kZion + " --seed -7", "--seed -7"},
      {"seed over 64 bits", kZion + " --seed 1180591620717411303424", "--seed"},
  });
}

TEST(BadInput, BadNamesGetOneLine) {
  TiffSpec plain = square();
  plain.georef = false;
  expect_one_line({
      {"missing names file", kZion + " --labels " + temp_dir() + "/no_places.geojson",
       "no_places.geojson"},
      {"names file that is not vector data",
       kZion + " --labels " + write_text_file("garbage.geojson", "this is not json"),
       "garbage.geojson"},
      {"names file with no name field",
       kZion + " --labels " + places("untitled.geojson", R"({"title": "x"})", -113, 37.3),
       "no 'name' field"},
      {"names file with nothing inside the DEM",
       kZion + " --labels " + places("elsewhere.geojson", R"({"name": "x"})", 0, 0),
       "none of its 1 features"},
      {"names file with an unknown kind",
       kZion + " --labels " +
           places("glacier.geojson", R"({"name": "x", "kind": "glacier"})", -113, 37.3),
       "glacier"},
      {"names file with no CRS", kZion + " --labels " + shapefile_without_crs(), "no CRS"},
      {"names on a DEM with no CRS",
       write_tiff("plain_named.tif", plain) + " --pixel-size 30 --labels " +
           places("ok.geojson", R"({"name": "x"})", -113, 37.3),
       "the DEM has no CRS"},
      {"--labels-lang alone", kZion + " --labels-lang de", "--labels-lang"},
  });
}

// Flags that set the size themselves (no --size appended), and output paths.
TEST(BadInput, SizesAndOutputPathsGetOneLine) {
  const std::string out_dir = fresh_dir("bad_out");
  const std::string folder = fresh_dir("a_folder.png");
  for (auto [name, args, mention] :
       {std::tuple{"size that wraps 32 bits", std::string(" --size 4294967616x200"),
                   std::string("--size 4294967616x200")},
        std::tuple{"own memory limit", std::string(" --size 8000x6000 --max-memory 0.001"),
                   std::string("--max-memory 0.001")},
        std::tuple{"--print past 30000 px", std::string(" --print 300x200cm --dpi 600"),
                   std::string("70866x47244 pixels")},
        std::tuple{"--print without a unit", std::string(" --print 50x35"),
                   std::string("--print 50x35")}}) {
    SCOPED_TRACE(name);
    CliRun r = run("render " + kZion + args + " --quiet -o " + out_dir + "/painting.png");
    EXPECT_EQ(r.code, 2);
    ASSERT_EQ(r.err.size(), 1u);
    EXPECT_NE(r.err[0].find(mention), std::string::npos) << r.err[0];
  }
  // Output paths.
  for (auto [name, out, mention] :
       {std::tuple{"missing output folder", temp_dir() + "/no/such/dir/p.png",
                   std::string("does not exist")},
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

// No input is ever overwritten: -o, --stats and --layers files naming an input (directly or
// through a symlink) or each other are refused, and the inputs stay byte for byte.
TEST(BadInput, NoInputIsEverOverwritten) {
  const std::string dir = fresh_dir("clash");
  const std::string dem = dir + "/dem.tif", lc = dir + "/lc.tif";
  fs::copy_file(kZion, dem);
  fs::copy_file(repo_data("zion_nlcd2011.tif"), lc);
  fs::create_symlink(dem, dir + "/link.png");
  const std::string layers = fresh_dir("clash_layers");
  fs::copy_file(kZion, layers + "/depth.tif");
  const std::string before = slurp(dem), before_lc = slurp(lc);
  for (auto [name, args, mention] :
       {std::tuple{"-o is the DEM", dem + " -o " + dem, std::string("input DEM")},
        std::tuple{"-o links to the DEM", dem + " -o " + dir + "/link.png",
                   std::string("link.png")},
        std::tuple{"-o is the land cover", dem + " --landcover " + lc + " -o " + lc,
                   std::string("--landcover")},
        std::tuple{"--stats is the DEM", dem + " --stats " + dem + " -o " + dir + "/p.png",
                   std::string("--stats")},
        std::tuple{"--stats and -o one file",
                   dem + " --stats " + dir + "/same.png -o " + dir + "/same.png",
                   std::string("same file")},
        std::tuple{"a layer file is the DEM",
                   layers + "/depth.tif --layers " + layers + " -o " + dir + "/p.png",
                   std::string("depth.tif")}}) {
    SCOPED_TRACE(name);
    const CliRun r = run("render " + args + kSmall);
    EXPECT_EQ(r.code, 2);
    ASSERT_EQ(r.err.size(), 1u) << (r.err.empty() ? "" : r.err[0]);
    EXPECT_NE(r.err[0].find(mention), std::string::npos) << r.err[0];
    EXPECT_EQ(slurp(dem), before);
    EXPECT_EQ(slurp(lc), before_lc);
    EXPECT_FALSE(fs::exists(dir + "/p.png"));
    EXPECT_FALSE(fs::exists(dir + "/same.png"));
  }
  EXPECT_EQ(slurp(layers + "/depth.tif"), slurp(kZion));
}

}  // namespace panomap
