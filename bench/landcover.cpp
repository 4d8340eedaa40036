// bench/landcover (issue 40): 100 000 OpenStreetMap polygons (forest, water, scrub, meadow, in
// an .osm file GDAL's OSM driver reads) burnt onto a 4000 x 4000 DEM grid. Target <= 3 s.
#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <ogr_spatialref.h>
#include "bench_util.h"
#include "core/hash.h"

#include "terrain/terrain.h"

namespace {
using namespace panomap;

constexpr int kGrid = 4000, kPolygons = 100000;
constexpr double kCell = 30, kLat0 = 46.0, kLon0 = 8.0;

// A 4000 x 4000 grid of 30 m cells in UTM 32N around 46 N 8 E (heights do not matter).
Terrain grid() {
  Terrain t;
  t.height = Image<float>(kGrid, kGrid, 1000.0f);
  t.state = Image<CellState>(kGrid, kGrid, CellState::valid);
  t.classes = Image<Class>(kGrid, kGrid, Class::none);
  t.dx = t.dy = kCell;
  OGRSpatialReference utm;
  utm.importFromEPSG(32632);
  char* wkt = nullptr;
  utm.exportToWkt(&wkt);
  t.georef.crs_wkt = wkt;
  CPLFree(wkt);
  t.georef.has_crs = true;
  t.georef.center_lat = kLat0 + 0.54;
  t.georef.geotransform = {421000, kCell, 0, 5095000 + kGrid * kCell, 0, -kCell};
  return t;
}

// 100 000 small closed ways (4 nodes each) scattered over the grid, in lon/lat.
std::string osm_file() {
  const std::string path =
      (std::filesystem::temp_directory_path() / "panomap_bench_100k.osm").string();
  if (std::filesystem::exists(path)) return path;
  std::ofstream f(path);
  f << "<?xml version='1.0' encoding='UTF-8'?>\n<osm version=\"0.6\">\n";
  const char* tags[] = {"<tag k=\"landuse\" v=\"forest\"/>", "<tag k=\"natural\" v=\"water\"/>",
                        "<tag k=\"natural\" v=\"scrub\"/>", "<tag k=\"landuse\" v=\"meadow\"/>"};
  // The grid spans about 1.55 degrees of longitude and 1.08 of latitude from (7.99, 46.0).
  for (int k = 0; k < kPolygons; ++k) {
    const double lon = 8.0 + 1.5 * double(hash(1, k, 1) % 100000) / 1e5;
    const double lat = 46.02 + 1.04 * double(hash(1, k, 2) % 100000) / 1e5;
    const double d = 0.001 + 0.004 * double(hash(1, k, 3) % 1000) / 1e3;
    const double pts[4][2] = {{lon, lat}, {lon + d, lat}, {lon + d, lat + d}, {lon, lat + d}};
    for (int i = 0; i < 4; ++i)
      f << "<node id=\"" << 4 * k + i + 1 << "\" lat=\"" << pts[i][1] << "\" lon=\"" << pts[i][0]
        << "\" version=\"1\"/>\n";
  }
  for (int k = 0; k < kPolygons; ++k) {
    f << "<way id=\"" << k + 1 << "\" version=\"1\">";
    for (int i = 0; i < 5; ++i) f << "<nd ref=\"" << 4 * k + i % 4 + 1 << "\"/>";
    f << tags[k % 4] << "</way>\n";
  }
  f << "</osm>\n";
  return path;
}

void BM_OsmPolygonsOnto4000Grid(benchmark::State& state) {
  spdlog::set_level(spdlog::level::warn);
  gdal_init();
  const Terrain t = grid();
  const std::string osm = osm_file();
  for (auto _ : state) {
    const LandcoverResult r = load_vector_landcover(osm, t, LandcoverTable{});
    benchmark::DoNotOptimize(r.classes.data());
    state.counters["coverage"] = r.coverage;
  }
}
BENCHMARK(BM_OsmPolygonsOnto4000Grid)->Unit(benchmark::kSecond)->Apply(bench::median_of_3);

}  // namespace

BENCHMARK_MAIN();
