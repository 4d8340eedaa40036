// Print-size posters in bounded memory (issue 18): the picture is painted tile by tile. Each
// tile is painted from its window, the tile grown by a halo wide enough that every stage that
// looks at neighbours (class smoothing, fall lines to their cap and the stroke width, tree
// occupancy, tone blends, silhouettes) sees the same input on both sides of a seam. What
// depends on the whole picture (PictureStats, the water strokes, the names) is computed once,
// before the tiles, from the pre-pass (app/window.h), as for a picture painted whole.
#pragma once
#include <string>
#include <vector>

#include "app/config.h"
#include "app/paint.h"
#include "app/tally.h"
#include "app/window.h"
#include "core/image.h"
#include "io/progress.h"
#include "io/report.h"
#include "labels/text.h"
#include "render/scene.h"
#include "view/camera.h"
#include "view/light.h"

namespace panomap {

struct TileGrid {
  int width = 0, height = 0;  // the picture
  int tile_size = 0, halo = 0, block = 1;
  std::vector<PixelWindow> tiles;  // the tiles' own pixels, row by row; they cover the picture
  // Tile k grown by the halo, clipped to the picture.
  PixelWindow window(size_t k) const;
};

// Tiles of tile_size (rounded up to whole blocks of the fall lines' grid) and a halo of whole
// blocks at least halo_px wide, so that a window is made of whole blocks.
TileGrid tile_grid(int width, int height, int tile_size, int halo_px, int block_px);

// The halo a picture's stages need, in pixels, from its keys at output size.
int halo_px(const Config& c);

// How a tiled picture differs from the untiled one: the mean absolute difference (over RGB,
// DN) within `band` pixels of a seam between tiles, and elsewhere (issue 18: seams cannot be
// seen when the first is at most 1.5 times the second).
struct SeamDifference {
  double near_seams = 0, elsewhere = 0;
  int64_t near_pixels = 0, other_pixels = 0;
};
SeamDifference seam_difference(const Image<Rgba8>& tiled, const Image<Rgba8>& untiled,
                               const TileGrid& grid, int band = 16);

// Tile k of the grid: its window painted as the untiled pipeline paints a picture, with the
// shared pass; the composite of the tile's own pixels, and their tally.
struct TilePainting {
  Image<Rgba8> pixels;
  PaintingTally tally;
};
TilePainting paint_tile(const ViewScene& view, const PrePass& pre, const TileGrid& grid, size_t k,
                        const OutputConfig& c, Progress& progress);

// Paints the picture tile by tile into `output` (.png or .tif), one window in memory at a
// time. `c` is the configuration at output size. Returns the tiles' tallies added up.
PaintingTally render_tiles(const ViewScene& view, const TileGrid& grid, const PrePass& pre,
                           const OutputConfig& c, const std::string& output, double dpi,
                           Progress& progress);

}  // namespace panomap
