// `panomap footprint` (issue 42): where the camera of a view stands and the ground its picture
// sees, as a GeoPackage in the DEM's own CRS, so a map maker sees on the map what the panorama
// will show. The view is chosen as `render` chooses it (app/session.h).
#pragma once
#include <string>

#include "app/session.h"

namespace panomap {

void write_footprint(const ServeInputs& inputs, int width, int height, const std::string& output);

}  // namespace panomap
