// Perspective camera with a shifted principal point, so automatic framing can place the
// terrain in the picture without tilting the view (a shift lens, as panorama painters use).
#pragma once
#include <optional>

#include "core/image.h"
#include "core/keys.h"
#include "core/vec.h"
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

struct Camera {
  int width = 0, height = 0;
  // A tile's camera sees the picture's pixels from (x0, y0): its pixel (x, y) is the picture's
  // (x0 + x, y0 + y), with the very same ray (issue 18). 0 for the whole picture.
  int x0 = 0, y0 = 0;
  Vec3d eye, forward, right, up;
  double focal_px = 1;    // focal length in pixels
  double cx = 0, cy = 0;  // principal point (pixels; y down)
  double heading_deg = 0, tilt_deg = 0, distance_m = 0, fov_deg = 0;
  Vec3d target;

  // Unit direction of the ray through the pixel position (x, y) (pixel centres at +0.5).
  Vec3d ray(double x, double y) const {
    return normalize(forward * focal_px + right * (x + x0 - cx) - up * (y + y0 - cy));
  }
  // Image position of a world point; false when it is behind the eye.
  bool project(Vec3d p, double& x, double& y) const {
    Vec3d d = p - eye;
    double z = dot(d, forward);
    if (z <= 1e-9) return false;
    x = cx - x0 + focal_px * dot(d, right) / z;
    y = cy - y0 - focal_px * dot(d, up) / z;
    return true;
  }
  // Image-plane direction of a 3D direction w at p: the Jacobian of the projection applied
  // to w (notes §1.2), in pixels per metre, image y down.
  Vec2 project_direction(Vec3d p, Vec3d w) const {
    Vec3d d = p - eye;
    double z = dot(d, forward), wz = dot(w, forward);
    double jx = focal_px * (dot(w, right) * z - dot(d, right) * wz) / (z * z);
    double jy = -focal_px * (dot(w, up) * z - dot(d, up) * wz) / (z * z);
    return {float(jx), float(jy)};
  }
};

// The camera of a window of the picture `camera` sees (same eye, same rays).
inline Camera window_camera(const Camera& camera, PixelWindow w) {
  Camera c = camera;
  c.x0 = camera.x0 + w.x0;
  c.y0 = camera.y0 + w.y0;
  c.width = w.width;
  c.height = w.height;
  return c;
}
// The same view at `scale` times the resolution (a pre-pass or a probe).
Camera scaled_camera(const Camera& camera, int width, int height);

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
