#include "app/pipeline.h"

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_invoke.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>

#include "app/json.h"
#include "compose/color_transfer.h"
#include "compose/composite.h"
#include "compose/image_io.h"
#include "core/fs.h"
#include "core/hash.h"
#include "render/render.h"
#include "render/scene.h"
#include "view/heading.h"
#include "shade/base_colour.h"
#include "shade/boundary_smoothing.h"
#include "shade/tone.h"
#include "strokes/fall_lines.h"
#include "strokes/skeletal_strokes.h"
#include "strokes/trees.h"

namespace panomap {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

// Progress: on a terminal, one bar over the stages with an ETA from each stage's typical share
// of a poster render; otherwise a plain log line per stage; nothing with --quiet.
class Timings {
 public:
  explicit Timings(bool quiet)
      : quiet_(quiet), tty_(isatty(2) != 0), start_(Clock::now()), last_(start_) {}
  ~Timings() {
    if (tty_ && !quiet_ && drawn_) std::fputs("\n", stderr);
  }
  void stage(const std::string& name) {
    auto now = Clock::now();
    double s = std::chrono::duration<double>(now - last_).count();
    stages_.push_back({name, s});
    last_ = now;
    if (quiet_) return;
    if (!tty_) {
      spdlog::info("{:<14} {:7.2f} s", name, s);
      return;
    }
    done_ += weight(name);
    const double elapsed = total();
    const double eta = done_ > 0 ? elapsed / done_ * std::max(0.0, 1 - done_) : 0;
    const int width = 30, fill = int(std::lround(std::min(1.0, done_) * width));
    std::fprintf(stderr, "\r[%s%s] %-12s %6.1f s  ETA %5.1f s ",
                 std::string(size_t(fill), '#').c_str(),
                 std::string(size_t(width - fill), '.').c_str(), name.c_str(), elapsed, eta);
    std::fflush(stderr);
    drawn_ = true;
  }
  double total() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  const std::vector<std::pair<std::string, double>>& stages() const { return stages_; }

 private:
  static double weight(const std::string& n) {
    static const std::map<std::string, double> w = {
        {"dem", .06},     {"classes", .01},   {"surface", .03}, {"bvh", .02},       {"light", .01},
        {"gbuffer", .23}, {"smoothing", .03}, {"base", .04},    {"fall_lines", .2}, {"trees", .09},
        {"strokes", .16}, {"water", .01},     {"compose", .03}, {"write", .08}};
    auto it = w.find(n);
    return it == w.end() ? 0.0 : it->second;
  }
  bool quiet_, tty_;
  bool drawn_ = false;
  double done_ = 0;
  Clock::time_point start_, last_;
  std::vector<std::pair<std::string, double>> stages_;
};

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;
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

int scaled(double px, double s) {
  return std::max(1, int(std::lround(px * s)));
}
double scaledf(double px, double s) {
  return std::max(1.0, px * s);
}

// Terrain through light: the part `info` and `render` share.
struct Stage1 {
  Terrain terrain;
  Surface surface;
  Camera camera;
  std::unique_ptr<TerrainScene> scene;
  Light light;
  double probe_shade = 0;
};

}  // namespace

namespace {

Stage1 prepare(const RenderRequest& rq, Timings& tm) {
  const Config& c = rq.config;
  Stage1 s;
  s.terrain = load_dem(rq.dem, rq.dem_options);
  tm.stage("dem");
  if (!rq.landcover.empty()) {
    LandcoverResult lc = load_landcover(rq.landcover, s.terrain, c.landcover);
    s.terrain.classes = std::move(lc.classes);
    // Slivers the land cover misses (up to 1 % of the grid) take their neighbours' classes.
    extend_landcover(
        s.terrain.classes, s.terrain.state,
        std::max(2, std::max(s.terrain.height.width(), s.terrain.height.height()) / 100));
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
  classify(s.terrain, c.classify);
  tm.stage("classes");
  SurfaceOptions so = c.surface;
  CameraOptions co = c.camera;
  co.heading_deg = c.heading_deg ? *c.heading_deg
                                 : choose_heading(s.terrain, c.surface, c.camera, c.width, c.height);
  so.heading_deg = co.heading_deg;
  s.surface = build_surface(s.terrain, so);
  tm.stage("surface");
  s.camera = make_camera(s.surface, c.width, c.height, co);
  s.scene = std::make_unique<TerrainScene>(s.surface);
  tm.stage("bvh");
  LightChoice lc = choose_light(*s.scene, s.surface, s.camera, c.light);
  s.light = lc.light;
  s.probe_shade = lc.shade_fraction;
  tm.stage("light");
  return s;
}

// Share of the valid (not left-out) DEM cells in each class.
std::array<double, kClassCount> class_shares(const Terrain& t) {
  std::array<double, kClassCount> n{};
  double total = 0;
  for (size_t i = 0; i < t.classes.size(); ++i)
    if (t.state[i] != CellState::outside) {
      n[size_t(t.classes[i])] += 1;
      total += 1;
    }
  for (double& v : n) v = total > 0 ? v / total : 0;
  return n;
}

// input, classes, class_codes, camera and light: what info and render both report.
void write_view_json(Json& j, const Stage1& s, double shade_fraction) {
  const Terrain& t = s.terrain;
  j.begin_object("input")
      .value("width", t.source_width)
      .value("height", t.source_height)
      .value("crs", t.source_crs_name)
      .value("metres_per_pixel", std::sqrt(t.dx * t.dy))
      .value("grid_width", t.height.width())
      .value("grid_height", t.height.height())
      .value("elevation_min_m", t.min_height)
      .value("elevation_max_m", t.max_height)
      .value("nodata_fraction", t.nodata_fraction)
      .end();
  const auto shares = class_shares(t);
  j.begin_object("classes");
  for (int k = 1; k < kClassCount; ++k)
    j.value(std::string(kClassNames[size_t(k)]), shares[size_t(k)]);
  j.end();
  j.begin_object("class_codes");
  for (int k = 0; k < kClassCount; ++k) j.value(std::string(kClassNames[size_t(k)]), k);
  j.end();
  const Camera& c = s.camera;
  j.begin_object("camera")
      .value("heading_deg", c.heading_deg)
      .value("tilt_deg", c.tilt_deg)
      .value("fov_deg", c.fov_deg)
      .value("distance_m", c.distance_m)
      .begin_array("eye")
      .value("", c.eye.x)
      .value("", c.eye.y)
      .value("", c.eye.z)
      .end()
      .begin_array("target")
      .value("", c.target.x)
      .value("", c.target.y)
      .value("", c.target.z)
      .end()
      .end();
  j.begin_object("light")
      .value("azimuth_deg", s.light.azimuth_deg)
      .value("altitude_deg", s.light.altitude_deg)
      .value("shade_fraction", shade_fraction)
      .end();
}

Image<uint8_t> luminance8(const Image<float>& l) {
  Image<uint8_t> o(l.width(), l.height());
  for (size_t i = 0; i < l.size(); ++i) o[i] = to_u8(l[i]);
  return o;
}

// A class map in legible colours, for the class layer.
Image<Rgba8> class_colors(const Image<Class>& c) {
  static const Rgb k[kClassCount] = {
      {0, 0, 0},          {0.2f, 0.4f, 0.8f},    {0.95f, 0.95f, 1},  {0.55f, 0.45f, 0.4f},
      {0.1f, 0.4f, 0.2f}, {0.45f, 0.65f, 0.25f}, {0.8f, 0.8f, 0.45f}};
  Image<Rgba8> o(c.width(), c.height());
  for (size_t i = 0; i < c.size(); ++i) o[i] = to_rgba8(k[size_t(c[i])], 1);
  return o;
}

}  // namespace

double estimate_memory(int64_t dem_cells, int width, int height) {
  const double px = double(width) * double(height);
  // G-buffer 38 B, transient hit coords 8, classes/tone/depth01 6, 6 layers of 4, fall lines
  // ~6, stroke occupancy 4 + scratch 1, final 4 and encoder copy 3.
  const double per_px = 38 + 8 + 6 + 24 + 6 + 5 + 7;
  // Terrain and surface: heights, states, classes, positions, normals, gradients, elevation,
  // Embree's copy and BVH (about 60 B per grid cell).
  const double per_cell = 4 + 1 + 1 + 36 + 4 + 12 + 60;
  return px * per_px + double(dem_cells) * per_cell + 150e6;
}

Report terrain_info(const RenderRequest& rq) {
  Timings tm(true);
  Stage1 s = prepare(rq, tm);
  Json j;
  j.begin_object();
  write_view_json(j, s, s.probe_shade);
  j.end();
  const Terrain& t = s.terrain;
  std::string txt;
  txt += fmt::format("raster          {} x {} cells\n", t.source_width, t.source_height);
  txt += fmt::format("crs             {}\n", t.source_crs_name);
  txt += fmt::format("prepared grid   {} x {} cells, {:.2f} x {:.2f} m per cell ({})\n",
                     t.height.width(), t.height.height(), t.dx, t.dy,
                     t.georef.has_crs ? t.georef.crs_name : "no CRS");
  txt += fmt::format("elevation       {:.1f} .. {:.1f} m\n", t.min_height, t.max_height);
  txt += fmt::format("nodata          {:.2f} %\n", 100 * t.nodata_fraction);
  const auto shares = class_shares(t);
  txt += "classes        ";
  for (int k = 1; k < kClassCount; ++k)
    txt += fmt::format(" {} {:.1f} %", kClassNames[size_t(k)], 100.0 * shares[size_t(k)]);
  txt += "\n";
  const Camera& c = s.camera;
  txt += fmt::format(
      "camera          heading {:.1f} deg, tilt {:.1f} deg, fov {:.2f} deg, distance {:.0f} m\n",
      c.heading_deg, c.tilt_deg, c.fov_deg, c.distance_m);
  txt += fmt::format(
      "light           azimuth {:.1f} deg, altitude {:.1f} deg, shade {:.1f} % (probe)\n",
      s.light.azimuth_deg, s.light.altitude_deg, 100 * s.probe_shade);
  return {j.str(), txt};
}

Report render_painting(const RenderRequest& rq) {
  std::unique_ptr<tbb::global_control> threads;
  if (rq.threads > 0)
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    size_t(rq.threads));
  const Config& c = rq.config;
  const int W = c.width, H = c.height;
  if (!rq.output.empty()) check_output_path(rq.output);
  if (!rq.layers_dir.empty() && !is_dir(rq.layers_dir))
    throw InputError("--layers " + rq.layers_dir + ": folder does not exist");
  if (!rq.stats_path.empty()) check_output_path(rq.stats_path);
  {
    // Memory guard, before anything big is allocated. The DEM size is read from its header.
    const double limit = rq.max_memory_gb > 0 ? rq.max_memory_gb * 1e9 : available_memory_bytes();
    const double est_px = estimate_memory(0, W, H);
    if (est_px > limit)
      throw InputError(fmt::format(
          "--size {}x{}: the render would need about {:.1f} GB, more than the {:.1f} GB "
          "available; lower --size (or --dem-max)",
          W, H, est_px / 1e9, limit / 1e9));
  }
  Timings tm(rq.quiet);
  Stage1 s = prepare(rq, tm);
  {
    const double limit = rq.max_memory_gb > 0 ? rq.max_memory_gb * 1e9 : available_memory_bytes();
    const double est = estimate_memory(int64_t(s.terrain.height.size()), W, H);
    if (est > limit)
      throw InputError(fmt::format(
          "the render would need about {:.1f} GB, more than the {:.1f} GB available; lower "
          "--size or --dem-max",
          est / 1e9, limit / 1e9));
  }
  const double px = W / kReferenceWidth;  // pixel-parameter scale (notes A11)
  GBuffer g = render(*s.scene, s.surface, s.camera, s.light, c.render, c.seed);
  s.scene.reset();  // free the BVH before the stroke stages
  tm.stage("gbuffer");
  const double shade = shade_fraction(g.flags);
  // One DEM cell in image pixels at the terrain centre: the staircase size of the class
  // raster and the scale of the direction field's noise.
  const double magnification =
      s.camera.focal_px * std::sqrt(s.terrain.dx * s.terrain.dy) / s.camera.distance_m;
  const int auto_radius = std::clamp(int(std::lround(magnification)), 1, 8);

  const Image<Class> classes =
      smooth_class_boundaries(g, c.smoothing_radius_px >= 0 ? c.smoothing_radius_px : auto_radius);
  g.classes = classes;  // the G-buffer's class channel is the smoothed one from here on
  tm.stage("smoothing");

  ToneResult tr = tone(g);
  const Image<float> depth01 = normalised_distance(g);
  Image<Rgba8> base = base_colour(g, classes, tr.tone, depth01, c.base);
  if (c.base.silhouette.mode != SilhouetteMode::none) {
    const Image<float> sil =
        silhouettes(g, c.base.silhouette, scaledf(c.base.silhouette.width_px, px));
    tint(base, sil,
         c.base.silhouette.mode == SilhouetteMode::halo ? c.base.sky.horizon
                                                        : c.base.silhouette.line_color,
         float(c.base.silhouette.strength));
  }
  Image<Rgba8> sky_layer = sky(s.camera, c.base.sky, horizon_row(g));
  tm.stage("base");
  const fs::path layer_dir(rq.layers_dir);
  auto p = [&](const char* n) { return (layer_dir / n).string(); };
  if (!rq.layers_dir.empty()) {
    // The G-buffer channels go out now, so the big ones can be freed before the strokes.
    write_gray8(p("luminance.png"), luminance8(g.luminance));
    write_float(p("luminance.tif"), g.luminance);
    Image<Rgba8> nrm(W, H), grad(W, H);
    Image<uint8_t> shade_img(W, H), tone_img(W, H), cls8(W, H);
    for (size_t i = 0; i < g.flags.size(); ++i) {
      const Vec3 n = g.normal[i];
      nrm[i] = g.is_terrain(i)
                   ? to_rgba8(Rgb{n.x * 0.5f + 0.5f, n.y * 0.5f + 0.5f, n.z * 0.5f + 0.5f}, 1)
                   : Rgba8{0, 0, 0, 255};
      const Vec2 d = g.gradient[i];
      grad[i] =
          to_rgba8(Rgb{d.x * 0.5f + 0.5f, d.y * 0.5f + 0.5f, g.is_terrain(i) ? 0.5f : 0.0f}, 1);
      shade_img[i] = g.is_terrain(i) ? (g.in_shade(i) ? 80 : 255) : 0;
      tone_img[i] = tr.tone[i] == kNoTone ? 0 : uint8_t(230 - 90 * tr.tone[i]);
      cls8[i] = uint8_t(classes[i]);
    }
    write_rgba(p("normal.png"), nrm, false);
    write_rgba(p("gradient.png"), grad, false);
    write_float2(p("gradient.tif"), g.gradient);
    Image<float> depth = g.distance;
    float dmax = 0;
    for (size_t i = 0; i < depth.size(); ++i)
      if (g.is_terrain(i)) dmax = std::max(dmax, depth[i]);
    Image<uint8_t> depth8(W, H);
    for (size_t i = 0; i < depth.size(); ++i) {
      if (!g.is_terrain(i)) depth[i] = 0;
      depth8[i] = g.is_terrain(i) ? to_u8(1.0f - depth01[i]) : 0;
    }
    write_gray8(p("depth.png"), depth8);
    write_float(p("depth.tif"), depth);
    write_rgba(p("class.png"), class_colors(classes), false);
    write_gray8(p("class.tif"), cls8);
    write_gray8(p("shade.png"), shade_img);
    write_gray8(p("tone.png"), tone_img);
    write_float(p("facing.tif"), g.facing);
    // The whole G-buffer as one multichannel EXR, for inspection in a compositor.
    const float inf = std::numeric_limits<float>::infinity();
    write_channels(p("gbuffer.exr"), W, H,
                   {{"Y", [&](size_t i) { return g.luminance[i]; }},
                    {"N.X", [&](size_t i) { return g.normal[i].x; }},
                    {"N.Y", [&](size_t i) { return g.normal[i].y; }},
                    {"N.Z", [&](size_t i) { return g.normal[i].z; }},
                    {"gradient.X", [&](size_t i) { return g.gradient[i].x; }},
                    {"gradient.Y", [&](size_t i) { return g.gradient[i].y; }},
                    {"Z", [&](size_t i) { return g.is_terrain(i) ? g.distance[i] : inf; }},
                    {"elevation", [&](size_t i) { return g.elevation[i]; }},
                    {"facing", [&](size_t i) { return g.facing[i]; }},
                    {"class", [&](size_t i) { return float(classes[i]); }},
                    {"shade", [&](size_t i) { return g.in_shade(i) ? 1.0f : 0.0f; }}});
  }
  g.normal = {};  // 12 B/px nobody needs from here on (peak memory, issue "Poster size")

  FallLineOptions fo;
  for (Class k : {Class::evergreen, Class::deciduous})
    fo.max_length[size_t(k)] = scaled(c.tree_length_px, px);
  for (Class k : {Class::rock, Class::snow})
    fo.max_length[size_t(k)] = scaled(c.cliff_length_px, px);
  const FallField field =
      fall_field(g, classes, c.field_smoothing_px >= 0 ? c.field_smoothing_px : auto_radius);
  g.gradient = {};  // the field holds its own smoothed copy
  const FallLines lines = fall_lines(field, fo);
  g.elevation = {};
  tm.stage("fall_lines");

  TreeOptions to = c.trees;
  to.seed = c.seed;
  to.aerial = c.base.aerial;
  to.haze = c.base.sky.horizon;
  to.spacing_px = scaledf(to.spacing_px, px);
  to.brush_width_px = scaledf(to.brush_width_px, px);
  to.pad_px = to.pad_px * px;
  std::array<std::vector<Brush>, kClassCount> brushes;
  for (int k = 1; k < kClassCount; ++k)
    if (!c.brushes[size_t(k)].empty())
      brushes[size_t(k)] =
          load_brushes(c.brushes[size_t(k)], std::string(kClassNames[size_t(k)]) + " brushes");
  const std::vector<TreeSeed> seeds = tree_seeds(lines, g, classes, tr.tone, depth01, to);
  Image<Rgba8> trees = paint_trees(seeds, depth01, brushes, c.stroke_colors, to, W, H);
  std::vector<uint32_t> tree_px;
  tree_px.reserve(seeds.size());
  for (const auto& t : seeds) tree_px.push_back(uint32_t(g.flags.index(int(t.x), int(t.y))));
  const double cv = density_cv(tree_px, g, classes, s.camera.focal_px);
  const double jcv = density_cv(jittered_tree_pixels(g, classes, seeds.size(), c.seed), g, classes,
                                s.camera.focal_px);
  tm.stage("trees");

  auto stroke_opts = [&](StrokeOptions o) {
    o.seed = c.seed;
    o.aerial = c.base.aerial;
    o.haze = c.base.sky.horizon;
    for (auto& w : o.widths_px) w = scaledf(w, px);
    o.overlap_px *= px;
    o.min_run_px = scaledf(o.min_run_px, px);
    o.extend_to_px = scaled(c.cliff_length_px, px);
    return o;
  };
  // Rock and snow have their own layers and occupancy: they run side by side.
  StrokeLayer rock, snow;
  tbb::parallel_invoke(
      [&] {
        rock = skeletal_strokes(Class::rock, lines, field, tr.tone, depth01,
                                brushes[size_t(Class::rock)], c.stroke_colors[size_t(Class::rock)],
                                stroke_opts(c.rock));
      },
      [&] {
        snow = skeletal_strokes(Class::snow, lines, field, tr.tone, depth01,
                                brushes[size_t(Class::snow)], c.stroke_colors[size_t(Class::snow)],
                                stroke_opts(c.snow));
      });
  tm.stage("strokes");
  WaterOptions wo = c.water;
  wo.seed = c.seed;
  wo.row_spacing_px = scaledf(wo.row_spacing_px, px);
  wo.min_length_px = scaledf(wo.min_length_px, px);
  wo.max_length_px = std::max(wo.min_length_px, scaledf(wo.max_length_px, px));
  wo.width_px = scaledf(wo.width_px, px);
  StrokeLayer water = water_strokes(g, classes, sky_layer, wo);
  tm.stage("water");

  std::vector<Image<Rgba8>*> layer_ptrs = {&sky_layer,  &base,       &water.layer,
                                           &rock.layer, &snow.layer, &trees};
  const std::string target = !rq.color_target.empty() ? rq.color_target : c.transfer_target;
  if (!target.empty()) {
    // Reinhard transfer (§5): statistics of the composite against the target; the same
    // per-colour map goes to every layer, so the layer files still composite to `final`.
    const Image<Rgba8> target_img = read_rgba(target);
    const Image<Rgba8> plain = composite({layer_ptrs.begin(), layer_ptrs.end()});
    const ChannelStats from = channel_stats(to_space(plain, c.transfer_space));
    const ChannelStats to_stats = channel_stats(to_space(target_img, c.transfer_space));
    for (Image<Rgba8>* l : layer_ptrs) *l = apply_transfer(*l, from, to_stats, c.transfer_space);
    tm.stage("color_transfer");
  }
  Image<Rgba8> final_img;
  if (rq.layers_dir.empty()) {
    // Nobody needs the sky layer on its own: compose the painting over it in place.
    final_img = std::move(sky_layer);
    composite_over(final_img, {layer_ptrs.begin() + 1, layer_ptrs.end()});
  } else {
    final_img = composite({layer_ptrs.begin(), layer_ptrs.end()});
  }
  tm.stage("compose");

  if (!rq.output.empty()) write_rgba(rq.output, final_img, false);
  if (!rq.layers_dir.empty()) {
    write_rgba(p("sky.png"), *layer_ptrs[0], true);
    write_rgba(p("base.png"), *layer_ptrs[1], true);
    write_rgba(p("water.png"), *layer_ptrs[2], true);
    write_rgba(p("rock.png"), *layer_ptrs[3], true);
    write_rgba(p("snow.png"), *layer_ptrs[4], true);
    write_rgba(p("trees.png"), *layer_ptrs[5], true);
    write_rgba(p("final.png"), final_img, false);
    // Fall lines drawn in colour over the base (the paper's Fig. 6 / 14).
    Image<Rgba8> fl = composite({&sky_layer, &base});
    for (size_t k = 0; k < lines.count(); ++k) {
      const uint64_t h = hash(c.seed, k, 99);
      const Rgba8 col{uint8_t(h), uint8_t(h >> 8), uint8_t(h >> 16), 255};
      for (uint32_t q : lines.path(k)) fl[q] = col;
    }
    write_rgba(p("fall_lines.png"), fl, false);
    write_uint32(p("fall_lines_id.tif"), path_ids(lines));
    std::string csv = "x,y,distance,facing,class,size\n";
    for (const auto& t : seeds)
      csv += fmt::format("{:.1f},{:.1f},{:.2f},{:.4f},{},{:.4f}\n", t.x, t.y, t.distance, t.facing,
                         class_name(t.cls), t.scale);
    write_text(p("tree_seeds.csv"), csv);
  }
  tm.stage("write");

  Json j;
  j.begin_object();
  write_view_json(j, s, shade);
  j.begin_object("image").value("width", W).value("height", H).end();
  j.begin_object("tones");
  for (int k = 1; k < kClassCount; ++k) {
    j.begin_object(std::string(kClassNames[size_t(k)]));
    for (int sh = 0; sh < 2; ++sh) {
      const auto& st = tr.stats.sets[size_t(k)][size_t(sh)];
      j.begin_object(sh ? "shade" : "light").value("count", st.count).begin_array("fractions");
      for (double f : st.fractions) j.value("", f);
      j.end().end();
    }
    j.end();
  }
  j.end();
  size_t total_len = 0;
  for (size_t k = 0; k < lines.count(); ++k) total_len += lines.length(k);
  j.begin_object("fall_lines")
      .value("count", int64_t(lines.count()))
      .value("mean_length_px", lines.count() ? double(total_len) / double(lines.count()) : 0.0)
      .end();
  j.begin_object("trees")
      .value("count", int64_t(seeds.size()))
      .value("density_cv", cv)
      .value("jittered_density_cv", jcv)
      .end();
  j.begin_object("strokes");
  for (auto [name, l] :
       {std::pair{"rock", &rock}, std::pair{"snow", &snow}, std::pair{"water", &water}})
    j.begin_object(name).value("count", l->count).value("coverage", l->coverage).end();
  j.end();
  j.begin_object("timings_s");
  for (const auto& [name, sec] : tm.stages()) j.value(name, sec);
  j.value("total", tm.total());
  j.end();
  j.value("peak_rss_mb", peak_rss_mb());
  j.value("threads", int64_t(rq.threads > 0 ? rq.threads : tbb::info::default_concurrency()));
  j.value("seed", int64_t(c.seed));
  j.end();
  if (!rq.stats_path.empty()) write_text(rq.stats_path, j.str() + "\n");
  if (!rq.quiet && !isatty(2))
    spdlog::info("total          {:7.2f} s, peak {:.0f} MB", tm.total(), peak_rss_mb());
  return {j.str(), {}};
}

}  // namespace panomap
