#include "shade/base_color.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/oiio.h"

namespace panomap {

DepthRange depth_range(const GBuffer& g) {
  std::vector<float> sample;
  const size_t stride = std::max<size_t>(1, g.flags.size() / 400000);  // ~400k samples
  sample.reserve(g.flags.size() / stride + 1);
  for (size_t i = 0; i < g.flags.size(); i += stride)
    if (g.is_terrain(i)) sample.push_back(g.distance[i]);
  if (sample.empty()) return {};
  auto pct = [&](double q) {
    size_t k = std::min(sample.size() - 1, size_t(std::lround(q * double(sample.size() - 1))));
    std::nth_element(sample.begin(), sample.begin() + long(k), sample.end());
    return sample[k];
  };
  return {pct(0.01), pct(0.99), true};
}

Image<float> normalised_distance(const GBuffer& g, DepthRange range) {
  Image<float> out(g.width, g.height, 1.0f);
  if (!range.any) return out;
  const auto [lo, hi, any] = range;
  const float inv = hi > lo ? 1.0f / (hi - lo) : 0.0f;
  tbb::parallel_for(0, g.height, [&](int y) {
    for (int x = 0; x < g.width; ++x) {
      size_t i = out.index(x, y);
      if (g.is_terrain(i)) out[i] = clamp01((g.distance[i] - lo) * inv);
    }
  });
  return out;
}

Image<float> silhouettes(const GBuffer& g, const SilhouetteOptions& o, double width_px) {
  const int W = g.width, H = g.height;
  Image<float> s(W, H, 0.0f);
  if (o.mode == SilhouetteMode::none) return s;
  const int r = std::max(1, int(std::lround(width_px)));
  // A pixel is on a silhouette when a neighbour lies on a separate surface: nearer for a halo
  // (the pixel is on the far slope just behind a crest), farther for a line (the pixel is
  // the near crest itself).
  const bool line = o.mode == SilhouetteMode::line;
  tbb::parallel_for(0, H, [&](int y) {
    for (int x = 0; x < W; ++x) {
      const size_t i = s.index(x, y);
      if (!g.is_terrain(i)) continue;
      bool edge = false;
      for (int dy = -1; dy <= 1 && !edge; ++dy)
        for (int dx = -1; dx <= 1 && !edge; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if ((dx == 0 && dy == 0) || !g.flags.contains(xx, yy)) continue;
          const size_t j = s.index(xx, yy);
          if (!g.is_terrain(j) || g.continuous(i, j)) continue;
          edge = line ? g.distance[j] > g.distance[i] : g.distance[j] < g.distance[i];
        }
      if (edge) s[i] = 1.0f;
    }
  });
  if (o.mode == SilhouetteMode::halo) {
    // Spread each crest upward over r pixels of the far surface with a linear falloff: rows
    // from the bottom up, remembering per column the nearest crest below (O(1) per pixel and
    // row-major, so it streams through memory at any size). In place: crests hold exactly 1,
    // halo values stay below 1 (and a fresh 76 MB copy costs a quarter second in page faults).
    // Columns are independent: strips of 256 run in parallel, each row-major inside.
    tbb::parallel_for(tbb::blocked_range<int>(0, W, 256), [&](const tbb::blocked_range<int>& cols) {
      std::vector<int> edge_y(size_t(cols.size()), -1);
      for (int y = H - 1; y >= 0; --y)
        for (int x = cols.begin(); x < cols.end(); ++x) {
          const size_t i = s.index(x, y);
          int& e = edge_y[size_t(x - cols.begin())];
          if (s[i] >= 1.0f) {
            e = y;
            continue;
          }
          if (e < 0 || !g.is_terrain(i)) continue;
          const int d = e - y;
          if (d > r) continue;
          if (g.continuous(i, s.index(x, e), float(d)))
            s[i] = std::max(s[i], 1.0f - float(d) / float(r + 1));
        }
    });
    return s;
  }
  return s;
}

namespace {
// Each terrain pixel's base colour (§4.2), handed to `put(i, colour)`.
template <typename Put>
void each_base_colour(const GBuffer& g, const Image<Class>& classes, const Image<uint8_t>& tone,
                      const Image<float>& depth01, const BaseOptions& o, const PaletteShift& shift,
                      Put&& put) {
  tbb::parallel_for(0, g.height, [&](int y) {
    for (int x = 0; x < g.width; ++x) {
      const size_t i = g.flags.index(x, y);
      if (!g.is_terrain(i) || tone[i] == kNoTone) continue;
      const float t = depth01[i];
      // Water takes one tone: a flat sea's luminance drifts smoothly with the view angle, and
      // three tone bins would cut it into bands; its strokes carry the variation (§4.3).
      const Class k = classes[i];
      const int tn = k == Class::water ? int(kMedium) : int(tone[i]);
      Rgb c = o.colors[size_t(k)].at(g.in_shade(i), tn, t);
      // An open forest: its trees are thinned to the canopy cover (strokes/trees.h), and the
      // ground between them is the open ground's, not a dense canopy's mass.
      if ((k == Class::evergreen || k == Class::deciduous) && !g.tree_cover.empty() &&
          g.tree_cover[i] < 100)
        c = mix(o.colors[size_t(o.open_ground)].at(g.in_shade(i), tn, t), c,
                float(g.tree_cover[i]) / 100.0f);
      if (shift.any()) c = c + local_shift(shift, g, i, k, t);
      put(i, aerial(c, t, o.aerial, o.sky.horizon));
    }
  });
}
}  // namespace

Image<Rgba8> base_color(const GBuffer& g, const Image<Class>& classes, const Image<uint8_t>& tone,
                        const Image<float>& depth01, const BaseOptions& o,
                        const PaletteShift& shift) {
  Image<Rgba8> out(g.width, g.height);
  each_base_colour(g, classes, tone, depth01, o, shift,
                   [&](size_t i, Rgb c) { out[i] = to_rgba8(c, 1.0f); });
  return out;
}

Image<RgbaF> base_color_exact(const GBuffer& g, const Image<Class>& classes,
                              const Image<uint8_t>& tone, const Image<float>& depth01,
                              const BaseOptions& o, const PaletteShift& shift) {
  Image<RgbaF> out(g.width, g.height);
  each_base_colour(g, classes, tone, depth01, o, shift, [&](size_t i, Rgb c) {
    out[i] = {c, 1.0f};
  });
  return out;
}

std::vector<int> skyline(const GBuffer& g) {
  std::vector<int> first(size_t(g.width), g.height);
  for (int x = 0; x < g.width; ++x)
    for (int y = 0; y < g.height; ++y)
      if (g.is_terrain(g.flags.index(x, y))) {
        first[size_t(x)] = y;
        break;
      }
  return first;
}

double horizon_row(const std::vector<int>& skyline) {
  if (skyline.empty()) return 0;
  std::vector<int> first = skyline;
  std::nth_element(first.begin(), first.begin() + long(first.size() / 2), first.end());
  return first[first.size() / 2];
}

Image<uint8_t> beyond_terrain(const GBuffer& g, double horizon) {
  const int W = g.width, H = g.height;
  Image<uint8_t> out(W, H, 0);
  const int y0 = std::clamp(int(std::ceil(horizon)), 0, H);
  std::vector<std::pair<int, int>> stack;
  auto push = [&](int x, int y) {
    if (x < 0 || x >= W || y < y0 || y >= H || out(x, y) || g.is_terrain(g.flags.index(x, y)))
      return;
    out(x, y) = 1;
    stack.emplace_back(x, y);
  };
  for (int y = y0; y < H; ++y) push(0, y), push(W - 1, y);
  for (int x = 0; x < W; ++x) push(x, H - 1);
  while (!stack.empty()) {
    const auto [x, y] = stack.back();
    stack.pop_back();
    push(x - 1, y), push(x + 1, y), push(x, y - 1), push(x, y + 1);
  }
  return out;
}

Image<Rgba8> sky(const Camera& cam, PixelWindow w, const SkyOptions& o, double horizon,
                 const Image<uint8_t>& beyond) {
  Image<Rgba8> out(w.width, w.height);
  if (!o.image.empty()) {
    std::vector<float> rgb;
    if (const std::string err =
            oiio::api().cover(o.image, cam.width, cam.height, w.x0, w.y0, w.width, w.height, &rgb);
        !err.empty())
      throw InputError(o.image + ": could not read the sky image (" + err + ")");
    for (size_t i = 0; i < out.size(); ++i)
      out[i] = to_rgba8(Rgb{rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]}, 1.0f);
    return out;
  }
  const SkyGradient grad = sky_gradient(o, horizon);
  tbb::parallel_for(0, w.height, [&](int y) {
    const Rgba8 c = to_rgba8(grad.at(w.y0 + y, false), 1.0f);
    const Rgba8 off = to_rgba8(grad.at(w.y0 + y, true), 1.0f);
    for (int x = 0; x < w.width; ++x) out(x, y) = !beyond.empty() && beyond(x, y) ? off : c;
  });
  return out;
}

SkyGradient sky_gradient(const SkyOptions& o, double horizon) {
  // The gradient spans from the horizon row up to gradient_deg/25 of that height (so a
  // larger angle stretches it); beyond the terrain, paper or the gradient mirrored.
  SkyGradient s;
  s.horizon = o.horizon;
  s.zenith = o.zenith;
  s.paper = o.paper;
  s.outside = o.outside;
  s.horizon_row = horizon;
  s.span = std::max(1.0, horizon) * std::clamp(o.gradient_deg / 25.0, 0.2, 4.0);
  return s;
}

Rgb SkyGradient::at(int y, bool beyond) const {
  if (beyond && outside == Outside::paper) return paper;
  const double d = beyond ? (y + 0.5) - horizon_row : horizon_row - (y + 0.5);
  const float t = float(std::pow(std::clamp(d / span, 0.0, 1.0), 0.8));
  return mix(horizon, zenith, t);
}

void declare_keys(Keys& keys, BaseOptions& o) {
  // base shading (§4.2)
  for (int k = 1; k < kClassCount; ++k) {
    std::string n(kClassNames[size_t(k)]);
    keys.palette("colors." + n, o.colors[size_t(k)], "base colour of " + n);
  }
  keys.real("aerial.strength", o.aerial.strength, 0, 1, "", "4.2",
            "aerial perspective: blend towards the horizon haze at the far end");
  keys.real("aerial.desaturation", o.aerial.desaturation, 0, 1, "", "4.2",
            "aerial perspective: loss of saturation at the far end");
  keys.real("aerial.horizon_start", o.aerial.horizon_start, 0, 1, "", "4.2",
            "horizon haze: normalised distance (0 near, 1 far) where it begins");
  keys.real("aerial.horizon_strength", o.aerial.horizon_strength, 0, 1, "", "4.2",
            "horizon haze: blend towards sky.horizon at the far end (0 = none)");
  keys.color("sky.horizon", o.sky.horizon, "4.2", "sky at the horizon, also the haze colour");
  keys.color("sky.zenith", o.sky.zenith, "4.2", "sky high above the horizon");
  keys.real("sky.gradient_deg", o.sky.gradient_deg, 1, 90, "deg", "4.2",
            "elevation at which the sky reaches the zenith colour");
  keys.image_path("sky.image", o.sky.image, "4.2",
                  "sky image, fitted to the picture (\"\" = gradient)");
  keys.choice("sky.outside", o.sky.outside, {{"paper", Outside::paper}, {"sky", Outside::sky}}, "-",
              "beyond the terrain below its skyline (whole-terrain views): paper or sky");
  keys.color("sky.paper", o.sky.paper, "-", "the paper colour beyond the terrain");
  keys.choice("silhouette.mode", o.silhouette.mode,
              {{"halo", SilhouetteMode::halo},
               {"line", SilhouetteMode::line},
               {"none", SilhouetteMode::none}},
              "3.1", "silhouettes between overlapping ridges (principle 4)");
  keys.pixels("silhouette.width_px", o.silhouette.width_px, 0.5, 100, PixelScale::size, "3.1",
              "halo width at the reference width");
  keys.real("silhouette.strength", o.silhouette.strength, 0, 1, "", "3.1", "halo or line strength");
  keys.color("silhouette.line_color", o.silhouette.line_color, "3.1", "colour of silhouette lines");
  keys.choice("colors.open_ground", o.open_ground,
              {{"grass", Class::grass}, {"shrub", Class::shrub}, {"alpine", Class::alpine}}, "4.2",
              "the ground between the trees of an open forest (--tree-cover under 100 %): its "
              "colours show in the share the canopy leaves open (shrub for dry woodland)");
  keys.pixels("colors.tone_blend_px", o.tone_blend_px, 0, 100, PixelScale::offset, "4.2",
              "width of the blend between tone colours of a class (0 = the paper's hard bins)");
  keys.real("imagery.strength", o.imagery_strength, 0, 1, "", "-",
            "--imagery: how far each class's palette leans to the image's local colour of that "
            "class (hue and chroma; its tones keep their lightness)");
  declare_keys(keys, o.coast);
}

}  // namespace panomap
