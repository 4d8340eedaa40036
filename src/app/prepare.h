// Terrain through light: the part `info`, `render` and `plan` share (internal to app/).
#pragma once
#include <memory>
#include <optional>
#include <vector>

#include "app/pipeline.h"
#include "io/progress.h"
#include "labels/features.h"
#include "render/scene.h"
#include "terrain/surface.h"
#include "terrain/terrain.h"
#include "view/camera.h"
#include "view/light.h"

namespace panomap {

struct Prepared {
  Terrain terrain;
  Surface surface;
  Camera camera;
  std::unique_ptr<TerrainScene> scene;
  LightChoice light;
  bool frame_filled = false;  // cropped to the terrain: nothing lies beyond it in the picture
  std::vector<LabelFeature> features;  // what --labels names
};

// The DEM and land cover, classified.
Terrain load_terrain(const RenderRequest& request, Progress& progress);
// What --labels names.
std::vector<LabelFeature> label_features(const RenderRequest& request, const Terrain& terrain);
// The view's heading: the scene's, or the automatic one (§4.1).
double view_heading(const Terrain& terrain, const Config& config);
// The surface's options for a heading (its base is bent along the view, §4.1).
SurfaceOptions surface_options(const Config& config, double heading_deg);
// The camera framed on a built surface and scene, and the light (the automatic ones where the
// scene leaves them unset): what `prepare` and `panomap serve`'s previews both choose.
struct Framing {
  Camera camera;
  bool frame_filled = false;
  LightChoice light;
};
Framing frame_view(const TerrainScene& scene, const Surface& surface, const Config& config,
                   double heading_deg, Progress& progress);
// Its camera only (the light left unset): what a change of the light alone keeps.
Framing frame_camera(const TerrainScene& scene, const Surface& surface, const Config& config,
                     double heading_deg, Progress& progress);
// Terrain, surface, scene, the automatic view and light.
Prepared prepare(const RenderRequest& request, Progress& progress);
// The surface and scene for a view that is already chosen (a tile of a plan).
Prepared prepare_view(const RenderRequest& request, const Camera& camera, const Light& light,
                      bool frame_filled, Progress& progress);

}  // namespace panomap
