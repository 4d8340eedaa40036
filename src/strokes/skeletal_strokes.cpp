#include "strokes/skeletal_strokes.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numeric>

#include "core/hash.h"

namespace panomap {
namespace {

// The occupancy footprint of a stroke point: a disc of diameter fw around pos (one pixel
// when fw <= 1). fn(x, y) is called for its pixels until it returns false.
struct Disc {
  const Image<uint8_t>& occupancy;
  float fw, fr;
  int fri;
  template <typename Fn>
  bool each(Vec2 pos, Fn&& fn) const {
    const int cx = int(std::floor(pos.x)), cy = int(std::floor(pos.y));
    for (int y = cy - fri; y <= cy + fri; ++y)
      for (int x = cx - fri; x <= cx + fri; ++x) {
        if (!occupancy.contains(x, y)) continue;
        bool in;
        if (fw <= 1) {
          in = x == cx && y == cy;
        } else {
          const float dx = float(x) + 0.5f - pos.x, dy = float(y) + 0.5f - pos.y;
          in = dx * dx + dy * dy <= fr * fr;
        }
        if (in && !fn(x, y)) return false;
      }
    return true;
  }
  bool free(Vec2 pos) const {
    return each(pos, [&](int x, int y) { return occupancy(x, y) == 0; });
  }
};

}  // namespace

double stroke_width(const StrokeOptions& o, uint64_t seed, uint64_t key) {
  return std::max(
      1.0, o.widths_px[std::min(o.widths_px.size() - 1,
                                size_t(hash_float(seed, key, 1) * float(o.widths_px.size())))]);
}

void drop_specks(std::vector<uint8_t>& drawn, double min_run) {
  for (size_t i = 0; i < drawn.size();) {
    if (!drawn[i]) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j < drawn.size() && drawn[j]) ++j;
    if (double(j - i) < min_run) std::fill(drawn.begin() + long(i), drawn.begin() + long(j), 0);
    i = j;
  }
}

namespace {

std::vector<std::pair<uint32_t, uint32_t>> runs_of(const std::vector<uint8_t>& drawn) {
  std::vector<std::pair<uint32_t, uint32_t>> runs;
  for (uint32_t i = 0; i < drawn.size(); ++i)
    if (drawn[i] && (runs.empty() || runs.back().second != i))
      runs.push_back({i, i + 1});
    else if (drawn[i])
      runs.back().second = i + 1;
  return runs;
}

}  // namespace

void add_stroke(const StrokeContext& c, std::vector<Vec2> pos, uint32_t origin, uint64_t key,
                uint32_t owner, Image<uint8_t>& occupancy, std::vector<uint8_t>& drawn,
                StrokeSet& out, uint8_t origin_tone) {
  const StrokeOptions& o = c.options;
  const uint64_t seed = c.seed;
  const double w = stroke_width(o, seed, key);
  const double fw = std::max(1.0, w - o.overlap_px);
  const Disc disc{occupancy, float(fw), float(fw / 2), int(std::ceil(float(fw / 2)))};
  // Occupancy: test the footprint at each point against earlier strokes (a stroke never
  // blocks itself), drop the specks, then mark what is kept.
  drawn.assign(pos.size(), 0);
  for (size_t i = 0; i < pos.size(); ++i) drawn[i] = disc.free(pos[i]);
  // The extension down the fall line goes on only while its footprints are free (it is
  // brushwork beyond the pruned path, never a reason to test the whole cap length).
  if (int(pos.size()) < o.extend_to_px && !pos.empty() && drawn.back()) {
    Vec2 p = pos.back();
    int px = int(std::floor(p.x)), py = int(std::floor(p.y));
    while (int(pos.size()) < o.extend_to_px && advance(c.field, c.g, c.cls, p, px, py) &&
           disc.free(p)) {
      pos.push_back(p);
      drawn.push_back(1);
    }
  }
  drop_specks(drawn, o.min_run_px);
  for (size_t i = 0; i < pos.size(); ++i) {
    if (!drawn[i]) continue;
    disc.each(pos[i], [&](int x, int y) {
      occupancy(x, y) = 1;
      return true;
    });
    out.footprints.push_back({pos[i].x, pos[i].y, fw <= 1 ? 0.0f : disc.fr, owner});
  }
  append_stroke(c, std::move(pos), drawn, origin, key, out, origin_tone);
}

void append_stroke(const StrokeContext& c, std::vector<Vec2> pos, const std::vector<uint8_t>& drawn,
                   uint32_t origin, uint64_t key, StrokeSet& out, uint8_t origin_tone,
                   int origin_shade) {
  const StrokeOptions& o = c.options;
  const uint64_t seed = c.seed;
  const double w = stroke_width(o, seed, key);
  if (std::find(drawn.begin(), drawn.end(), 1) == drawn.end()) return;
  const float d01 = c.depth01[origin];
  const bool shade = origin_shade < 0 ? c.g.in_shade(origin) : origin_shade > 0;
  // The origin's tone, moved one step lighter or darker for a share of the strokes.
  const float jitter = hash_float(seed, key, 4);
  const int step = jitter < o.tone_jitter / 2 ? -1 : jitter < o.tone_jitter ? 1 : 0;
  const uint8_t t0 = origin_tone != kNoTone ? origin_tone : c.tone[origin];
  const int tn = std::clamp((t0 == kNoTone ? int(kMedium) : int(t0)) + step, 0, 2);
  Stroke st;
  st.id = key;
  st.cls = c.cls;
  st.runs = runs_of(drawn);
  st.path = std::move(pos);
  st.width = float(w);
  st.rimless = w < o.rim_min_width_px;
  // The side of the stroke's chord that faces the light in the picture gets the highlight: the
  // rim lifted to the core and lit_rim of its depth above it. A stroke that runs nearly along
  // the light fades to both rims dark, so a stroke a fly-through turns across the light
  // changes its lit side over several frames, not in one. Shade has no direct light.
  const Vec2 chord = st.path.back() - st.path.front();
  const float chord_len = length(chord);
  if (!shade && !st.rimless && o.lit_rim > 0 && chord_len > 0) {
    const float facing = dot(Vec2{-chord.y, chord.x}, c.toward_light) / chord_len;
    const float f = std::clamp(std::abs(facing) / 0.35f, 0.0f, 1.0f);
    st.lit_side = std::copysign(float(1 + o.lit_rim) * f * f * (3 - 2 * f), facing);
  }
  st.opacity = float(o.opacity);
  st.brush = uint16_t(
      std::min(c.brush_count - 1, size_t(hash_float(seed, key, 2) * float(c.brush_count))));
  Rgb colour = mix(c.colors.at(shade, tn, d01), c.colors.next_darker(shade, tn, d01),
                   float(o.darken_max) * hash_float(seed, key, 3));
  if (!shade && c.height && o.low_cast_strength > 0) {
    const float low = clamp01(1.0f - float((*c.height)[origin]) / 255.0f / float(o.low_cast_span));
    const Rgb tint = mix(Rgb{1, 1, 1}, o.low_cast, float(o.low_cast_strength) * low);
    colour = {colour.r * tint.r, colour.g * tint.g, colour.b * tint.b};
  }
  const HazedColour hc = aerial_split(colour, d01, c.haze);
  st.color = hc.color;
  st.lift = hc.lift;
  out.strokes.push_back(std::move(st));
}

StrokeSet skeletal_strokes(Class cls, const FallLines& lines, const FallField& field,
                           const GBuffer& g, const Image<uint8_t>& tone,
                           const Image<float>& depth01, size_t brush_count, const Palette& colors,
                           const StrokeOptions& o, const Haze& haze, uint64_t seed,
                           const Image<uint8_t>* height, Vec2 toward_light) {
  StrokeSet out;
  if (brush_count == 0 || o.widths_px.empty()) return out;
  const StrokeContext c{cls,    field, g,    tone, depth01, brush_count,
                        colors, o,     haze, seed, height,  toward_light};
  // Taken or free: a stroke never meets its own marks (it tests before it marks), so the
  // owner is recorded in the footprints only.
  Image<uint8_t> occupancy(lines.width, lines.height, 0);
  std::vector<uint8_t> drawn;
  // The class's paths, longest first, their positions re-traced in parallel (each is its own);
  // the occupancy test that follows is the serial part, as it depends on the order.
  std::vector<uint32_t> mine;
  for (size_t k = 0; k < lines.count(); ++k)
    if (lines.cls[k] == cls) mine.push_back(uint32_t(k));
  std::vector<std::vector<Vec2>> positions = path_positions(field, g, lines, mine);
  for (size_t j = 0; j < mine.size(); ++j) {
    const uint32_t origin = lines.path(mine[j])[0];
    // Random choices keyed to the origin's picture pixel: the same in any tile.
    add_stroke(c, std::move(positions[j]), origin, g.picture_index(origin), mine[j] + 1, occupancy,
               drawn, out);
  }
  return out;
}

Image<uint8_t> class_height(const FallField& field, const Image<float>& elevation, Class cls,
                            std::pair<float, float> range) {
  Image<uint8_t> h(field.width, field.height, 255);
  const auto [lo, hi] = range;
  const float scale = hi > lo ? 255.0f / (hi - lo) : 0.0f;
  tbb::parallel_for(0, field.height, [&](int y) {
    for (size_t i = h.index(0, y), e = i + size_t(field.width); i < e; ++i)
      if (field.class_at(i) == cls)
        h[i] = uint8_t(std::lround(std::clamp((elevation[i] - lo) * scale, 0.0f, 255.0f)));
  });
  return h;
}

WaterTones water_tones(const GBuffer& g, const Image<Class>& classes, const Image<Rgba8>& sky) {
  const int W = g.width, H = g.height;
  WaterTones w;
  // The sky's darkest and lightest colours (2nd and 98th luminance percentiles).
  std::vector<std::pair<float, Rgb>> sk;
  for (size_t i = 0; i < sky.size(); i += 97)
    sk.push_back({luminance(to_rgb(sky[i])), to_rgb(sky[i])});
  std::sort(sk.begin(), sk.end(), [](auto& a, auto& b) { return a.first < b.first; });
  w.dark = sk.empty() ? Rgb{0.3f, 0.4f, 0.6f} : sk[sk.size() * 2 / 100].second;
  w.light = sk.empty() ? Rgb{0.9f, 0.9f, 0.9f} : sk[sk.size() * 98 / 100].second;
  auto is_water = [&](size_t i) { return g.is_terrain(i) && classes[i] == Class::water; };
  // Water luminance range (2-98 %), from a histogram: luminance lies in [0, 1].
  constexpr int kBins = 1024;
  using Histogram = std::array<int64_t, kBins>;
  auto bin = [](float l) { return std::clamp(int(l * float(kBins)), 0, kBins - 1); };
  const Histogram hist = tbb::parallel_reduce(
      tbb::blocked_range<int>(0, H), Histogram{},
      [&](const tbb::blocked_range<int>& rows, Histogram h) {
        for (int y = rows.begin(); y < rows.end(); ++y)
          for (size_t i = g.flags.index(0, y), e = i + size_t(W); i < e; ++i)
            if (is_water(i)) h[size_t(bin(g.luminance[i]))]++;
        return h;
      },
      [](Histogram a, const Histogram& b) {
        for (size_t k = 0; k < a.size(); ++k) a[k] += b[k];
        return a;
      });
  w.pixels = std::accumulate(hist.begin(), hist.end(), int64_t{0});
  if (w.pixels == 0) return w;
  auto percentile = [&](int64_t rank) {
    int64_t seen = 0;
    for (int k = 0; k < kBins; ++k)
      if ((seen += hist[size_t(k)]) > rank) return (float(k) + 0.5f) / float(kBins);
    return 1.0f;
  };
  w.lo = percentile(w.pixels * 2 / 100);
  w.hi = percentile(w.pixels * 98 / 100);
  return w;
}

Rgb WaterTones::at(float lum) const {
  return mix(dark, light, hi > lo ? clamp01((lum - lo) / (hi - lo)) : 0.5f);
}

StrokeSet water_strokes(const GBuffer& g, const Image<Class>& classes, const Image<Rgba8>& sky,
                        const WaterOptions& o, uint64_t seed) {
  const int W = g.width, H = g.height;
  StrokeSet out;
  const WaterTones tones = water_tones(g, classes, sky);
  if (tones.pixels == 0) return out;
  auto is_water = [&](size_t i) { return g.is_terrain(i) && classes[i] == Class::water; };
  const int spacing = std::max(2, int(std::lround(o.row_spacing_px)));
  // Rows of strokes, each a run along the row of a random length, then a random gap.
  for (int row = 0; row * spacing < H; ++row) {
    const int y = row * spacing + int(hash_float(seed, uint64_t(row), 7) * float(spacing));
    if (y >= H) break;
    int x = 0;
    while (x < W) {
      if (!is_water(g.flags.index(x, y))) {
        ++x;
        continue;
      }
      const uint64_t id = uint64_t(y) * uint64_t(W) + uint64_t(x);
      const float len =
          float(o.min_length_px + (o.max_length_px - o.min_length_px) * hash_float(seed, id, 8));
      const int gap = int(std::lround(len * (0.2 + 0.8 * hash_float(seed, id, 9))));
      const int xe = std::min(W, x + std::max(2, int(len)));
      const int xm = std::min(W - 1, (x + xe) / 2);
      const size_t ci = g.flags.index(xm, y);
      Stroke st;
      st.id = uint32_t(id);
      st.cls = Class::water;
      st.path = {{float(x), float(y) + 0.5f}, {float(xe), float(y) + 0.5f}};  // the row's centre
      st.runs = {{0u, 2u}};
      st.width = float(std::max(1.0, o.width_px));
      st.opacity = float(o.opacity);
      st.taper_px = std::max(1.0f, len * 0.25f);
      st.color = tones.at(g.luminance[ci]);
      out.strokes.push_back(std::move(st));
      x = xe + gap;
    }
  }
  return out;
}

double visible_length_px(const Stroke& st) {
  double len = 0;
  for (auto [first, last] : st.runs)
    for (uint32_t k = first + 1; k < last && k < st.path.size(); ++k)
      len += std::hypot(st.path[k].x - st.path[k - 1].x, st.path[k].y - st.path[k - 1].y);
  return len;
}

double mean_visible_length_px(const std::vector<Stroke>& strokes) {
  double total = 0;
  int64_t n = 0;
  for (const Stroke& st : strokes) {
    if (st.runs.empty()) continue;
    total += visible_length_px(st);
    ++n;
  }
  return n ? total / double(n) : 0;
}

StrokeOptions at_least_wide(StrokeOptions o, double scale) {
  if (o.widths_px.empty()) return o;
  const double narrowest = *std::min_element(o.widths_px.begin(), o.widths_px.end()) * scale;
  if (narrowest <= 0 || narrowest >= o.min_width_px) return o;
  const double k = o.min_width_px / narrowest;
  for (double& w : o.widths_px) w *= k;
  o.overlap_px *= k;
  return o;
}

void declare_keys(Keys& keys, Class cls, StrokeOptions& o, std::vector<std::string>& brushes,
                  Palette& colors) {
  const std::string n(class_name(cls));
  keys.widths(n + ".widths_px", o.widths_px, "5",
              n + " stroke widths, one picked at random (paper: 3-6)");
  keys.pixels(n + ".overlap_px", o.overlap_px, 0, 50, PixelScale::offset, "4.3",
              n + " stroke overlap");
  keys.real(n + ".min_width_px", o.min_width_px, 0, 50, "px", "-",
            "the narrowest a " + n +
                " stroke is drawn, in output pixels, however small the picture: widths and "
                "overlap grow together");
  keys.real(n + ".rim_min_width_px", o.rim_min_width_px, 0, 50, "px", "-",
            "narrower " + n +
                " strokes, in output pixels, are painted in their brush's mean tone across, "
                "without core and rim");
  keys.pixels(n + ".min_run_px", o.min_run_px, 0, 100, PixelScale::size, "4.3",
              "visible runs shorter than this are dropped");
  keys.real(n + ".darken_max", o.darken_max, 0, 1, "", "4.3",
            "random blend towards the next darker colour (paper: 0-50 %)");
  keys.real(n + ".opacity", o.opacity, 0, 1, "", "4.3", n + " stroke opacity");
  keys.real(n + ".tone_jitter", o.tone_jitter, 0, 1, "", "4.3",
            "share of strokes a tone lighter or darker than their origin (half each)");
  keys.real(n + ".lit_rim", o.lit_rim, 0, 1, "", "3.2",
            "a lit " + n +
                " stroke's rim on the side towards the light as a highlight: as far above the "
                "brush's core as this share of the rim's depth below it (0: both rims dark)");
  keys.paths(n + ".brushes", brushes, "4.3", n + " stroke brushes (skeletal strokes)");
  keys.palette("strokes." + n, colors, n + " stroke colours");
  if (cls != Class::snow) return;
  keys.color(n + ".low_cast", o.low_cast, "3.2",
             "the cast of lit snow strokes low down (Berann: \"yellow or pink\" in lower areas, "
             "pure white high up)");
  keys.real(n + ".low_cast_strength", o.low_cast_strength, 0, 1, "", "3.2",
            "how much of the low cast the lowest lit snow strokes take (0: none)");
  keys.real(n + ".low_cast_span", o.low_cast_span, 0.01, 1, "", "3.2",
            "share of the snow's elevation range, from its lowest point, over which the cast "
            "fades out");
}

void declare_keys(Keys& keys, WaterOptions& o) {
  // water (§4.3)
  keys.pixels("water.row_spacing_px", o.row_spacing_px, 1, 500, PixelScale::size, "4.3",
              "distance between rows of water strokes");
  keys.pixels("water.min_length_px", o.min_length_px, 1, 5000, PixelScale::size, "4.3",
              "shortest water stroke");
  keys.pixels("water.max_length_px", o.max_length_px, 1, 5000, PixelScale::size, "4.3",
              "longest water stroke");
  keys.pixels("water.width_px", o.width_px, 0.5, 100, PixelScale::size, "4.3",
              "water stroke width");
  keys.real("water.opacity", o.opacity, 0, 1, "", "4.3", "water stroke opacity");
}

}  // namespace panomap
