#include "app/paint.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <utility>

#include "compose/color_transfer.h"
#include "compose/composite.h"
#include "io/image_io.h"
#include "io/layers.h"
#include "io/vector.h"
#include "shade/base_color.h"
#include "shade/shore.h"
#include "shade/tone_blend.h"
#include "strokes/local_colour.h"
#include "strokes/painters.h"
#include "strokes/skeletal_strokes.h"
#include "view/framing.h"

namespace panomap {

Brushes load_style_brushes(const Config& c) {
  Brushes b;
  for (int k = 1; k < kClassCount; ++k)
    if (!c.brushes[size_t(k)].empty())
      b[size_t(k)] =
          load_brushes(c.brushes[size_t(k)], std::string(kClassNames[size_t(k)]) + " brushes");
  return b;
}

std::array<size_t, kClassCount> brush_counts(const Brushes& b) {
  std::array<size_t, kClassCount> n{};
  for (size_t k = 0; k < n.size(); ++k) n[k] = b[k].size();
  return n;
}

// The exact base over the sky, unquantised where the sky is a gradient (a sky image is 8-bit
// already): the bottom of the 16-bit painting.
void under_sky(Image<RgbaF>& exact, const Image<Rgba8>& sky_layer, const SkyOptions& o,
               double horizon, int row0, const Image<uint8_t>& beyond) {
  const SkyGradient grad = sky_gradient(o, horizon);
  tbb::parallel_for(0, exact.height(), [&](int y) {
    for (int x = 0; x < exact.width(); ++x) {
      RgbaF& p = exact(x, y);
      if (p.a >= 1) continue;
      const RgbaF s = o.image.empty()
                          ? RgbaF{grad.at(row0 + y, !beyond.empty() && beyond(x, y)), 1.0f}
                          : to_rgbaf(sky_layer(x, y));
      p = over(p, s);
    }
  });
}

namespace {

// A cliff or snow stroke set painted with its class's brushes, and what the report says of it.
StrokeLayer cliff_layer(Class k, StrokeSet set, const std::vector<Brush>& b, const GBuffer& g,
                        const Image<Class>& classes) {
  StrokeLayer out{paint_strokes(set.strokes, b, g.width, g.height),
                  {},
                  set.strokes.size(),
                  0,
                  mean_visible_length_px(set.strokes)};
  out.coverage = coverage(out.layer, class_mask(g.flags, classes, k));
  out.records = std::move(set.strokes);
  return out;
}

// The snow's heights for its low cast (§3.2), in the picture's elevation range of snow;
// empty when the style has no low cast.
Image<uint8_t> low_cast_height(const FallField& field, const Image<float>& elevation,
                               const ElevationRanges& ranges, const Config& c) {
  if (c.snow.low_cast_strength <= 0) return {};
  return class_height(field, elevation, Class::snow, ranges[size_t(Class::snow)]);
}

// Cliff or snow strokes (§4.3): records along the fall lines, then painted.
StrokeLayer cliff_or_snow(Class k, const FallLines& lines, const FallField& field, const GBuffer& g,
                          const Image<Class>& classes, const ToneResult& tones,
                          const Image<float>& depth01, const Image<uint8_t>* height,
                          Vec2 toward_light, const Brushes& brushes, const PaletteShift& shift,
                          const Config& c) {
  const std::vector<Brush>& b = brushes[size_t(k)];
  StrokeSet set = skeletal_strokes(k, lines, field, g, tones.tone, depth01, b.size(),
                                   c.stroke_colors[size_t(k)], k == Class::rock ? c.rock : c.snow,
                                   c.base.haze(), c.seed, height, toward_light);
  follow_local_colour(set.strokes, shift, g, depth01, c.base.haze());
  return cliff_layer(k, std::move(set), b, g, classes);
}

// Water strokes (§4.3), clipped to the water.
StrokeLayer water_layer(const GBuffer& g, const Image<Class>& classes,
                        std::vector<Stroke> strokes) {
  const Image<uint8_t> mask = class_mask(g.flags, classes, Class::water);
  StrokeLayer out{
      paint_water(strokes, mask), {}, strokes.size(), 0, mean_visible_length_px(strokes)};
  out.coverage = coverage(out.layer, mask);
  out.records = std::move(strokes);
  return out;
}

}  // namespace

Image<Rgba8> compose(PaintLayers& paint, bool keep_layers) {
  const std::vector<Image<Rgba8>*> all = paint.stack();
  if (keep_layers) return composite({all.begin(), all.end()});
  Image<Rgba8> out = std::move(paint.sky);
  composite_over(out, {all.begin() + 1, all.end()});
  return out;
}

std::vector<PaintLayer> PaintLayers::named() const {
  std::vector<PaintLayer> n{{"sky", &sky},   {"base", &base}, {"water", &water},
                            {"rock", &rock}, {"snow", &snow}, {"trees", &trees}};
  if (!labels.empty()) n.push_back({"labels", &labels});
  return n;
}

BaseLayer base_layer(const GBuffer& g, const Image<Class>& classes, const Image<uint8_t>& tone,
                     const Image<float>& depth01, const BaseOptions& o, const PaletteShift& shift,
                     bool exact) {
  BaseLayer b{base_color(g, classes, tone, depth01, o, shift), {}};
  if (exact) b.exact = base_color_exact(g, classes, tone, depth01, o, shift);
  soften_tone_edges(b.base, g, classes, tone, o.tone_blend_px);
  if (exact) soften_tone_edges(b.exact, g, classes, tone, o.tone_blend_px);
  auto apply = [&](const Image<float>& strength, Rgb color, double amount) {
    tint(b.base, strength, color, float(amount));
    if (exact) tint(b.exact, strength, color, float(amount));
  };
  if (o.coast.strength > 0)
    apply(shore_line(g, classes, o.coast.width_px), o.coast.color, o.coast.strength);
  if (o.silhouette.mode != SilhouetteMode::none)
    apply(silhouettes(g, o.silhouette, o.silhouette.width_px),
          o.silhouette.mode == SilhouetteMode::halo ? o.sky.horizon : o.silhouette.line_color,
          o.silhouette.strength);
  return b;
}

PictureStats picture_stats(const GBuffer& g, const Image<Class>& classes, const FallField& field) {
  PictureStats p;
  p.tone_cuts = tone_cuts(g, classes);
  p.depth = depth_range(g);
  p.horizon_row = horizon_row(skyline(g));
  p.elevation = elevation_ranges(field, g.elevation);
  std::array<int64_t, kClassCount> n{}, shade{};
  for (size_t i = 0; i < classes.size(); ++i)
    if (g.is_terrain(i)) ++n[size_t(classes[i])], shade[size_t(classes[i])] += g.in_shade(i);
  for (size_t k = 0; k < size_t(kClassCount); ++k)
    p.shade_share[k] = n[k] ? float(double(shade[k]) / double(n[k])) : 0.0f;
  return p;
}

Strokes stroke_layers(const GBuffer& g, Image<float> elevation, const FallField& field,
                      const Image<Class>& classes, const ToneResult& tones,
                      const Image<float>& depth01, const ElevationRanges& ranges,
                      std::vector<Stroke> water, Vec2 toward_light, const Brushes& brushes,
                      const PaletteShift& shift, const OutputConfig& c, Progress& progress) {
  Strokes st;
  const Image<uint8_t> snow_height = low_cast_height(field, elevation, ranges, c);
  const Image<uint8_t>* snow_cast = snow_height.empty() ? nullptr : &snow_height;
  st.lines = fall_lines(field, std::move(elevation), g, fall_line_options(c, !g.tree_cover.empty()),
                        ranges);
  progress.stage("fall_lines");
  // The trees, the cliffs and the snow each read the fall lines and write only their own
  // layer and occupancy, so they run side by side: the serial part of each (Algorithm 2's
  // walk, the strokes' occupancy passes) then overlaps the others' parallel work.
  tbb::parallel_invoke(
      [&] {
        st.seeds = tree_seeds(st.lines, g, classes, tones.tone, depth01, c.trees);
        if (g.tree_cover.empty() && grows_bushes(c.trees))
          for (TreeSeed& t : bush_seeds(g, classes, tones.tone, depth01, c.trees, c.seed)) {
            t.index = uint32_t(st.seeds.size());
            st.seeds.push_back(t);
          }
        thin_by_tree_cover(st.seeds, g, c.seed);  // the bushes came thinned already
        st.tree_records = tree_records(st.seeds, depth01, brush_counts(brushes), c.stroke_colors,
                                       c.trees, c.base.haze(), c.seed, toward_light);
        follow_local_colour(st.tree_records, shift, g, depth01, c.base.haze());
        st.trees = paint_trees(st.tree_records, brushes, g.width, g.height);
      },
      [&] {
        st.rock = cliff_or_snow(Class::rock, st.lines, field, g, classes, tones, depth01, nullptr,
                                toward_light, brushes, shift, c);
      },
      [&] {
        st.snow = cliff_or_snow(Class::snow, st.lines, field, g, classes, tones, depth01, snow_cast,
                                toward_light, brushes, shift, c);
      });
  progress.stage("strokes");
  st.water = water_layer(g, classes, std::move(water));
  progress.stage("water");
  return st;
}

Strokes seeded_layers(const GBuffer& g, const Image<float>& elevation, const FallField& field,
                      const Image<Class>& classes, const ToneResult& tones,
                      const Image<float>& depth01, const ElevationRanges& ranges,
                      const ToneCuts& cuts, const Light& light, const Surface& surface,
                      const Camera& camera, const std::vector<SeenSeed>& seeds,
                      const Image<Rgba8>& sky, const Brushes& brushes, const PaletteShift& shift,
                      const OutputConfig& c, SeedWinners& winners) {
  if (winners.light && (winners.light->azimuth_deg != light.azimuth_deg ||
                        winners.light->altitude_deg != light.altitude_deg))
    for (SeedLooks* l : {&winners.trees, &winners.rock, &winners.snow})
      for (auto& [id, look] : l->looks) look = {kNoTone, false};
  winners.light = light;
  Strokes st;
  auto ids = [](const auto& records) {
    std::vector<uint64_t> v;
    for (const auto& r : records) v.push_back(r.id);
    std::sort(v.begin(), v.end());
    return v;
  };
  const Vec2 toward = light_in_picture(light, camera);
  auto trees = [&] {
    st.seeds = seeded_trees(seeds, winners.trees, g, cuts, depth01, c.trees);
    thin_by_tree_cover(st.seeds, g, c.seed);
    thin_bushes(st.seeds, c.trees.bush_density, c.seed);
    winners.trees.looks.clear();
    for (const TreeSeed& t : st.seeds) winners.trees.looks.push_back({t.id, {t.tone, t.shade}});
    winners.trees.sort();
    st.tree_records = tree_records(st.seeds, depth01, brush_counts(brushes), c.stroke_colors,
                                   c.trees, c.base.haze(), c.seed, toward);
    follow_local_colour(st.tree_records, shift, g, depth01, c.base.haze());
    st.trees = paint_trees(st.tree_records, brushes, g.width, g.height);
  };
  const Image<uint8_t> snow_height = low_cast_height(field, elevation, ranges, c);
  const Image<uint8_t>* snow_cast = snow_height.empty() ? nullptr : &snow_height;
  auto cliffs = [&](Class k) {
    const std::vector<Brush>& b = brushes[size_t(k)];
    SeedLooks& won = k == Class::rock ? winners.rock : winners.snow;
    SeedLooks painted;
    StrokeSet set = seeded_strokes(
        k, seeds, won, painted, surface, camera, field, g, tones.tone, cuts, depth01, b.size(),
        c.stroke_colors[size_t(k)], k == Class::rock ? c.rock : c.snow, c.base.haze(), c.seed,
        c.cliff_length_px, k == Class::snow ? snow_cast : nullptr, toward);
    follow_local_colour(set.strokes, shift, g, depth01, c.base.haze());
    won = std::move(painted);
    return cliff_layer(k, std::move(set), b, g, classes);
  };
  // Each writes its own layer and its own winners: side by side, as in stroke_layers.
  tbb::parallel_invoke(
      trees, [&] { st.rock = cliffs(Class::rock); }, [&] { st.snow = cliffs(Class::snow); });
  StrokeSet water =
      seeded_water(seeds, winners.water, g, water_tones(g, classes, sky), c.water, c.seed);
  winners.water = ids(water.strokes);
  st.water = water_layer(g, classes, std::move(water.strokes));
  return st;
}

void add_stroke_reports(Json& j, const Strokes& st) {
  j["fall_lines"] = fall_line_report(st.lines);
  const size_t bushes = size_t(std::count_if(
      st.seeds.begin(), st.seeds.end(), [](const TreeSeed& t) { return t.cls == Class::shrub; }));
  j["trees"] = forest_report(st.seeds.size() - bushes, st.forest);
  j["trees"]["bushes"] = bushes;
  auto one = [](const StrokeLayer& l) {
    return stroke_report(l.count, l.coverage, l.mean_visible_length_px);
  };
  j["strokes"] = {{"rock", one(st.rock)}, {"snow", one(st.snow)}, {"water", one(st.water)}};
}

double px_per_pt(int width) {
  return 300.0 / 72.0 * width / kReferenceWidth;
}

void transfer_colors(const std::vector<Image<Rgba8>*>& layers, const std::string& target,
                     TransferSpace space) {
  const Image<Rgba8> target_img = read_rgba(target);
  const Image<Rgba8> plain = composite({layers.begin(), layers.end()});
  const ChannelStats from = channel_stats(to_space(plain, space));
  const ChannelStats to_stats = channel_stats(to_space(target_img, space));
  for (Image<Rgba8>* l : layers) *l = apply_transfer(*l, from, to_stats, space);
}

void write_paintings(const RenderRequest& rq, PaintLayers& paint, Image<RgbaF> exact,
                     const Strokes& st, const Brushes& brushes, const LabelResult& names,
                     const Image<uint8_t>& water_mask, const OutputConfig& c, Progress& progress) {
  const bool layers = !rq.layers_dir.empty(), vector = is_vector(rq.output);
  const bool exact16 = !exact.empty();
  if (exact16) {  // the 16-bit painting first, so its float base is freed early
    std::vector<const Image<Rgba8>*> over{&paint.water, &paint.rock, &paint.snow, &paint.trees};
    if (!paint.labels.empty()) over.push_back(&paint.labels);
    write_rgb16(rq.output, composite16(std::move(exact), over), rq.dpi);
  }
  if (vector) {
    const bool pdf = is_pdf(rq.output);
    const VectorPainting v{c.width,
                           c.height,
                           rq.dpi,
                           paint.sky,
                           paint.base,
                           st.water.records,
                           water_mask,
                           st.rock.records,
                           brushes[size_t(Class::rock)],
                           st.snow.records,
                           brushes[size_t(Class::snow)],
                           st.tree_records,
                           brushes,
                           pdf || rq.svg_trees_raster ? &paint.trees : nullptr,
                           names.records};
    pdf ? write_pdf(rq.output, v) : write_svg(rq.output, v);
    progress.stage("vector");
    if (!layers) return;
  }
  const Image<Rgba8> final_img = compose(paint, layers);
  progress.stage("compose");
  if (!exact16 && !vector && !rq.output.empty())
    write_rgba(rq.output, final_img, false, rq.dpi, rq.png_level);
  if (layers)
    write_paint_layers(rq.layers_dir, paint.named(), final_img, st.lines, st.seeds, c.seed);
  progress.stage("write");
}

}  // namespace panomap
