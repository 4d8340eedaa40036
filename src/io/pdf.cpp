// The painting as PDF through Cairo (issue "Vector output"): the SVG's content in its order,
// the continuous-tone layers as full-resolution images, strokes as filled outlines, names as
// real text (Pango draws them, so the PDF carries the fonts and the text can be searched).
#include <cairo-pdf.h>
#include <tbb/parallel_for.h>

#include "core/check.h"
#include "io/image_io.h"
#include "io/vector.h"

namespace panomap {
namespace {

// A straight-alpha RGBA image as Cairo's premultiplied ARGB32.
CairoSurfacePtr to_cairo(const Image<Rgba8>& img) {
  CairoSurfacePtr s(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, img.width(), img.height()));
  if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS)
    throw InternalError("cairo could not make an image for the PDF");
  unsigned char* data = cairo_image_surface_get_data(s.get());
  const int stride = cairo_image_surface_get_stride(s.get());
  tbb::parallel_for(0, img.height(), [&](int y) {
    auto* row = reinterpret_cast<uint32_t*>(data + size_t(y) * size_t(stride));
    for (int x = 0; x < img.width(); ++x) {
      const Rgba8 p = img(x, y);
      auto pre = [&](uint8_t c) { return uint32_t((c * p.a + 127) / 255); };
      row[x] = uint32_t(p.a) << 24 | pre(p.r) << 16 | pre(p.g) << 8 | pre(p.b);
    }
  });
  cairo_surface_mark_dirty(s.get());
  return s;
}

CairoSurfacePtr to_cairo_mask(const Image<uint8_t>& m) {
  CairoSurfacePtr s(cairo_image_surface_create(CAIRO_FORMAT_A8, m.width(), m.height()));
  unsigned char* data = cairo_image_surface_get_data(s.get());
  const int stride = cairo_image_surface_get_stride(s.get());
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x)
      data[size_t(y) * size_t(stride) + size_t(x)] = m(x, y) ? 255 : 0;
  cairo_surface_mark_dirty(s.get());
  return s;
}

void paint_image(cairo_t* cr, const Image<Rgba8>& img) {
  CairoSurfacePtr s = to_cairo(img);
  cairo_set_source_surface(cr, s.get(), 0, 0);
  cairo_paint(cr);
}

void fill_rings(cairo_t* cr, const std::vector<Ring>& rings, Rgb c, double alpha) {
  for (const Ring& r : rings) {
    if (r.empty()) continue;
    cairo_move_to(cr, r[0].x, r[0].y);
    for (size_t i = 1; i < r.size(); ++i) cairo_line_to(cr, r[i].x, r[i].y);
    cairo_close_path(cr);
  }
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
  cairo_fill(cr);
}

void strokes(cairo_t* cr, const std::vector<Stroke>& set, const std::vector<Brush>& brushes) {
  std::vector<BrushProfile> profiles;
  for (const Brush& b : brushes) profiles.push_back(brush_profile(b));
  for (const Stroke& st : set)
    if (st.brush < profiles.size())
      fill_rings(cr, stroke_outline(st, profiles[st.brush]), st.color,
                 st.opacity * profiles[st.brush].mean_alpha);
}

}  // namespace

void write_pdf(const std::string& path, const VectorPainting& p) {
  const double dpi = p.dpi > 0 ? p.dpi : 300;
  write_atomically(path, [&](const std::string& tmp) {
    CairoSurfacePtr pdf(
        cairo_pdf_surface_create(tmp.c_str(), p.width * 72.0 / dpi, p.height * 72.0 / dpi));
    if (cairo_surface_status(pdf.get()) != CAIRO_STATUS_SUCCESS)
      throw InputError(path + ": cannot write the PDF here");
    cairo_pdf_surface_set_metadata(pdf.get(), CAIRO_PDF_METADATA_CREATOR, "panomap");
    cairo_t* cr = cairo_create(pdf.get());
    cairo_scale(cr, 72.0 / dpi, 72.0 / dpi);  // user space: the picture's pixels
    paint_image(cr, p.sky);
    paint_image(cr, p.base);
    // Water strokes, clipped to the water as the raster painter clips them.
    cairo_push_group(cr);
    for (const Stroke& st : p.water) fill_rings(cr, water_outline(st), st.color, st.opacity);
    cairo_pop_group_to_source(cr);
    CairoSurfacePtr mask = to_cairo_mask(p.water_mask);
    cairo_mask_surface(cr, mask.get(), 0, 0);
    strokes(cr, p.rock, p.rock_brushes);
    strokes(cr, p.snow, p.snow_brushes);
    if (p.trees_raster) paint_image(cr, *p.trees_raster);
    draw_labels(cr, p.labels);
    cairo_show_page(cr);
    const cairo_status_t status = cairo_status(cr);
    cairo_destroy(cr);
    cairo_surface_finish(pdf.get());
    if (status != CAIRO_STATUS_SUCCESS || cairo_surface_status(pdf.get()) != CAIRO_STATUS_SUCCESS)
      throw InternalError(std::string("cairo failed writing the PDF: ") +
                          cairo_status_to_string(status));
  });
}

}  // namespace panomap
