// The pinhole the rays are shot from (paper §4.1): a perspective camera with a shifted
// principal point, so automatic framing can place the terrain in the picture without tilting
// the view (a shift lens, as panorama painters use). Plain data; view/ chooses its values.
#pragma once
#include "core/image.h"
#include "core/vec.h"

namespace panomap {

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

}  // namespace panomap
