#include "labels/text.h"

#include <pango/pangocairo.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "core/check.h"

namespace panomap {
namespace {

// The same font options for measuring and drawing, on any surface: unhinted outlines and
// metrics, so a label's box is the same on the raster, the PDF and the SVG, at any size.
void set_font_options(PangoContext* ctx) {
  cairo_font_options_t* fo = cairo_font_options_create();
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
  pango_cairo_context_set_font_options(ctx, fo);
  cairo_font_options_destroy(fo);
}

// The label's text laid out: the name, then (smaller, centred under it) the second line.
PangoLayout* make_layout(PangoContext* ctx, const LabelText& t) {
  PangoLayout* layout = pango_layout_new(ctx);
  PangoFontDescription* desc = pango_font_description_from_string(t.font.c_str());
  pango_font_description_set_absolute_size(desc, t.size_px * PANGO_SCALE);
  pango_font_description_set_style(desc, t.italic ? PANGO_STYLE_ITALIC : PANGO_STYLE_NORMAL);
  pango_font_description_set_weight(desc, t.bold ? PANGO_WEIGHT_BOLD : PANGO_WEIGHT_NORMAL);
  pango_layout_set_font_description(layout, desc);
  pango_font_description_free(desc);
  pango_layout_set_alignment(layout, PANGO_ALIGN_CENTER);
  const std::string text = t.second.empty() ? t.name : t.name + "\n" + t.second;
  pango_layout_set_text(layout, text.c_str(), int(text.size()));
  if (!t.second.empty()) {
    PangoAttrList* attrs = pango_attr_list_new();
    PangoAttribute* size = pango_attr_size_new_absolute(int(t.second_size_px * PANGO_SCALE));
    size->start_index = guint(t.name.size() + 1);
    size->end_index = guint(text.size());
    pango_attr_list_insert(attrs, size);
    pango_layout_set_attributes(layout, attrs);
    pango_attr_list_unref(attrs);
  }
  return layout;
}

void set_source(cairo_t* cr, Rgb c, double alpha) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

void mark_path(cairo_t* cr, const MarkShape& m) {
  for (const auto& line : m.lines) {
    cairo_new_sub_path(cr);
    for (const Vec2& p : line) cairo_line_to(cr, p.x, p.y);
    if (m.filled) cairo_close_path(cr);
  }
}

void draw_mark(cairo_t* cr, const LabelRecord& r) {
  const MarkShape m = mark_shape(r);
  if (m.lines.empty()) return;
  mark_path(cr, m);
  set_source(cr, r.halo_color, r.halo_opacity);
  cairo_set_line_width(cr, m.halo_width_px);
  cairo_stroke(cr);
  mark_path(cr, m);
  set_source(cr, r.color, 1);
  if (m.filled) {
    cairo_fill(cr);
  } else {
    cairo_set_line_width(cr, m.line_width_px);
    cairo_stroke(cr);
  }
}

void draw_leader(cairo_t* cr, const LabelRecord& r) {
  double sx, sy, ex, ey;
  if (!leader_segment(r, sx, sy, ex, ey)) return;
  for (int pass = 0; pass < 2; ++pass) {
    cairo_move_to(cr, sx, sy);
    cairo_line_to(cr, ex, ey);
    if (pass == 0) {
      set_source(cr, r.halo_color, r.halo_opacity);
      cairo_set_line_width(cr, leader_halo_px(r));
    } else {
      set_source(cr, r.leader_color, 1);
      cairo_set_line_width(cr, r.leader_px);
    }
    cairo_stroke(cr);
  }
}

}  // namespace

struct TextShaper::Impl {
  PangoFontMap* font_map = nullptr;
  PangoContext* context = nullptr;
};

TextShaper::TextShaper() : impl_(std::make_unique<Impl>()) {
  impl_->font_map = pango_cairo_font_map_new();
  impl_->context = pango_font_map_create_context(impl_->font_map);
  set_font_options(impl_->context);
}

TextShaper::~TextShaper() {
  g_object_unref(impl_->context);
  g_object_unref(impl_->font_map);
}

TextShaper::Extent TextShaper::measure(const LabelText& text) const {
  PangoLayout* layout = make_layout(impl_->context, text);
  PangoRectangle logical;
  pango_layout_get_extents(layout, nullptr, &logical);
  Extent e{double(logical.width) / PANGO_SCALE, double(logical.height) / PANGO_SCALE,
           pango_layout_get_unknown_glyphs_count(layout)};
  PangoLayoutIter* it = pango_layout_get_iter(layout);
  for (int line = 0; line < 2; ++line) {
    e.baseline[line] = double(pango_layout_iter_get_baseline(it)) / PANGO_SCALE;
    if (!pango_layout_iter_next_line(it)) break;
  }
  pango_layout_iter_free(it);
  g_object_unref(layout);
  return e;
}

MarkShape mark_shape(const LabelRecord& r) {
  MarkShape m;
  const double s = r.mark_px;
  const float ax = float(r.ax), ay = float(r.ay);
  auto arc = [&](double cx, double cy, double rad, double a0, double a1, int n) {
    std::vector<Vec2> line;
    for (int k = 0; k <= n; ++k) {
      const double a = a0 + (a1 - a0) * k / n;
      line.push_back({float(cx + rad * std::cos(a)), float(cy + rad * std::sin(a))});
    }
    return line;
  };
  switch (r.mark) {
    case LabelMark::triangle:
      m.lines.push_back({{ax, float(ay - 0.62 * s)},
                         {float(ax + 0.55 * s), float(ay + 0.33 * s)},
                         {float(ax - 0.55 * s), float(ay + 0.33 * s)}});
      break;
    case LabelMark::dot:
      m.lines.push_back(arc(ax, ay, 0.4 * s, 0, 2 * M_PI, 24));
      break;
    case LabelMark::pass:
      m.filled = false;
      m.lines.push_back(arc(ax - 0.75 * s, ay, 0.5 * s, -0.9, 0.9, 8));
      m.lines.push_back(arc(ax + 0.75 * s, ay, 0.5 * s, M_PI - 0.9, M_PI + 0.9, 8));
      break;
    case LabelMark::none:
      break;
  }
  m.line_width_px = r.leader_px * 1.5;
  m.halo_width_px = 2 * r.halo_px + (m.filled ? 0 : m.line_width_px);
  return m;
}

bool leader_segment(const LabelRecord& r, double& sx, double& sy, double& ex, double& ey) {
  if (!r.leader) return false;
  leader_end(r, ex, ey);
  const double dx = ex - r.ax, dy = ey - r.ay, len = std::hypot(dx, dy);
  if (len <= r.mark_px) return false;
  // From the mark's edge, so the line does not cross the mark.
  sx = r.ax + dx / len * 0.6 * r.mark_px;
  sy = r.ay + dy / len * 0.6 * r.mark_px;
  return true;
}

double leader_halo_px(const LabelRecord& r) {
  return r.leader_px + 2 * r.halo_px * 0.6;
}

void leader_end(const LabelRecord& r, double& x, double& y) {
  x = std::clamp(r.ax, r.x0, r.x1);
  y = std::clamp(r.ay, r.y0, r.y1);
}

namespace {

// One label: its leader, mark, halo and text, with `ctx` for the layout.
void draw_label(cairo_t* cr, PangoContext* ctx, const LabelRecord& r) {
  if (r.leader) draw_leader(cr, r);
  draw_mark(cr, r);
  PangoLayout* layout = make_layout(ctx, r.text);
  // The text sits inside its block, inset by the halo.
  cairo_move_to(cr, r.x0 + r.halo_px, r.y0 + r.halo_px);
  pango_cairo_layout_path(cr, layout);
  set_source(cr, r.halo_color, r.halo_opacity);
  cairo_set_line_width(cr, 2 * r.halo_px);
  cairo_stroke(cr);
  cairo_move_to(cr, r.x0 + r.halo_px, r.y0 + r.halo_px);
  set_source(cr, r.color, 1);
  pango_cairo_show_layout(cr, layout);
  g_object_unref(layout);
}

void draw_setup(cairo_t* cr) {
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
}

// The pixels a label can touch: its block, mark and leader, with the halo around them.
std::array<int, 4> label_rect(const LabelRecord& r, PixelWindow w) {
  const double pad = r.halo_px + r.mark_px + r.leader_px + 2;
  const double x0 = std::min(r.x0, r.ax) - pad, y0 = std::min(r.y0, r.ay) - pad;
  const double x1 = std::max(r.x1, r.ax) + pad, y1 = std::max(r.y1, r.ay) + pad;
  return {
      std::clamp(int(std::floor(x0)), w.x0, w.x1()), std::clamp(int(std::floor(y0)), w.y0, w.y1()),
      std::clamp(int(std::ceil(x1)), w.x0, w.x1()), std::clamp(int(std::ceil(y1)), w.y0, w.y1())};
}

// Cairo's ARGB32 (premultiplied, one native-endian word a pixel) as straight RGBA.
RgbaF from_cairo(uint32_t v) {
  const float a = float(v >> 24) / 255.0f;
  if (a <= 0) return {};
  const float k = 1.0f / (255.0f * a);
  return {{float((v >> 16) & 255) * k, float((v >> 8) & 255) * k, float(v & 255) * k}, a};
}

}  // namespace

void draw_labels(cairo_t* cr, std::span<const LabelRecord> records) {
  PangoContext* ctx = pango_cairo_create_context(cr);
  set_font_options(ctx);
  cairo_save(cr);
  draw_setup(cr);
  for (const LabelRecord& r : records) draw_label(cr, ctx, r);
  cairo_restore(cr);
  g_object_unref(ctx);
}

Image<Rgba8> paint_labels(const std::vector<LabelRecord>& records, PixelWindow window) {
  Image<Rgba8> out(window.width, window.height);
  // Each label on its own small surface, in parallel (placement keeps blocks, marks and leaders
  // apart, so the order they meet in does not matter), then put over the layer in order.
  std::vector<std::array<int, 4>> rects(records.size());
  std::vector<CairoSurfacePtr> surfaces(records.size());
  tbb::parallel_for(size_t(0), records.size(), [&](size_t k) {
    rects[k] = label_rect(records[k], window);
    const auto [x0, y0, x1, y1] = rects[k];
    if (x1 <= x0 || y1 <= y0) return;
    CairoSurfacePtr s(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, x1 - x0, y1 - y0));
    if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS)
      throw InternalError("cairo could not make an image for a label");
    cairo_t* cr = cairo_create(s.get());
    cairo_translate(cr, -x0, -y0);
    draw_labels(cr, std::span(&records[k], 1));  // Pango: this thread's font map
    cairo_destroy(cr);
    cairo_surface_flush(s.get());
    surfaces[k] = std::move(s);
  });
  tbb::parallel_for(window.y0, window.y1(), [&](int y) {
    for (size_t k = 0; k < records.size(); ++k) {
      const auto [x0, y0, x1, y1] = rects[k];
      if (y < y0 || y >= y1 || !surfaces[k]) continue;
      cairo_surface_t* s = surfaces[k].get();
      const auto* row = reinterpret_cast<const uint32_t*>(
          cairo_image_surface_get_data(s) +
          size_t(y - y0) * size_t(cairo_image_surface_get_stride(s)));
      for (int x = x0; x < x1; ++x) {
        if (row[x - x0] == 0) continue;
        Rgba8& p = out(x - window.x0, y - window.y0);
        const RgbaF o = over(from_cairo(row[x - x0]), to_rgbaf(p));
        p = to_rgba8(o.c, o.a);
      }
    }
  });
  return out;
}

}  // namespace panomap
