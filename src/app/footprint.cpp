#include "app/footprint.h"

#include <ogr_spatialref.h>

#include <filesystem>
#include <memory>

#include "io/footprint.h"
#include "io/image_io.h"

namespace panomap {

void write_footprint(const ServeInputs& inputs, int width, int height, const std::string& output) {
  const std::string ext = std::filesystem::path(output).extension().string();
  if (ext != ".gpkg" && ext != ".GPKG")
    throw InputError("-o " + output + ": expected a GeoPackage file name, such as view.gpkg");
  check_output_path(output);
  Progress quiet(true);
  ViewSession session(inputs, quiet);
  ViewQuery q;
  q.width = width;
  q.height = height;
  q.labels = false;
  const ViewFacts f = session.facts(q);
  const Terrain& t = session.terrain();
  const auto& gt = t.georef.geotransform;
  // A vertex is the centre of its cell of the prepared grid.
  const auto on_grid = [&](double gx, double gy) {
    return std::pair<double, double>{gt[0] + (gx + 0.5) * gt[1] + (gy + 0.5) * gt[2],
                                     gt[3] + (gx + 0.5) * gt[4] + (gy + 0.5) * gt[5]};
  };
  ViewOnMap v;
  v.eye = on_grid(f.eye_x, f.eye_y);
  v.target = on_grid(f.target_x, f.target_y);
  for (auto [x, y] : f.footprint) v.footprint.push_back(on_grid(x, y));
  v.heading_deg = f.camera.heading_deg;
  v.tilt_deg = f.camera.tilt_deg;
  v.distance_m = f.camera.distance_m;
  v.fov_deg = f.camera.fov_deg;
  v.crs_wkt = t.georef.has_crs ? t.georef.crs_wkt : "";
  // Into the DEM file's own CRS when the grid was warped from another one.
  if (t.georef.has_crs && !t.source_crs_wkt.empty() && t.source_crs_wkt != t.georef.crs_wkt) {
    OGRSpatialReference from, to;
    if (from.importFromWkt(t.georef.crs_wkt.c_str()) == OGRERR_NONE &&
        to.importFromWkt(t.source_crs_wkt.c_str()) == OGRERR_NONE) {
      from.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
      to.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
      std::unique_ptr<OGRCoordinateTransformation> ct(
          OGRCreateCoordinateTransformation(&from, &to));
      if (ct) {
        auto move = [&](std::pair<double, double>& p) {
          if (!ct->Transform(1, &p.first, &p.second))
            throw InternalError("footprint: a point would not transform to the DEM's CRS");
        };
        move(v.eye);
        move(v.target);
        for (auto& p : v.footprint) move(p);
        v.crs_wkt = t.source_crs_wkt;
      }
    }
  }
  write_view_gpkg(output, v);
}

}  // namespace panomap
