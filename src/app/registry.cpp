#include "app/registry.h"

#include <limits>

namespace panomap::registry {

// The table of keys (one call per key, grouped by stage): long by nature, so one function.
void Registry::build() {
  Config& c = c_;
  // terrain (§4.1)
  real("terrain.exaggeration_low", c.surface.exaggeration_low, 0.1, 20, "x", "4.1",
       "vertical exaggeration at the lowest terrain (paper: 1.5 to 5 typical)");
  real("terrain.exaggeration_high", c.surface.exaggeration_high, 0.1, 20, "x", "4.1",
       "vertical exaggeration at the highest terrain; blended linearly as a local scale");
  real("terrain.curvature", c.surface.curvature_deg, 0, 60, "deg", "4.1",
       "bend of the base plane at the far edge (y = a x^2, arc length kept); 0 = flat");
  // classifier
  real_auto("classify.snowline_m", c.classify.snowline_m, -500, 9000, "m", "-",
            "snowline of the automatic classifier; auto = the higher of min + fraction x relief "
            "and 0.8 x the climatic snowline at the DEM's latitude");
  real("classify.snowline_fraction", c.classify.snowline_fraction, 0, 1, "", "-",
       "auto snowline as a share of the relief above the lowest point");
  real("classify.snow_aspect_shift_m", c.classify.snow_aspect_shift_m, 0, 2000, "m", "-",
       "how much lower snow lies on slopes turned away from the sun");
  real("classify.snow_max_slope_deg", c.classify.snow_max_slope_deg, 0, 90, "deg", "-",
       "steeper than this no snow holds: rock");
  real("classify.treeline_below_snow_m", c.classify.treeline_below_snow_m, 0, 5000, "m", "-",
       "treeline as a height below the snowline");
  real("classify.rock_slope_deg", c.classify.rock_slope_deg, 0, 90, "deg", "-",
       "slopes steeper than this are rock (cliffs)");
  real("classify.cliff_slope_deg", c.classify.cliff_slope_deg, 0, 90, "deg", "-",
       "over a land cover: cells steeper than this are rock whatever their code; 90 = off");
  real("classify.grass_slope_deg", c.classify.grass_slope_deg, 0, 90, "deg", "-",
       "slopes gentler than this below the treeline are grass (valley floors)");
  real("classify.deciduous_fraction", c.classify.deciduous_fraction, 0, 1, "", "-",
       "lowest share of the forest belt that is deciduous");
  real("classify.lake_min_area_m2", c.classify.lake_min_area_m2, 0, 1e12, "m^2", "-",
       "smallest flat closed depression taken as a lake");
  real("classify.lake_flat_tolerance_m", c.classify.lake_flat_tolerance_m, 0, 50, "m", "-",
       "height tolerance within which a lake surface counts as flat");
  real("classify.sea_level_m", c.classify.sea_level_m, -500, 500, "m", "-",
       "cells at or below this are sea");
  // camera (§4.1, §5 "we view them from a far distance")
  real_auto("camera.heading_deg", c.heading_deg, -360, 360, "deg", "4.1",
            "compass direction the viewer looks toward (0 = north); auto = of north, east, "
            "west and south the one that fills the picture best, high ground in the back");
  real("camera.tilt_deg", c.camera.tilt_deg, 1, 89, "deg", "4.1", "angle of view below horizontal");
  real_auto("camera.fov_deg", c.camera.fov_deg, 0.5, 120, "deg", "4.1",
            "horizontal field of view; auto = framed so the terrain fills the width");
  real_auto("camera.distance_m", c.camera.distance_m, 1, 1e8, "m", "5",
            "eye to terrain centre; auto = distance_factor x terrain extent (far, as in §5)");
  real("camera.distance_factor", c.camera.distance_factor, 0.2, 100, "x", "5",
       "auto distance as a multiple of the terrain's extent");
  real("camera.sky_band", c.camera.sky_band, 0, 0.9, "", "4.2",
       "share of the picture height kept for sky above the terrain");
  real("camera.fill", c.camera.fill, 0, 1, "", "4.1",
       "0: the whole terrain fits the width; 1: its far band fills the width (sides cropped)");
  real("camera.crop_foreground", c.camera.crop_foreground, 0, 0.9, "", "4.1",
       "share of the terrain's picture height that may run off the bottom to fill the width");
  // light (principle 7)
  real_auto("light.azimuth_deg", c.light.azimuth_deg, -360, 360, "deg", "3.1",
            "compass direction the light comes from; auto = front-left, diagonal to the ridges");
  real_auto("light.altitude_deg", c.light.altitude_deg, 1, 90, "deg", "3.1",
            "light elevation above the horizon; auto = balance light and shade");
  real("light.target_shade", c.light.target_shade, 0.02, 0.9, "", "3.1",
       "share of terrain in shade the automatic light aims at");
  // render (§4.1)
  integer("render.ao_samples", c.render.ao_samples, 1, 1024, "rays", "4.1",
          "ambient-occlusion rays per DEM vertex in shade");
  real("render.ao_distance_m", c.render.ao_distance_m, 1, 1e7, "m", "4.1",
       "ambient-occlusion rays stop at this distance");
  real("render.ambient", c.render.ambient, 0, 1, "", "4.1", "shade luminance = ambient x AO");
  real("render.reflection_lowering_deg", c.render.reflection_lowering_deg, 0, 45, "deg", "4.1",
       "water: reflection rays lowered by this angle (paper: 10-15)");
  real("render.sky_luminance", c.render.sky_luminance, 0, 1, "", "4.1",
       "luminance of the sky seen in water reflections");
  integer("render.seed", c.seed, 0, std::numeric_limits<int64_t>::max(), "", "-",
          "seed of every random choice (--seed overrides)");
  integer("render.width", c.width, 16, 30000, "px", "5", "output width (--size overrides)");
  integer("render.height", c.height, 16, 30000, "px", "5", "output height (--size overrides)");
  integer("render.smoothing_radius_px", c.smoothing_radius_px, -1, 64, "px", "4.1",
          "class boundary smoothing radius; auto = one DEM cell in pixels", true);
  // base shading (§4.2)
  for (int k = 1; k < kClassCount; ++k) {
    std::string n(kClassNames[size_t(k)]);
    palette("colors." + n, c.base.colors[size_t(k)], "base colour of " + n);
  }
  real("aerial.strength", c.base.aerial.strength, 0, 1, "", "4.2",
       "aerial perspective: blend towards the horizon haze at the far end");
  real("aerial.desaturation", c.base.aerial.desaturation, 0, 1, "", "4.2",
       "aerial perspective: loss of saturation at the far end");
  color("sky.horizon", c.base.sky.horizon, "4.2", "sky at the horizon, also the haze colour");
  color("sky.zenith", c.base.sky.zenith, "4.2", "sky high above the horizon");
  real("sky.gradient_deg", c.base.sky.gradient_deg, 1, 90, "deg", "4.2",
       "elevation at which the sky reaches the zenith colour");
  image_path("sky.image", c.base.sky.image, "4.2",
             "sky image, fitted to the picture (\"\" = gradient)");
  choice("silhouette.mode", c.base.silhouette.mode,
         {{"halo", SilhouetteMode::halo},
          {"line", SilhouetteMode::line},
          {"none", SilhouetteMode::none}},
         "3.1", "silhouettes between overlapping ridges (principle 4)");
  real("silhouette.width_px", c.base.silhouette.width_px, 0.5, 100, "px", "3.1",
       "halo width at the reference width");
  real("silhouette.strength", c.base.silhouette.strength, 0, 1, "", "3.1", "halo or line strength");
  color("silhouette.line_color", c.base.silhouette.line_color, "3.1", "colour of silhouette lines");
  // fall lines (§4.3)
  integer("fall_lines.tree_length_px", c.tree_length_px, 1, 1000, "px", "5",
          "path length cap for the forest classes (paper: 50)");
  integer("fall_lines.cliff_length_px", c.cliff_length_px, 1, 1000, "px", "5",
          "path length cap for rock and snow (paper: 70)");
  integer("fall_lines.smoothing_px", c.field_smoothing_px, -1, 64, "px", "4.3",
          "direction-field smoothing radius; auto = one DEM cell in pixels", true);
  // trees (§4.3, Algorithm 2)
  real("trees.spacing_px", c.trees.spacing_px, 0.5, 500, "px", "4.3",
       "treeSpacing: stride after a seed on a surface facing the viewer");
  real("trees.brush_width_px", c.trees.brush_width_px, 0.5, 200, "px", "4.3",
       "tree brush width in the foreground");
  real("trees.pad_px", c.trees.pad_px, 0, 100, "px", "5", "padding of the tree shape (paper: 3-4)");
  real("trees.perspective", c.trees.perspective, 0.05, 1, "", "4.3",
       "texel-size perspective factor: scale of the farthest trees");
  real("trees.darken_max", c.trees.darken_max, 0, 1, "", "4.3",
       "random blend towards the next darker colour (paper: 0-30 %)");
  for (Class k : {Class::evergreen, Class::deciduous}) {
    std::string n(class_name(k));
    paths("trees." + n + "_brushes", c.brushes[size_t(k)], "4.3", n + " tree brushes");
    palette("strokes." + n, c.stroke_colors[size_t(k)], n + " tree colours");
  }
  // cliff and snow (§4.3)
  for (auto [k, opt] : {std::pair{Class::rock, &c.rock}, std::pair{Class::snow, &c.snow}}) {
    std::string n(class_name(k));
    widths(n + ".widths_px", opt->widths_px, "5",
           n + " stroke widths, one picked at random (paper: 3-6)");
    real(n + ".overlap_px", opt->overlap_px, 0, 50, "px", "4.3", n + " stroke overlap");
    real(n + ".min_run_px", opt->min_run_px, 0, 100, "px", "4.3",
         "visible runs shorter than this are dropped");
    real(n + ".darken_max", opt->darken_max, 0, 1, "", "4.3",
         "random blend towards the next darker colour (paper: 0-50 %)");
    real(n + ".opacity", opt->opacity, 0, 1, "", "4.3", n + " stroke opacity");
    paths(n + ".brushes", c.brushes[size_t(k)], "4.3", n + " stroke brushes (skeletal strokes)");
    palette("strokes." + n, c.stroke_colors[size_t(k)], n + " stroke colours");
  }
  // water (§4.3)
  real("water.row_spacing_px", c.water.row_spacing_px, 1, 500, "px", "4.3",
       "distance between rows of water strokes");
  real("water.min_length_px", c.water.min_length_px, 1, 5000, "px", "4.3", "shortest water stroke");
  real("water.max_length_px", c.water.max_length_px, 1, 5000, "px", "4.3", "longest water stroke");
  real("water.width_px", c.water.width_px, 0.5, 100, "px", "4.3", "water stroke width");
  real("water.opacity", c.water.opacity, 0, 1, "", "4.3", "water stroke opacity");
  // land cover
  choice("landcover.default", c.landcover.default_class,
         {{"auto", std::optional<Class>()},
          {"water", std::optional(Class::water)},
          {"snow", std::optional(Class::snow)},
          {"rock", std::optional(Class::rock)},
          {"evergreen", std::optional(Class::evergreen)},
          {"deciduous", std::optional(Class::deciduous)},
          {"grass", std::optional(Class::grass)}},
         "4.1", "class for land-cover codes not in landcover.codes (auto = classifier)");
  // colour transfer (§5)
  choice("transfer.space", c.transfer_space,
         {{"lab", TransferSpace::lab}, {"rgb", TransferSpace::rgb}}, "5",
         "colour transfer statistics space: l-alpha-beta (Reinhard) or RGB (the paper)");
  image_path("transfer.target", c.transfer_target, "5",
             "target painting for colour transfer (\"\" = none)");
}

}  // namespace panomap::registry
