// The whole painting as one call: what `panomap render` and `panomap info` run. The CLI only
// fills a RenderRequest; tests and benchmarks call the same functions.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "app/config.h"
#include "io/png.h"
#include "io/progress.h"

namespace panomap {

struct RenderRequest {
  std::vector<std::string> dem;        // one raster, or tiles to mosaic
  std::vector<std::string> landcover;  // --landcover, in order: later ones override earlier
  std::string tree_cover;              // --tree-cover: a canopy-cover raster in percent
  std::string imagery;                 // --imagery: an image of the ground, for its colours
  Config config;                       // with the style applied (make_request, default_config())
  DemOptions dem_options;
  std::string output;                // .png or .tif; empty = none
  std::string layers_dir;            // --layers
  std::string stats_path;            // --stats
  std::string color_target;          // --color-target (overrides transfer.target)
  std::vector<std::string> labels;   // --labels: names files, or "auto" (the DEM's summits)
  std::string labels_lang;           // --labels-lang: prefer name:<lang>
  bool svg_trees_raster = false;     // --svg-trees raster: the trees as one image in the SVG
  int threads = 0;                   // 0 = all cores
  double max_memory_gb = 0;          // 0 = what the machine has; only ever refuses (issue 43)
  int tile_size = 0;                 // --tile-size: paint in tiles of this size; 0 = only for a
                                     // picture of more than kAutoTilePixels (app/run.h)
  double dpi = 0;                    // --dpi / --print: the painting's resolution, written into it
  int png_level = kDefaultPngLevel;  // --png-level: libdeflate's, 1 fastest .. 12 smallest
  // --coherent: trees and strokes from seeds on the terrain surface, as a fly-through paints
  // them (issue 19), instead of the paper's image-space placement.
  bool coherent = false;
  bool quiet = false;
  Progress::Observer observer;  // told of each stage (panomap serve's render progress)
};

// What `info` prints (text) and `--stats` records (the JSON document, io/report.h).
struct Report {
  std::string json;  // the --stats document
  std::string text;  // the human summary (info)
};

Report render_painting(const RenderRequest& request);
Report terrain_info(const RenderRequest& request);

// Across machines (issue 18). `plan`: the shared pre-pass and the tiles, written to plan_path;
// `args` are the render options as given (replayed by each tile). `render --plan`: tile k of a
// plan into request.output. `assemble`: the plan's tiles (tile_K.tif in tiles_dir) as one
// poster.
struct Plan;
Report write_plan(const RenderRequest& request, const std::vector<std::string>& args,
                  const std::string& plan_path);
Report render_plan_tile(const RenderRequest& request, const Plan& plan, size_t k);
Report assemble_poster(const Plan& plan, const std::string& tiles_dir, const std::string& output,
                       double dpi);

}  // namespace panomap
