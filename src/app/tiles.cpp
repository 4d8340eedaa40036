#include "app/tiles.h"

#include <algorithm>
#include <cmath>

#include "app/paint.h"
#include "compose/composite.h"
#include "core/check.h"
#include "core/image.h"
#include "io/tiled_output.h"

namespace panomap {
// One tile: its window painted as a picture is painted, with the shared pre-pass; the
// composite of its own pixels, and their tally.
TilePainting paint_tile(const ViewScene& v, const PrePass& pre, const TileGrid& grid, size_t k,
                        const OutputConfig& c, Progress& progress) {
  const PixelWindow w = grid.window(k), tile = grid.tiles.at(k);
  WindowRequest rq;
  rq.window = w;
  rq.stats = &pre.stats;
  rq.shared = &pre;
  if (!pre.names.empty()) rq.names = &pre.names;
  PaintedWindow p = paint_window(v, rq, c, progress);
  const PixelWindow own{tile.x0 - w.x0, tile.y0 - w.y0, tile.width, tile.height};
  TilePainting out{Image<Rgba8>(tile.width, tile.height),
                   painting_tally(p, v.camera.focal_px, c.seed, own)};
  const Image<Rgba8> all = compose(p.paint, false);
  for (int y = 0; y < tile.height; ++y)
    for (int x = 0; x < tile.width; ++x) out.pixels(x, y) = all(own.x0 + x, own.y0 + y);
  progress.stage("compose");
  return out;
}

PixelWindow TileGrid::window(size_t k) const {
  const PixelWindow& t = tiles.at(k);
  const int x0 = std::max(0, t.x0 - halo), y0 = std::max(0, t.y0 - halo);
  const int x1 = std::min(width, t.x1() + halo), y1 = std::min(height, t.y1() + halo);
  return {x0, y0, x1 - x0, y1 - y0};
}

TileGrid tile_grid(int width, int height, int tile_size, int halo, int block) {
  PANOMAP_CHECK(width > 0 && height > 0 && tile_size > 0 && block > 0);
  TileGrid g;
  g.width = width;
  g.height = height;
  g.block = block;
  g.tile_size = (tile_size + block - 1) / block * block;
  g.halo = (std::max(0, halo) + block - 1) / block * block;
  for (int y = 0; y < height; y += g.tile_size)
    for (int x = 0; x < width; x += g.tile_size)
      g.tiles.push_back(
          {x, y, std::min(g.tile_size, width - x), std::min(g.tile_size, height - y)});
  return g;
}

SeamDifference seam_difference(const Image<Rgba8>& a, const Image<Rgba8>& b, const TileGrid& grid,
                               int band) {
  PANOMAP_CHECK(a.width() == b.width() && a.height() == b.height());
  // Distance to the nearest seam, per column and per row (seams lie on the tile lines).
  auto seam_distance = [&](int n, int t) {
    std::vector<int> d(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      const int r = i % t;
      const int to_prev = i >= t ? r : n, to_next = (i - r + t) < n ? t - 1 - r : n;
      d[size_t(i)] = std::min(to_prev, to_next);
    }
    return d;
  };
  const std::vector<int> dx = seam_distance(a.width(), grid.tile_size);
  const std::vector<int> dy = seam_distance(a.height(), grid.tile_size);
  SeamDifference s;
  double near = 0, other = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const Rgba8 p = a(x, y), q = b(x, y);
      const double d = (std::abs(p.r - q.r) + std::abs(p.g - q.g) + std::abs(p.b - q.b)) / 3.0;
      if (std::min(dx[size_t(x)], dy[size_t(y)]) < band) {
        near += d;
        ++s.near_pixels;
      } else {
        other += d;
        ++s.other_pixels;
      }
    }
  s.near_seams = s.near_pixels ? near / double(s.near_pixels) : 0;
  s.elsewhere = s.other_pixels ? other / double(s.other_pixels) : 0;
  return s;
}

int halo_px(const Config& c) {
  double widest = 1;
  for (const StrokeOptions* o : {&c.rock, &c.snow})
    for (double w : o->widths_px) widest = std::max(widest, w);
  // A stroke reaches its cap (and its extension) from an origin just outside the tile; a tree
  // its brush and footprint; the base's filters their radii.
  const double strokes = std::max(double(c.cliff_length_px), double(c.rock.extend_to_px)) + widest;
  const double trees =
      c.tree_length_px + 2 * (c.trees.brush_width_px + c.trees.pad_px) + c.trees.spacing_px;
  const double base = 2 * std::max(8, c.smoothing_radius_px) +
                      2 * std::max(8, c.field_smoothing_px) + c.base.tone_blend_px +
                      c.base.silhouette.width_px + c.base.coast.width_px;
  return int(std::ceil(std::max({strokes, trees, base}))) + 2;
}

}  // namespace panomap

namespace panomap {

PaintingTally render_tiles(const ViewScene& v, const TileGrid& grid, const PrePass& pre,
                           const OutputConfig& c, const std::string& output, double dpi,
                           Progress& progress) {
  TiledOutput out(output, grid.width, grid.height, dpi);
  PaintingTally all;
  for (size_t k = 0; k < grid.tiles.size(); ++k) {
    const PixelWindow t = grid.tiles[k];
    TilePainting p = paint_tile(v, pre, grid, k, c, progress);
    // The tile's channels go back before the writer's buffers come: kept, they would sit on
    // top of them (1.98 against 1.77 GB at the 390 Mpx print); the next tile's, mapped again
    // within seconds, are still cheap (core/image.h).
    release_kept_blocks();
    out.write(p.pixels, t.x0, t.y0);
    all += p.tally;
    progress.stage("write");
  }
  out.finish();
  progress.stage("write");
  return all;
}

}  // namespace panomap
