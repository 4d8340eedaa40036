#include "app/pipeline.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <utility>

#include "app/paint.h"
#include "app/plan.h"
#include "app/prepare.h"
#include "app/run.h"
#include "app/tiles.h"
#include "app/window.h"
#include "core/fs.h"
#include "core/image.h"
#include "core/oiio.h"
#include "git_commit.h"
#include "io/image_io.h"
#include "io/layers.h"
#include "io/report.h"
#include "labels/labels.h"
#include "strokes/painters.h"
#include "strokes/trees.h"

namespace panomap {
namespace {

// A .tif painting is composed in float and written with 16 bits a channel, unless a colour
// transfer (which maps 8-bit layers) recolours it.
bool paints_16_bit(const RenderRequest& rq) {
  return is_tiff(rq.output) && rq.color_target.empty() && rq.config.transfer_target.empty();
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

std::vector<NamedPath> inputs_of(const RenderRequest& rq) {
  std::vector<NamedPath> in;
  for (const auto& d : rq.dem) in.push_back({"the input DEM", d});
  for (const auto& l : rq.landcover) in.push_back({"the --landcover file", l});
  in.push_back({"the --tree-cover raster", rq.tree_cover});
  in.push_back({"the --imagery file", rq.imagery});
  in.push_back({"the --color-target image", rq.color_target});
  for (const auto& l : rq.labels)
    if (l != "auto") in.push_back({"the --labels file", l});
  return in;
}

// Every output can be written, before the expensive work starts, and none is an input.
void check_outputs(const RenderRequest& rq) {
  if (!rq.output.empty()) check_output_path(rq.output);
  if (!rq.layers_dir.empty() && !is_dir(rq.layers_dir))
    throw InputError("--layers " + rq.layers_dir + ": folder does not exist");
  if (!rq.stats_path.empty()) check_output_path(rq.stats_path);
  std::vector<NamedPath> out{{"-o", rq.output}, {"--stats", rq.stats_path}};
  if (!rq.layers_dir.empty())
    for (const std::string& n : layer_file_names())
      out.push_back({"--layers", (std::filesystem::path(rq.layers_dir) / n).string()});
  Run::check_clashes(inputs_of(rq), out);
  // A TIFF, a PDF and the layers are written through OpenImageIO's module: opened now, so that
  // an install without it fails before the painting, not after it.
  if (is_tiff(rq.output) || is_pdf(rq.output) || !rq.layers_dir.empty()) oiio::api();
}

// The memory guard for a picture painted whole or in the grid's tiles.
void guard(const Run& run, const RenderRequest& rq, const OutputConfig& c, int64_t cells,
           const TileGrid* grid) {
  if (grid) {
    const PixelWindow w = grid->window(0);
    run.guard_memory(estimate_memory(cells, w.width, w.height), "--tile-size (or --dem-max)");
  } else {
    run.guard_memory(estimate_memory(cells, c.width, c.height, paints_16_bit(rq)),
                     untileable(rq).empty() ? "--size or --dem-max, or paint in tiles with "
                                              "--tile-size 2048"
                                            : "--size or --dem-max");
  }
}

// The view of a prepared scene. `ao` keeps the AO of each DEM vertex (it depends on the vertex
// and the seed only): the pre-pass's serves the picture, and a tile's serves its neighbours'
// halos, so no vertex is shaded twice.
ViewScene view_of(const Prepared& s, const Brushes& brushes, AmbientCache& ao) {
  return {s.scene.get(),  s.surface,
          s.camera,       s.light.light,
          s.frame_filled, std::sqrt(s.terrain.dx * s.terrain.dy),
          brushes,        &ao};
}

// The report of a tiled render or a plan: the view and the tiles.
Json tiles_report(const Prepared& s, const OutputConfig& c, const TileGrid& grid) {
  Json j = view_report(s.terrain, s.camera, s.light.light, s.light.shade_fraction);
  j["image"] = {{"width", c.width}, {"height", c.height}};
  j["tile_size"] = grid.tile_size;
  j["tile_halo"] = grid.halo;
  Json tiles = Json::array();
  for (const PixelWindow& t : grid.tiles) tiles.push_back({t.x0, t.y0, t.x1(), t.y1()});
  j["tiles"] = std::move(tiles);
  return j;
}

// The names, placed on the whole picture (their anchors need the scene's rays).
LabelResult names_of(const Prepared& s, const OutputConfig& c, std::vector<LabelAnchor>& anchors) {
  anchors = label_anchors(s.features, s.surface, *s.scene, s.camera, c.labels.anchors);
  return place_names(s.features, anchors, c.labels, c.width, c.height, px_per_pt(c.width));
}

// What the tiles share (issue 18): the pre-pass, and the names placed on the whole picture.
PrePass shared_pass(const RenderRequest& rq, const Prepared& s, const ViewScene& view,
                    const OutputConfig& c, Json& j, Progress& progress) {
  std::vector<LabelAnchor> anchors;
  LabelResult names = names_of(s, c, anchors);
  if (!rq.labels.empty()) j["labels"] = label_report(s.features, anchors, names);
  return pre_pass(view, rq.config, std::move(names.records), progress);
}

// The picture tile by tile (issue 18): the same window painting on each tile's window, with
// the pre-pass that a picture painted whole takes too.
Report render_tiled(const RenderRequest& rq, Run& run, const Prepared& s, const OutputConfig& c,
                    const TileGrid& grid) {
  Json j = tiles_report(s, c, grid);
  const Brushes brushes = load_style_brushes(c);
  AmbientCache ao;
  const ViewScene view = view_of(s, brushes, ao);
  const PrePass pre = shared_pass(rq, s, view, c, j, run.progress());
  j["palettes"] = palette_report(c.base.colors, s.terrain.imagery, c.base.imagery_strength,
                                 pre.stats.shade_share);
  add_tally_reports(j, render_tiles(view, grid, pre, c, rq.output, rq.dpi, run.progress()));
  return {run.finish(std::move(j), c.seed, rq.stats_path), {}};
}

WindowRequest whole_picture(const RenderRequest& rq, const OutputConfig& c,
                            const std::optional<PrePass>& pre, SeedWinners& winners) {
  WindowRequest w;
  w.window = {0, 0, c.width, c.height};
  // Seeds on the surface, as a fly-through paints them (issue 19).
  w.placement = rq.coherent ? StrokePlacement::seeded : StrokePlacement::image_space;
  w.winners = &winners;
  w.exact16 = paints_16_bit(rq);
  if (pre) {
    w.stats = &pre->stats;
    w.shared = &*pre;
  }
  return w;
}

// The picture painted whole. Wider than the pre-pass, it takes the pre-pass's statistics, as
// its tiles would (issue 43), so tiling never changes a pixel.
Report render_whole(const RenderRequest& rq, Run& run, Prepared& s, const OutputConfig& c) {
  Progress& progress = run.progress();
  const bool layers = !rq.layers_dir.empty();
  const Brushes brushes = load_style_brushes(c);
  AmbientCache ao;
  ViewScene view = view_of(s, brushes, ao);
  std::vector<LabelAnchor> anchors;
  const LabelResult names = names_of(s, c, anchors);
  std::optional<PrePass> pre;
  if (needs_pre_pass(c.width)) pre = pre_pass(view, rq.config, {}, progress);
  WindowBuffers b = window_buffers(view, {0, 0, c.width, c.height}, c, layers, progress);
  s.scene.reset();  // free the BVH before the stroke stages
  view.scene = nullptr;
  SeedWinners first;
  WindowRequest wr = whole_picture(rq, c, pre, first);
  if (!s.features.empty()) wr.names = &names.records;
  PaintedWindow p = paint_window(view, std::move(b), wr, c, progress);
  if (layers) {
    write_gbuffer_layers(rq.layers_dir, p.g, p.g.take_normal(), p.classes, p.tones.tone, p.depth01);
    write_landcover_grid(rq.layers_dir, s.terrain);
    progress.stage("gbuffer_layers");  // its own line, not the next stage's
  }
  // Forest evenness against jitter (Fig. 15) is a figure for the report only.
  if (!rq.stats_path.empty()) {
    p.st.forest = forest_stats(p.st.seeds, p.g, p.classes, s.camera.focal_px, c.seed);
    progress.stage("forest_stats");
  }
  const std::string target = !rq.color_target.empty() ? rq.color_target : c.transfer_target;
  if (!target.empty()) {
    transfer_colors(p.paint.in_order(), target, c.transfer_space);
    progress.stage("color_transfer");
  }
  const Image<uint8_t> water_mask =
      is_vector(rq.output) ? class_mask(p.g.flags, p.classes, Class::water) : Image<uint8_t>();
  write_paintings(rq, p.paint, std::move(p.exact), p.st, brushes, names, water_mask, c, progress);
  Json j = view_report(s.terrain, s.camera, s.light.light, shade_fraction(p.g.flags));
  j["image"] = {{"width", c.width}, {"height", c.height}};
  j["tones"] = tone_report(p.tones.stats);
  j["palettes"] = palette_report(c.base.colors, s.terrain.imagery, c.base.imagery_strength,
                                 p.stats.shade_share, image_colours_in_view(p.g, p.classes));
  add_stroke_reports(j, p.st);
  if (!rq.labels.empty()) j["labels"] = label_report(s.features, anchors, names);
  return {run.finish(std::move(j), c.seed, rq.stats_path), {}};
}

}  // namespace

Report terrain_info(const RenderRequest& rq) {
  Progress progress(true);
  Prepared s = prepare(rq, progress);
  const Json j = view_report(s.terrain, s.camera, s.light.light, s.light.shade_fraction);
  return {j.dump(), info_text(s.terrain, s.camera, s.light.light, s.light.shade_fraction)};
}

Report render_painting(const RenderRequest& rq) {
  Run run(rq.threads, rq.quiet, rq.max_memory_gb);
  if (rq.observer) run.progress().observe(rq.observer);
  check_outputs(rq);
  const OutputConfig c = at_output_size(rq.config);  // pixel keys converted once (notes A11)
  const int tile = Run::tile_size(c.width, c.height, rq.tile_size, untileable(rq));
  std::optional<TileGrid> grid;
  if (tile > 0)
    grid = tile_grid(c.width, c.height, tile, halo_px(c), fall_line_options(c).block_px);
  guard(run, rq, c, 0, grid ? &*grid : nullptr);  // before anything is read
  Prepared s = prepare(rq, run.progress());
  guard(run, rq, c, int64_t(s.terrain.height.size()), grid ? &*grid : nullptr);
  return grid ? render_tiled(rq, run, s, c, *grid) : render_whole(rq, run, s, c);
}

Report write_plan(const RenderRequest& request, const std::vector<std::string>& args,
                  const std::string& plan_path) {
  Run run(request.threads, request.quiet, request.max_memory_gb);
  RenderRequest rq = request;
  rq.output = plan_path + ".png";  // what the tiles can write
  if (const std::string why = untileable(rq); !why.empty()) throw InputError("plan: " + why);
  rq.output = plan_path;  // checked as an output, never an input
  check_outputs(rq);
  const OutputConfig c = at_output_size(rq.config);
  const TileGrid grid =
      tile_grid(c.width, c.height, rq.tile_size > 0 ? rq.tile_size : kAutoTileSize, halo_px(c),
                fall_line_options(c).block_px);
  Prepared s = prepare(rq, run.progress());
  guard(run, rq, c, int64_t(s.terrain.height.size()), &grid);
  Json j = tiles_report(s, c, grid);
  const Brushes brushes = load_style_brushes(c);
  Plan plan;
  AmbientCache ao;
  plan.shared = shared_pass(rq, s, view_of(s, brushes, ao), c, j, run.progress());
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
  run.progress().stage("write");
  return {run.finish(std::move(j), c.seed, rq.stats_path), {}};
}

Report render_plan_tile(const RenderRequest& request, const Plan& plan, size_t k) {
  Run run(request.threads, request.quiet, request.max_memory_gb);
  if (k >= plan.grid.tiles.size())
    throw InputError(
        fmt::format("--tile {}: the plan has tiles 0 to {}", k, plan.grid.tiles.size() - 1));
  if (plan.commit != PANOMAP_GIT_COMMIT)
    spdlog::warn("the plan was written by panomap commit {}, this is {}: tiles may not match",
                 plan.commit, PANOMAP_GIT_COMMIT);
  RenderRequest rq = request;
  check_outputs(rq);
  rq.config.heading_deg = plan.camera.heading_deg;  // the plan's surface
  const OutputConfig c = at_output_size(rq.config);
  Prepared s = prepare_view(rq, plan.camera, plan.light, plan.frame_filled, run.progress());
  guard(run, rq, c, int64_t(s.terrain.height.size()), &plan.grid);
  const Brushes brushes = load_style_brushes(c);
  AmbientCache ao;
  const TilePainting p =
      paint_tile(view_of(s, brushes, ao), plan.shared, plan.grid, k, c, run.progress());
  release_kept_blocks();  // before the writer's buffers, as render_tiles does
  write_tile(rq.output, p.pixels, plan.grid.tiles[k]);
  run.progress().stage("write");
  Json j = tiles_report(s, c, plan.grid);
  j["tile"] = k;
  add_tally_reports(j, p.tally);  // of this tile's own pixels
  return {run.finish(std::move(j), c.seed, rq.stats_path), {}};
}

Report assemble_poster(const Plan& plan, const std::string& tiles_dir, const std::string& output,
                       double dpi) {
  assemble(plan, tiles_dir, output, dpi);
  return {};
}

}  // namespace panomap
