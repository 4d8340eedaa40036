#include <gtest/gtest.h>

#include <ogr_spatialref.h>

#include <memory>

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
  OGRSpatialReference grid, wgs;
  grid.importFromWkt(t.georef.crs_wkt.c_str());
  wgs.SetWellKnownGeogCS("WGS84");
  wgs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  grid.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&wgs, &grid));
  ASSERT_TRUE(ct);
  const auto& gt = t.georef.geotransform;
  // Class shares within a few cells of a lon/lat point.
  auto shares = [&](double lon, double lat, int r) {
    double x = lon, y = lat;
    EXPECT_TRUE(ct->Transform(1, &x, &y));
    const int i = int((x - gt[0]) / gt[1]), j = int((y - gt[3]) / gt[5]);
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

}  // namespace panomap
