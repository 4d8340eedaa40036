// Where each feature's name would go (issue "Names on the map"): its 3D point on the
// exaggerated, curved surface, projected with the render's camera, and whether the eye sees it.
#pragma once
#include <vector>

#include "core/keys.h"
#include "labels/features.h"
#include "render/camera.h"
#include "render/scene.h"
#include "terrain/surface.h"

namespace panomap {

// What became of a feature's label: the anchor stage decides outside and occluded, the
// placement the rest.
enum class LabelStatus { candidate, placed, outside, occluded, collision, duplicate, unnamed };
inline constexpr const char* kLabelStatusNames[] = {"candidate", "placed",    "outside", "occluded",
                                                    "collision", "duplicate", "unnamed"};

struct LabelAnchor {
  Vec3d world;            // on the surface
  double px = 0, py = 0;  // picture position (y down)
  double distance_m = 0;  // from the eye
  LabelStatus status = LabelStatus::candidate;
};

struct AnchorOptions {
  // Terrain this close in front of the anchor (in DEM cells, plus 0.1 % of the distance) does
  // not hide it: the surface around a summit grazes the ray to it.
  double occlusion_tolerance_cells = 2;
  // Peaks and volcanoes move to the highest vertex this close, so the mark sits on the DEM's
  // summit, not on its flank (a gazetteer's point is rarely the DEM's highest cell).
  double peak_snap_m = 150;
};

// One anchor per feature, in order. Features off the grid, on cells left out of the picture,
// behind the eye or outside the picture are `outside`; a feature hidden by terrain (one
// occlusion ray against the scene) is `occluded`.
std::vector<LabelAnchor> label_anchors(const std::vector<LabelFeature>& features,
                                       const Surface& surface, const TerrainScene& scene,
                                       const Camera& camera, const AnchorOptions& options);

void declare_keys(Keys& keys, AnchorOptions& o);

}  // namespace panomap
