#include "view/camera.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace panomap {

Camera make_camera(const Surface& s, int width, int height, const CameraOptions& o) {
  std::vector<Vec3> pts;
  const int step = std::max(1, std::max(s.width, s.height) / 256);
  auto add = [&](int i, int j) {
    if (s.state(i, j) != CellState::outside) pts.push_back(s.position[s.index(i, j)]);
  };
  for (int j = 0; j < s.height; j += step)
    for (int i = 0; i < s.width; i += step) add(i, j);
  for (int j = 0; j < s.height; ++j) {
    add(0, j);
    add(s.width - 1, j);
  }
  for (int i = 0; i < s.width; ++i) {
    add(i, 0);
    add(i, s.height - 1);
  }
  return make_camera(pts, width, height, o);
}

namespace {

// The far band of the terrain (top 20 % of its image height) is narrower than the near edge;
// `fill` crops the sides [xmin, xmax] towards it so the terrain reaches both picture edges.
void narrow_to_far_band(const std::vector<Vec3>& points, const Camera& c, double fill, double ymin,
                        double ymax, double& xmin, double& xmax) {
  double fxmin = 1e300, fxmax = -1e300;
  const double band = ymax - 0.2 * (ymax - ymin);
  for (const Vec3& pf : points) {
    const Vec3d d = to_d(pf) - c.eye;
    const double z = dot(d, c.forward);
    if (z <= 1) continue;
    const double X = dot(d, c.right) / z, Y = dot(d, c.up) / z;
    if (Y < band) continue;
    fxmin = std::min(fxmin, X);
    fxmax = std::max(fxmax, X);
  }
  if (!(fxmax > fxmin)) return;
  const double f = std::clamp(fill, 0.0, 1.0);
  const double mid = (xmin + xmax) / 2, half = (xmax - xmin) / 2;
  const double fhalf = std::min(half, std::max(fxmax - mid, mid - fxmin));
  const double h2 = half + (fhalf - half) * f;
  xmin = mid - h2;
  xmax = mid + h2;
}

}  // namespace

Camera make_camera(const std::vector<Vec3>& points, int width, int height, const CameraOptions& o) {
  Camera c;
  c.width = width;
  c.height = height;
  c.heading_deg = o.heading_deg;
  c.tilt_deg = o.tilt_deg;
  const double hd = deg2rad(o.heading_deg), tl = deg2rad(o.tilt_deg);
  c.forward =
      normalize(Vec3d{std::sin(hd) * std::cos(tl), std::cos(hd) * std::cos(tl), -std::sin(tl)});
  c.right = normalize(cross(c.forward, Vec3d{0, 0, 1}));
  c.up = cross(c.right, c.forward);

  // Terrain box (vertices that are in the picture).
  Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  auto for_vertices = [&](auto&& fn) {
    for (const Vec3& p : points) fn(to_d(p));
  };
  for_vertices([&](Vec3d p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  });
  PANOMAP_CHECK_GE(hi.x, lo.x);
  c.target = (lo + hi) * 0.5;
  const double extent = std::max({hi.x - lo.x, hi.y - lo.y, 1.0});
  c.distance_m = o.distance_m.value_or(o.distance_factor * extent);
  c.eye = c.target - c.forward * c.distance_m;

  // Normalised image-plane extent of the terrain as seen from the eye.
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for_vertices([&](Vec3d p) {
    Vec3d d = p - c.eye;
    double z = dot(d, c.forward);
    if (z <= 1) return;
    double X = dot(d, c.right) / z, Y = dot(d, c.up) / z;
    xmin = std::min(xmin, X);
    xmax = std::max(xmax, X);
    ymin = std::min(ymin, Y);
    ymax = std::max(ymax, Y);
  });
  if (!(xmax > xmin) || !(ymax > ymin))
    throw InputError(
        "camera: the terrain is not in front of the camera; check "
        "camera.distance_m and camera.tilt_deg");
  narrow_to_far_band(points, c, o.fill, ymin, ymax, xmin, xmax);
  if (o.fov_deg) {
    c.focal_px = width / 2.0 / std::tan(deg2rad(*o.fov_deg) / 2);
  } else {
    // Fit the width (of the far band, by `fill`) and the height below the sky band.
    // A share of the foreground (crop_foreground) may run off the bottom to fill the width.
    c.focal_px = std::min(width / (xmax - xmin), height * (1 - o.sky_band) / (ymax - ymin) /
                                                     (1 - std::clamp(o.crop_foreground, 0.0, 0.9)));
  }
  c.fov_deg = rad2deg(2 * std::atan(width / 2.0 / c.focal_px));
  c.cx = width / 2.0 - c.focal_px * (xmin + xmax) / 2;
  // Top of the terrain at the bottom of the sky band; if the terrain is then shorter than the
  // picture, lower it to the bottom edge (more sky rather than a blank foreground).
  const double top = o.sky_band * height;
  c.cy = top + c.focal_px * ymax;
  // The near edge is ragged (its relief): let the lowest points run 3 % past the bottom.
  const double bottom = c.cy - c.focal_px * ymin;
  if (bottom < 1.03 * height) c.cy += 1.03 * height - bottom;
  return c;
}

Camera orbit_camera(const Camera& still, double heading_deg, double tilt_deg, double fov_deg,
                    double distance_m) {
  Camera c = still;
  c.heading_deg = heading_deg;
  c.tilt_deg = tilt_deg;
  const double hd = deg2rad(heading_deg), tl = deg2rad(tilt_deg);
  c.forward =
      normalize(Vec3d{std::sin(hd) * std::cos(tl), std::cos(hd) * std::cos(tl), -std::sin(tl)});
  c.right = normalize(cross(c.forward, Vec3d{0, 0, 1}));
  c.up = cross(c.right, c.forward);
  c.distance_m = distance_m;
  c.eye = c.target - c.forward * distance_m;
  c.fov_deg = fov_deg;
  c.focal_px = c.width / 2.0 / std::tan(deg2rad(fov_deg) / 2);
  const double k = c.focal_px / still.focal_px;
  c.cx = c.width / 2.0 + (still.cx - still.width / 2.0) * k;
  c.cy = c.height / 2.0 + (still.cy - still.height / 2.0) * k;
  return c;
}

int one_cell_px(const Camera& camera, double cell_m) {
  const double magnification = camera.focal_px * cell_m / camera.distance_m;
  return std::clamp(int(std::lround(magnification)), 1, 8);
}

void declare_keys(Keys& keys, CameraOptions& o, std::optional<double>& heading_deg) {
  // camera (§4.1, §5 "we view them from a far distance")
  keys.real_auto("camera.heading_deg", heading_deg, -360, 360, "deg", "4.1",
                 "compass direction the viewer looks toward (0 = north); auto = of north, east, "
                 "west and south the one that fills the picture best, high ground in the back");
  keys.real("camera.tilt_deg", o.tilt_deg, 1, 89, "deg", "4.1", "angle of view below horizontal");
  keys.real_auto("camera.fov_deg", o.fov_deg, 0.5, 120, "deg", "4.1",
                 "horizontal field of view; auto = framed so the terrain fills the width");
  keys.real_auto("camera.distance_m", o.distance_m, 1, 1e8, "m", "5",
                 "eye to terrain centre; auto = distance_factor x terrain extent (far, as in §5)");
  keys.real("camera.distance_factor", o.distance_factor, 0.2, 100, "x", "5",
            "auto distance as a multiple of the terrain's extent");
  keys.real("camera.sky_band", o.sky_band, 0, 0.9, "", "4.2",
            "share of the picture height kept for sky above the terrain");
  keys.real("camera.fill", o.fill, 0, 1, "", "4.1",
            "0: the whole terrain fits the width; 1: its far band fills the width (sides cropped)");
  keys.real("camera.crop_foreground", o.crop_foreground, 0, 0.9, "", "4.1",
            "share of the terrain's picture height that may run off the bottom to fill the width");
}

}  // namespace panomap
