// The view on the map (issue 42): the camera, the point the picture's centre looks at, and the
// ground the picture sees, as a GeoPackage a GIS loads over the DEM.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace panomap {

struct ViewOnMap {
  std::string crs_wkt;  // of the coordinates below; empty: none (a plain heightmap)
  std::pair<double, double> eye, target;
  std::vector<std::pair<double, double>> footprint;  // a ring, not closed
  double heading_deg = 0, tilt_deg = 0, distance_m = 0, fov_deg = 0;
};

// Layers `camera` (the eye, with heading, tilt, distance, field of view and the target's
// coordinates), `target` and
// `footprint` (a polygon), written to a temporary name and renamed.
void write_view_gpkg(const std::string& path, const ViewOnMap& view);

}  // namespace panomap
