#include "app/pipeline.h"

#include <spdlog/spdlog.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_invoke.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <utility>

#include "compose/color_transfer.h"
#include "compose/composite.h"
#include "core/fs.h"
#include "io/image_io.h"
#include "io/layers.h"
#include "io/progress.h"
#include "io/report.h"
#include "labels/labels.h"
#include "render/render.h"
#include "render/scene.h"
#include "shade/base_color.h"
#include "shade/boundary_smoothing.h"
#include "shade/shore.h"
#include "shade/tone.h"
#include "strokes/fall_lines.h"
#include "strokes/painters.h"
#include "strokes/skeletal_strokes.h"
#include "strokes/trees.h"
#include "view/framing.h"
#include "view/heading.h"
#include "view/light.h"

namespace panomap {
namespace {

// --threads: the run's parallelism, for as long as the render lasts.
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads) {
    if (threads > 0)
      limit_ = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                     size_t(threads));
  }

 private:
  std::unique_ptr<tbb::global_control> limit_;
};

int or_auto(int value, int automatic) {
  return value >= 0 ? value : automatic;
}

RenderOptions with_normals(RenderOptions o, bool normals) {
  o.normal_channel = normals;
  return o;
}

using Brushes = std::array<std::vector<Brush>, kClassCount>;

Brushes load_style_brushes(const Config& c) {
  Brushes b;
  for (int k = 1; k < kClassCount; ++k)
    if (!c.brushes[size_t(k)].empty())
      b[size_t(k)] =
          load_brushes(c.brushes[size_t(k)], std::string(kClassNames[size_t(k)]) + " brushes");
  return b;
}

std::array<size_t, kClassCount> brush_counts(const Brushes& b) {
  std::array<size_t, kClassCount> n{};
  for (size_t k = 0; k < n.size(); ++k) n[k] = b[k].size();
  return n;
}

// The report's closing entries; written to --stats.
Report finish_report(Json j, const RenderRequest& rq, uint64_t seed, const Progress& progress) {
  j["timings_s"] = timing_report(progress.stages(), progress.total());
  j["peak_rss_mb"] = peak_rss_mb();
  j["threads"] = int64_t(rq.threads > 0 ? rq.threads : tbb::info::default_concurrency());
  j["seed"] = int64_t(seed);
  const std::string text = j.dump(2);
  if (!rq.stats_path.empty()) write_text(rq.stats_path, text + "\n");
  if (!rq.quiet && !isatty(2))
    spdlog::info("total          {:7.2f} s, peak {:.0f} MB", progress.total(), peak_rss_mb());
  return {text, {}};
}

double available_memory_bytes() {
  std::ifstream f("/proc/meminfo");
  std::string k;
  double v;
  std::string unit;
  while (f >> k >> v >> unit)
    if (k == "MemAvailable:") return v * 1024.0;
  return 8e9;
}

// A .tif painting is composed in float and written with 16 bits a channel, unless a colour
// transfer (which maps 8-bit layers) recolours it.
bool paints_16_bit(const RenderRequest& rq) {
  return is_tiff(rq.output) && rq.color_target.empty() && rq.config.transfer_target.empty();
}

// Memory guard: an InputError naming --size before anything big is allocated.
void guard_memory(const RenderRequest& rq, int64_t dem_cells) {
  const Config& c = rq.config;
  const double limit = rq.max_memory_gb > 0 ? rq.max_memory_gb * 1e9 : available_memory_bytes();
  const double est = estimate_memory(dem_cells, c.width, c.height, paints_16_bit(rq));
  if (est <= limit) return;
  if (rq.max_memory_gb > 0)
    throw InputError(fmt::format(
        "--max-memory {:g}: the render would need about {:.2g} GB; raise --max-memory or lower "
        "--size (or --dem-max)",
        rq.max_memory_gb, est / 1e9));
  if (dem_cells == 0)
    throw InputError(
        fmt::format("--size {}x{}: the render would need about {:.1f} GB, more than the {:.1f} GB "
                    "available; lower --size (or --dem-max)",
                    c.width, c.height, est / 1e9, limit / 1e9));
  throw InputError(fmt::format(
      "the render would need about {:.1f} GB, more than the {:.1f} GB available; lower --size "
      "or --dem-max",
      est / 1e9, limit / 1e9));
}

// A file's identity: its resolved path (symlinks followed); GDAL's virtual paths as given.
std::string resolved(const std::string& path) {
  if (path.rfind("/vsi", 0) == 0) return path;
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::weakly_canonical(path, ec);
  return ec ? path : p.string();
}

// No input is ever overwritten, and no two outputs are one file: each output is checked, by
// resolved path, against every input and every other output.
void check_no_clash(const RenderRequest& rq) {
  std::vector<std::pair<std::string, std::string>> inputs, outputs;  // (what, path)
  for (const auto& d : rq.dem) inputs.push_back({"the input DEM", d});
  if (!rq.landcover.empty()) inputs.push_back({"the --landcover file", rq.landcover});
  if (!rq.color_target.empty()) inputs.push_back({"the --color-target image", rq.color_target});
  for (const auto& l : rq.labels)
    if (l != "auto") inputs.push_back({"the --labels file", l});
  if (!rq.output.empty()) outputs.push_back({"-o", rq.output});
  if (!rq.stats_path.empty()) outputs.push_back({"--stats", rq.stats_path});
  if (!rq.layers_dir.empty())
    for (const std::string& n : layer_file_names())
      outputs.push_back({"--layers", (std::filesystem::path(rq.layers_dir) / n).string()});
  for (size_t k = 0; k < outputs.size(); ++k) {
    const auto& [flag, out] = outputs[k];
    for (const auto& [what, in] : inputs)
      if (resolved(out) == resolved(in))
        throw InputError(
            fmt::format("{} {}: that is {}, which is never overwritten; choose "
                        "another output name",
                        flag, out, what));
    for (size_t j = 0; j < k; ++j)
      if (resolved(out) == resolved(outputs[j].second))
        throw InputError(fmt::format("{} {} and {} {} name the same file; give each its own",
                                     outputs[j].first, outputs[j].second, flag, out));
  }
}

// Every output can be written, before the expensive work starts.
void check_outputs(const RenderRequest& rq) {
  if (!rq.output.empty()) check_output_path(rq.output);
  if (!rq.layers_dir.empty() && !is_dir(rq.layers_dir))
    throw InputError("--layers " + rq.layers_dir + ": folder does not exist");
  if (!rq.stats_path.empty()) check_output_path(rq.stats_path);
  check_no_clash(rq);
}

// Terrain through light: the part `info` and `render` share.
struct Prepared {
  Terrain terrain;
  Surface surface;
  Camera camera;
  std::unique_ptr<TerrainScene> scene;
  LightChoice light;
  bool frame_filled = false;  // cropped to the terrain: nothing lies beyond it in the picture
  std::vector<LabelFeature> features;  // what --labels names
};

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
      spdlog::warn(
          "{}: {} cells have codes not in landcover.codes ({}); mapped by "
          "landcover.default",
          rq.landcover, n, codes);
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

// Base colours with their shore lines (issue "Coasts and islands") and silhouettes (paper
// §4.2, principle 4); `exact` also keeps them unquantised, for the 16-bit painting.
struct BaseLayer {
  Image<Rgba8> base;
  Image<RgbaF> exact;  // empty unless asked for
};
BaseLayer base_layer(const GBuffer& g, const Image<Class>& classes, const Image<uint8_t>& tone,
                     const Image<float>& depth01, const BaseOptions& o, bool exact) {
  BaseLayer b{base_color(g, classes, tone, depth01, o), {}};
  if (exact) b.exact = base_color_exact(g, classes, tone, depth01, o);
  auto apply = [&](const Image<float>& strength, Rgb color, double amount) {
    tint(b.base, strength, color, float(amount));
    if (exact) tint(b.exact, strength, color, float(amount));
  };
  if (o.coast.strength > 0)
    apply(shore_line(g, classes, o.coast.width_px), o.coast.color, o.coast.strength);
  if (o.silhouette.mode != SilhouetteMode::none)
    apply(silhouettes(g, o.silhouette, o.silhouette.width_px),
          o.silhouette.mode == SilhouetteMode::halo ? o.sky.horizon : o.silhouette.line_color,
          o.silhouette.strength);
  return b;
}

// The exact base over the sky, unquantised where the sky is a gradient (a sky image is 8-bit
// already): the bottom of the 16-bit painting.
void under_sky(Image<RgbaF>& exact, const Image<Rgba8>& sky_layer, const SkyOptions& o,
               double horizon, const Image<uint8_t>& beyond) {
  const SkyGradient grad = sky_gradient(o, horizon);
  tbb::parallel_for(0, exact.height(), [&](int y) {
    for (int x = 0; x < exact.width(); ++x) {
      RgbaF& p = exact(x, y);
      if (p.a >= 1) continue;
      const RgbaF s = o.image.empty() ? RgbaF{grad.at(y, !beyond.empty() && beyond(x, y)), 1.0f}
                                      : to_rgbaf(sky_layer(x, y));
      p = over(p, s);
    }
  });
}

// The sky layer (§4.2) from the picture's horizon; with `exact`, the unquantised base is put
// over the sky too. In a filled frame whatever shows no terrain is sky (a sloping skyline's
// wedge too); otherwise what lies beyond the terrain is the style's outside (paper or sky).
Image<Rgba8> sky_layer(const GBuffer& g, const Camera& camera, const SkyOptions& o,
                       bool frame_filled, Image<RgbaF>* exact) {
  const double horizon = horizon_row(skyline(g));
  const Image<uint8_t> beyond = frame_filled ? Image<uint8_t>() : beyond_terrain(g, horizon);
  Image<Rgba8> layer = sky(camera, o, horizon, beyond);
  if (exact) under_sky(*exact, layer, o, horizon, beyond);
  return layer;
}

// The paint layers (paper §4.4), bottom to top, and the names over them.
struct PaintLayers {
  Image<Rgba8> sky, base, water, rock, snow, trees;
  Image<Rgba8> labels;  // empty unless names were asked for
  // The painting's layers, which a colour transfer recolours (the names keep their colours).
  std::vector<Image<Rgba8>*> in_order() { return {&sky, &base, &water, &rock, &snow, &trees}; }
  std::vector<Image<Rgba8>*> stack() {
    std::vector<Image<Rgba8>*> all = in_order();
    if (!labels.empty()) all.push_back(&labels);
    return all;
  }
  std::vector<PaintLayer> named() const {
    std::vector<PaintLayer> n{{"sky", &sky},   {"base", &base}, {"water", &water},
                              {"rock", &rock}, {"snow", &snow}, {"trees", &trees}};
    if (!labels.empty()) n.push_back({"labels", &labels});
    return n;
  }
};

// The layers composited. Without layer files nobody needs the sky layer on its own, so the
// painting is composed over it in place (no fresh poster-sized image).
Image<Rgba8> compose(PaintLayers& paint, bool keep_layers) {
  const std::vector<Image<Rgba8>*> all = paint.stack();
  if (keep_layers) return composite({all.begin(), all.end()});
  Image<Rgba8> out = std::move(paint.sky);
  composite_over(out, {all.begin() + 1, all.end()});
  return out;
}

// One stroke class's layer, with what the report says of it.
struct StrokeLayer {
  Image<Rgba8> layer;
  size_t count = 0;     // strokes with a visible run
  double coverage = 0;  // share of the class's pixels under a stroke
  double mean_visible_length_px = 0;
};

// Cliff or snow strokes (§4.3): records along the fall lines, then painted.
StrokeLayer cliff_or_snow(Class k, const FallLines& lines, const FallField& field, const GBuffer& g,
                          const Image<Class>& classes, const ToneResult& tones,
                          const Image<float>& depth01, const Brushes& brushes, const Config& c) {
  const std::vector<Brush>& b = brushes[size_t(k)];
  const StrokeSet set = skeletal_strokes(k, lines, field, g, tones.tone, depth01, b.size(),
                                         c.stroke_colors[size_t(k)],
                                         k == Class::rock ? c.rock : c.snow, c.base.haze(), c.seed);
  StrokeLayer out{paint_strokes(set.strokes, b, g.width, g.height), set.strokes.size(), 0,
                  mean_visible_length_px(set.strokes)};
  out.coverage = coverage(out.layer, class_mask(g.flags, classes, k));
  return out;
}

// Water strokes (§4.3), clipped to the water.
StrokeLayer water_layer(const GBuffer& g, const Image<Class>& classes, const Image<Rgba8>& sky,
                        const WaterOptions& o, uint64_t seed) {
  const StrokeSet set = water_strokes(g, classes, sky, o, seed);
  const Image<uint8_t> mask = class_mask(g.flags, classes, Class::water);
  StrokeLayer out{paint_water(set.strokes, mask), set.strokes.size(), 0,
                  mean_visible_length_px(set.strokes)};
  out.coverage = coverage(out.layer, mask);
  return out;
}

// The stroke stages (§4.3), each a layer: fall lines, trees, cliff and snow strokes, water.
struct Strokes {
  FallLines lines;
  std::vector<TreeSeed> seeds;
  ForestStats forest;
  Image<Rgba8> trees;
  StrokeLayer rock, snow, water;
};
Strokes stroke_layers(GBuffer& g, const Image<Class>& classes, const ToneResult& tones,
                      const Image<float>& depth01, const Image<Rgba8>& sky, const Camera& camera,
                      int auto_radius, const Config& c, Progress& progress) {
  Strokes st;
  const FallField field =
      fall_field(std::move(g.gradient), g, classes, or_auto(c.field_smoothing_px, auto_radius));
  st.lines = fall_lines(field, std::move(g.elevation), g, fall_line_options(c));
  progress.stage("fall_lines");
  const Brushes brushes = load_style_brushes(c);
  st.seeds = tree_seeds(st.lines, g, classes, tones.tone, depth01, c.trees);
  st.trees = paint_trees(tree_records(st.seeds, depth01, brush_counts(brushes), c.stroke_colors,
                                      c.trees, c.base.haze(), c.seed),
                         brushes, g.width, g.height);
  st.forest = forest_stats(st.seeds, g, classes, camera.focal_px, c.seed);
  progress.stage("trees");
  tbb::parallel_invoke(  // own layers and occupancy: they run side by side
      [&] {
        st.rock =
            cliff_or_snow(Class::rock, st.lines, field, g, classes, tones, depth01, brushes, c);
      },
      [&] {
        st.snow =
            cliff_or_snow(Class::snow, st.lines, field, g, classes, tones, depth01, brushes, c);
      });
  progress.stage("strokes");
  st.water = water_layer(g, classes, sky, c.water, c.seed);
  progress.stage("water");
  return st;
}

void add_stroke_reports(Json& j, const Strokes& st) {
  j["fall_lines"] = fall_line_report(st.lines);
  j["trees"] = forest_report(st.seeds.size(), st.forest);
  auto one = [](const StrokeLayer& l) {
    return stroke_report(l.count, l.coverage, l.mean_visible_length_px);
  };
  j["strokes"] = {{"rock", one(st.rock)}, {"snow", one(st.snow)}, {"water", one(st.water)}};
}

// The style's label sizes are points on a poster of the reference width at 300 dpi.
double px_per_pt(int width) {
  return 300.0 / 72.0 * width / kReferenceWidth;
}

// Reinhard transfer (§5): statistics of the composite against the target; the same
// per-colour map goes to every layer, so the layer files still composite to `final`.
void transfer_colors(const std::vector<Image<Rgba8>*>& layers, const std::string& target,
                     TransferSpace space) {
  const Image<Rgba8> target_img = read_rgba(target);
  const Image<Rgba8> plain = composite({layers.begin(), layers.end()});
  const ChannelStats from = channel_stats(to_space(plain, space));
  const ChannelStats to_stats = channel_stats(to_space(target_img, space));
  for (Image<Rgba8>* l : layers) *l = apply_transfer(*l, from, to_stats, space);
}

}  // namespace

double estimate_memory(int64_t dem_cells, int width, int height, bool exact16) {
  const double px = double(width) * double(height);
  // G-buffer 38 B, transient hit coords 8, classes/tone/depth01 6, 6 layers of 4, fall lines
  // ~6, stroke occupancy 4 + scratch 1, final 4 and encoder copy 3.
  // The 16-bit TIFF adds the unquantised base (16) and the 16-bit painting (6).
  const double per_px = 38 + 8 + 6 + 24 + 6 + 5 + 7 + (exact16 ? 22 : 0);
  // Terrain and surface: heights, states, classes, positions, normals, gradients, elevation,
  // Embree's copy and BVH (about 60 B per grid cell).
  const double per_cell = 4 + 1 + 1 + 36 + 4 + 12 + 60;
  return px * per_px + double(dem_cells) * per_cell + 150e6;
}

Report terrain_info(const RenderRequest& rq) {
  Progress progress(true);
  Prepared s = prepare(rq, progress);
  const Json j = view_report(s.terrain, s.camera, s.light.light, s.light.shade_fraction);
  return {j.dump(), info_text(s.terrain, s.camera, s.light.light, s.light.shade_fraction)};
}

Report render_painting(const RenderRequest& rq) {
  ThreadLimit thread_limit(rq.threads);
  check_outputs(rq);
  guard_memory(rq, 0);
  Progress progress(rq.quiet);
  Prepared s = prepare(rq, progress);
  guard_memory(rq, int64_t(s.terrain.height.size()));
  const Config c = at_output_size(rq.config);  // pixel keys converted once (notes A11)
  const bool layers = !rq.layers_dir.empty();
  GBuffer g =
      render(*s.scene, s.surface, s.camera, s.light.light, with_normals(c.render, layers), c.seed);
  // The names' anchors need the scene's rays, so they come before it is freed.
  const std::vector<LabelAnchor> anchors =
      label_anchors(s.features, s.surface, *s.scene, s.camera, c.labels.anchors);
  s.scene.reset();  // free the BVH before the stroke stages
  progress.stage("gbuffer");
  const int auto_radius = one_cell_px(s.camera, std::sqrt(s.terrain.dx * s.terrain.dy));
  const Image<Class> classes =
      smooth_class_boundaries(g, or_auto(c.smoothing_radius_px, auto_radius));
  progress.stage("smoothing");
  const ToneResult tones = tone(g, classes);
  const Image<float> depth01 = normalised_distance(g);
  PaintLayers paint;
  const bool exact16 = paints_16_bit(rq);
  BaseLayer base = base_layer(g, classes, tones.tone, depth01, c.base, exact16);
  paint.base = std::move(base.base);
  paint.sky = sky_layer(g, s.camera, c.base.sky, s.frame_filled, exact16 ? &base.exact : nullptr);
  progress.stage("base");
  if (layers)
    write_gbuffer_layers(rq.layers_dir, g, std::move(g.normal), classes, tones.tone, depth01);
  Strokes st =
      stroke_layers(g, classes, tones, depth01, paint.sky, s.camera, auto_radius, c, progress);
  paint.trees = std::move(st.trees);
  paint.rock = std::move(st.rock.layer);
  paint.snow = std::move(st.snow.layer);
  paint.water = std::move(st.water.layer);
  const std::string target = !rq.color_target.empty() ? rq.color_target : c.transfer_target;
  if (!target.empty()) {
    transfer_colors(paint.in_order(), target, c.transfer_space);
    progress.stage("color_transfer");
  }
  const LabelResult names =
      place_names(s.features, anchors, c.labels, c.width, c.height, px_per_pt(c.width));
  if (!s.features.empty()) paint.labels = paint_labels(names.records, c.width, c.height);
  progress.stage("labels");
  if (exact16) {  // the 16-bit painting first, so its float base is freed before the 8-bit one
    std::vector<const Image<Rgba8>*> over{&paint.water, &paint.rock, &paint.snow, &paint.trees};
    if (!paint.labels.empty()) over.push_back(&paint.labels);
    write_rgb16(rq.output, composite16(std::exchange(base.exact, {}), over), rq.dpi);
  }
  const Image<Rgba8> final_img = compose(paint, layers);
  progress.stage("compose");
  if (!exact16 && !rq.output.empty()) write_rgba(rq.output, final_img, false, rq.dpi);
  if (layers)
    write_paint_layers(rq.layers_dir, paint.named(), final_img, st.lines, st.seeds, c.seed);
  progress.stage("write");
  Json j = view_report(s.terrain, s.camera, s.light.light, shade_fraction(g.flags));
  j["image"] = {{"width", c.width}, {"height", c.height}};
  j["tones"] = tone_report(tones.stats);
  add_stroke_reports(j, st);
  if (!rq.labels.empty()) j["labels"] = label_report(s.features, anchors, names);
  return finish_report(std::move(j), rq, c.seed, progress);
}

}  // namespace panomap
