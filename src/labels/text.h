// Names as records, then painted (issue "Names on the map"): each placed label is plain data
// (its text, font, size, colours, box, mark and leader), so the raster painter here and the
// vector writers draw the same thing. Text is shaped by Pango (HarfBuzz underneath) with
// fonts found through fontconfig, and drawn by Cairo.
#pragma once
#include <cairo.h>

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/color.h"
#include "core/image.h"
#include "core/vec.h"

namespace panomap {

// One label's text as shaped: lines of `size_px` (the second, if any, `second_size_px`).
struct LabelText {
  std::string name;    // first line
  std::string second;  // second line (the elevation), or ""
  std::string font;    // fontconfig family, e.g. "Noto Serif"
  double size_px = 12, second_size_px = 9;
  bool italic = false, bold = false;
};

enum class LabelMark { none, triangle, dot, pass };

struct LabelRecord {
  size_t feature = 0;
  LabelText text;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // the text block (its halo included)
  double ax = 0, ay = 0;                  // anchor
  LabelMark mark = LabelMark::none;
  double mark_px = 0;
  bool leader = false;          // a line from the anchor to the block
  double baseline[2] = {0, 0};  // the lines' baselines below the text's top (x0 + halo_px)
  Rgb color, halo_color, leader_color;
  double halo_px = 1, halo_opacity = 0.85, leader_px = 1;
};

// Measures label texts; one per thread (it owns a Pango context).
class TextShaper {
 public:
  TextShaper();
  ~TextShaper();
  TextShaper(const TextShaper&) = delete;
  TextShaper& operator=(const TextShaper&) = delete;
  struct Extent {
    double width = 0, height = 0;  // the logical box, px
    int unknown_glyphs = 0;        // characters no installed font has (drawn as boxes)
    double baseline[2] = {0, 0};   // of each line, from the layout's top (vector text)
  };
  Extent measure(const LabelText& text) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A Cairo surface, destroyed with its owner.
struct CairoSurfaceCloser {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
using CairoSurfacePtr = std::unique_ptr<cairo_surface_t, CairoSurfaceCloser>;

// Draws the records with Cairo onto `cr`, whose user space is the picture's pixels (a raster
// or PDF surface): each label's leader, mark, halo and text, in order.
void draw_labels(cairo_t* cr, std::span<const LabelRecord> records);

// The labels layer: the records painted on a transparent picture-sized RGBA image.
// Painted for `window` of the picture (a tile, issue 18).
Image<Rgba8> paint_labels(const std::vector<LabelRecord>& records, PixelWindow window);
inline Image<Rgba8> paint_labels(const std::vector<LabelRecord>& records, int width, int height) {
  return paint_labels(records, PixelWindow{0, 0, width, height});
}

// The point on the block nearest the anchor, where its leader ends.
void leader_end(const LabelRecord& r, double& x, double& y);
// The leader from the mark's edge to the block; false when the label has none.
bool leader_segment(const LabelRecord& r, double& sx, double& sy, double& ex, double& ey);
double leader_halo_px(const LabelRecord& r);  // the halo's width under a leader

// The mark at the anchor, in pixels: rings to fill (a summit's triangle, a town's dot) or
// lines to stroke (a pass's two arcs), each over a halo of halo_width_px.
struct MarkShape {
  std::vector<std::vector<Vec2>> lines;
  bool filled = true;
  double line_width_px = 1, halo_width_px = 2;
};
MarkShape mark_shape(const LabelRecord& r);

}  // namespace panomap
