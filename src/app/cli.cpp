#include "app/cli.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <fmt/format.h>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <string_view>

#include "app/animate.h"
#include "app/flags.h"
#include "app/footprint.h"
#include "app/pipeline.h"
#include "app/plan.h"
#include "app/serve.h"
#include "compose/color_transfer.h"
#include "git_commit.h"
#include "io/image_io.h"

namespace panomap {
namespace {

std::array<double, 4> parse_crop(const std::string& s) {
  std::array<double, 4> v{};
  char extra = 0;
  if (std::sscanf(s.c_str(), "%lf,%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &v[3], &extra) != 4 ||
      !(v[2] > v[0]) || !(v[3] > v[1]))
    throw InputError("--crop " + s + ": expected MINX,MINY,MAXX,MAXY with MAX > MIN");
  return v;
}

struct Flags {
  std::vector<std::string> dem;
  std::vector<std::string> landcover;
  std::string tree_cover, imagery, style = "berann", scene, size, crop, crop_crs = "lonlat", output,
                                   layers, stats, color_target, labels_lang, svg_trees = "vector";
  std::vector<std::string> sets, labels;
  // Numbers are kept as text and parsed strictly (whole, finite, in range, no overflow).
  std::string seed, threads, dem_max, pixel_size, max_memory, nodata, print, dpi, tile_size,
      png_level;
  bool quiet = false, preview = false, coherent = false, progress = false;
  std::string plan, tile;  // render --plan PLAN --tile K
};

void add_common(CLI::App* cmd, Flags& f, bool dem_required = true) {
  CLI::Option* dem = cmd->add_option("DEM", f.dem,
                                     "elevation raster (GeoTIFF, .dem, .hgt, .asc, ...); several "
                                     "tiles are mosaicked");
  if (dem_required) dem->required();
  cmd->add_option("--landcover", f.landcover,
                  "land cover: a raster (NLCD codes by default) or vector polygons "
                  "(OpenStreetMap, glacier outlines, a class field); repeatable, later ones "
                  "override earlier ones");
  cmd->add_option("--tree-cover", f.tree_cover,
                  "canopy-cover raster in percent (e.g. NLCD Tree Canopy Cover): scales the "
                  "trees' density cell by cell");
  cmd->add_option("--imagery", f.imagery,
                  "a satellite or aerial image of the same ground (any CRS; RGB, or bands by "
                  "imagery.bands): each class's palette leans to its local colour");
  cmd->add_option("--style", f.style, "berann, niehues or a style .toml");
  cmd->add_option("--scene", f.scene, "scene .toml (camera, light, terrain, ...)");
  cmd->add_option("--set", f.sets, "override any key: section.key=value");
  cmd->add_option("--size", f.size, "output size WIDTHxHEIGHT");
  cmd->add_option("--pixel-size", f.pixel_size,
                  "cell size in metres for a raster with no georeference");
  cmd->add_option("--crop", f.crop, "MINX,MINY,MAXX,MAXY window of the DEM");
  cmd->add_option("--crop-crs", f.crop_crs, "lonlat (default) or native: the CRS of --crop");
  cmd->add_option("--dem-max", f.dem_max, "downsample the DEM so its longer side is at most N");
  cmd->add_option("--threads", f.threads, "threads (default: all cores)");
  cmd->add_option("--nodata", f.nodata,
                  "the DEM's nodata value, where the file declares none or the wrong one");
  cmd->add_flag("--quiet", f.quiet, "no progress output");
  cmd->add_flag("--progress", f.progress,
                "print 'panomap: progress FRACTION STAGE' lines on stderr (for the QGIS plugin)");
}

RenderRequest make_request(const Flags& f, bool for_render) {
  RenderRequest rq;
  rq.dem = f.dem;
  rq.landcover = f.landcover;
  rq.tree_cover = f.tree_cover;
  rq.imagery = f.imagery;
  rq.dem_options.min_side = 16;
  Config c;
  apply_file(c, resolve_style(f.style));
  if (!f.scene.empty()) apply_file(c, f.scene);
  for (const auto& s : f.sets) apply_set(c, s);
  if (f.preview) {
    c.width = 1280;
    c.height = 720;
    rq.dem_options.dem_max = 1000;  // about the picture's own resolution
  }
  if (!f.size.empty()) parse_size(f.size, c);
  // --print sets the size from paper at --dpi (300 unless given); --dpi alone only tags it.
  const double dpi = f.dpi.empty() ? 0 : positive_flag("--dpi", f.dpi, 10000, "dots per inch");
  if (!f.print.empty()) {
    if (!f.size.empty())
      throw InputError("--print " + f.print + ": give --print or --size, not both");
    parse_print(f.print, dpi > 0 ? dpi : 300, c);
  }
  rq.dpi = !f.print.empty() && dpi == 0 ? 300 : dpi;
  if (!f.png_level.empty()) rq.png_level = whole_flag("--png-level", f.png_level, 1, 12);
  if (!f.seed.empty()) {
    const auto seed = whole<uint64_t>(f.seed, 0, std::numeric_limits<uint64_t>::max());
    if (!seed)
      throw InputError("--seed " + f.seed + ": expected a whole number from 0 to " +
                       std::to_string(std::numeric_limits<uint64_t>::max()));
    c.seed = *seed;
  }
  rq.config = c;
  if (!f.pixel_size.empty())
    rq.dem_options.pixel_size_m = positive_flag("--pixel-size", f.pixel_size, 1e6, "metres");
  if (!f.nodata.empty()) {
    // NaN is a nodata value like any other; a number must be finite.
    const bool nan = f.nodata == "nan" || f.nodata == "NaN";
    const auto v = nan ? std::optional<double>(std::numeric_limits<double>::quiet_NaN())
                       : real(f.nodata, -std::numeric_limits<double>::max(),
                              std::numeric_limits<double>::max());
    if (!v) throw InputError("--nodata " + f.nodata + ": expected a number (or nan)");
    rq.dem_options.nodata = *v;
  }
  if (!f.crop.empty()) {
    rq.dem_options.crop = parse_crop(f.crop);
    if (f.crop_crs != "lonlat" && f.crop_crs != "native")
      throw InputError("--crop-crs " + f.crop_crs + ": expected lonlat or native");
    rq.dem_options.crop_lonlat = f.crop_crs == "lonlat";
  }
  if (!f.dem_max.empty())
    rq.dem_options.dem_max = whole_flag("--dem-max", f.dem_max, 16, 1'000'000);
  // 0 is all cores; more than 1024 threads is a typo, not a machine.
  if (!f.threads.empty()) rq.threads = whole_flag("--threads", f.threads, 0, 1024);
  rq.quiet = f.quiet;
  rq.coherent = f.coherent;
  if (f.progress)
    rq.observer = [](const std::string& stage, double done) {
      std::fprintf(stderr, "panomap: progress %.3f %s\n", done, stage.c_str());
      std::fflush(stderr);
    };
  if (for_render) {
    rq.output = f.output;
    rq.layers_dir = f.layers;
    rq.stats_path = f.stats;
    rq.color_target = f.color_target;
    rq.labels = f.labels;
    if (f.svg_trees != "vector" && f.svg_trees != "raster")
      throw InputError("--svg-trees " + f.svg_trees + ": expected vector or raster");
    rq.svg_trees_raster = f.svg_trees == "raster";
    rq.labels_lang = f.labels_lang;
    if (!f.labels_lang.empty() && f.labels.empty())
      throw InputError("--labels-lang " + f.labels_lang + ": give --labels FILE too");
    if (!f.max_memory.empty())
      rq.max_memory_gb = positive_flag("--max-memory", f.max_memory, 1e6, "GB");
    if (!f.tile_size.empty()) rq.tile_size = whole_flag("--tile-size", f.tile_size, 64, 65536);
  }
  return rq;
}

// `panomap render` and its options (`plan` takes the same).
CLI::App* add_render(CLI::App& app, Flags& f, const char* name = "render",
                     const char* what = "paint a panorama map") {
  CLI::App* render = app.add_subcommand(name, what);
  const bool plan = std::string(name) == "plan";
  add_common(render, f, plan);
  if (!plan) {
    render->add_option("--plan", f.plan, "paint one tile of a plan (panomap plan): --tile K");
    render->add_option("--tile", f.tile, "the tile of --plan to paint, 0 to N-1");
  }
  render->add_option("-o,--output", f.output,
                     "output painting (.png 8-bit, .tif 16-bit, .svg or .pdf layered vector)");
  render->add_option("--seed", f.seed, "seed of every random choice");
  render->add_option("--layers", f.layers, "folder for the layer files and G-buffer channels");
  render->add_option("--labels", f.labels,
                     "names to paint: a vector file (GeoJSON, GeoPackage, shapefile, KML, CSV "
                     "with lon/lat), or auto for the DEM's prominent summits; repeatable");
  render->add_option("--svg-trees", f.svg_trees,
                     "trees in an SVG: vector (a symbol per brush, default) or raster (one image)");
  render->add_option("--labels-lang", f.labels_lang,
                     "language of the names: prefer the name:LANG field (e.g. en, de)");
  render->add_option("--stats", f.stats, "write a JSON report (docs/stats.schema.json)");
  render->add_option("--color-target", f.color_target,
                     "painting whose colours to transfer (Reinhard)");
  render->add_option("--max-memory", f.max_memory,
                     "refuse a render that would need more than this many GB (default: what is "
                     "available); never changes the picture");
  render->add_option("--tile-size", f.tile_size,
                     "paint in tiles of N pixels (default: tiles of 4096 for a picture of more "
                     "than 64 Mpx); .png or .tif");
  render->add_flag("--preview", f.preview, "a quick 1280x720 painting of the same scene");
  if (!plan)
    render->add_flag("--coherent", f.coherent,
                     "trees and strokes from seeds on the terrain, as animate paints them");
  render->add_option(
      "--print", f.print,
      "paper size WIDTHxHEIGHT in cm, mm or in (e.g. 50x35cm): sets --size at --dpi");
  render->add_option("--dpi", f.dpi,
                     "print resolution (default 300 with --print), written into the file");
  render->add_option("--png-level", f.png_level,
                     "PNG compression: 1 (fastest, the default) to 12 (smallest file)");
  return render;
}

// `panomap transfer SOURCE TARGET -o OUT --space lab|rgb`.
void run_transfer(const std::string& src, const std::string& tgt, const std::string& out,
                  const std::string& space) {
  if (space != "lab" && space != "rgb")
    throw InputError("--space " + space + ": expected lab or rgb");
  check_output_path(out);
  Image<Rgba8> s = read_rgba(src), t = read_rgba(tgt);
  write_rgba(out, color_transfer(s, t, space == "lab" ? TransferSpace::lab : TransferSpace::rgb),
             false);
}

// The render options of `plan` as given, for the tiles to replay: every argument after the
// subcommand but -o and --stats (the plan's own files).
std::vector<std::string> plan_args(int argc, char** argv) {
  std::vector<std::string> out;
  int i = 1;
  while (i < argc && std::string(argv[i]) != "plan") ++i;
  for (++i; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-o" || a == "--output" || a == "--stats") {
      ++i;
      continue;
    }
    if (a.rfind("--output=", 0) == 0 || a.rfind("--stats=", 0) == 0 ||
        (a.rfind("-o", 0) == 0 && a.size() > 2 && a[2] != '-'))
      continue;
    out.push_back(a);
  }
  return out;
}

std::string absolute(const std::string& path) {
  return path.empty() ? path : std::filesystem::absolute(path).string();
}

// `render --plan PLAN --tile K`: the request is the plan's own options, replayed in the folder
// the plan was written in; only -o, --stats, --threads and --quiet are the tile's.
void run_plan_tile(const Flags& f) {
  if (f.tile.empty()) throw InputError("--plan " + f.plan + ": give --tile K too");
  if (!f.dem.empty())
    throw InputError("--plan " + f.plan +
                     ": the DEM and every option come from the plan; give "
                     "only --tile, -o, --stats, --threads and --quiet");
  const Plan plan = read_plan(f.plan);
  const size_t k = size_t(whole_flag("--tile", f.tile, 0, 1 << 30));
  const std::string plan_dir = std::filesystem::absolute(f.plan).parent_path().string();
  const std::string output = f.output.empty() ? tile_file(plan_dir, k) : absolute(f.output);
  const std::string stats = absolute(f.stats);
  std::error_code ec;
  if (std::filesystem::is_directory(plan.cwd, ec)) std::filesystem::current_path(plan.cwd);
  CLI::App app;
  Flags pf;
  add_render(app, pf, "plan");
  std::vector<std::string> args{"plan"};
  args.insert(args.end(), plan.args.begin(), plan.args.end());
  std::reverse(args.begin(), args.end());  // CLI11 takes them last first
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    throw InputError(fmt::format("--plan {}: its options do not parse ({})", f.plan, e.what()));
  }
  RenderRequest rq = make_request(pf, true);
  rq.output = output;
  rq.stats_path = stats;
  rq.quiet = f.quiet;
  rq.threads = f.threads.empty() ? 0 : whole_flag("--threads", f.threads, 0, 1024);
  render_plan_tile(rq, plan, k);
}

// Every subcommand and the values its options fill.
struct Commands {
  Flags f;
  CLI::App *render = nullptr, *plan = nullptr, *assemble = nullptr, *animate = nullptr,
           *info = nullptr, *transfer = nullptr, *keys = nullptr, *serve = nullptr,
           *footprint = nullptr;
  std::string tiles_dir;
  AnimateRequest anim;
  std::string src, tgt, out, space = "lab";
  bool markdown = false, json = false;
  std::string host = "127.0.0.1", port = "8080";
};

void add_footprint(CLI::App& app, Commands& c) {
  c.footprint = app.add_subcommand(
      "footprint", "the camera and the ground the view sees, as a GeoPackage in the DEM's CRS");
  add_common(c.footprint, c.f);
  c.footprint
      ->add_option("-o,--output", c.f.output, "GeoPackage with layers camera, target and footprint")
      ->required();
}

void add_serve(CLI::App& app, Commands& c) {
  c.serve = app.add_subcommand(
      "serve", "choose the view in a browser, with a painted preview (http://127.0.0.1:8080/)");
  add_common(c.serve, c.f);
  c.serve->add_option("--labels", c.f.labels,
                      "names to paint: a vector file, or auto for the DEM's summits; repeatable");
  c.serve->add_option("--labels-lang", c.f.labels_lang, "prefer the name:LANG field");
  c.serve->add_option("--seed", c.f.seed, "seed of every random choice");
  c.serve->add_option("--host", c.host,
                      "address to listen on (default 127.0.0.1: this machine only)");
  c.serve->add_option("--port", c.port, "port to listen on (default 8080; 0: any free port)");
}

void add_assemble(CLI::App& app, Commands& c) {
  c.assemble =
      app.add_subcommand("assemble", "join a plan's tiles into the poster (.tif COG or .png)");
  c.assemble->add_option("PLAN", c.f.plan, "the plan (panomap plan)")->required();
  c.assemble->add_option("-o,--output", c.f.output, "poster .tif or .png")->required();
  c.assemble->add_option("--tiles", c.tiles_dir, "folder of tile_K.tif (default: the plan's)");
  c.assemble->add_option("--dpi", c.f.dpi,
                         "print resolution written into the file (default: the plan's)");
}

void add_animate(CLI::App& app, Commands& c) {
  c.animate = app.add_subcommand(
      "animate", "a fly-through along a camera path: frames whose strokes stay on the terrain");
  add_common(c.animate, c.f);
  c.animate->add_option("--path", c.anim.path, "camera path .toml: fps, [[keyframe]] tables")
      ->required();
  c.animate->add_option("-o,--output", c.f.output, "folder for frame_0000.png, ...")->required();
  c.animate->add_option("--video", c.anim.video, "also encode the frames to this .mp4 (ffmpeg)");
  c.animate->add_option("--seed", c.f.seed, "seed of every random choice");
  c.animate->add_option("--stats", c.f.stats,
                        "write a JSON report: frames with their flicker, flicker_mean");
  c.animate->add_flag("--image-space", c.anim.image_space,
                      "paint each frame as a still (strokes placed in the image), to compare");
}

void add_commands(CLI::App& app, Commands& c) {
  c.render = add_render(app, c.f);
  c.plan = add_render(app, c.f, "plan",
                      "write a poster's shared pre-pass and tiles to -o PLAN.json, for "
                      "render --plan on any machine");
  add_assemble(app, c);
  add_animate(app, c);
  c.info = app.add_subcommand("info", "describe a DEM and the view render would choose");
  add_common(c.info, c.f);
  c.transfer = app.add_subcommand("transfer", "colour transfer (Reinhard et al. 2001)");
  c.transfer->add_option("SOURCE", c.src, "image to recolour")->required();
  c.transfer->add_option("TARGET", c.tgt, "image whose colour statistics to take")->required();
  c.transfer->add_option("-o,--output", c.out, "output image")->required();
  c.transfer->add_option("--space", c.space, "lab (Reinhard) or rgb (the paper)");
  c.keys = app.add_subcommand("keys", "list every scene and style key");
  c.keys->add_flag("--markdown", c.markdown, "as the docs/scene.md table");
  c.keys->add_flag("--json", c.json, "as JSON: key, type, unit, default, section, meaning");
  add_serve(app, c);
  add_footprint(app, c);
}

// What serve and footprint start from: render's inputs, and the style, scene and --set apart
// (a view's own keys go over them).
ServeInputs serve_inputs(const Flags& f) {
  ServeInputs in;
  in.request = make_request(f, false);
  in.request.labels = f.labels;
  in.request.labels_lang = f.labels_lang;
  in.style = f.style;
  in.scene = f.scene;
  in.sets = f.sets;
  if (!f.seed.empty()) in.seed = in.request.config.seed;
  return in;
}

// The subcommand given, run; throws InputError on bad input.
void dispatch(Commands& c, int argc, char** argv) {
  Flags& f = c.f;
  if (*c.render && !f.plan.empty()) {
    run_plan_tile(f);
  } else if (*c.render) {
    if (f.dem.empty()) throw InputError("render: give a DEM (or --plan PLAN --tile K)");
    if (f.output.empty() && f.layers.empty() && f.stats.empty()) f.output = "panomap.png";
    render_painting(make_request(f, true));
  } else if (*c.plan) {
    if (f.output.empty()) throw InputError("plan: give -o PLAN.json");
    Flags pf = f;
    pf.output.clear();
    write_plan(make_request(pf, true), plan_args(argc, argv), f.output);
  } else if (*c.assemble) {
    const Plan p = read_plan(f.plan);
    const double dpi =
        f.dpi.empty() ? p.dpi : positive_flag("--dpi", f.dpi, 10000, "dots per inch");
    assemble_poster(p,
                    c.tiles_dir.empty() ? std::filesystem::absolute(f.plan).parent_path().string()
                                        : c.tiles_dir,
                    f.output, dpi);
  } else if (*c.animate) {
    if (f.size.empty()) f.size = "1280x720";
    Flags af = f;
    af.output.clear();
    c.anim.render = make_request(af, true);
    c.anim.frames_dir = f.output;
    animate(c.anim);
  } else if (*c.info) {
    std::fputs(terrain_info(make_request(f, false)).text.c_str(), stdout);
  } else if (*c.transfer) {
    run_transfer(c.src, c.tgt, c.out, c.space);
  } else if (*c.footprint) {
    ServeInputs in = serve_inputs(f);
    write_footprint(in, in.request.config.width, in.request.config.height, f.output);
  } else if (*c.serve) {
    ServeOptions o;
    o.inputs = serve_inputs(f);
    o.host = c.host;
    o.port = whole_flag("--port", c.port, 0, 65535);
    o.quiet = f.quiet;
    serve(o);
  } else if (*c.keys) {
    if (c.json)
      std::puts(keys_json().c_str());
    else if (c.markdown)
      std::fputs(scene_markdown().c_str(), stdout);
    else
      for (const KeyDoc& k : documented_keys())
        std::printf("%s = %s  # %s\n", k.key.c_str(), k.default_value.c_str(), k.meaning.c_str());
  }
}

}  // namespace

int run_cli(int argc, char** argv) {
  auto logger = spdlog::stderr_color_mt("panomap");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("panomap: %v");
  CLI::App app{"panomap: panorama maps painted from GIS data (Bratkova, Shirley, Thompson)"};
  app.set_version_flag("--version", std::string("panomap ") + PANOMAP_VERSION + " (commit " +
                                        PANOMAP_GIT_COMMIT + ")");
  app.require_subcommand(1);
  Commands c;
  add_commands(app, c);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string msg = e.what();
    for (auto& ch : msg)
      if (ch == '\n') ch = ' ';
    std::fprintf(stderr, "panomap: error: %s (see panomap --help)\n", msg.c_str());
    return 2;
  }
  try {
    if (c.f.quiet) spdlog::set_level(spdlog::level::warn);
    dispatch(c, argc, argv);
    return 0;
  } catch (const InputError& e) {
    std::fprintf(stderr, "panomap: error: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "panomap: error: out of memory; lower --size or --dem-max\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "panomap: %s\n", e.what());
    return 1;
  }
}

}  // namespace panomap
