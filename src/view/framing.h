// Framing that fills the picture (issue "A finished panorama"; design notes §4: "Berann never
// shows the edge of his model"): the view is cropped to the terrain so that it reaches the
// left, right and bottom edges, with only sky above it.
#pragma once
#include <functional>

#include "view/camera.h"

namespace panomap {

// Whether pixel position (x, y) of a camera's picture shows terrain (a primary ray hit).
using TerrainAt = std::function<bool(const Camera& camera, double x, double y)>;

// The largest crop of `whole` (a view that shows all the terrain, room around it) with the
// picture's aspect whose left, right and bottom borders lie on terrain and whose sky above the
// horizon takes `sky_band` of the height. A crop of a shift-lens picture is the same eye with
// a longer focal length and a moved principal point, so nothing else of the view changes. The
// crop is found on a coarse probe of `whole`, then checked along its borders at full size and
// tightened until at least 99.5 % of them are terrain. nullopt when no crop fills the frame (a
// degenerate terrain); the caller keeps its own view then. Among the crops at least 90 % as
// wide as the widest, one that keeps `subject` (a pixel position of `whole`, the highest
// summit) a fifth of the width inside wins; then the most central.
std::optional<Camera> fill_frame(const Camera& whole, const TerrainAt& terrain_at, double sky_band,
                                 std::optional<std::pair<double, double>> subject = {});

// Share of a camera's border pixels that show terrain: the bottom row, and the left and right
// columns below `horizon_row` (only sky may lie above the terrain).
double frame_fill(const Camera& camera, const TerrainAt& terrain_at, double horizon_row);

}  // namespace panomap
