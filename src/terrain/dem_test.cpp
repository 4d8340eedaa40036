#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "gdal_fixtures.h"
#include "synthetic.h"
#include "terrain/terrain.h"

namespace panomap {
using namespace test;

struct Expect {
  const char* file;
  double cell_m, cell_tol;
  double lo, hi, range_tol;
  double nodata, nodata_tol;
};

// Facts from data/README.md: metres per pixel after preparation, elevation range in
// metres (St. Helens is stored in feet), nodata share, square cells after warping lat/lon.
TEST(LoadDem, EveryBundledRealDem) {
  const Expect cases[] = {
      {"zion_srtm.tif", std::sqrt(74.0 * 92.6), 2.0, 1024, 2892, 25, 0.0, 1e-9},
      {"mt_rainier_srtm3.tif", std::sqrt(64.3 * 92.6), 2.0, 263, 4371, 25, 0.0063, 0.0005},
      {"mt_everest_srtm3.tif", std::sqrt(82.0 * 92.6), 2.0, 192, 8642, 60, 0.0908, 0.001},
      {"mt_st_helens_10m.dem", 10.0, 0.01, 680, 2550, 3, 0.0224, 0.001},
  };
  for (const Expect& e : cases) {
    SCOPED_TRACE(e.file);
    Terrain t = load_dem(repo_data(e.file), DemOptions{});
    EXPECT_NEAR(t.dx, e.cell_m, e.cell_tol);
    EXPECT_NEAR(t.dy, t.dx, 1e-6 * t.dx) << "cells must be square";
    EXPECT_NEAR(t.min_height, e.lo, e.range_tol);
    EXPECT_NEAR(t.max_height, e.hi, e.range_tol);
    EXPECT_NEAR(t.nodata_fraction, e.nodata, e.nodata_tol);
    for (size_t i = 0; i < t.height.size(); ++i)
      ASSERT_TRUE(std::isfinite(t.height[i])) << "voids must be filled";
  }
}

namespace {
// An n x n ramp z = base + slope * x with nodata (-9999) where `missing` says.
TiffSpec ramp_with_voids(int n, float base, float slope,
                         const std::function<bool(int, int)>& missing) {
  TiffSpec s;
  s.width = s.height = n;
  s.nodata = -9999;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      s.values.push_back(missing(x, y) ? -9999.0f : base + slope * float(x));
  return s;
}
}  // namespace

TEST(LoadDem, EdgeNodataIsLeftOutAndVoidsAreFilled) {
  const TiffSpec s = ramp_with_voids(20, 500, 5, [](int x, int y) {
    return x + y < 4 ||                                 // ragged corner
           (x >= 9 && x <= 11 && y >= 9 && y <= 11) ||  // interior void
           (x >= 8 && x <= 11 && y == 19);              // a void on the edge
  });
  Terrain t = load_dem(write_tiff("voids.tif", s), DemOptions{});
  EXPECT_EQ(t.state(0, 0), CellState::outside);
  EXPECT_EQ(t.state(10, 10), CellState::filled);
  EXPECT_NEAR(t.height(10, 10), 550, 10);  // smooth fill, not a pit
  EXPECT_EQ(t.state(15, 15), CellState::valid);
  EXPECT_EQ(t.state(9, 19), CellState::filled) << "a void touching the edge is still a void";
}

// The fill searches a short way unless a void needs more: a void far wider than that is
// still filled smoothly all through, not left flat or at the lowest height.
TEST(LoadDem, WideVoidsAreFilledAllThrough) {
  const TiffSpec s = ramp_with_voids(
      300, 1000, 2, [](int x, int y) { return x >= 40 && x < 260 && y >= 40 && y < 260; });
  const Terrain t = load_dem(write_tiff("wide_void.tif", s), DemOptions{});
  EXPECT_EQ(t.state(150, 150), CellState::filled);
  EXPECT_NEAR(t.height(150, 150), 1300, 40);  // the ramp, roughly: interpolated across
  EXPECT_LT(t.height(100, 150), t.height(200, 150));
}

TEST(LoadDem, RefusesWhatIsNotAHeight) {
  TiffSpec nan;
  nan.values.assign(64, 100.0f);
  nan.values[9] = std::nanf("");
  EXPECT_THROW(load_dem(write_tiff("nan.tif", nan), DemOptions{}), InputError);
  TiffSpec huge;
  huge.values.assign(64, 100.0f);
  huge.values[3] = 1e30f;
  EXPECT_THROW(load_dem(write_tiff("huge.tif", huge), DemOptions{}), InputError);
  TiffSpec tiny;
  tiny.width = tiny.height = 1;
  tiny.values = {5};
  EXPECT_THROW(load_dem(write_tiff("tiny.tif", tiny), DemOptions{}), InputError);
  TiffSpec empty;
  empty.nodata = 0;
  empty.values.assign(64, 0.0f);
  EXPECT_THROW(load_dem(write_tiff("allnodata.tif", empty), DemOptions{}), InputError);
}

TEST(LoadDem, PlainHeightmapNeedsPixelSize) {
  TiffSpec s;
  s.georef = false;
  const std::string p = write_tiff("plain.tif", s);
  EXPECT_THROW(load_dem(p, DemOptions{}), InputError);
  DemOptions o;
  o.pixel_size_m = 25;
  Terrain t = load_dem(p, o);
  EXPECT_EQ(t.dx, 25);
  EXPECT_EQ(t.height.width(), 8);
}

// What the band says about its values is applied: scale and offset (stored x 0.5 + 1000),
// and the unit type (cm, km, US survey feet); an unknown unit is refused, naming it.
TEST(LoadDem, BandScaleOffsetAndUnitsAreApplied) {
  TiffSpec s;
  s.type = GDT_Int16;
  s.values.assign(64, 400.0f);
  s.values[0] = 600;
  s.scale = 0.5;
  s.offset = 1000;
  Terrain t = load_dem(write_tiff("scaled.tif", s), DemOptions{});
  EXPECT_FLOAT_EQ(t.min_height, 1200);
  EXPECT_FLOAT_EQ(t.max_height, 1300);
  EXPECT_NE(t.height_units.find("0.5"), std::string::npos) << t.height_units;
  for (auto [unit, factor] :
       {std::pair{"cm", 0.01}, {"km", 1000.0}, {"US survey foot", 1200.0 / 3937}}) {
    TiffSpec u;
    u.values.assign(64, 2.0f);
    u.values[0] = 4;
    u.unit = unit;
    const Terrain tu = load_dem(write_tiff("unit.tif", u), DemOptions{});
    EXPECT_NEAR(tu.max_height, 4 * factor, 1e-6 * factor) << unit;
  }
  TiffSpec odd;
  odd.unit = "furlong";
  try {
    load_dem(write_tiff("odd.tif", odd), DemOptions{});
    FAIL() << "an unknown unit must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("furlong"), std::string::npos) << e.what();
  }
}

// Web Mercator (EPSG:3857) metres are 1/cos(latitude) ground metres: at 46.5 N a 131 m cell
// is about 90 m on the ground, and the relief must not be flattened by taking it as 131 m.
TEST(LoadDem, WebMercatorCellsAreMeasuredOnTheGround) {
  TiffSpec s;
  s.width = s.height = 64;
  s.epsg = 3857;
  s.gt = {-13580000, 131, 0, 5861000, 0, -131};
  const Terrain t = load_dem(write_tiff("webmerc.tif", s), DemOptions{});
  EXPECT_NEAR(t.dx, 131 * std::cos(46.5 * M_PI / 180), 1.5);
  EXPECT_NEAR(t.dy, t.dx, 1e-6 * t.dx);
  EXPECT_NEAR(t.georef.center_lat, 46.5, 0.2);
  // A projected CRS without that distortion (UTM) keeps its cells as they are.
  EXPECT_DOUBLE_EQ(load_dem(write_tiff("utm.tif", TiffSpec{}), DemOptions{}).dx, 30);
}

// --dem-max on a heightmap with no georeference averages it down like any other raster.
TEST(LoadDem, PlainHeightmapDownsamples) {
  TiffSpec s;
  s.georef = false;
  s.width = s.height = 40;
  s.values.clear();
  for (int i = 0; i < 1600; ++i) s.values.push_back(float(100 + i % 40));
  DemOptions o;
  o.pixel_size_m = 25;
  o.dem_max = 10;
  const Terrain t = load_dem(write_tiff("plain40.tif", s), o);
  EXPECT_EQ(t.height.width(), 10);
  EXPECT_NEAR(t.dx, 100, 1e-9);
  EXPECT_NEAR(t.min_height, 101.5, 1.0);  // means of 4 x 4 cells of the ramp
}

TEST(LoadDem, ConstantDemIsValid) {
  TiffSpec s;
  s.values.assign(64, 1234.0f);
  Terrain t = load_dem(write_tiff("flat.tif", s), DemOptions{});
  EXPECT_EQ(t.min_height, 1234);
  EXPECT_EQ(t.max_height, 1234);
}

namespace {
// Tiles cut from a ramp on one UTM grid: (col, row) offsets in cells, sizes in cells.
std::string ramp_tile(const std::string& name, int col, int row, int w, int h) {
  TiffSpec s;
  s.width = w;
  s.height = h;
  s.gt = {500000.0 + 30 * col, 30, 0, 5200000.0 - 30 * row, 0, -30};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) s.values.push_back(float(100 + 3 * (x + col) + 2 * (y + row)));
  return write_tiff(name, s);
}
}  // namespace

// Tiles that cover a rectangle mosaic into exactly the raster they were cut from.
TEST(LoadDem, TilesMosaicIntoTheWholeRaster) {
  const Terrain whole = load_dem(ramp_tile("whole.tif", 0, 0, 40, 30), DemOptions{});
  const Terrain tiled = load_dem(std::vector<std::string>{ramp_tile("nw.tif", 0, 0, 25, 12),
                                                          ramp_tile("ne.tif", 25, 0, 15, 12),
                                                          ramp_tile("s.tif", 0, 12, 40, 18)},
                                 DemOptions{});
  EXPECT_EQ(tiled.height, whole.height);
  EXPECT_EQ(tiled.state, whole.state);
  EXPECT_EQ(tiled.dx, whole.dx);
  EXPECT_EQ(tiled.georef.geotransform, whole.georef.geotransform);
}

// A gap between tiles is not a void: it is left out, not filled in, even inside the data's
// outline (two tiles touching at a corner).
TEST(LoadDem, GapsBetweenTilesAreLeftOut) {
  const Terrain t = load_dem(std::vector<std::string>{ramp_tile("a.tif", 0, 0, 20, 20),
                                                      ramp_tile("b.tif", 20, 20, 20, 20)},
                             DemOptions{});
  ASSERT_EQ(t.height.width(), 40);
  ASSERT_EQ(t.height.height(), 40);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) {
      const bool in_tile = (x < 20 && y < 20) || (x >= 20 && y >= 20);
      EXPECT_EQ(t.state(x, y) == CellState::outside, !in_tile) << x << "," << y;
    }
}

TEST(LoadDem, TilesInAnotherCrsAreRefused) {
  TiffSpec other;
  other.epsg = 32611;
  try {
    load_dem(std::vector<std::string>{ramp_tile("utm10.tif", 0, 0, 8, 8),
                                      write_tiff("utm11.tif", other)},
             DemOptions{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("utm11.tif"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gdalwarp"), std::string::npos) << e.what();
  }
}

// A mosaic of a hundred tiles with more cells than a run holds is read decimated to fit,
// without --dem-max (issue 18), and still the same ramp.
TEST(LoadDem, AHundredTilesAreReadDecimatedToFit) {
  std::vector<std::string> tiles;
  for (int r = 0; r < 10; ++r)
    for (int c = 0; c < 10; ++c)
      tiles.push_back(ramp_tile(fmt::format("m{}_{}.tif", r, c), 30 * c, 30 * r, 30, 30));
  DemOptions o;
  o.max_cells = 20000;  // the mosaic has 90000
  const Terrain t = load_dem(tiles, o);
  EXPECT_LE(int64_t(t.height.size()), o.max_cells);
  EXPECT_GE(t.height.width(), 100);
  EXPECT_EQ(t.source_width, 300);
  // The ramp 100 + 3x + 2y of the source, at the decimated cells' centres.
  const double step = 300.0 / t.height.width();
  for (int y = 5; y < t.height.height() - 5; y += 17)
    for (int x = 5; x < t.height.width() - 5; x += 17)
      EXPECT_NEAR(t.height(x, y), 100 + 3 * (x + 0.5) * step + 2 * (y + 0.5) * step - 2.5, 8.0)
          << x << "," << y;
}

TEST(LoadDem, DemMaxDownsamples) {
  DemOptions o;
  o.dem_max = 300;
  Terrain t = load_dem(repo_data("mt_st_helens_10m.dem"), o);
  EXPECT_LE(std::max(t.height.width(), t.height.height()), 301);
  EXPECT_NEAR(t.dx, 14000.0 / 300, 1.0);
}

TEST(Landcover, ZionSharesMatchTheNlcdFile) {
  Terrain t = load_dem(repo_data("zion_srtm.tif"), DemOptions{});
  LandcoverTable table = nlcd_table();
  LandcoverResult r = load_landcover(repo_data("zion_nlcd2011.tif"), t, table);
  EXPECT_GT(r.coverage, 0.97);
  // Shares in the file itself (README pixel counts, mapped through the same table).
  const std::map<int, double> counts = {
      {11, 1209}, {21, 14149},  {22, 3173}, {23, 195},  {31, 106070}, {41, 196044}, {42, 564668},
      {43, 6825}, {52, 545771}, {71, 4878}, {81, 8460}, {82, 268},    {90, 6422},   {95, 75}};
  std::array<double, kClassCount> expect{};
  double total = 0;
  for (auto [code, n] : counts) {
    expect[size_t(table.codes.at(code))] += n;
    total += n;
  }
  std::array<double, kClassCount> got{};
  double covered = 0;
  for (size_t i = 0; i < r.classes.size(); ++i)
    if (r.classes[i] != Class::none) {
      got[size_t(r.classes[i])]++;
      covered++;
    }
  for (int k = 1; k < kClassCount; ++k)
    EXPECT_NEAR(got[size_t(k)] / covered, expect[size_t(k)] / total, 0.02)
        << kClassNames[size_t(k)];
}

TEST(Landcover, SliversTakeTheirNeighboursClasses) {
  Image<Class> c(30, 10, Class::none);
  Image<CellState> st(30, 10, CellState::valid);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 26; ++x) c(x, y) = x < 13 ? Class::grass : Class::evergreen;
  st(29, 0) = CellState::outside;
  extend_landcover(c, st, 2);
  EXPECT_EQ(c(26, 5), Class::evergreen);
  EXPECT_EQ(c(27, 5), Class::evergreen);
  EXPECT_EQ(c(28, 5), Class::none);  // farther than 2 cells: left to the classifier
  EXPECT_EQ(c(29, 0), Class::none);
}

// A land cover eight times finer than the DEM (WorldCover's 10 m on a 90 m grid): each cell
// takes the class most of it is. Here one pixel in 64 is water, and it is the pixel under each
// cell's centre, which nearest neighbour would pick for every cell.
TEST(Landcover, FinerLandCoverTakesEachCellsMajority) {
  TiffSpec dem;
  dem.width = dem.height = 40;
  dem.gt = {500000, 90, 0, 5200000, 0, -90};
  dem.values.resize(1600);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) dem.values[size_t(y * 40 + x)] = float(1000 + 3 * x + 2 * y);
  const Terrain t = load_dem(write_tiff("coarse_dem.tif", dem), DemOptions{});
  ASSERT_EQ(t.height.width(), 40);
  TiffSpec lc;
  lc.width = lc.height = 320;
  lc.gt = {500000, 11.25, 0, 5200000, 0, -11.25};
  lc.values.assign(size_t(320 * 320), 42.0f);
  for (int y = 4; y < 320; y += 8)
    for (int x = 4; x < 320; x += 8) lc.values[size_t(y * 320 + x)] = 11;
  const LandcoverResult r = load_landcover(write_tiff("fine_lc.tif", lc), t, nlcd_table());
  int64_t water = 0;
  for (size_t i = 0; i < r.classes.size(); ++i) water += r.classes[i] == Class::water;
  EXPECT_EQ(water, 0);
  EXPECT_EQ(r.classes(20, 20), Class::evergreen);
  // On a grid as fine as the DEM's, each cell keeps its own pixel's class.
  TiffSpec same = lc;
  same.width = same.height = 40;
  same.gt = dem.gt;
  same.values.assign(1600, 42.0f);
  same.values[size_t(20 * 40 + 20)] = 11;
  const LandcoverResult s = load_landcover(write_tiff("same_lc.tif", same), t, nlcd_table());
  EXPECT_EQ(s.classes(20, 20), Class::water);
}

// The legend a land cover's codes point to, when they are not the scene's: only one that has
// them all, and no guess where two do or none does.
TEST(Landcover, CodesPointToTheirLegend) {
  const std::map<int, int64_t> worldcover = {{10, 50}, {20, 30}, {60, 5}, {80, 1}};
  EXPECT_EQ(matching_legend(worldcover, Legend::nlcd), Legend::worldcover);
  EXPECT_EQ(matching_legend(worldcover, Legend::worldcover), std::nullopt);
  const std::map<int, int64_t> corine_grid = {{2, 9}, {18, 40}, {24, 70}, {41, 3}};
  EXPECT_EQ(matching_legend(corine_grid, Legend::nlcd), Legend::corine);
  // NLCD 11, 21, 41, 42 are CORINE grid codes too: either could be meant.
  EXPECT_EQ(matching_legend({{11, 1}, {21, 3}, {41, 4}, {42, 5}}, Legend::worldcover),
            std::nullopt);
  EXPECT_EQ(matching_legend({{11, 1}, {21, 3}, {41, 4}, {42, 5}, {52, 2}}, Legend::worldcover),
            Legend::nlcd);
  EXPECT_EQ(matching_legend({{7777, 1}}, Legend::nlcd), std::nullopt);
}

TEST(Landcover, NoOverlapIsAnError) {
  Terrain t = load_dem(repo_data("zion_srtm.tif"), DemOptions{});
  TiffSpec far;  // UTM 45N, the other side of the globe
  far.epsg = 32645;
  far.values.assign(64, 42.0f);
  EXPECT_THROW(load_landcover(write_tiff("far_lc.tif", far), t, nlcd_table()), InputError);
}

}  // namespace panomap
