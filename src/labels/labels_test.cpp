#include "labels/labels.h"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <fstream>
#include <random>

#include "gdal_fixtures.h"
#include "labels/prominence.h"
#include "synthetic.h"
#include "view/camera.h"

namespace panomap {
using namespace test;

namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const std::string p = temp_dir() + "/" + name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

// A 100 x 100 grid of 100 m cells in UTM 10N (the Rainier area), as the DEM reader gives it.
Georef utm_grid() {
  Georef g;
  OGRSpatialReference srs;
  srs.importFromEPSG(32610);
  char* wkt = nullptr;
  srs.exportToWkt(&wkt);
  g.crs_wkt = wkt;
  CPLFree(wkt);
  g.has_crs = true;
  g.geotransform = {590000, 100, 0, 5195000, 0, -100};  // around 121.8 W, 46.9 N
  return g;
}

bool overlap(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  return a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
}

}  // namespace

TEST(Prominence, LowerSummitIsItsHeightAboveTheSaddle) {
  // Two cones, 1000 m and 700 m high, whose flanks meet at a saddle of about 400 m.
  Terrain t = synthetic_terrain(121, 61, 10, [](double x, double y) {
    const double a = 1000 - 2 * std::hypot(x + 300, y), b = 700 - 2 * std::hypot(x - 300, y);
    return std::max({a, b, 0.0});
  });
  const std::vector<Summit> s = prominent_summits(t.height, t.state, 50);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[0].height_m, 1000, 1);
  EXPECT_NEAR(s[0].prominence_m, 1000, 1);  // the highest: above the lowest cell (0 m)
  EXPECT_NEAR(s[1].height_m, 700, 1);
  // The saddle lies where 400 - 2x = 100 + 2x on y = 0: x = 75 m, 250 m high (260 m on the
  // 10 m grid).
  EXPECT_NEAR(s[1].prominence_m, 450, 15);
  EXPECT_EQ(s[1].x, 90);  // x = +300 m
  // A least prominence above the lower summit's keeps only the highest.
  EXPECT_EQ(prominent_summits(t.height, t.state, 460).size(), 1u);
}

TEST(Prominence, SummitsOnTheEdgeAreNotReported) {
  // A plane rising to the east: its highest cells lie on the edge, their saddle beyond it.
  Terrain t = synthetic_terrain(40, 40, 10, [](double x, double) { return 500 + x; });
  EXPECT_TRUE(prominent_summits(t.height, t.state, 1).empty());
}

TEST(Placement, NoTwoPlacedBoxesOverlapAndNoneLeavesThePicture) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(0, 400), y(0, 300), w(20, 90), h(8, 24);
  std::vector<LabelCandidate> c;
  for (int k = 0; k < 300; ++k)
    c.push_back({x(rng), y(rng), w(rng), h(rng), 4, false, k % 2 == 0, fmt::format("n{}", k)});
  const std::vector<Placement> p = place_labels(c, 400, 300, PlacementOptions{});
  std::vector<std::array<double, 4>> boxes;
  for (const Placement& q : p)
    if (q.status == LabelStatus::placed) boxes.push_back({q.x0, q.y0, q.x1, q.y1});
  ASSERT_GT(boxes.size(), 20u);
  ASSERT_LT(boxes.size(), c.size());  // crowded: some collide
  for (size_t i = 0; i < boxes.size(); ++i) {
    EXPECT_GE(boxes[i][0], 0);
    EXPECT_GE(boxes[i][1], 0);
    EXPECT_LE(boxes[i][2], 400);
    EXPECT_LE(boxes[i][3], 300);
    for (size_t j = 0; j < i; ++j) EXPECT_FALSE(overlap(boxes[i], boxes[j])) << i << " " << j;
  }
}

TEST(Placement, ALabelNearTheBorderIsMovedInNotCut) {
  // An anchor 3 px from the right edge: upper right would cut it; it goes to the left.
  const std::vector<Placement> p =
      place_labels({{397, 150, 60, 14, 4, false, false, "Edge"}}, 400, 300, PlacementOptions{});
  ASSERT_EQ(p[0].status, LabelStatus::placed);
  EXPECT_LE(p[0].x1, 400 - PlacementOptions{}.margin_px);
  EXPECT_LT(p[0].x1, 397);
}

TEST(Placement, TwoFeaturesAtTheSameSpotGiveOneLabel) {
  const std::vector<Placement> p =
      place_labels({{200, 150, 60, 14, 4, false, true, "Mount Rainier"},
                    {201, 150.5, 80, 14, 4, false, true, "Tahoma"},
                    {230, 150, 60, 14, 4, false, true, "Mount Rainier"},  // the same name, near
                    {320, 150, 60, 14, 4, false, true, "Other"}},
                   400, 300, PlacementOptions{});
  EXPECT_EQ(p[0].status, LabelStatus::placed);
  EXPECT_EQ(p[1].status, LabelStatus::duplicate);
  EXPECT_EQ(p[2].status, LabelStatus::duplicate);
  EXPECT_EQ(p[3].status, LabelStatus::placed);
}

TEST(Placement, SummitNamesGoAboveTheirMarkAndMovedNamesGetALeader) {
  PlacementOptions o;
  std::vector<LabelCandidate> c = {{200, 150, 60, 14, 6, false, true, "Peak"}};
  std::vector<Placement> p = place_labels(c, 400, 300, o);
  ASSERT_EQ(p[0].status, LabelStatus::placed);
  EXPECT_NEAR((p[0].x0 + p[0].x1) / 2, 200, 1e-9);
  EXPECT_LT(p[0].y1, 150);
  EXPECT_FALSE(p[0].leader);
  // Ring the anchor with blocks: only a place further out is free, with a leader.
  c.clear();
  for (int k = 0; k < 8; ++k) {
    const double a = k * kPi / 4;
    c.push_back({200 + 30 * std::cos(a), 150 + 20 * std::sin(a), 50, 16, 0, true, false,
                 fmt::format("ring{}", k)});
  }
  c.push_back({200, 150, 50, 14, 4, false, true, "Hidden"});
  p = place_labels(c, 400, 300, o);
  ASSERT_EQ(p.back().status, LabelStatus::placed);
  EXPECT_TRUE(p.back().leader);
}

TEST(Text, NonLatinNamesAreShapedWithRealGlyphs) {
  TextShaper shaper;
  for (const char* name : {"富士山", "Zürich", "Öræfajökull", "Монблан", "Ὄλυμπος", "白頭山"}) {
    LabelText t;
    t.name = name;
    t.font = "Noto Serif";
    t.size_px = 20;
    const TextShaper::Extent e = shaper.measure(t);
    EXPECT_EQ(e.unknown_glyphs, 0) << name;
    EXPECT_GT(e.width, 15) << name;
    EXPECT_GT(e.height, 15) << name;
  }
  // A code point no font has is counted, so the test above can fail.
  LabelText missing;
  missing.name = "\xf3\xb0\x80\x80";  // U+F0000, private use
  missing.font = "Noto Serif";
  EXPECT_GT(shaper.measure(missing).unknown_glyphs, 0);
}

TEST(Text, PaintedLabelsCoverTheirBoxAndNothingElse) {
  LabelRecord r;
  r.text = {"Mount Rainier", "4392 m", "Noto Serif", 18, 14};
  TextShaper shaper;
  const TextShaper::Extent e = shaper.measure(r.text);
  r.halo_px = 2;
  r.x0 = 50;
  r.y0 = 40;
  r.x1 = r.x0 + e.width + 4;
  r.y1 = r.y0 + e.height + 4;
  r.color = {0.1f, 0.1f, 0.1f};
  r.halo_color = {1, 1, 1};
  const Image<Rgba8> img = paint_labels({r}, 300, 200);
  int inside = 0, outside = 0;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 300; ++x) {
      if (img(x, y).a == 0) continue;
      const bool in = x >= r.x0 - 1 && x <= r.x1 + 1 && y >= r.y0 - 1 && y <= r.y1 + 1;
      (in ? inside : outside)++;
    }
  EXPECT_GT(inside, 300);
  EXPECT_EQ(outside, 0);
  EXPECT_EQ(paint_labels({r}, 300, 200), img);  // the same records, the same pixels
}

TEST(Anchors, AnAnchorBehindARidgeIsOccluded) {
  // Flat ground at 100 m with an east-west ridge 800 m high across the middle; the viewer
  // looks north over it.
  Terrain t = synthetic_terrain(121, 121, 30, [](double, double y) {
    return 100 + 800 * std::exp(-y * y / (2 * 150.0 * 150.0));
  });
  const Surface s = build_surface(t, flat_options(0));
  const TerrainScene scene(s);
  CameraOptions co;
  co.heading_deg = 0;
  co.sky_band = 0;
  const Camera cam = make_camera(s, 400, 300, co);
  // Rows run north to south: row 60 is the ridge line; 45 is 450 m behind it, 85 750 m before.
  std::vector<LabelFeature> f(4);
  f[0].gx = 60, f[0].gy = 45;   // behind
  f[1].gx = 60, f[1].gy = 85;   // in front
  f[2].gx = 60, f[2].gy = 60;   // on the crest
  f[3].gx = 500, f[3].gy = 60;  // off the grid
  for (LabelFeature& x : f) x.kind = LabelKind::poi;
  const std::vector<LabelAnchor> a = label_anchors(f, s, scene, cam, AnchorOptions{});
  EXPECT_EQ(a[0].status, LabelStatus::occluded);
  EXPECT_EQ(a[1].status, LabelStatus::candidate);
  EXPECT_EQ(a[2].status, LabelStatus::candidate);
  EXPECT_EQ(a[3].status, LabelStatus::outside);
  EXPECT_GT(a[0].distance_m, a[1].distance_m);  // farther, as it lies behind
}

TEST(Features, OsmGeoJsonWithNestedTagsAndFeetIsRead) {
  const std::string path = write_file("osm.geojson", R"({"type": "FeatureCollection", "features": [
    {"type": "Feature", "properties": {"name": "Mount Rainier", "name:de": "Rainier-Berg",
     "natural": "volcano", "ele": "14,411 ft"},
     "geometry": {"type": "Point", "coordinates": [-121.7604, 46.8529]}},
    {"type": "Feature", "properties": {"tags": {"name": "Mowich Lake", "natural": "water"}},
     "geometry": {"type": "Polygon", "coordinates": [[[-121.87, 46.93], [-121.86, 46.93],
       [-121.86, 46.94], [-121.87, 46.94], [-121.87, 46.93]]]}},
    {"type": "Feature", "properties": {"name": "Far away", "place": "town"},
     "geometry": {"type": "Point", "coordinates": [10, 50]}}]})");
  const Georef g = utm_grid();
  std::vector<LabelFeature> f = read_label_features(path, g, 100, 100, {"de"});
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f[0].name, "Rainier-Berg");
  EXPECT_EQ(f[0].kind, LabelKind::volcano);
  EXPECT_NEAR(*f[0].ele_m, 4392.5, 0.5);
  EXPECT_GE(f[0].gx, 0);  // Rainier lies in the grid
  EXPECT_LE(f[0].gx, 99);
  EXPECT_EQ(f[1].name, "Mowich Lake");
  EXPECT_EQ(f[1].kind, LabelKind::lake);
  EXPECT_EQ(f[2].kind, LabelKind::town);
  EXPECT_GT(f[2].gx, 1000);  // far outside, kept (reported as outside)
  // Without the language, the plain name.
  EXPECT_EQ(read_label_features(path, g, 100, 100, {})[0].name, "Mount Rainier");
}

// The file OpenStreetMap's own export gives (.osm XML), read by OGR's OSM driver: the peak and
// the lake are named, the road is not (a map of peaks names no streets).
TEST(Features, OpenStreetMapExportIsReadAsItIs) {
  const std::string path = write_file("export.osm", R"(<?xml version="1.0" encoding="UTF-8"?>
<osm version="0.6" generator="openstreetmap-cgimap">
 <node id="1" lat="46.8529" lon="-121.7604" version="1">
  <tag k="name" v="Mount Rainier"/><tag k="natural" v="volcano"/><tag k="ele" v="4392"/>
 </node>
 <node id="2" lat="46.80" lon="-121.70" version="1"/>
 <node id="3" lat="46.81" lon="-121.69" version="1"/>
 <way id="10" version="1"><nd ref="2"/><nd ref="3"/>
  <tag k="highway" v="secondary"/><tag k="name" v="Stevens Canyon Road"/></way>
 <node id="4" lat="46.9300" lon="-121.8600" version="1">
  <tag k="name" v="Mowich Lake"/><tag k="natural" v="water"/></node>
</osm>
)");
  std::vector<LabelFeature> f = read_label_features(path, utm_grid(), 100, 100, {});
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].name, "Mount Rainier");
  EXPECT_EQ(f[0].kind, LabelKind::volcano);
  EXPECT_EQ(*f[0].ele_m, 4392);
  EXPECT_EQ(f[1].name, "Mowich Lake");
  EXPECT_EQ(f[1].kind, LabelKind::lake);
}

TEST(Features, CsvWithLonLatColumnsIsRead) {
  const std::string path =
      write_file("peaks.csv", "name,lat,lon,ele\nMount Rainier,46.8529,-121.7604,4392\n");
  std::vector<LabelFeature> f = read_label_features(path, utm_grid(), 100, 100, {});
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].kind, LabelKind::peak);  // a named height with no tag
  EXPECT_EQ(*f[0].ele_m, 4392);
}

TEST(Features, ElevationTextIsParsedInMetresOrFeet) {
  EXPECT_EQ(*parse_elevation("4392"), 4392);
  EXPECT_EQ(*parse_elevation("4392 m"), 4392);
  EXPECT_NEAR(*parse_elevation("1000 ft"), 304.8, 1e-9);
  EXPECT_FALSE(parse_elevation("high"));
  EXPECT_FALSE(parse_elevation("12 furlongs"));
}

TEST(Labels, PriorityIsRankThenKindThenProminence) {
  std::vector<LabelFeature> f(4);
  f[0].kind = LabelKind::poi;
  f[1].kind = LabelKind::peak, f[1].prominence_m = 100;
  f[2].kind = LabelKind::peak, f[2].prominence_m = 900;
  f[3].kind = LabelKind::poi, f[3].rank = 1;
  EXPECT_EQ(label_priority(f), (std::vector<size_t>{3, 2, 1, 0}));
}

TEST(Labels, ANamedPeakReplacesTheAutomaticSummitItStandsOn) {
  std::vector<LabelFeature> named(1), automatic(2);
  named[0].name = "Named";
  named[0].kind = LabelKind::peak;
  named[0].gx = 10, named[0].gy = 10;
  automatic[0].gx = 11, automatic[0].gy = 10, automatic[0].prominence_m = 500;
  automatic[0].ele_m = 2000;
  automatic[1].gx = 40, automatic[1].gy = 10;
  const std::vector<LabelFeature> m = merge_summits(named, automatic, 30, 30, 100);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].name, "Named");
  EXPECT_EQ(m[0].prominence_m, 500);
  EXPECT_EQ(*m[0].ele_m, 2000);
  EXPECT_EQ(m[1].gx, 40);
}

}  // namespace panomap
