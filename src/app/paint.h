// The painting stages the pipeline runs after the G-buffer (paper §4.2-§4.4): base and sky,
// the stroke layers with their records, and the painting's files. Internal to app/: the
// pipeline (pipeline.cpp) is the short list of calls that uses them.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "app/config.h"
#include "app/pipeline.h"
#include "io/layers.h"
#include "io/progress.h"
#include "io/report.h"
#include "labels/labels.h"
#include "render/gbuffer.h"
#include "shade/base_color.h"
#include "shade/tone.h"
#include "strokes/brush.h"
#include "strokes/coherent.h"
#include "strokes/fall_lines.h"
#include "strokes/records.h"
#include "strokes/trees.h"
#include "view/camera.h"
#include "view/light.h"

namespace panomap {

inline int or_auto(int value, int automatic) {
  return value >= 0 ? value : automatic;
}

using Brushes = std::array<std::vector<Brush>, kClassCount>;
// The style's brush images per class (an InputError naming a file that does not load).
Brushes load_style_brushes(const Config& c);
// How many brushes each class has (tree_records picks among them).
std::array<size_t, kClassCount> brush_counts(const Brushes& b);

// Base colours with their shore lines (issue "Coasts and islands") and silhouettes (paper
// §4.2, principle 4); `exact` also keeps them unquantised, for the 16-bit painting.
struct BaseLayer {
  Image<Rgba8> base;
  Image<RgbaF> exact;  // empty unless asked for
};
BaseLayer base_layer(const GBuffer& g, const Image<Class>& classes, const Image<uint8_t>& tone,
                     const Image<float>& depth01, const BaseOptions& o, const PaletteShift& shift,
                     bool exact);

// The unquantised base (of the 16-bit painting) put over the sky layer, as compositing puts
// the base over the sky; `row0` is the window's first row in the picture.
void under_sky(Image<RgbaF>& exact, const Image<Rgba8>& sky_layer, const SkyOptions& o,
               double horizon_row, int row0, const Image<uint8_t>& beyond);

// The paint layers (paper §4.4), bottom to top, and the names over them.
struct PaintLayers {
  Image<Rgba8> sky, base, water, rock, snow, trees;
  Image<Rgba8> labels;  // empty unless names were asked for
  // The painting's layers, which a colour transfer recolours (the names keep their colours).
  std::vector<Image<Rgba8>*> in_order() { return {&sky, &base, &water, &rock, &snow, &trees}; }
  // What is painted, bottom to top: a window painted to its base (a preview's coarse frame)
  // has no stroke layers.
  std::vector<Image<Rgba8>*> stack() {
    std::vector<Image<Rgba8>*> all;
    for (Image<Rgba8>* l : in_order())
      if (!l->empty()) all.push_back(l);
    if (!labels.empty()) all.push_back(&labels);
    return all;
  }
  std::vector<PaintLayer> named() const;
};

// The one compose (issue 43): the layers in painting order, for a still, a tile and a frame.
// Without layer files nobody needs the sky layer on its own, so the painting is composed over
// it in place (no fresh picture-sized image).
Image<Rgba8> compose(PaintLayers& paint, bool keep_layers);

// One stroke class's layer, its records, and what the report says of it.
struct StrokeLayer {
  Image<Rgba8> layer;
  std::vector<Stroke> records;  // what the layer paints, for the vector writers
  size_t count = 0;             // strokes with a visible run
  double coverage = 0;          // share of the class's pixels under a stroke
  double mean_visible_length_px = 0;
};

// The stroke stages (§4.3), each a layer: fall lines, trees, cliff and snow strokes, water.
struct Strokes {
  FallLines lines;
  std::vector<TreeSeed> seeds;
  ForestStats forest;
  std::vector<Tree> tree_records;
  Image<Rgba8> trees;
  StrokeLayer rock, snow, water;
};
// What a picture's painting depends on beyond each pixel's neighbourhood: computed once for
// the whole picture and shared by its tiles (issue 18), or from the G-buffer of an untiled
// render itself.
struct PictureStats {
  ToneCuts tone_cuts;
  DepthRange depth;
  double horizon_row = 0;  // the picture's row
  ElevationRanges elevation{};
  // Each class's share of its pixels in shade: how a palette's light and shade colours mix in
  // the picture, which the colours of the place match (issue 45).
  std::array<float, kClassCount> shade_share{};
};
PictureStats picture_stats(const GBuffer& g, const Image<Class>& classes, const FallField& field);

// The stroke stages (§4.3) on a G-buffer's field: fall lines, trees, cliff and snow strokes,
// and the water strokes given (in the G-buffer's pixels); `toward_light` is light_in_picture,
// for the strokes' lit rims. `elevation` is the G-buffer's, handed on for the upstream order.
Strokes stroke_layers(const GBuffer& g, Image<float> elevation, const FallField& field,
                      const Image<Class>& classes, const ToneResult& tones,
                      const Image<float>& depth01, const ElevationRanges& elevation_ranges,
                      std::vector<Stroke> water, Vec2 toward_light, const Brushes& brushes,
                      const PaletteShift& shift, const OutputConfig& c, Progress& progress);
// The same layers from surface seeds (issue 19: strokes that stay on the terrain): trees and
// cliff and snow strokes from the seeds the frame sees, in their fixed order; no fall lines
// are traced but the strokes' own.
// `winners` holds the previous frame's trees and rock and snow strokes (their sorted ids), which
// go first (winners_first), and is replaced by this frame's.
struct SeedWinners {
  SeedLooks trees, rock, snow;
  std::vector<uint64_t> water;
  std::optional<Light> light;  // the looks' light: another light forgets them
};
// The water strokes come from water seeds too, coloured as the still's (`sky` gives the range).
// `elevation` (the shot's, as `cuts`) sets the snow's low cast.
Strokes seeded_layers(const GBuffer& g, const Image<float>& elevation, const FallField& field,
                      const Image<Class>& classes, const ToneResult& tones,
                      const Image<float>& depth01, const ElevationRanges& elevation_ranges,
                      const ToneCuts& cuts, const Light& light, const Surface& surface,
                      const Camera& camera, const std::vector<SeenSeed>& seeds,
                      const Image<Rgba8>& sky, const Brushes& brushes, const PaletteShift& shift,
                      const OutputConfig& c, SeedWinners& winners);
// fall_lines, trees and strokes in the report.
void add_stroke_reports(Json& j, const Strokes& st);

// Reinhard transfer (§5): statistics of the composite against the target; the same
// per-colour map goes to every layer, so the layer files still composite to `final`.
void transfer_colors(const std::vector<Image<Rgba8>*>& layers, const std::string& target,
                     TransferSpace space);

// The style's label sizes are points on a poster of the reference width at 300 dpi.
double px_per_pt(int width);

// The painting's files: a 16-bit TIFF, an 8-bit PNG, or an SVG or PDF drawn from the records
// (issue "Vector output"), and the --layers files.
void write_paintings(const RenderRequest& rq, PaintLayers& paint, Image<RgbaF> exact,
                     const Strokes& st, const Brushes& brushes, const LabelResult& names,
                     const Image<uint8_t>& water_mask, const OutputConfig& c, Progress& progress);

}  // namespace panomap
