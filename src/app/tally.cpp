#include "app/tally.h"

#include <cmath>

#include "strokes/skeletal_strokes.h"

namespace panomap {
namespace {

bool inside(PixelWindow w, int x, int y) {
  return x >= w.x0 && x < w.x1() && y >= w.y0 && y < w.y1();
}

PaintingTally::Layer& operator+=(PaintingTally::Layer& a, const PaintingTally::Layer& b) {
  a.count += b.count;
  a.visible += b.visible;
  a.visible_length_px += b.visible_length_px;
  a.class_px += b.class_px;
  a.covered_px += b.covered_px;
  return a;
}

// A layer's strokes whose origin lies in `own`, and its coverage of the class there.
// Rock and snow strokes are keyed to their origin's picture index; water strokes (placed on
// the pre-pass) by where they start.
PaintingTally::Layer layer_tally(const StrokeLayer& l, const Image<Rgba8>& layer, const GBuffer& g,
                                 const Image<Class>& classes, Class cls, PixelWindow own) {
  PaintingTally::Layer t;
  const PixelWindow picture_own{own.x0 + g.window.x0, own.y0 + g.window.y0, own.width, own.height};
  for (const Stroke& st : l.records) {
    const bool ours =
        cls == Class::water
            ? inside(own, int(std::floor(st.path.front().x)), int(std::floor(st.path.front().y)))
            : inside(picture_own, int(st.id % uint64_t(g.picture_width)),
                     int(st.id / uint64_t(g.picture_width)));
    if (!ours) continue;
    ++t.count;
    if (st.runs.empty()) continue;
    ++t.visible;
    t.visible_length_px += visible_length_px(st);
  }
  for (int y = own.y0; y < own.y1(); ++y)
    for (size_t i = g.flags.index(own.x0, y), e = i + size_t(own.width); i < e; ++i)
      if (!(g.flags[i] & kSky) && classes[i] == cls) {
        ++t.class_px;
        t.covered_px += layer[i].a >= 64;
      }
  return t;
}

}  // namespace

PaintingTally& PaintingTally::operator+=(const PaintingTally& o) {
  tones += o.tones;
  fall_lines += o.fall_lines;
  fall_line_px += o.fall_line_px;
  trees += o.trees;
  bushes += o.bushes;
  forest += o.forest;
  rock += o.rock;
  snow += o.snow;
  water += o.water;
  return *this;
}

PaintingTally painting_tally(const PaintedWindow& p, double focal_px, uint64_t seed,
                             PixelWindow own) {
  const GBuffer& g = p.g;
  const Image<Class>& classes = p.classes;
  const Strokes& st = p.st;
  const ToneResult& tones = p.tones;
  PaintingTally t;
  t.tones = tone_stats(g, classes, tones.tone, own);
  for (size_t k = 0; k < st.lines.count(); ++k) {
    const uint32_t origin = st.lines.path(k)[0];
    if (!inside(own, int(origin % uint32_t(g.width)), int(origin / uint32_t(g.width)))) continue;
    ++t.fall_lines;
    t.fall_line_px += int64_t(st.lines.length(k));
  }
  for (const TreeSeed& s : st.seeds)
    (s.cls == Class::shrub ? t.bushes : t.trees) += inside(own, int(s.x), int(s.y));
  t.forest = forest_tally(st.seeds, g, classes, focal_px, seed, own);
  t.rock = layer_tally(st.rock, p.paint.rock, g, classes, Class::rock, own);
  t.snow = layer_tally(st.snow, p.paint.snow, g, classes, Class::snow, own);
  t.water = layer_tally(st.water, p.paint.water, g, classes, Class::water, own);
  return t;
}

void add_tally_reports(Json& j, const PaintingTally& t) {
  j["tones"] = tone_report(t.tones);
  j["fall_lines"] = fall_line_report(t.fall_lines, t.fall_line_px);
  j["trees"] = forest_report(size_t(t.trees), t.forest.stats());
  j["trees"]["bushes"] = t.bushes;
  auto one = [](const PaintingTally::Layer& l) {
    return stroke_report(size_t(l.count),
                         l.class_px ? double(l.covered_px) / double(l.class_px) : 0.0,
                         l.visible ? l.visible_length_px / double(l.visible) : 0.0);
  };
  j["strokes"] = {{"rock", one(t.rock)}, {"snow", one(t.snow)}, {"water", one(t.water)}};
}

}  // namespace panomap
