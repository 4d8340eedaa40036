#include <gtest/gtest.h>

#include <ogr_spatialref.h>

#include <algorithm>
#include <memory>

#include "gdal_fixtures.h"
#include "synthetic.h"
#include "terrain/terrain.h"

namespace panomap {
using namespace test;

namespace {
Terrain unclassified(Terrain t) {
  t.classes = Image<Class>(t.height.width(), t.height.height(), Class::none);
  return t;
}
}  // namespace

TEST(Classify, ConeWithALakeAtItsFoot) {
  // A 3000 m volcano rising from a plain at 500 m; a flat closed basin 20 m deep to its east.
  Terrain t = unclassified(synthetic_terrain(161, 161, 50, [](double x, double y) {
    double r = std::hypot(x, y);
    double h = std::max(500.0, 3500 - 0.75 * r);
    double lr = std::hypot(x - 2800, y);
    if (lr < 500)
      h = 480;  // lake surface, flat
    else if (lr < 700)
      h = std::max(h, 480 + (lr - 500) * 0.2);                 // rim above it
    return h + 0.3 * std::sin(x / 97.0) * std::cos(y / 83.0);  // a little texture
  }));
  classify(t, ClassifyOptions{});
  auto at = [&](double x, double y) {
    int i = int(std::lround(x / 50 + 80)), j = int(std::lround(80 - y / 50));
    return t.classes(i, j);
  };
  EXPECT_EQ(at(2800, 0), Class::water);  // lake
  EXPECT_EQ(at(0, 200), Class::snow);    // summit
  EXPECT_NE(at(-3500, -3500), Class::snow);
  EXPECT_EQ(at(-3700, -3700), Class::grass);  // flat plain
  // Forest belt on the moderate lower slopes.
  int forest = 0;
  for (int i = 0; i < 161; ++i)
    for (int j = 0; j < 161; ++j) forest += is_forest(t.classes(i, j));
  EXPECT_GT(forest, 500);
}

TEST(Classify, GentlePlaneIsGrassNotWater) {
  Terrain t =
      unclassified(synthetic_terrain(60, 60, 30, [](double x, double) { return 800 + 0.02 * x; }));
  classify(t, ClassifyOptions{});
  for (size_t i = 0; i < t.classes.size(); ++i) ASSERT_EQ(t.classes[i], Class::grass);
}

TEST(Classify, CliffIsRock) {
  // Plain, a 60-degree wall, plateau.
  Terrain t = unclassified(synthetic_terrain(80, 40, 20, [](double x, double) {
    return x < -100  ? 600
           : x > 100 ? 600 + 200 * std::tan(deg2rad(60))
                     : 600 + (x + 100) * std::tan(deg2rad(60));
  }));
  classify(t, ClassifyOptions{});
  EXPECT_EQ(t.classes(40, 20), Class::rock);
  EXPECT_NE(t.classes(5, 20), Class::rock);
}

// Over a land cover, a cliff the land cover calls forest or grass is rock; water stays
// water, gentle ground keeps its land-cover class, and 90 degrees turns the rule off.
TEST(Classify, LandcoverCliffsAreRock) {
  auto wall = [](double x, double) {
    return x < -100  ? 600
           : x > 100 ? 600 + 200 * std::tan(deg2rad(60))
                     : 600 + (x + 100) * std::tan(deg2rad(60));
  };
  for (double cliff : {38.0, 90.0}) {
    Terrain t = synthetic_terrain(80, 40, 20, wall);
    t.classes = Image<Class>(80, 40, Class::evergreen);
    t.classes(40, 10) = Class::water;
    t.classes(40, 30) = Class::grass;
    ClassifyOptions o;
    o.cliff_slope_deg = cliff;
    classify(t, o);
    const Class on_cliff = cliff < 90 ? Class::rock : Class::evergreen;
    EXPECT_EQ(t.classes(40, 20), on_cliff);
    EXPECT_EQ(t.classes(40, 30), cliff < 90 ? Class::rock : Class::grass);
    EXPECT_EQ(t.classes(40, 10), Class::water);
    EXPECT_EQ(t.classes(5, 20), Class::evergreen);   // plain
    EXPECT_EQ(t.classes(75, 20), Class::evergreen);  // plateau
  }
}

// The climate's lines against latitude (issue 40, docs/classes.md): the published values at
// their knots, the same in both hemispheres, falling towards the poles.
TEST(Classify, ClimateLinesFollowLatitude) {
  EXPECT_DOUBLE_EQ(climatic_treeline(10), 3800);
  EXPECT_DOUBLE_EQ(climatic_treeline(46.5), 1900);  // the Alps and the Cascades
  EXPECT_DOUBLE_EQ(climatic_treeline(60), 1000);
  EXPECT_DOUBLE_EQ(climatic_treeline(-60), 1000);
  EXPECT_DOUBLE_EQ(climatic_treeline(75), 0);
  EXPECT_DOUBLE_EQ(climatic_snowline(0), 4900);
  EXPECT_DOUBLE_EQ(climatic_snowline(36), 5300);  // Karakoram
  EXPECT_DOUBLE_EQ(climatic_snowline(47), 2700);
  EXPECT_DOUBLE_EQ(climatic_snowline(-70), 400);
  for (double lat = 25; lat < 80; lat += 0.5) {
    EXPECT_LE(climatic_treeline(lat + 0.5), climatic_treeline(lat)) << lat;
    EXPECT_LE(climatic_snowline(lat + 0.5), climatic_snowline(lat)) << lat;
    EXPECT_LT(climatic_treeline(lat), climatic_snowline(lat)) << lat;
  }
}

namespace {

// A terrain georeferenced at a latitude: the classifier takes the climate's lines.
Terrain at_latitude(Terrain t, double lat) {
  t = unclassified(std::move(t));
  t.georef.has_crs = true;
  t.georef.center_lat = lat;
  return t;
}

// Cells of class k, and of class k below `below` metres.
int64_t count(const Terrain& t, Class k, double below = 1e9) {
  int64_t n = 0;
  for (size_t i = 0; i < t.classes.size(); ++i) n += t.classes[i] == k && t.height[i] < below;
  return n;
}

}  // namespace

// The Karakoram's case (issue 40): a DEM whose floor is at 4300 m at 35.7 N lies wholly above
// the treeline: no forest, no lowland meadow. Of two valleys alike but for the head, the one
// below a basin rising above 6500 m holds a glacier on its floor, ice that flowed down from
// above the snowline; the other, whose head stays near the snowline, is bare.
TEST(Classify, HighDesertRangeHasNoForestAndItsValleyGlacierIsIce) {
  Terrain t = at_latitude(
      synthetic_terrain(200, 140, 200,
                        [](double x, double y) {
                          const double floor = 4300 + 0.01 * (x + 20000);  // falls to the west
                          const double d = std::min(std::abs(y - 6000), std::abs(y + 6000));
                          const double walls = std::min(700.0, 0.35 * d);
                          const double basin = y > 0 && x > 10000 ? (x - 10000) * 0.3 : 0;
                          return floor + walls + basin;
                        }),
      35.7);
  classify(t, ClassifyOptions{});
  EXPECT_EQ(t.lines.rule, "climate");
  EXPECT_NEAR(t.lines.snowline_m, 5300, 20);
  EXPECT_LT(t.lines.treeline_m, 4300);
  EXPECT_EQ(count(t, Class::evergreen) + count(t, Class::deciduous), 0);
  EXPECT_EQ(count(t, Class::grass), 0) << "above the treeline there is no lowland meadow";
  // The valley floors from x = -5 km to 8 km, at 4450-4580 m, below the snowline.
  int64_t north = 0, south = 0, cells = 0;
  for (int i = 75; i < 140; ++i, ++cells) {
    north += t.classes(i, 70 - 30) == Class::snow;
    south += t.classes(i, 70 + 30) == Class::snow;
  }
  EXPECT_GT(double(north) / double(cells), 0.8) << "the valley glacier";
  EXPECT_EQ(south, 0) << "the valley with no basin above the snowline";
  EXPECT_GT(count(t, Class::alpine), 0) << "bare ground";
}

// The Alps' case (issue 40): at 46.8 N a tile from 400 m valleys to 3700 m peaks is forest up
// to about 1900 m and white only high up, never in the forested valleys.
TEST(Classify, AlpineTileIsForestedBelowAndWhiteOnlyHighUp) {
  Terrain t = at_latitude(synthetic_terrain(161, 161, 100,
                                            [](double x, double y) {
                                              const double r = std::hypot(x, y);
                                              return std::max(
                                                  400.0, 3700 - 0.5 * r);  // a massif, 27 degrees
                                            }),
                          46.8);
  classify(t, ClassifyOptions{});
  EXPECT_NEAR(t.lines.snowline_m, 2747, 5);
  EXPECT_NEAR(t.lines.treeline_m, 1880, 5);
  EXPECT_EQ(count(t, Class::snow, 2000), 0) << "no snow in the forest belt";
  EXPECT_GT(count(t, Class::snow), 0);
  int64_t belt = 0, forest = 0;  // 800-1750 m, on the massif's slopes
  for (size_t i = 0; i < t.classes.size(); ++i)
    if (t.height[i] > 800 && t.height[i] < 1750) {
      ++belt;
      forest += is_forest(t.classes[i]);
    }
  EXPECT_GT(double(forest) / double(belt), 0.9);
  EXPECT_LT(double(count(t, Class::snow)) / double(t.classes.size()), 0.1);
}

// Above the treeline a gentle plateau is alpine meadow and a steep slope scree (rock), never
// lowland meadow; without a georeference the relief rule applies, and says so.
TEST(Classify, AboveTheTreelineIsAlpineMeadowOrScree) {
  auto plateau = [](double x, double) {
    return x < 0 ? 2400 + 0.02 * x : 2400 + x * std::tan(deg2rad(30));
  };
  Terrain t = at_latitude(synthetic_terrain(60, 20, 30, plateau), 46.5);
  classify(t, ClassifyOptions{});
  EXPECT_EQ(t.classes(10, 10), Class::alpine);
  EXPECT_EQ(t.classes(50, 10), Class::rock);
  EXPECT_EQ(count(t, Class::grass), 0);
  Terrain plain = unclassified(synthetic_terrain(60, 20, 30, plateau));
  classify(plain, ClassifyOptions{});
  EXPECT_EQ(plain.lines.rule, "relief");
}

// A large lake cut by the raster's edge (issue 40: the north end of a lake the tile's south
// edge cuts) is water; a valley floor that slopes along its length to that edge, in whole
// metres as an integer DEM stores it (terraces of one height), and the same unquantised, is
// not.
TEST(Classify, LakesCutByTheEdgeAreWaterFloodPlainsAreNot) {
  auto basin = [](double x, double y, bool lake) {
    const double r = std::hypot(x, y + 3000);  // the lake's centre lies off the south edge
    if (lake && r < 2200) return 400.0;
    return 400.0 + 5 + 0.08 * std::max(0.0, r - 2200) + 0.02 * std::abs(x);
  };
  Terrain t = unclassified(
      synthetic_terrain(120, 100, 50, [&](double x, double y) { return basin(x, y, true); }));
  classify(t, ClassifyOptions{});
  int64_t edge_water = 0;
  for (int x = 0; x < 120; ++x) edge_water += t.classes(x, 99) == Class::water;
  EXPECT_GT(edge_water, 40) << "the lake reaches the edge";
  EXPECT_EQ(t.classes(60, 90), Class::water);
  EXPECT_NE(t.classes(60, 10), Class::water) << "the hills north of it";
  for (bool quantised : {true, false}) {
    SCOPED_TRACE(quantised ? "integer heights" : "float heights");
    Terrain v = unclassified(synthetic_terrain(120, 100, 50, [&](double x, double y) {
      const double floor = 300 + 0.0015 * (y + 2500);  // 1.5 m a km, falling to the south
      const double h = floor + 0.15 * std::max(0.0, std::abs(x) - 600);
      return quantised ? std::floor(h) : h;
    }));
    classify(v, ClassifyOptions{});
    int64_t water = 0;
    for (size_t i = 0; i < v.classes.size(); ++i) water += v.classes[i] == Class::water;
    EXPECT_EQ(water, 0) << "a flood plain is no lake";
  }
}

TEST(Classify, KeepsLandcoverClasses) {
  Terrain t = unclassified(synthetic_terrain(20, 20, 30, [](double, double) { return 100.0; }));
  t.classes(3, 3) = Class::rock;
  classify(t, ClassifyOptions{});
  EXPECT_EQ(t.classes(3, 3), Class::rock);
}

}  // namespace panomap

namespace panomap {

// On the real Rainier tile: snow and glaciers on Rainier and Adams, forest on the lower
// slopes, rock between (issue "Foundation").
TEST(Classify, PlausibleOnRainier) {
  Terrain t = load_dem(test::repo_data("mt_rainier_srtm3.tif"), DemOptions{});
  classify(t, ClassifyOptions{});
  // Class shares within a few cells of a lon/lat point.
  auto shares = [&](double lon, double lat, int r) {
    const auto [i, j] = test::grid_cell(t, lon, lat);
    std::array<double, kClassCount> n{};
    double total = 0;
    for (int dj = -r; dj <= r; ++dj)
      for (int di = -r; di <= r; ++di)
        if (t.classes.contains(i + di, j + dj)) {
          n[size_t(t.classes(i + di, j + dj))]++;
          total++;
        }
    for (double& v : n) v /= total;
    return n;
  };
  EXPECT_GT(shares(-121.7603, 46.8529, 4)[size_t(Class::snow)], 0.5) << "Rainier summit";
  EXPECT_GT(shares(-121.4909, 46.2024, 3)[size_t(Class::snow)], 0.4) << "Adams summit";
  // Rainier's flanks: a ring with rock between the snow and the forest below.
  auto flank = shares(-121.7603, 46.8529, 90);  // 7 km around the summit
  EXPECT_GT(flank[size_t(Class::rock)], 0.1);
  EXPECT_GT(flank[size_t(Class::evergreen)] + flank[size_t(Class::deciduous)], 0.1);
  // Forest dominates the whole tile's lower slopes.
  std::array<double, kClassCount> all{};
  for (size_t k = 0; k < t.classes.size(); ++k) all[size_t(t.classes[k])]++;
  EXPECT_GT(
      (all[size_t(Class::evergreen)] + all[size_t(Class::deciduous)]) / double(t.classes.size()),
      0.4);
  EXPECT_LT(all[size_t(Class::snow)] / double(t.classes.size()), 0.05);
}

// A real lake cut by the edge: Rimrock Lake (a reservoir on the Tieton, 46.64 N), with the
// Rainier tile cropped at 121.18 W through it. Its western half is water, as is the whole lake
// when the tile holds all of it.
TEST(Classify, RealLakeCutByTheEdgeIsWater) {
  DemOptions o;
  o.crop = std::array<double, 4>{-121.5, 46.5, -121.18, 46.8};
  auto lake_cells = [](const Terrain& t) {
    int64_t n = 0;
    for (size_t i = 0; i < t.classes.size(); ++i) n += t.classes[i] == Class::water;
    return n;
  };
  Terrain cut = load_dem(test::repo_data("mt_rainier_srtm3.tif"), o);
  classify(cut, ClassifyOptions{});
  int64_t at_edge = 0;
  for (int y = 0; y < cut.classes.height(); ++y)
    at_edge += cut.classes(cut.classes.width() - 1, y) == Class::water;
  EXPECT_GE(at_edge, 3) << "the lake reaches the cut";
  EXPECT_GT(double(lake_cells(cut)) * cut.dx * cut.dy, 2e6) << "its western part, in m^2";
}

// The ice's routing order is a stable sort by height, highest first: the same cells in the
// same order on a grid full of ties (a quarter of the heights equal, -0 and +0 among them),
// with the cells outside the data left out.
TEST(Glaciers, HighestFirstIsAStableSortByHeight) {
  const int w = 300, h = 200;
  Image<float> z(w, h);
  Image<CellState> state(w, h, CellState::valid);
  uint64_t r = 12345;
  for (size_t i = 0; i < z.size(); ++i) {
    r = r * 6364136223846793005ull + 1442695040888963407ull;
    const int q = int(r >> 40) % 1000;
    z[i] = q < 250 ? (q % 2 ? 0.0f : -0.0f) : float(q % 97) - 40.5f + float(q) * 1e-3f;
    if (q % 53 == 0) state[i] = CellState::outside;
  }
  std::vector<uint32_t> expected;
  for (size_t i = 0; i < z.size(); ++i)
    if (state[i] != CellState::outside) expected.push_back(uint32_t(i));
  std::stable_sort(expected.begin(), expected.end(),
                   [&](uint32_t a, uint32_t b) { return z[a] > z[b]; });
  EXPECT_EQ(highest_first(z, state), expected);
}

}  // namespace panomap
