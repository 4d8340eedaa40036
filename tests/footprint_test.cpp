// `panomap footprint` and the CLI's machine-readable faces the QGIS plugin reads (issue 42):
// the GeoPackage's layers in the DEM's CRS, `keys --json` with ranges, `--progress` lines.
#include <gtest/gtest.h>

#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "terrain/gdal_util.h"

namespace panomap {
namespace {
using namespace test;

TEST(Footprint, CameraTargetAndGroundInTheDemsCrs) {
  const std::string dir = fresh_dir("footprint");
  const CliRun r = run("footprint " + kZion + " --size 960x540 --set camera.heading_deg=90 -o " +
                       dir + "/view.gpkg --quiet");
  ASSERT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
  gdal_init();
  std::unique_ptr<GDALDataset> ds(
      GDALDataset::Open((dir + "/view.gpkg").c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
  ASSERT_TRUE(ds);
  OGRLayer* cam = ds->GetLayerByName("camera");
  OGRLayer* fp = ds->GetLayerByName("footprint");
  ASSERT_TRUE(cam && fp && ds->GetLayerByName("target"));
  EXPECT_TRUE(cam->GetSpatialRef()->IsGeographic());  // the SRTM tile's own lon/lat
  std::unique_ptr<OGRFeature> c(cam->GetNextFeature()), f(fp->GetNextFeature());
  ASSERT_TRUE(c && f);
  EXPECT_DOUBLE_EQ(c->GetFieldAsDouble("heading_deg"), 90);
  const OGRPoint target(c->GetFieldAsDouble("target_x"), c->GetFieldAsDouble("target_y"));
  EXPECT_TRUE(f->GetGeometryRef()->Contains(&target));
  // Looking east, the camera stands west of what it sees.
  const auto* eye = c->GetGeometryRef()->toPoint();
  EXPECT_LT(eye->getX(), target.getX());
  EXPECT_FALSE(f->GetGeometryRef()->Contains(eye));

  const CliRun bad = run("footprint " + kZion + " -o " + dir + "/view.png --quiet");
  EXPECT_EQ(bad.code, 2);
  ASSERT_EQ(bad.err.size(), 1u);
  EXPECT_NE(bad.err[0].find("expected a GeoPackage"), std::string::npos) << bad.err[0];
}

TEST(Footprint, KeysJsonHasRangesAndProgressLinesCountUp) {
  const CliRun k = run("keys --json");
  ASSERT_EQ(k.code, 0);
  const auto keys = nlohmann::json::parse(k.out);
  bool tilt = false;
  for (const auto& key : keys)
    if (key["key"] == "camera.tilt_deg") {
      tilt = true;
      EXPECT_EQ(key["min"], 1);
      EXPECT_EQ(key["max"], 89);
      EXPECT_EQ(key["default"], "30");
    }
  EXPECT_TRUE(tilt);
  const std::string dir = fresh_dir("progress");
  const CliRun r = run("render " + kZion + kSmall + " --progress -o " + dir + "/p.png");
  ASSERT_EQ(r.code, 0);
  double last = -1;
  int lines = 0;
  for (const std::string& l : r.err) {
    double v = 0;
    char stage[64] = {0};
    if (std::sscanf(l.c_str(), "panomap: progress %lf %63s", &v, stage) != 2) continue;
    EXPECT_GE(v, last) << l;
    last = v;
    ++lines;
  }
  EXPECT_GE(lines, 5);
  EXPECT_GT(last, 0.9);
}

}  // namespace
}  // namespace panomap
