#include "app/tiles.h"

#include <algorithm>
#include <cmath>

#include "app/paint.h"
#include "compose/composite.h"
#include "core/check.h"
#include "io/tiled_output.h"
#include "render/render.h"
#include "shade/boundary_smoothing.h"
#include "strokes/skeletal_strokes.h"

namespace panomap {
namespace {

// The water strokes that reach into the window, in its pixels.
std::vector<Stroke> water_in(const std::vector<Stroke>& water, PixelWindow w) {
  std::vector<Stroke> out;
  for (const Stroke& st : water) {
    const float y = st.path.front().y, xa = st.path.front().x, xb = st.path.back().x;
    if (y + st.width < float(w.y0) || y - st.width > float(w.y1()) || xb < float(w.x0) ||
        xa > float(w.x1()))
      continue;
    Stroke t = st;
    for (Vec2& q : t.path) q = q - Vec2{float(w.x0), float(w.y0)};
    out.push_back(std::move(t));
  }
  return out;
}

// Beyond the terrain in the window: its sky pixels where the pre-pass saw beyond.
Image<uint8_t> beyond_in(const PrePass& p, const GBuffer& g) {
  Image<uint8_t> out(g.width, g.height, 0);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const int px = std::min(p.beyond.width() - 1, int((g.window.x0 + x) / p.scale));
      const int py = std::min(p.beyond.height() - 1, int((g.window.y0 + y) / p.scale));
      out(x, y) = !g.is_terrain(g.flags.index(x, y)) && p.beyond(px, py);
    }
  return out;
}

}  // namespace

constexpr int kPrePassWidth = 1600;

PrePass pre_pass(const TiledView& v, const Config& request_config, uint64_t seed,
                 std::vector<LabelRecord> names) {
  Config pc = request_config;
  pc.width = std::min(request_config.width, kPrePassWidth);
  pc.height = std::max(
      16, int(std::lround(double(request_config.height) * pc.width / request_config.width)));
  pc = at_output_size(pc);
  const Camera cam = scaled_camera(v.camera, pc.width, pc.height);
  RenderOptions ro = pc.render;
  ro.normal_channel = false;
  GBuffer g = render(v.scene, v.surface, cam, v.light, ro, seed);
  const int auto_radius = one_cell_px(cam, v.cell_m);
  const Image<Class> classes =
      smooth_class_boundaries(g, or_auto(pc.smoothing_radius_px, auto_radius));
  const FallField field =
      fall_field(std::move(g.gradient), g, classes, or_auto(pc.field_smoothing_px, auto_radius));
  PrePass p;
  p.scale = double(request_config.width) / pc.width;
  p.stats = picture_stats(g, classes, field);
  if (!v.frame_filled) p.beyond = beyond_terrain(g, p.stats.horizon_row);
  const Image<Rgba8> sky = sky_layer(g, cam, pc.base.sky, p.stats.horizon_row, v.frame_filled,
                                     Image<uint8_t>(p.beyond), nullptr);
  p.water = water_strokes(g, classes, sky, pc.water, seed).strokes;
  const float s = float(p.scale);
  for (Stroke& st : p.water) {
    for (Vec2& q : st.path) q = q * s;
    st.taper_px *= s;
    st.width *= s;
  }
  p.stats.horizon_row *= p.scale;
  p.names = std::move(names);
  return p;
}

// One tile: its window painted as the untiled pipeline paints a picture, with the shared
// statistics; returns the composite of its own pixels.
TilePainting paint_tile(const TiledView& v, const PrePass& pre, const TileGrid& grid, size_t k,
                        const Config& c, Progress& progress) {
  const PixelWindow w = grid.window(k), tile = grid.tiles.at(k);
  const std::vector<LabelRecord>& names = pre.names;
  RenderOptions ro = c.render;
  ro.normal_channel = false;
  GBuffer g = render(v.scene, v.surface, v.camera, w, v.light, ro, c.seed);
  progress.stage("gbuffer");
  const int auto_radius = one_cell_px(v.camera, v.cell_m);
  const Image<Class> classes =
      smooth_class_boundaries(g, or_auto(c.smoothing_radius_px, auto_radius));
  progress.stage("smoothing");
  const FallField field =
      fall_field(std::move(g.gradient), g, classes, or_auto(c.field_smoothing_px, auto_radius));
  const ToneResult tones = tone(g, classes, pre.stats.tone_cuts);
  const Image<float> depth01 = normalised_distance(g, pre.stats.depth);
  PaintLayers paint;
  BaseLayer base = base_layer(g, classes, tones.tone, depth01, c.base, false);
  paint.base = std::move(base.base);
  paint.sky = sky_layer(g, v.camera, c.base.sky, pre.stats.horizon_row, v.frame_filled,
                        v.frame_filled ? Image<uint8_t>() : beyond_in(pre, g), nullptr);
  progress.stage("base");
  Strokes st =
      stroke_layers(g, field, classes, tones, depth01, pre.stats.elevation, water_in(pre.water, w),
                    light_in_picture(v.light, v.camera), c, progress);
  const PixelWindow own{tile.x0 - w.x0, tile.y0 - w.y0, tile.width, tile.height};
  TilePainting out{Image<Rgba8>(tile.width, tile.height),
                   painting_tally(g, classes, tones, st, v.camera.focal_px, c.seed, own)};
  paint.trees = std::move(st.trees);
  paint.rock = std::move(st.rock.layer);
  paint.snow = std::move(st.snow.layer);
  paint.water = std::move(st.water.layer);
  if (!names.empty()) paint.labels = paint_labels(names, w);
  Image<Rgba8> all = std::move(paint.sky);
  std::vector<const Image<Rgba8>*> over;
  for (Image<Rgba8>* l : paint.stack())
    if (l != &paint.sky) over.push_back(l);
  composite_over(all, over);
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

PaintingTally render_tiles(const TiledView& v, const TileGrid& grid, const PrePass& pre,
                           const Config& c, const std::string& output, double dpi,
                           Progress& progress) {
  TiledOutput out(output, grid.width, grid.height, dpi);
  PaintingTally all;
  for (size_t k = 0; k < grid.tiles.size(); ++k) {
    const PixelWindow t = grid.tiles[k];
    TilePainting p = paint_tile(v, pre, grid, k, c, progress);
    out.write(p.pixels, t.x0, t.y0);
    all += p.tally;
    progress.stage("write");
  }
  out.finish();
  progress.stage("write");
  return all;
}

}  // namespace panomap
