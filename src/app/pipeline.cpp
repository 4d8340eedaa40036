#include "app/pipeline.h"

#include "app/paint.h"
#include "app/plan.h"
#include "app/prepare.h"
#include "app/tiles.h"

#include <spdlog/spdlog.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <utility>

#include "core/fs.h"
#include "git_commit.h"
#include "io/image_io.h"
#include "io/progress.h"
#include "io/report.h"
#include "labels/labels.h"
#include "render/render.h"
#include "render/scene.h"
#include "shade/boundary_smoothing.h"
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

RenderOptions with_normals(RenderOptions o, bool normals) {
  o.normal_channel = normals;
  return o;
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

double memory_limit(const RenderRequest& rq) {
  return rq.max_memory_gb > 0 ? rq.max_memory_gb * 1e9 : available_memory_bytes();
}

// What a tiled render cannot write (yet): the reason, or empty.
std::string untileable(const RenderRequest& rq) {
  if (is_vector(rq.output)) return "SVG and PDF are written untiled";
  if (!rq.layers_dir.empty()) return "--layers are written untiled";
  if (rq.output.empty()) return "it needs -o FILE.png or FILE.tif";
  if (!rq.color_target.empty() || !rq.config.transfer_target.empty())
    return "a colour transfer needs the whole picture";
  if (rq.coherent) return "--coherent paints untiled";
  return {};
}

// The tile size to paint with: --tile-size, or, when the untiled render would not fit in
// memory, the largest of 4096, 2048, 1024 whose windows fit; 0 = untiled.
int choose_tile_size(const RenderRequest& rq, int64_t dem_cells, int halo) {
  const Config& c = rq.config;
  if (rq.tile_size > 0) {
    if (const std::string why = untileable(rq); !why.empty())
      throw InputError(fmt::format("--tile-size {}: {}", rq.tile_size, why));
    return rq.tile_size;
  }
  const double limit = memory_limit(rq);
  if (estimate_memory(dem_cells, c.width, c.height, paints_16_bit(rq)) <= limit ||
      !untileable(rq).empty())
    return 0;
  for (int t : {4096, 2048, 1024})
    if (estimate_memory(dem_cells, std::min(c.width, t + 2 * halo),
                        std::min(c.height, t + 2 * halo)) <= limit)
      return t;
  return 0;
}

// Memory guard: an InputError naming --size before anything big is allocated.
void guard_memory(const RenderRequest& rq, int64_t dem_cells, int tile_size = 0, int halo = 0) {
  const Config& c = rq.config;
  const double limit = memory_limit(rq);
  const int w = tile_size > 0 ? std::min(c.width, tile_size + 2 * halo) : c.width;
  const int h = tile_size > 0 ? std::min(c.height, tile_size + 2 * halo) : c.height;
  const double est = estimate_memory(dem_cells, w, h, tile_size == 0 && paints_16_bit(rq));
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

TiledView tiled_view(const Prepared& s) {
  return {*s.scene,      s.surface,      s.camera,
          s.light.light, s.frame_filled, std::sqrt(s.terrain.dx * s.terrain.dy)};
}

// The report of a tiled render or a plan: the view and the tiles.
Json tiles_report(const Prepared& s, const Config& c, const TileGrid& grid) {
  Json j = view_report(s.terrain, s.camera, s.light.light, s.light.shade_fraction);
  j["image"] = {{"width", c.width}, {"height", c.height}};
  j["tile_size"] = grid.tile_size;
  j["tile_halo"] = grid.halo;
  Json tiles = Json::array();
  for (const PixelWindow& t : grid.tiles) tiles.push_back({t.x0, t.y0, t.x1(), t.y1()});
  j["tiles"] = std::move(tiles);
  return j;
}

// What the tiles share (issue 18): the pre-pass, and the names placed on the whole picture.
PrePass shared_pass(const RenderRequest& rq, const Prepared& s, const Config& c, Json& j) {
  const std::vector<LabelAnchor> anchors =
      label_anchors(s.features, s.surface, *s.scene, s.camera, c.labels.anchors);
  const LabelResult names =
      place_names(s.features, anchors, c.labels, c.width, c.height, px_per_pt(c.width));
  if (!rq.labels.empty()) j["labels"] = label_report(s.features, anchors, names);
  return pre_pass(tiled_view(s), rq.config, c.seed, names.records);
}

// The picture tile by tile (issue 18): the same stages on each tile's window, with what
// depends on the whole picture computed once before the tiles.
Report render_tiled(const RenderRequest& rq, Prepared& s, const Config& c, const TileGrid& grid,
                    Progress& progress) {
  Json j = tiles_report(s, c, grid);
  const PrePass pre = shared_pass(rq, s, c, j);
  progress.stage("pre_pass");
  add_tally_reports(j, render_tiles(tiled_view(s), grid, pre, c, rq.output, rq.dpi, progress));
  return finish_report(std::move(j), rq, c.seed, progress);
}

Report render_painting(const RenderRequest& rq) {
  ThreadLimit thread_limit(rq.threads);
  check_outputs(rq);
  Progress progress(rq.quiet);
  const Config c = at_output_size(rq.config);  // pixel keys converted once (notes A11)
  const int halo = halo_px(c);
  if (choose_tile_size(rq, 0, halo) == 0) guard_memory(rq, 0);
  Prepared s = prepare(rq, progress);
  const int64_t cells = int64_t(s.terrain.height.size());
  if (const int tile = choose_tile_size(rq, cells, halo); tile > 0) {
    const TileGrid grid = tile_grid(c.width, c.height, tile, halo, fall_line_options(c).block_px);
    guard_memory(rq, cells, grid.tile_size, grid.halo);
    return render_tiled(rq, s, c, grid, progress);
  }
  guard_memory(rq, cells);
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
  // The gradient goes into the field (the layer files keep a copy).
  const FallField field = fall_field(layers ? Image<Vec2>(g.gradient) : std::move(g.gradient), g,
                                     classes, or_auto(c.field_smoothing_px, auto_radius));
  const PictureStats stats = picture_stats(g, classes, field);
  const ToneResult tones = tone(g, classes, stats.tone_cuts);
  const Image<float> depth01 = normalised_distance(g, stats.depth);
  PaintLayers paint;
  const bool exact16 = paints_16_bit(rq);
  BaseLayer base = base_layer(g, classes, tones.tone, depth01, c.base, exact16);
  paint.base = std::move(base.base);
  paint.sky = sky_layer(g, s.camera, c.base.sky, stats.horizon_row, s.frame_filled, {},
                        exact16 ? &base.exact : nullptr);
  progress.stage("base");
  if (layers) {
    write_gbuffer_layers(rq.layers_dir, g, std::move(g.normal), classes, tones.tone, depth01);
    progress.stage("gbuffer_layers");  // its own line, not the next stage's
  }
  Strokes st;
  if (rq.coherent) {  // seeds on the surface, as a fly-through paints them (issue 19)
    SeedWinners first;
    st = seeded_layers(g, field, classes, tones, depth01, stats.elevation, stats.tone_cuts,
                       s.light.light, s.surface, s.camera,
                       seen_seeds(s.surface, s.camera, g, kSeedsPerPixel, c.seed), paint.sky,
                       load_style_brushes(c), c, first);
    progress.stage("strokes");
  } else {
    std::vector<Stroke> water = water_strokes(g, classes, paint.sky, c.water, c.seed).strokes;
    st = stroke_layers(g, field, classes, tones, depth01, stats.elevation, std::move(water),
                       light_in_picture(s.light.light, s.camera), c, progress);
  }
  // Forest evenness against jitter (Fig. 15) is a figure for the report only.
  if (!rq.stats_path.empty()) {
    st.forest = forest_stats(st.seeds, g, classes, s.camera.focal_px, c.seed);
    progress.stage("forest_stats");
  }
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
  const Image<uint8_t> water_mask =
      is_vector(rq.output) ? class_mask(g.flags, classes, Class::water) : Image<uint8_t>();
  write_paintings(rq, paint, base, st, names, water_mask, c, progress);
  Json j = view_report(s.terrain, s.camera, s.light.light, shade_fraction(g.flags));
  j["image"] = {{"width", c.width}, {"height", c.height}};
  j["tones"] = tone_report(tones.stats);
  add_stroke_reports(j, st);
  if (!rq.labels.empty()) j["labels"] = label_report(s.features, anchors, names);
  return finish_report(std::move(j), rq, c.seed, progress);
}

Report write_plan(const RenderRequest& request, const std::vector<std::string>& args,
                  const std::string& plan_path) {
  ThreadLimit thread_limit(request.threads);
  RenderRequest rq = request;
  rq.output = plan_path + ".png";  // what the tiles can write
  if (const std::string why = untileable(rq); !why.empty()) throw InputError("plan: " + why);
  rq.output = plan_path;  // checked as an output, never an input
  check_outputs(rq);
  Progress progress(rq.quiet);
  const Config c = at_output_size(rq.config);
  const int halo = halo_px(c);
  Prepared s = prepare(rq, progress);
  const int64_t cells = int64_t(s.terrain.height.size());
  int tile = rq.tile_size;
  for (int t : {4096, 2048, 1024})
    if (tile == 0 && estimate_memory(cells, std::min(c.width, t + 2 * halo),
                                     std::min(c.height, t + 2 * halo)) <= memory_limit(rq))
      tile = t;
  const TileGrid grid =
      tile_grid(c.width, c.height, tile > 0 ? tile : 1024, halo, fall_line_options(c).block_px);
  guard_memory(rq, cells, grid.tile_size, grid.halo);
  Json j = tiles_report(s, c, grid);
  Plan plan;
  plan.shared = shared_pass(rq, s, c, j);
  progress.stage("pre_pass");
  plan.cwd = std::filesystem::current_path().string();
  plan.args = args;
  plan.commit = PANOMAP_GIT_COMMIT;
  plan.camera = s.camera;
  plan.light = s.light.light;
  plan.shade_fraction = s.light.shade_fraction;
  plan.frame_filled = s.frame_filled;
  plan.dpi = rq.dpi;
  plan.grid = grid;
  write_text(plan_path, plan_json(plan));
  progress.stage("write");
  return finish_report(std::move(j), rq, c.seed, progress);
}

Report render_plan_tile(const RenderRequest& request, const Plan& plan, size_t k) {
  ThreadLimit thread_limit(request.threads);
  if (k >= plan.grid.tiles.size())
    throw InputError(
        fmt::format("--tile {}: the plan has tiles 0 to {}", k, plan.grid.tiles.size() - 1));
  if (plan.commit != PANOMAP_GIT_COMMIT)
    spdlog::warn("the plan was written by panomap commit {}, this is {}: tiles may not match",
                 plan.commit, PANOMAP_GIT_COMMIT);
  RenderRequest rq = request;
  check_outputs(rq);
  Progress progress(rq.quiet);
  rq.config.heading_deg = plan.camera.heading_deg;  // the plan's surface
  const Config c = at_output_size(rq.config);
  Prepared s = prepare_view(rq, plan.camera, plan.light, plan.frame_filled, progress);
  guard_memory(rq, int64_t(s.terrain.height.size()), plan.grid.tile_size, plan.grid.halo);
  const TilePainting p = paint_tile(tiled_view(s), plan.shared, plan.grid, k, c, progress);
  write_tile(rq.output, p.pixels, plan.grid.tiles[k]);
  progress.stage("write");
  Json j = tiles_report(s, c, plan.grid);
  j["tile"] = k;
  add_tally_reports(j, p.tally);  // of this tile's own pixels
  return finish_report(std::move(j), rq, c.seed, progress);
}

Report assemble_poster(const Plan& plan, const std::string& tiles_dir, const std::string& output,
                       double dpi) {
  assemble(plan, tiles_dir, output, dpi);
  return {};
}

}  // namespace panomap
