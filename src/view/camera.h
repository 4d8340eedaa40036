// The view (§4.1): the camera's options and its automatic framing; the camera itself is
// render/camera.h.
#pragma once
#include <optional>

#include "core/image.h"
#include "core/keys.h"
#include "core/vec.h"
#include "render/camera.h"
#include "terrain/surface.h"

namespace panomap {

struct CameraOptions {
  double heading_deg = 0;            // compass direction the viewer looks toward
  double tilt_deg = 30;              // angle below horizontal
  std::optional<double> fov_deg;     // horizontal field of view; auto: fit the terrain
  std::optional<double> distance_m;  // eye to terrain centre; auto: a far viewpoint
  double distance_factor = 3.0;      // auto distance = factor * terrain extent
  double sky_band = 0.12;            // share of the picture height kept for sky
  double fill = 1.0;                 // 0: the whole terrain fits the width; 1: the far
                                     // band fills it (near corners cropped)
  double crop_foreground = 0.2;      // share of the terrain's picture height that may
                                     // run off the bottom so the terrain fills the width
};

// The still's view moved (issue 19): the same target, picture and shift of the principal
// point (as a share of the focal length), seen from another heading, tilt, field of view and
// distance.
Camera orbit_camera(const Camera& still, double heading_deg, double tilt_deg, double fov_deg,
                    double distance_m);

// Builds the camera for an output size; framing comes from the surface's vertices (or from
// framing_points(), which gives the same view without building the surface).
Camera make_camera(const Surface& surface, int width, int height, const CameraOptions& options);
Camera make_camera(const std::vector<Vec3>& points, int width, int height,
                   const CameraOptions& options);

// One DEM cell of cell_m metres in image pixels at the terrain centre (1 to 8): the staircase
// size of the class raster and the scale of the direction field's noise, so the automatic
// smoothing radii (notes §5.1).
int one_cell_px(const Camera& camera, double cell_m);

// Scene keys of the camera (camera.*; heading_deg unset = automatic).
void declare_keys(Keys& keys, CameraOptions& o, std::optional<double>& heading_deg);

}  // namespace panomap
