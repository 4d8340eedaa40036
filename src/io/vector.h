// Vector output (issue "Vector output"): the painting as layered SVG and PDF, drawn from the
// same records the raster painters use. Sky and base are continuous tone and go in as
// full-resolution images; rock, snow and water strokes are one filled outline each (the
// stroke's width along its fall line, shaped as its brush is, only its visible runs); trees
// are one symbol per brush, placed and coloured per tree; names are real text.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "core/color.h"
#include "core/image.h"
#include "labels/text.h"
#include "strokes/brush.h"
#include "strokes/records.h"

namespace panomap {

// Everything the vector writers draw, in painting order. References into the pipeline's
// values for the length of one write call.
struct VectorPainting {
  int width = 0, height = 0;
  double dpi = 0;  // 0: 300 for the PDF page; the SVG's size is in pixels
  const Image<Rgba8>& sky;
  const Image<Rgba8>& base;
  const std::vector<Stroke>& water;
  const Image<uint8_t>& water_mask;  // 1 where the water strokes may paint
  const std::vector<Stroke>& rock;
  const std::vector<Brush>& rock_brushes;
  const std::vector<Stroke>& snow;
  const std::vector<Brush>& snow_brushes;
  const std::vector<Tree>& trees;
  const std::array<std::vector<Brush>, kClassCount>& tree_brushes;
  const Image<Rgba8>* trees_raster = nullptr;  // --svg-trees raster: this image instead
  const std::vector<LabelRecord>& labels;
};

// A closed outline in pixels; a shape is one or more of them (filled nonzero).
using Ring = std::vector<Vec2>;

// How a brush covers its strip along a skeletal stroke: at each of `samples` steps along u,
// the [lo, hi] of v where its alpha reaches half its peak, and the opacity at which that
// outline lays the brush's paint (mean_alpha). A brush whose tone is darker along its edges (a
// core and a rim) also gives its core's [lo, hi], the rim's mean thickness in v and the two
// mean tones, so that two fills draw it: the whole outline in the rim's tone and the core over
// it (or beside it, as a ring).
struct BrushProfile {
  std::vector<float> lo, hi;
  std::vector<float> core_lo, core_hi;  // = lo, hi without a rim
  float mean_alpha = 1;  // the brush's whole alpha over the outline's area, at most 1
  float rim = 0;         // 0: no rim
  float core_tone = 1, rim_tone = 1;
  float mean_tone = 1;  // over the whole outline: a rimless stroke's (Stroke::rimless)
};
BrushProfile brush_profile(const Brush& brush, int samples = 24);
std::vector<BrushProfile> brush_profiles(const std::vector<Brush>& brushes);
// Whether a stroke is drawn as rim and core: its brush has a rim and the stroke is wide enough.
inline bool has_rim(const BrushProfile& p, const Stroke& st) {
  return p.rim > 0 && !st.rimless;
}
// Whether a rimmed stroke has a lit rim (Stroke::lit_side), drawn as its own band.
inline bool has_lit_rim(const BrushProfile& p, const Stroke& st) {
  return has_rim(p, st) && st.lit_side != 0;
}
// The half of a rimmed profile on one side of its core's centre line (upper: v above it, the
// side of the path's normal): its outline and core outline bound that side's rim as a ring.
BrushProfile half_profile(const BrushProfile& p, bool upper);
// The tone a lit rim is drawn in: lit_tone of the rim's mean tone.
inline float lit_rim_tone(const BrushProfile& p, const Stroke& st) {
  return lit_tone(p.rim_tone, p.core_tone, std::abs(st.lit_side));
}
// The tone a stroke's one fill takes where it has no rim: the core's, or over the whole
// outline for a rimless stroke.
inline float fill_tone(const BrushProfile& p, const Stroke& st) {
  return st.rimless ? p.mean_tone : p.core_tone;
}

// A rock or snow stroke's outline: one ring per visible run, the brush's profile laid along the
// whole path's arc length as the raster painter lays it. With core = true, the outline of the
// brush's core instead (the rim's centre line is then rim * width / 2 outside it).
std::vector<Ring> stroke_outline(const Stroke& stroke, const BrushProfile& profile,
                                 bool core = false);
// A water stroke's outline: a bar tapered to a point over taper_px at each end.
std::vector<Ring> water_outline(const Stroke& stroke);

// A tree brush as two shapes in its own unit box (x 0..1 across, y 0..aspect down from the
// top): its silhouette, filled with the tree's colour at `fill_opacity`, and its darker part,
// black at `shade_opacity` over it. A tree of colour c (times the brush's tone) plus lift is
// drawn in (c * mean_tone + lift) / darkening, so that its mean colour and its coverage are
// the raster tree's.
struct TreeSymbol {
  Ring silhouette, shade;
  float mean_tone = 1, fill_opacity = 1, shade_opacity = 0, darkening = 1;
};
TreeSymbol tree_symbol(const Brush& brush, int rows = 24);

// The SVG: Inkscape layers sky, base, water, rock, snow, trees, labels (in painting order).
void write_svg(const std::string& path, const VectorPainting& painting);
// The PDF, through Cairo: the same content and order; the page is width x height pixels at
// `dpi` (300 if 0). Trees go in as one image (a PDF has no per-use colour for a symbol).
void write_pdf(const std::string& path, const VectorPainting& painting);

}  // namespace panomap
