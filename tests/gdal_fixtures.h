// Small rasters written with GDAL for the input tests.
#pragma once
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "terrain/gdal_util.h"
#include "terrain/terrain.h"

namespace panomap::test {

struct TiffSpec {
  int width = 8, height = 8;
  std::vector<float> values;  // width*height, row-major; empty = ramp
  bool georef = true;         // EPSG:32610 UTM grid at 30 m
  std::optional<double> nodata;
  std::array<double, 6> gt{500000, 30, 0, 5200000, 0, -30};
  int epsg = 32610;
  GDALDataType type = GDT_Float32;
  double scale = 1, offset = 0;  // the band's: heights = stored * scale + offset
  std::string unit;              // the band's unit type; "" = none
};

inline std::string temp_dir() {
  auto d = std::filesystem::temp_directory_path() / ("panomap_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d.string();
}

inline std::string write_tiff(const std::string& name, const TiffSpec& s) {
  gdal_init();
  const std::string path = temp_dir() + "/" + name;
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  GDALDataset* ds = drv->Create(path.c_str(), s.width, s.height, 1, s.type, nullptr);
  std::vector<float> v = s.values;
  if (v.empty())
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) v.push_back(float(100 + 3 * x + 2 * y));
  if (s.georef) {
    double gt[6];
    std::copy(s.gt.begin(), s.gt.end(), gt);
    ds->SetGeoTransform(gt);
    OGRSpatialReference srs;
    srs.importFromEPSG(s.epsg);
    ds->SetSpatialRef(&srs);
  }
  if (s.nodata) ds->GetRasterBand(1)->SetNoDataValue(*s.nodata);
  if (s.scale != 1) ds->GetRasterBand(1)->SetScale(s.scale);
  if (s.offset != 0) ds->GetRasterBand(1)->SetOffset(s.offset);
  if (!s.unit.empty()) ds->GetRasterBand(1)->SetUnitType(s.unit.c_str());
  CPLErr e = ds->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, s.width, s.height, v.data(), s.width,
                                            s.height, GDT_Float32, 0, 0);
  (void)e;
  GDALClose(ds);
  return path;
}

// The prepared grid's cell (column, row) that holds a lon/lat point.
inline std::pair<int, int> grid_cell(const Terrain& t, double lon, double lat) {
  OGRSpatialReference grid, wgs;
  grid.importFromWkt(t.georef.crs_wkt.c_str());
  wgs.SetWellKnownGeogCS("WGS84");
  wgs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  grid.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&wgs, &grid));
  double x = lon, y = lat;
  if (!ct || !ct->Transform(1, &x, &y)) return {-1, -1};
  const auto& gt = t.georef.geotransform;
  return {int(std::floor((x - gt[0]) / gt[1])), int(std::floor((y - gt[3]) / gt[5]))};
}

// The golden image's terrain: 96 x 96 cells of 200 m (19 km across), a massif up to 3.5 km
// over rolling hills on a slope.
inline TiffSpec golden_terrain() {
  TiffSpec s;
  s.width = s.height = 96;
  s.gt = {500000, 200, 0, 5200000, 0, -200};
  s.values.clear();
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x) {
      double r = std::hypot(x - 40.0, y - 50.0);
      s.values.push_back(float(300 + 2200 * std::exp(-r * r / 500.0) +
                               400 * std::sin(x / 9.0) * std::cos(y / 13.0) +
                               600 * (1 - y / 96.0)));
    }
  return s;
}

}  // namespace panomap::test
