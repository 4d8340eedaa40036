#include "app/prepare.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <utility>

#include "view/framing.h"
#include "view/heading.h"

namespace panomap {
namespace {

// The view (§4.1), cropped so the terrain fills the frame; nullopt when camera.fill < 1 or a
// set camera.fov_deg keep the framing from the outline, or no crop fills the frame.
std::optional<Camera> frame_filled(const TerrainScene& scene, const Surface& surface, int width,
                                   int height, const CameraOptions& o) {
  if (o.fill < 1 || o.fov_deg) return {};
  CameraOptions whole = o;  // all the terrain in view, with room around it
  whole.fill = 0;
  whole.crop_foreground = 0;
  whole.sky_band = std::max(o.sky_band, 0.25);
  const Camera all = make_camera(surface, width, height, whole);
  // The highest summit should stay well inside the picture.
  std::optional<std::pair<double, double>> summit;
  size_t top = 0;
  for (size_t i = 0; i < surface.elevation.size(); ++i)
    if (surface.state[i] != CellState::outside && surface.elevation[i] > surface.elevation[top])
      top = i;
  if (double x = 0, y = 0; all.project(to_d(surface.position[top]), x, y)) summit = {{x, y}};
  return fill_frame(
      all, [&](const Camera& c, double x, double y) { return terrain_at(scene, c, x, y); },
      o.sky_band, summit);
}

}  // namespace

Terrain load_terrain(const RenderRequest& rq, Progress& progress) {
  const Config& c = rq.config;
  DemOptions dem_options = rq.dem_options;
  dem_options.sea = c.classify.sea;  // the DEM reader and the classifier agree on the sea
  Terrain t = load_dem(rq.dem, dem_options);
  progress.stage("dem");
  if (!rq.landcover.empty()) {
    LandcoverResult lc = load_landcover(rq.landcover, t, c.landcover);
    t.classes = std::move(lc.classes);
    // Slivers the land cover misses (up to 1 % of the grid) take their neighbours' classes.
    extend_landcover(t.classes, t.state,
                     std::max(2, std::max(t.height.width(), t.height.height()) / 100));
    if (!lc.unknown.empty()) {
      std::string codes;
      int64_t n = 0;
      for (auto [code, cnt] : lc.unknown) {
        codes += (codes.empty() ? "" : ", ") + std::to_string(code);
        n += cnt;
      }
      const std::optional<Legend> likely = matching_legend(lc.codes, c.landcover.legend);
      spdlog::warn(
          "{}: {} cells have codes not in landcover.codes ({}); mapped by "
          "landcover.default{}",
          rq.landcover, n, codes,
          likely ? fmt::format("; all its codes are in the {0} legend: set landcover.legend = "
                               "\"{0}\"",
                               legend_name(*likely))
                 : "");
    }
  }
  classify(t, c.classify);
  progress.stage("classes");
  return t;
}

// --labels: the features of each names file, and for "auto" the DEM's prominent summits, those
// a named peak stands on left out (issue "Names on the map").
std::vector<LabelFeature> label_features(const RenderRequest& rq, const Terrain& t) {
  const LabelOptions& o = rq.config.labels;
  std::vector<LabelFeature> named, automatic;
  for (const std::string& path : rq.labels) {
    if (path == "auto") {
      if (automatic.empty()) automatic = automatic_summits(t, o.automatic, o.style.unit);
      continue;
    }
    std::vector<LabelFeature> f =
        read_label_features(path, t.georef, t.height.width(), t.height.height(), {rq.labels_lang});
    named.insert(named.end(), std::make_move_iterator(f.begin()), std::make_move_iterator(f.end()));
  }
  return merge_summits(std::move(named), automatic, t.dx, t.dy, o.automatic.merge_m);
}

Prepared prepare(const RenderRequest& rq, Progress& progress) {
  const Config& c = rq.config;
  Prepared s;
  s.terrain = load_terrain(rq, progress);
  s.features = label_features(rq, s.terrain);
  SurfaceOptions so = c.surface;
  CameraOptions co = c.camera;
  co.heading_deg = c.heading_deg
                       ? *c.heading_deg
                       : choose_heading(s.terrain, c.surface, c.camera, c.width, c.height);
  so.heading_deg = co.heading_deg;
  s.surface = build_surface(s.terrain, so);
  progress.stage("surface");
  s.scene = std::make_unique<TerrainScene>(s.surface);
  progress.stage("bvh");
  const auto filled = frame_filled(*s.scene, s.surface, c.width, c.height, co);
  s.frame_filled = filled.has_value();
  s.camera = filled ? *filled : make_camera(s.surface, c.width, c.height, co);
  progress.stage("framing");
  s.light = choose_light(*s.scene, s.surface, s.camera, c.light);
  progress.stage("light");
  return s;
}
Prepared prepare_view(const RenderRequest& rq, const Camera& camera, const Light& light,
                      bool frame_filled, Progress& progress) {
  Prepared s;
  s.terrain = load_terrain(rq, progress);
  SurfaceOptions so = rq.config.surface;
  so.heading_deg = camera.heading_deg;
  s.surface = build_surface(s.terrain, so);
  progress.stage("surface");
  s.scene = std::make_unique<TerrainScene>(s.surface);
  progress.stage("bvh");
  s.camera = camera;
  s.light.light = light;
  s.frame_filled = frame_filled;
  return s;
}

}  // namespace panomap
