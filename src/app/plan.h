// Across machines (issue 18): a plan is the shared pre-pass and the list of tiles, as JSON.
// Any machine paints any tile from it with no communication (`render --plan P --tile K`), and
// `assemble` joins the tiles through a GDAL VRT into the poster.
#pragma once
#include <string>
#include <vector>

#include "app/tiles.h"

namespace panomap {

struct Plan {
  // The render options as given to `plan` (DEM and every flag but -o and --stats), and the
  // folder they were given in: a tile re-reads the inputs exactly as the plan did.
  std::string cwd;
  std::vector<std::string> args;
  std::string commit;  // the panomap that wrote it: tiles must come from the same one
  Camera camera;
  Light light;
  double shade_fraction = 0;
  bool frame_filled = false;
  double dpi = 0;  // --print / --dpi: written into the poster
  PrePass shared;
  TileGrid grid;
};

std::string plan_json(const Plan& plan);
// InputError naming the file and what is wrong for anything that is not a readable plan.
Plan read_plan(const std::string& path);

// The file a tile is written to by default, and found by `assemble`: DIR/tile_K.tif.
std::string tile_file(const std::string& dir, size_t k);
// The tile's picture window, written into its GeoTIFF (PANOMAP_TILE = "x0 y0 x1 y1").
void write_tile(const std::string& path, const Image<Rgba8>& pixels, PixelWindow tile);
// The poster from the plan's tiles in `dir` (each checked against the plan): a COG (.tif) or a
// PNG, through a VRT, never holding the picture in memory.
void assemble(const Plan& plan, const std::string& dir, const std::string& output, double dpi);

}  // namespace panomap
