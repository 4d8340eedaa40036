// What nodata is (issues "What real rasters carry" and "Coasts and islands"): undeclared
// sentinels, --nodata, the sea decided by a nodata region's rim, voids filled, the classifier's
// sea against inland depressions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "gdal_fixtures.h"
#include "synthetic.h"
#include "terrain/terrain.h"

namespace panomap {
using namespace test;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// An n x n raster of `z(x, y)` (cells), `missing` cells holding `fill`.
TiffSpec raster(int n, const std::function<float(int, int)>& z,
                const std::function<bool(int, int)>& missing, float fill) {
  TiffSpec s;
  s.width = s.height = n;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) s.values.push_back(missing(x, y) ? fill : z(x, y));
  return s;
}

// A cone island 300 m high (27 degree slopes) whose coast lies 20 cells from its centre; beyond
// it nodata.
float island(int x, int y) {
  return float(300 - 15 * std::hypot(x - 32.0, y - 32.0));
}
bool off_island(int x, int y) {
  return island(x, y) < 0;
}

double water_share(const Terrain& t, const std::function<bool(int, int)>& where) {
  int64_t n = 0, w = 0;
  for (int y = 0; y < t.height.height(); ++y)
    for (int x = 0; x < t.height.width(); ++x)
      if (where(x, y)) {
        ++n;
        w += t.classes(x, y) == Class::water;
      }
  return n ? double(w) / double(n) : 0;
}

}  // namespace

// An undeclared -9999 block is nodata (a frame corner and a void), not a 10 km pit.
TEST(Nodata, UndeclaredSentinelIsNodata) {
  for (float sentinel : {-9999.0f, -32768.0f, -3.4028234663852886e38f}) {
    SCOPED_TRACE(sentinel);
    const TiffSpec s = raster(
        40, [](int x, int) { return float(1500 + 10 * x); },
        [](int x, int y) { return x + y < 6 || (x > 18 && x < 24 && y > 18 && y < 24); }, sentinel);
    const Terrain t = load_dem(write_tiff("sentinel.tif", s), DemOptions{});
    EXPECT_GT(t.min_height, 1400);
    EXPECT_EQ(t.state(0, 0), CellState::outside);
    EXPECT_EQ(t.state(20, 20), CellState::filled);
    EXPECT_NEAR(t.height(20, 20), 1700, 30);
  }
}

// A constant 0 block lining a mountain DEM's edge is padding: left out, not a wall to sea level.
TEST(Nodata, ZeroPaddingAlongTheEdgeIsNodata) {
  const TiffSpec s = raster(
      40, [](int x, int y) { return float(1500 + 10 * x + 5 * y); },
      [](int x, int) { return x < 8; }, 0.0f);
  const Terrain t = load_dem(write_tiff("zero_pad.tif", s), DemOptions{});
  EXPECT_GT(t.min_height, 1500);
  EXPECT_EQ(t.height.width(), 32) << "the padding is cropped off";
}

// --nodata names the value when the file declares none (or the wrong one).
TEST(Nodata, NodataOptionOverridesTheFile) {
  TiffSpec s = raster(
      40, [](int x, int) { return float(1500 + 10 * x); },
      [](int x, int y) { return x > 18 && x < 24 && y > 18 && y < 24; }, 123.0f);
  s.nodata = -1;  // declared, but wrong
  const std::string path = write_tiff("wrong_nodata.tif", s);
  EXPECT_LT(load_dem(path, DemOptions{}).min_height, 200);
  DemOptions o;
  o.nodata = 123;
  const Terrain t = load_dem(path, o);
  EXPECT_GT(t.min_height, 1400);
  EXPECT_EQ(t.state(20, 20), CellState::filled);
}

// An island whose sea is nodata: the sea, at sea level and water; nearly all of the nodata.
TEST(Nodata, IslandSeaIsWater) {
  for (float fill : {kNaN, -9999.0f}) {
    SCOPED_TRACE(fill);
    TiffSpec s = raster(64, island, off_island, fill);
    s.nodata = double(fill);
    Terrain t = load_dem(write_tiff("island.tif", s), DemOptions{});
    EXPECT_EQ(t.height.width(), 64) << "the sea reaches the raster's edges";
    EXPECT_NEAR(t.sea_fraction, 1 - M_PI * 20 * 20 / (64.0 * 64), 0.03);
    classify(t, ClassifyOptions{});
    EXPECT_GE(water_share(t, off_island), 0.95);
    EXPECT_EQ(t.height(0, 0), 0.0f);
    EXPECT_LT(water_share(t, [](int x, int y) { return island(x, y) > 50; }), 0.01);
  }
}

// A mountain with a void on its edge: filled as terrain, not sea.
TEST(Nodata, MountainEdgeVoidIsFilled) {
  TiffSpec s = raster(
      40, [](int x, int y) { return float(2000 + 20 * x - 10 * y); },
      [](int x, int y) { return y > 33 && x > 10 && x < 20; }, kNaN);
  s.nodata = double(kNaN);
  Terrain t = load_dem(write_tiff("edge_void.tif", s), DemOptions{});
  EXPECT_EQ(t.sea_fraction, 0);
  EXPECT_EQ(t.state(15, 39), CellState::filled);
  EXPECT_GT(t.height(15, 39), 1900);
  classify(t, ClassifyOptions{});
  EXPECT_NE(t.classes(15, 39), Class::water);
}

// A coastal strip whose sea is a declared nodata value loads exactly as one whose sea is NaN.
TEST(Nodata, DeclaredNodataSeaEqualsNaNSea) {
  auto coast = [](int x, int) { return float(8 * (x - 12)); };
  auto sea = [](int x, int) { return x < 12; };
  TiffSpec a = raster(40, coast, sea, -32768.0f), b = raster(40, coast, sea, kNaN);
  a.nodata = -32768;
  b.nodata = double(kNaN);
  Terrain ta = load_dem(write_tiff("coast_nd.tif", a), DemOptions{});
  Terrain tb = load_dem(write_tiff("coast_nan.tif", b), DemOptions{});
  ASSERT_EQ(ta.height.size(), tb.height.size());
  EXPECT_TRUE(
      std::equal(ta.height.pixels().begin(), ta.height.pixels().end(), tb.height.pixels().begin()));
  EXPECT_TRUE(
      std::equal(ta.state.pixels().begin(), ta.state.pixels().end(), tb.state.pixels().begin()));
  EXPECT_EQ(ta.state(0, 20), CellState::sea);
}

// SRTM ships no all-ocean tile: in a mosaic of coastal tiles the missing tile is a gap whose
// rim is the coast, so it is the sea; a gap among mountain tiles stays left out.
TEST(Nodata, MissingOceanTileInAMosaicIsSea) {
  for (float base : {0.0f, 1500.0f}) {
    SCOPED_TRACE(base);
    // Heights rise from `base` at the missing south-east tile's corner (cell 20, 20).
    auto tile = [&](const std::string& name, int col, int row) {
      TiffSpec s;
      s.width = s.height = 20;
      s.gt = {500000.0 + 30 * col, 30, 0, 5200000.0 - 30 * row, 0, -30};
      for (int y = 0; y < 20; ++y)
        for (int x = 0; x < 20; ++x) {
          const double d = std::max(20.0 - (x + col), 20.0 - (y + row));
          s.values.push_back(base + float(std::max(0.0, d) * 4));
        }
      return write_tiff(name + std::to_string(int(base)) + ".tif", s);
    };
    const Terrain t =
        load_dem(std::vector<std::string>{tile("nw", 0, 0), tile("ne", 20, 0), tile("sw", 0, 20)},
                 DemOptions{});
    ASSERT_EQ(t.height.width(), 40);
    EXPECT_EQ(t.state(30, 30), base == 0 ? CellState::sea : CellState::outside);
  }
}

// The classifier's sea reaches the edge and is flat at sea level; a DEM wholly below sea level
// (a rift valley) is land, and so is an inland depression.
TEST(Nodata, BelowSeaLevelIsNotAlwaysTheSea) {
  Terrain rift = synthetic_terrain(
      80, 80, 90, [](double x, double y) { return -400 + 0.02 * std::abs(x) + 0.005 * y; },
      Class::none);
  classify(rift, ClassifyOptions{});
  EXPECT_LT(water_share(rift, [](int, int) { return true; }), 0.05);
  Terrain coast = synthetic_terrain(
      80, 80, 90, [](double x, double) { return x < 0 ? 0.0 : x * 0.1; }, Class::none);
  classify(coast, ClassifyOptions{});
  EXPECT_GT(water_share(coast, [](int x, int) { return x < 38; }), 0.99);
  EXPECT_LT(water_share(coast, [](int x, int) { return x > 42; }), 0.01);
  Terrain bowl = synthetic_terrain(
      80, 80, 90, [](double x, double y) { return std::hypot(x, y) * 0.05 - 80; }, Class::none);
  classify(bowl, ClassifyOptions{});
  EXPECT_LT(water_share(bowl, [](int, int) { return true; }), 0.05);
}

// The Alaska coast's case (issue 40): a sea stored as 0, undeclared, beside a coast where a
// tidewater glacier's 70 m front stands in the sea along most of its length and a beach the
// rest: the sea, not the frame. (Only 30 % of its rim lies at sea level, where a nodata region
// stored at another value needs half.) And a sea stored as -10 is the sea too.
TEST(Nodata, SeaOfZerosBesideAGlacierFrontAndSeaAtMinusTen) {
  auto coast = [](float sea) {
    return raster(
        40,
        [=](int x, int y) {
          if (x < 20) return sea;
          const float up = float(x - 20);
          return y < 28 ? 70 + 5 * up : 2 + 3 * up;  // the glacier's front, then a beach
        },
        [](int, int) { return false; }, 0);
  };
  Terrain zeros = load_dem(write_tiff("ice_front.tif", coast(0)), DemOptions{});
  EXPECT_GT(zeros.sea_fraction, 0.45) << "the zeros are the sea, not the frame";
  classify(zeros, ClassifyOptions{});
  EXPECT_GT(water_share(zeros, [](int x, int) { return x < 19; }), 0.95);
  EXPECT_LT(water_share(zeros, [](int x, int) { return x > 22; }), 0.05);
  Terrain minus = load_dem(write_tiff("minus_ten.tif", coast(-10)), DemOptions{});
  classify(minus, ClassifyOptions{});
  EXPECT_GT(water_share(minus, [](int x, int) { return x < 19; }), 0.95);
  EXPECT_LT(water_share(minus, [](int x, int) { return x > 22; }), 0.05);
}

}  // namespace panomap
