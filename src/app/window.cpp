#include "app/window.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include <tbb/task_group.h>

#include "compose/composite.h"
#include "core/check.h"
#include "shade/boundary_smoothing.h"
#include "strokes/coherent.h"
#include "strokes/skeletal_strokes.h"
#include "view/framing.h"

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

// A [1 2 1]^2 / 16 filter over the base's terrain (sky left as it is): the base's hard
// class and tone edges fall on whole pixels, and from frame to frame they would step by a pixel
// where the terrain moves by a fraction; softened by half a pixel they move with it (issue 19).
Image<Rgba8> soften(const Image<Rgba8>& in) {
  Image<Rgba8> out = in;
  const int W = in.width(), H = in.height();
  tbb::parallel_for(1, H - 1, [&](int y) {
    for (int x = 1; x < W - 1; ++x) {
      if (in(x, y).a == 0) continue;
      float acc[4] = {0, 0, 0, 0}, wsum = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Rgba8 p = in(x + dx, y + dy);
          if (p.a == 0) continue;
          const float w = float((2 - std::abs(dx)) * (2 - std::abs(dy)));
          acc[0] += w * p.r;
          acc[1] += w * p.g;
          acc[2] += w * p.b;
          acc[3] += w * p.a;
          wsum += w;
        }
      out(x, y) = Rgba8{uint8_t(acc[0] / wsum + 0.5f), uint8_t(acc[1] / wsum + 0.5f),
                        uint8_t(acc[2] / wsum + 0.5f), in(x, y).a};
    }
  });
  return out;
}

// The statistics a window is painted with: the shared pre-pass's, or its own.
PictureStats window_stats(const WindowBuffers& b, const WindowRequest& rq) {
  PictureStats s = rq.stats ? *rq.stats : picture_stats(b.g, b.classes, b.field);
  if (rq.own_horizon) s.horizon_row = horizon_row(skyline(b.g));
  return s;
}

// The sky (§4.2) and, where nothing is shared, what lies beyond the terrain.
void paint_sky(const ViewScene& v, const WindowRequest& rq, const OutputConfig& c,
               PaintedWindow& p) {
  if (!v.frame_filled)
    p.beyond = rq.shared ? beyond_in(*rq.shared, p.g)
                         : beyond_terrain(p.g, p.stats.horizon_row - p.g.window.y0);
  p.paint.sky = sky(v.camera, p.g.window, c.base.sky, p.stats.horizon_row, p.beyond);
}

// The base layer (§4.2) and, for the 16-bit painting, its unquantised twin over the sky.
void paint_base(const WindowRequest& rq, const OutputConfig& c, PaintedWindow& p) {
  BaseLayer base = base_layer(p.g, p.classes, p.tones.tone, p.depth01, c.base, p.shift, rq.exact16);
  p.paint.base = rq.soften_base ? soften(base.base) : std::move(base.base);
  p.exact = std::move(base.exact);
  if (rq.exact16)
    under_sky(p.exact, p.paint.sky, c.base.sky, p.stats.horizon_row, p.g.window.y0, p.beyond);
}

// The water strokes (§4.3) in the window's pixels: the shared ones, or its own.
std::vector<Stroke> window_water(const PrePass* shared, const PaintedWindow& p,
                                 const OutputConfig& c) {
  if (shared) return water_in(shared->water, p.g.window);
  return water_strokes(p.g, p.classes, p.paint.sky, c.water, c.seed).strokes;
}

// The stroke stages (§4.3): the paper's image-space placement or seeds on the surface.
Strokes stroke_stages(const ViewScene& v, const FallField& field, Image<float> elevation,
                      const WindowRequest& rq, const OutputConfig& c, const PaintedWindow& p,
                      Progress& progress) {
  if (rq.placement == StrokePlacement::seeded) {
    PANOMAP_CHECK(rq.winners != nullptr);
    const std::vector<SeenSeed> seeds =
        seen_seeds(v.surface, v.camera, p.g, kSeedsPerPixel, c.seed);
    Strokes st = seeded_layers(p.g, elevation, field, p.classes, p.tones, p.depth01,
                               p.stats.elevation, p.stats.tone_cuts, v.light, v.surface, v.camera,
                               seeds, p.paint.sky, v.brushes, p.shift, c, *rq.winners);
    progress.stage("strokes");
    return st;
  }
  return stroke_layers(p.g, std::move(elevation), field, p.classes, p.tones, p.depth01,
                       p.stats.elevation, window_water(rq.shared, p, c),
                       light_in_picture(v.light, v.camera), v.brushes, p.shift, c, progress);
}

}  // namespace

WindowBuffers window_buffers(const ViewScene& v, PixelWindow w, const OutputConfig& c,
                             bool keep_channels, Progress& progress, bool directions) {
  PANOMAP_CHECK(v.scene != nullptr);
  RenderOptions ro = c.render;
  ro.normal_channel = keep_channels;
  WindowBuffers b;
  b.g = v.primary && v.primary->g.window == w
            ? render(*v.primary, *v.scene, v.surface, v.camera, v.light, ro, c.seed, v.ambient)
            : render(*v.scene, v.surface, v.camera, w, v.light, ro, c.seed, v.ambient, v.keep);
  progress.stage("gbuffer");
  const int auto_radius = one_cell_px(v.camera, v.cell_m);
  b.classes = smooth_class_boundaries(b.g, or_auto(c.smoothing_radius_px, auto_radius));
  progress.stage("smoothing");
  b.keep_channels = keep_channels;
  if (!directions)
    b.field = fall_field_labels(b.g, b.classes);
  else
    b.field = fall_field(keep_channels ? Image<Vec2>(b.g.gradient) : b.g.take_gradient(), b.g,
                         b.classes, or_auto(c.field_smoothing_px, auto_radius));
  progress.stage("field");  // the fall lines' direction field (§4.3), its own line since issue 44
  return b;
}

PaintedWindow paint_window(const ViewScene& v, WindowBuffers b, const WindowRequest& rq,
                           const OutputConfig& c, Progress& progress) {
  PaintedWindow p;
  p.stats = window_stats(b, rq);
  Image<float> elevation;  // the fall lines' upstream order (§4.3)
  if (rq.depth == WindowDepth::full)
    elevation = b.keep_channels ? Image<float>(b.g.elevation) : b.g.take_elevation();
  p.g = std::move(b.g);
  p.classes = std::move(b.classes);
  if (rq.depth == WindowDepth::statistics) {
    paint_sky(v, rq, c, p);
    return p;
  }
  p.tones = tone(p.g, p.classes, p.stats.tone_cuts);
  p.depth01 = normalised_distance(p.g, p.stats.depth);
  p.shift = palette_shift(c.base.colors, c.stroke_colors, p.stats.shade_share, v.surface.imagery,
                          c.base.imagery_strength);
  paint_sky(v, rq, c, p);
  if (rq.depth == WindowDepth::base) {
    paint_base(rq, c, p);
    progress.stage("base");
    return p;
  }
  progress.stage("tones");
  // The base is painted beside the strokes, which read none of it (they read the sky): their
  // serial parts (Algorithm 2's walk, the strokes' occupancy passes) leave a core free for it.
  // The strokes stay on this thread, where `progress` may cancel a stale preview.
  tbb::task_group beside;
  double base_s = 0;
  beside.run([&] {
    const auto t0 = std::chrono::steady_clock::now();
    paint_base(rq, c, p);
    base_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  });
  try {
    p.st = stroke_stages(v, b.field, std::move(elevation), rq, c, p, progress);
  } catch (...) {
    beside.wait();  // the base's task reads p: it ends before p does
    throw;
  }
  beside.wait();
  progress.beside("base", base_s);
  p.paint.trees = std::move(p.st.trees);
  p.paint.rock = std::move(p.st.rock.layer);
  p.paint.snow = std::move(p.st.snow.layer);
  p.paint.water = std::move(p.st.water.layer);
  if (rq.names && !rq.names->empty()) p.paint.labels = paint_labels(*rq.names, p.g.window);
  return p;
}

PrePass pre_pass(const ViewScene& v, const Config& request_config, std::vector<LabelRecord> names,
                 Progress& progress) {
  Config pc = request_config;
  pc.width = std::min(request_config.width, kPrePassWidth);
  pc.height = std::max(
      16, int(std::lround(double(request_config.height) * pc.width / request_config.width)));
  const OutputConfig c = at_output_size(pc);
  ViewScene pv = v;
  pv.camera = scaled_camera(v.camera, c.width, c.height);
  pv.primary = nullptr;  // kept hits are the picture camera's, not this one's
  pv.keep = nullptr;
  Progress quiet(true);
  WindowRequest rq;
  rq.window = {0, 0, c.width, c.height};
  rq.depth = WindowDepth::statistics;
  PaintedWindow w = paint_window(pv, rq, c, quiet);
  PrePass out;
  out.scale = double(request_config.width) / c.width;
  out.stats = w.stats;
  out.beyond = std::move(w.beyond);
  out.water = window_water(nullptr, w, c);
  const float s = float(out.scale);
  for (Stroke& st : out.water) {
    for (Vec2& q : st.path) q = q * s;
    st.taper_px *= s;
    st.width *= s;
  }
  out.stats.horizon_row *= out.scale;
  out.names = std::move(names);
  progress.stage("pre_pass");
  return out;
}

}  // namespace panomap
