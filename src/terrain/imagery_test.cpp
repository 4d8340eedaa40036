// The colours of the place (issue 45): an image's local colour per class, from that class's
// cells only, smooth across the image's edge, with snow, shade and the image's haze left out;
// and its bad inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "gdal_fixtures.h"
#include "terrain/terrain.h"

namespace panomap {
using namespace test;
namespace {

// A DEM in UTM 10N: 120 x 80 cells of 30 m, gentle relief.
Terrain dem(const std::function<float(int, int)>& height = {}) {
  TiffSpec s;
  s.width = 120;
  s.height = 80;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x)
      s.values.push_back(height ? height(x, y) : float(500 + 2 * x + y));
  return load_dem(write_tiff("imagery_dem.tif", s), DemOptions{});
}

// An image over the same box (30 m cells, UTM 10N), `bands` bands of `type`, each pixel's
// values from `pixel` (x, y, band).
std::string image(const std::string& name, int bands, GDALDataType type,
                  const std::function<double(int, int, int)>& pixel, bool georef = true,
                  std::array<double, 6> gt = {500000, 30, 0, 5200000, 0, -30}) {
  gdal_init();
  const std::string path = temp_dir() + "/" + name;
  const int w = 120, h = 80;
  GDALDataset* ds = GetGDALDriverManager()->GetDriverByName("GTiff")->Create(path.c_str(), w, h,
                                                                             bands, type, nullptr);
  if (georef) {
    ds->SetGeoTransform(gt.data());
    OGRSpatialReference srs;
    srs.importFromEPSG(32610);
    ds->SetSpatialRef(&srs);
  }
  for (int b = 1; b <= bands; ++b) {
    std::vector<double> v;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) v.push_back(pixel(x, y, b));
    EXPECT_EQ(
        ds->GetRasterBand(b)->RasterIO(GF_Write, 0, 0, w, h, v.data(), w, h, GDT_Float64, 0, 0),
        CE_None);
  }
  GDALClose(ds);
  return path;
}

// The terrain with its left half rock and its right half grass.
Terrain rock_and_grass() {
  Terrain t = dem();
  for (int y = 0; y < t.classes.height(); ++y)
    for (int x = 0; x < t.classes.width(); ++x)
      t.classes(x, y) = x < t.classes.width() / 2 ? Class::rock : Class::grass;
  return t;
}

Lab lab_at(const LocalColours& c, int x, int y) {
  return to_lab(to_rgb(c.cells(x, y)));
}

// Red rock on the left, green grass on the right, and a black fill a scene leaves around it.
double red_and_green(int x, int, int b) {
  const bool left = x < 60;
  const double rgb[2][3] = {{170, 90, 60}, {70, 120, 60}};
  return rgb[left ? 0 : 1][b - 1];
}

TEST(Imagery, EachClassTakesItsColourFromItsOwnCellsOnly) {
  const Terrain t = rock_and_grass();
  ImageryOptions o;
  o.scale_m = 1000;  // far wider than a cell: rock cells beside the grass see grass cells too
  const LocalColours c = load_imagery(image("rg.tif", 3, GDT_Byte, red_and_green), t, o);
  ASSERT_FALSE(c.empty());
  EXPECT_EQ(c.stretch, "8-bit");  // no dark object in it: no haze to take out
  EXPECT_NEAR(c.coverage, 1.0, 1e-9);
  // The rock cell next to the grass is as red as the rock far from it, the grass as green.
  const Lab rock_edge = lab_at(c, 59, 40), rock_far = lab_at(c, 5, 40);
  const Lab grass_edge = lab_at(c, 60, 40);
  EXPECT_GT(rock_edge.a, 15);
  EXPECT_NEAR(rock_edge.a, rock_far.a, 1.5);
  EXPECT_NEAR(rock_edge.b, rock_far.b, 1.5);
  EXPECT_LT(grass_edge.a, -10);
  EXPECT_GT(c.samples[size_t(Class::rock)], 0);
  EXPECT_GT(c.samples[size_t(Class::grass)], 0);
  EXPECT_EQ(c.samples[size_t(Class::snow)], 0);
  EXPECT_EQ(c.cells(59, 40).a, 255);
}

TEST(Imagery, OffTheImageTheWeightFallsSmoothlyToNothing) {
  const Terrain t = rock_and_grass();
  // The image covers the DEM's left third only.
  const std::string half = image("part.tif", 3, GDT_Byte, [](int x, int, int b) {
    return x < 40 ? (b == 1 ? 170.0 : b == 2 ? 90.0 : 60.0) : 0.0;
  });
  const LocalColours c = load_imagery(half, t, ImageryOptions{});
  EXPECT_NEAR(c.coverage, 40.0 / 120, 0.02);
  EXPECT_EQ(c.cells(2, 40).a, 255);  // inside, far from the edge
  EXPECT_EQ(c.cells(117, 40).a, 0);  // far outside: the style's palette
  int steepest = 0;
  for (int x = 1; x < 120; ++x) {
    EXPECT_LE(c.cells(x, 40).a, c.cells(x - 1, 40).a + 1) << x;  // never rising outwards
    steepest = std::max(steepest, int(c.cells(x - 1, 40).a) - int(c.cells(x, 40).a));
  }
  // About a kilometre (33 cells) of ramp: no cell-to-cell step larger than a few percent.
  EXPECT_LE(steepest, 20);
}

TEST(Imagery, SnowDeepShadowAndTheImagesHazeAreNoColourOfTheGround) {
  Terrain t = dem();
  t.classes = Image<Class>(t.height.width(), t.height.height(), Class::rock);
  // Sandstone with snow on every 4th column, black shadow on every 5th, and a blue haze of 40
  // added to every pixel's blue band.
  const std::string img = image("snowy.tif", 3, GDT_Byte, [](int x, int, int b) {
    if (x % 4 == 0) return 250.0;
    if (x % 5 == 0) return b == 3 ? 42.0 : 2.0;
    const double rgb[3] = {170, 110, 70};
    return rgb[b - 1] + (b == 3 ? 40 : 0);
  });
  const LocalColours c = load_imagery(img, t, ImageryOptions{});
  const Lab sand = to_lab(Rgb{170 / 255.0f, 110 / 255.0f, 70 / 255.0f});
  const Lab got = lab_at(c, 60, 40);
  // The sandstone's own hue, not greyed by snow nor darkened by shadow nor blued by haze.
  const double hue = std::atan2(got.b, got.a), want = std::atan2(sand.b, sand.a);
  // (The warp onto the DEM's grid averages some snow and shadow into the sandstone's cells.)
  EXPECT_NEAR(hue, want, 0.2);
  EXPECT_GT(std::hypot(got.a, got.b), 0.8 * std::hypot(sand.a, sand.b));
  EXPECT_EQ(c.stretch, "8-bit, haze subtracted");
}

TEST(Imagery, SixteenBitReflectanceIsStretchedAndBandsChosen) {
  const Terrain t = rock_and_grass();
  // Landsat-like UInt16, 5 bands, red in band 4, green 3, blue 2: reddish rock, green grass.
  // Water in the first rows and cloud in the last, as a scene has, set the 2-98 % stretch.
  const std::string img = image("ls.tif", 5, GDT_UInt16, [](int x, int y, int b) {
    if (y < 3) return 1000.0;
    if (y >= 77) return 30000.0;
    const bool left = x < 60;
    if (b == 4) return left ? 14000.0 : 8000.0;
    if (b == 3) return left ? 9000.0 : 11000.0;
    if (b == 2) return left ? 7000.0 : 7500.0;
    return 20000.0;
  });
  ImageryOptions o;
  o.bands = "4,3,2";
  const LocalColours c = load_imagery(img, t, o);
  EXPECT_EQ(c.stretch, "2-98 %");
  EXPECT_GT(lab_at(c, 10, 40).a, 10);   // red rock
  EXPECT_LT(lab_at(c, 110, 40).a, -5);  // green grass
  // Five bands and no colour interpretation: auto cannot tell which is red.
  try {
    load_imagery(img, t, ImageryOptions{});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("imagery.bands"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("5 bands"), std::string::npos) << e.what();
  }
  for (const std::string bad : {"4,3", "4,3,9", "r,g,b", "4,3,2,1"}) {
    o.bands = bad;
    try {
      load_imagery(img, t, o);
      FAIL() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("imagery.bands: \"" + bad + "\""), std::string::npos)
          << e.what();
    }
  }
}

TEST(Imagery, AnImageThatCannotBePlacedIsRefusedByName) {
  const Terrain t = rock_and_grass();
  auto message = [&](const std::string& path) {
    try {
      load_imagery(path, t, ImageryOptions{});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string plain = image("plain.tif", 3, GDT_Byte, red_and_green, false);
  EXPECT_NE(message(plain).find("no georeference"), std::string::npos) << message(plain);
  const std::string far =
      image("far.tif", 3, GDT_Byte, red_and_green, true, {700000, 30, 0, 5600000, 0, -30});
  EXPECT_NE(message(far).find("same ground"), std::string::npos) << message(far);
  EXPECT_NE(message(temp_dir() + "/missing.tif").find("missing.tif"), std::string::npos);
}

TEST(Imagery, TheImagesSunIsFoundFromItsShading) {
  // Ridges running north-south, lit from the east in the image: the west faces are dark.
  auto ridges = [](int x, int) { return float(800 + 120 * std::sin(x / 4.0)); };
  Terrain t = dem(ridges);
  t.classes = Image<Class>(t.height.width(), t.height.height(), Class::rock);
  const std::string img = image("sunlit.tif", 3, GDT_Byte, [&](int x, int, int b) {
    const double slope = 120 / 4.0 * std::cos(x / 4.0) / 30;  // dh/dx
    const double lit = std::clamp(0.6 - 0.5 * slope, 0.05, 1.0);
    const double rgb[3] = {200, 140, 100};
    return rgb[b - 1] * lit;
  });
  const LocalColours c = load_imagery(img, t, ImageryOptions{});
  EXPECT_EQ(c.shade_rule, "the image's sun");
  // The lit faces' colour: lighter than the image's mean over all faces.
  EXPECT_GT(lab_at(c, 60, 40).L,
            to_lab(Rgb{0.6f * 200 / 255, 0.6f * 140 / 255, 0.6f * 100 / 255}).L);
  // A flat image shows no sun: each class's darkest third goes instead.
  const LocalColours flat = load_imagery(image("flat.tif", 3, GDT_Byte, red_and_green), t, {});
  EXPECT_EQ(flat.shade_rule, "each class's darkest third");
}

// Debris-covered ice (issue 40): of ground classed as snow, the image's grey-brown rubble is
// rock, its white snow and its blue shaded snow stay snow, and a lone bare cell stays too.
TEST(Imagery, DebrisOnIceIsTheSnowTheImageShowsBare) {
  Terrain t = dem();
  t.classes = Image<Class>(t.height.width(), t.height.height(), Class::snow);
  const std::string img = image("debris.tif", 3, GDT_Byte, [](int x, int y, int b) {
    const double white[3] = {245, 245, 245}, rubble[3] = {125, 110, 95}, shade[3] = {85, 100, 150};
    if (x < 40) return x == 20 && y == 40 ? rubble[b - 1] : white[b - 1];
    return x < 80 ? rubble[b - 1] : shade[b - 1];
  });
  const ImageOnGrid g = image_on_grid(img, t, ImageryOptions{});
  const Image<uint8_t> debris = debris_on_ice(g, t);
  int64_t left = 0, middle = 0, right = 0;
  for (int y = 2; y < 78; ++y)
    for (int x = 2; x < 118; ++x) {
      if (x < 38)
        left += debris(x, y);
      else if (x >= 42 && x < 78)
        middle += !debris(x, y);
      else if (x >= 82)
        right += debris(x, y);
    }
  EXPECT_EQ(left, 0) << "white snow, and a lone bare cell in it, stay snow";
  EXPECT_EQ(middle, 0) << "rubble on ice is debris";
  EXPECT_EQ(right, 0) << "snow in shade is blue, not debris";
  // Only snow is asked: rubble-coloured rock or forest is no debris on ice.
  t.classes = Image<Class>(t.height.width(), t.height.height(), Class::rock);
  const Image<uint8_t> none = debris_on_ice(g, t);
  EXPECT_EQ(std::count(none.data(), none.data() + none.size(), uint8_t(1)), 0);
}

}  // namespace
}  // namespace panomap
