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

namespace {

// A raster land cover's codes that its table does not know: one warning, naming the legend
// whose codes they all are when there is one.
void warn_unknown_codes(const std::string& path, const LandcoverResult& lc, const Config& c) {
  if (lc.unknown.empty()) return;
  std::string codes;
  int64_t n = 0;
  for (auto [code, cnt] : lc.unknown) {
    codes += (codes.empty() ? "" : ", ") + std::to_string(code);
    n += cnt;
  }
  const std::optional<Legend> likely = matching_legend(lc.codes, c.landcover.legend);
  spdlog::warn("{}: {} cells have codes not in landcover.codes ({}); mapped by landcover.default{}",
               path, n, codes,
               likely ? fmt::format("; all its codes are in the {0} legend: set landcover.legend = "
                                    "\"{0}\"",
                                    legend_name(*likely))
                      : "");
}

// One --landcover source on the terrain's grid: a raster (its slivers, up to 1 % of the grid,
// take their neighbours' classes) or vector polygons; and how it was read.
LandcoverResult landcover_source(const std::string& path, const Terrain& t, const Config& c,
                                 LandcoverSource& source) {
  source.path = path;
  if (is_vector_source(path)) {
    LandcoverResult lc = load_vector_landcover(path, t, c.landcover);
    source.kind = "vector";
    source.legend = lc.legend;
    return lc;
  }
  LandcoverResult lc = load_landcover(path, t, c.landcover);
  extend_landcover(lc.classes, t.state,
                   std::max(2, std::max(t.height.width(), t.height.height()) / 100));
  warn_unknown_codes(path, lc, c);
  source.kind = "raster";
  source.legend = legend_name(c.landcover.legend);
  return lc;
}

// Each cell's final class, by who set it (0: the classifier, k: source k - 1), as shares.
void source_shares(Terrain& t, const Image<uint8_t>& setter) {
  std::vector<int64_t> n(t.sources.size() + 1, 0);
  int64_t cells = 0;
  for (size_t i = 0; i < setter.size(); ++i) {
    if (t.state[i] == CellState::outside) continue;
    ++cells;
    ++n[setter[i]];
  }
  for (size_t k = 0; k < t.sources.size(); ++k)
    t.sources[k].share = cells ? double(n[k + 1]) / double(cells) : 0;
  t.classifier_share = cells ? double(n[0]) / double(cells) : 1;
}

}  // namespace

Terrain load_terrain(const RenderRequest& rq, Progress& progress) {
  const Config& c = rq.config;
  DemOptions dem_options = rq.dem_options;
  dem_options.sea = c.classify.sea;  // the DEM reader and the classifier agree on the sea
  Terrain t = load_dem(rq.dem, dem_options);
  progress.stage("dem");
  // The order of truth (issue 40): each source over the ones before it where it says
  // something; the classifier decides the cells none covers.
  t.classes = Image<Class>(t.height.width(), t.height.height(), Class::none);
  Image<uint8_t> setter(t.height.width(), t.height.height(), 0);
  for (size_t k = 0; k < rq.landcover.size(); ++k) {
    LandcoverSource source;
    const LandcoverResult lc = landcover_source(rq.landcover[k], t, c, source);
    t.sources.push_back(source);
    if (!lc.glaciers_known.empty()) {
      if (t.glaciers_known.empty())
        t.glaciers_known = Image<uint8_t>(lc.glaciers_known.width(), lc.glaciers_known.height(), 0);
      for (size_t i = 0; i < lc.glaciers_known.size(); ++i)
        t.glaciers_known[i] |= lc.glaciers_known[i];
    }
    for (size_t i = 0; i < lc.classes.size(); ++i)
      if (lc.classes[i] != Class::none) {
        t.classes[i] = lc.classes[i];
        setter[i] = uint8_t(std::min<size_t>(k + 1, 255));
        if (!t.tree_cover.empty()) t.tree_cover[i] = 100;  // a later source says another thing
        if (!lc.tree_cover.empty() && lc.tree_cover[i] <= 100) {
          if (t.tree_cover.empty())
            t.tree_cover = Image<uint8_t>(lc.classes.width(), lc.classes.height(), 100);
          t.tree_cover[i] = lc.tree_cover[i];
        }
      }
  }
  // Measured canopy cover over what a legend's sparse codes say.
  if (!rq.tree_cover.empty()) {
    t.tree_cover = load_tree_cover(rq.tree_cover, t);
    t.tree_cover_path = rq.tree_cover;
  }
  if (!rq.landcover.empty() || !rq.tree_cover.empty()) progress.stage("landcover");
  classify(t, c.classify);
  source_shares(t, setter);
  progress.stage("classes");
  // After the classes: each class's colour comes from its own cells (issue 45).
  if (!rq.imagery.empty()) {
    const ImageOnGrid image = image_on_grid(rq.imagery, t, c.imagery);
    // What the image shows of the ground over what was guessed or surveyed as ice: a glacier
    // inventory outlines a tongue under its rubble as ice, and a painter paints rubble.
    int64_t n = 0, cells = 0;
    if (c.imagery.debris_on_ice) {
      const Image<uint8_t> debris = debris_on_ice(image, t);
      for (size_t i = 0; i < debris.size(); ++i) {
        cells += t.state[i] != CellState::outside;
        if (debris[i]) t.classes[i] = Class::rock, ++n;
      }
    }
    t.imagery = local_colours(image, t, c.imagery);
    t.imagery.debris_share = double(n) / double(std::max<int64_t>(1, cells));
    progress.stage("imagery");
  }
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

double view_heading(const Terrain& t, const Config& c) {
  return c.heading_deg ? *c.heading_deg : choose_heading(t, c.surface, c.camera, c.width, c.height);
}

SurfaceOptions surface_options(const Config& c, double heading_deg) {
  SurfaceOptions so = c.surface;
  so.heading_deg = heading_deg;
  return so;
}

Framing frame_camera(const TerrainScene& scene, const Surface& surface, const Config& c,
                     double heading_deg, Progress& progress) {
  CameraOptions co = c.camera;
  co.heading_deg = heading_deg;
  Framing f;
  const auto filled = frame_filled(scene, surface, c.width, c.height, co);
  f.frame_filled = filled.has_value();
  f.camera = filled ? *filled : make_camera(surface, c.width, c.height, co);
  progress.stage("framing");
  return f;
}

Framing frame_view(const TerrainScene& scene, const Surface& surface, const Config& c,
                   double heading_deg, Progress& progress) {
  Framing f = frame_camera(scene, surface, c, heading_deg, progress);
  f.light = choose_light(scene, surface, f.camera, c.light);
  progress.stage("light");
  return f;
}

Prepared prepare(const RenderRequest& rq, Progress& progress) {
  const Config& c = rq.config;
  Prepared s;
  s.terrain = load_terrain(rq, progress);
  s.features = label_features(rq, s.terrain);
  const double heading = view_heading(s.terrain, c);
  s.surface = build_surface(s.terrain, surface_options(c, heading));
  progress.stage("surface");
  s.scene = std::make_unique<TerrainScene>(s.surface);
  progress.stage("bvh");
  Framing f = frame_view(*s.scene, s.surface, c, heading, progress);
  s.camera = f.camera;
  s.frame_filled = f.frame_filled;
  s.light = f.light;
  return s;
}
Prepared prepare_view(const RenderRequest& rq, const Camera& camera, const Light& light,
                      bool frame_filled, Progress& progress) {
  Prepared s;
  s.terrain = load_terrain(rq, progress);
  s.surface = build_surface(s.terrain, surface_options(rq.config, camera.heading_deg));
  progress.stage("surface");
  s.scene = std::make_unique<TerrainScene>(s.surface);
  progress.stage("bvh");
  s.camera = camera;
  s.light.light = light;
  s.frame_filled = frame_filled;
  return s;
}

}  // namespace panomap
