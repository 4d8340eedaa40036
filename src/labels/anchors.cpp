#include "labels/anchors.h"

#include <algorithm>
#include <cmath>

namespace panomap {
namespace {

// The highest vertex within `radius` cells of (gx, gy) that is in the picture.
void snap_to_summit(const Surface& s, double& gx, double& gy, int rx, int ry) {
  const int cx = int(std::lround(gx)), cy = int(std::lround(gy));
  int bx = -1, by = -1;
  float best = -1e30f;
  for (int y = std::max(0, cy - ry); y <= std::min(s.height - 1, cy + ry); ++y)
    for (int x = std::max(0, cx - rx); x <= std::min(s.width - 1, cx + rx); ++x) {
      const size_t i = s.index(x, y);
      if (s.state.data()[i] == CellState::outside) continue;
      const double ex = double(x - cx) / std::max(rx, 1), ey = double(y - cy) / std::max(ry, 1);
      if (ex * ex + ey * ey > 1.0 + 1e-9) continue;
      if (s.elevation[i] > best) best = s.elevation[i], bx = x, by = y;
    }
  if (bx >= 0) gx = bx, gy = by;
}

// The surface point at fractional vertex coordinates (bilinear), or false where a corner is
// left out of the picture.
bool surface_point(const Surface& s, double gx, double gy, Vec3d& p) {
  const int x0 = std::clamp(int(std::floor(gx)), 0, s.width - 2);
  const int y0 = std::clamp(int(std::floor(gy)), 0, s.height - 2);
  const double fx = std::clamp(gx - x0, 0.0, 1.0), fy = std::clamp(gy - y0, 0.0, 1.0);
  Vec3d acc{0, 0, 0};
  double wsum = 0;
  for (int dy = 0; dy <= 1; ++dy)
    for (int dx = 0; dx <= 1; ++dx) {
      const double w = (dx ? fx : 1 - fx) * (dy ? fy : 1 - fy);
      const size_t i = s.index(x0 + dx, y0 + dy);
      if (s.state.data()[i] == CellState::outside) {
        if (w > 0) return false;
        continue;
      }
      acc = acc + to_d(s.position[i]) * w;
      wsum += w;
    }
  if (wsum <= 0) return false;
  p = acc * (1.0 / wsum);
  return true;
}

}  // namespace

std::vector<LabelAnchor> label_anchors(const std::vector<LabelFeature>& features,
                                       const Surface& surface, const TerrainScene& scene,
                                       const Camera& camera, const AnchorOptions& o) {
  std::vector<LabelAnchor> out(features.size());
  const double cell = std::max(surface.dx, surface.dy);
  for (size_t k = 0; k < features.size(); ++k) {
    const LabelFeature& f = features[k];
    LabelAnchor& a = out[k];
    a.status = LabelStatus::outside;
    double gx = f.gx, gy = f.gy;
    if (!(gx >= 0 && gy >= 0 && gx <= surface.width - 1 && gy <= surface.height - 1)) continue;
    if (f.kind == LabelKind::peak || f.kind == LabelKind::volcano)
      snap_to_summit(surface, gx, gy, int(o.peak_snap_m / surface.dx),
                     int(o.peak_snap_m / surface.dy));
    if (!surface_point(surface, gx, gy, a.world)) continue;
    a.distance_m = std::sqrt(dot(a.world - camera.eye, a.world - camera.eye));
    if (!camera.project(a.world, a.px, a.py) || a.px < 0 || a.py < 0 || a.px >= camera.width ||
        a.py >= camera.height)
      continue;
    const Vec3d dir = (a.world - camera.eye) * (1.0 / a.distance_m);
    const double tol = o.occlusion_tolerance_cells * cell + 1e-3 * a.distance_m;
    const float tfar = float(std::max(0.0, a.distance_m - tol));
    a.status = scene.occluded(to_f(camera.eye), to_f(dir), tfar) ? LabelStatus::occluded
                                                                 : LabelStatus::candidate;
  }
  scene.check_device("label visibility rays");
  return out;
}

void declare_keys(Keys& keys, AnchorOptions& o) {
  keys.real("labels.occlusion_tolerance_cells", o.occlusion_tolerance_cells, 0, 50, "cells", "-",
            "terrain this close in front of a name's anchor does not hide it");
  keys.real("labels.peak_snap_m", o.peak_snap_m, 0, 5000, "m", "-",
            "a peak's anchor moves to the highest point this close to where the file puts it");
}

}  // namespace panomap
