// The painting as PDF through Cairo (issue "Vector output"): the SVG's content in its order,
// the continuous-tone layers as full-resolution images, strokes as filled outlines, names as
// real text (Pango draws them, so the PDF carries the fonts and the text can be searched).
#include <cairo-pdf.h>
#include <tbb/parallel_for.h>

#include <memory>

#include "core/check.h"
#include "core/oiio.h"
#include "io/image_io.h"
#include "io/vector.h"

namespace panomap {
namespace {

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

// The sky under the base, as one opaque RGB image: nothing is drawn between them, and an image
// without alpha needs no soft mask.
CairoSurfacePtr opaque_ground(const Image<Rgba8>& sky, const Image<Rgba8>& base) {
  CairoSurfacePtr s(cairo_image_surface_create(CAIRO_FORMAT_RGB24, base.width(), base.height()));
  if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS)
    throw InternalError("cairo could not make an image for the PDF");
  unsigned char* data = cairo_image_surface_get_data(s.get());
  const int stride = cairo_image_surface_get_stride(s.get());
  tbb::parallel_for(0, base.height(), [&](int y) {
    auto* row = reinterpret_cast<uint32_t*>(data + size_t(y) * size_t(stride));
    for (int x = 0; x < base.width(); ++x) {
      const Rgba8 b = base(x, y), k = sky(x, y);
      auto over = [&](uint8_t top, uint8_t under) {
        return uint32_t((top * b.a + under * (255 - b.a) + 127) / 255);
      };
      row[x] = 0xff000000u | over(b.r, k.r) << 16 | over(b.g, k.g) << 8 | over(b.b, k.b);
    }
  });
  cairo_surface_mark_dirty(s.get());
  return s;
}

// The painting's pixels are shown as pixels (/Interpolate false): the page is at the render's
// own resolution, and a viewer's smoothing would blur the brushwork against the PNG.
void set_source_pixels(cairo_t* cr, cairo_surface_t* s) {
  cairo_set_source_surface(cr, s, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
}
void mask_pixels(cairo_t* cr, cairo_surface_t* s) {
  cairo_pattern_t* m = cairo_pattern_create_for_surface(s);
  cairo_pattern_set_filter(m, CAIRO_FILTER_NEAREST);
  cairo_mask(cr, m);
  cairo_pattern_destroy(m);
}

// An RGB24 surface as JPEG, attached as its mime data: Cairo then embeds the JPEG as it is
// (DCTDecode) instead of deflating the pixels. The ground and the trees are continuous tone
// (soft tone blends, aerial perspective, brush shading), which zlib deflates slowly and poorly:
// on one core that was most of the PDF's time and size.
void attach_jpeg(cairo_surface_t* s, int quality) {
  const int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  std::vector<unsigned char> rgb(size_t(w) * size_t(h) * 3);
  tbb::parallel_for(0, h, [&](int y) {
    const auto* row = reinterpret_cast<const uint32_t*>(data + size_t(y) * size_t(stride));
    unsigned char* out = &rgb[size_t(y) * size_t(w) * 3];
    for (int x = 0; x < w; ++x) {
      out[3 * x] = uint8_t(row[x] >> 16);
      out[3 * x + 1] = uint8_t(row[x] >> 8);
      out[3 * x + 2] = uint8_t(row[x]);
    }
  });
  auto jpeg = std::make_unique<std::vector<unsigned char>>();
  if (const std::string err = oiio::api().encode_jpeg(w, h, rgb.data(), quality, jpeg.get());
      !err.empty())
    throw InternalError("OpenImageIO could not encode a layer as JPEG: " + err);
  std::vector<unsigned char>* bytes = jpeg.release();
  cairo_surface_set_mime_data(
      s, CAIRO_MIME_TYPE_JPEG, bytes->data(), bytes->size(),
      [](void* v) { delete static_cast<std::vector<unsigned char>*>(v); }, bytes);
}

// The tree layer as a JPEG colour image under a deflated 8-bit alpha mask. Where there is no
// tree the colour is the ground's, so the JPEG has no hard edges to ring at the trees' rims.
void paint_trees_image(cairo_t* cr, const Image<Rgba8>& trees, cairo_surface_t* ground) {
  const int w = trees.width(), h = trees.height();
  CairoSurfacePtr color(cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h));
  CairoSurfacePtr alpha(cairo_image_surface_create(CAIRO_FORMAT_A8, w, h));
  if (cairo_surface_status(color.get()) != CAIRO_STATUS_SUCCESS ||
      cairo_surface_status(alpha.get()) != CAIRO_STATUS_SUCCESS)
    throw InternalError("cairo could not make an image for the PDF");
  unsigned char *c = cairo_image_surface_get_data(color.get()),
                *a = cairo_image_surface_get_data(alpha.get());
  const unsigned char* g = cairo_image_surface_get_data(ground);
  const size_t cs = size_t(cairo_image_surface_get_stride(color.get())),
               as = size_t(cairo_image_surface_get_stride(alpha.get())),
               gs = size_t(cairo_image_surface_get_stride(ground));
  tbb::parallel_for(0, h, [&](int y) {
    auto* crow = reinterpret_cast<uint32_t*>(c + size_t(y) * cs);
    const auto* grow = reinterpret_cast<const uint32_t*>(g + size_t(y) * gs);
    for (int x = 0; x < w; ++x) {
      const Rgba8 p = trees(x, y);
      crow[x] = p.a ? 0xff000000u | uint32_t(p.r) << 16 | uint32_t(p.g) << 8 | p.b : grow[x];
      a[size_t(y) * as + size_t(x)] = p.a;
    }
  });
  cairo_surface_mark_dirty(color.get());
  cairo_surface_mark_dirty(alpha.get());
  attach_jpeg(color.get(), 92);
  set_source_pixels(cr, color.get());
  mask_pixels(cr, alpha.get());
}

void add_rings(cairo_t* cr, const std::vector<Ring>& rings) {
  for (const Ring& r : rings) {
    if (r.empty()) continue;
    cairo_move_to(cr, r[0].x, r[0].y);
    for (size_t i = 1; i < r.size(); ++i) cairo_line_to(cr, r[i].x, r[i].y);
    cairo_close_path(cr);
  }
}

void fill_rings(cairo_t* cr, const std::vector<Ring>& rings, Rgb c, double alpha) {
  add_rings(cr, rings);
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
  cairo_fill(cr);
}

void strokes(cairo_t* cr, const std::vector<Stroke>& set, const std::vector<Brush>& brushes) {
  const std::vector<BrushProfile> profiles = brush_profiles(brushes);
  for (const Stroke& st : set) {
    if (st.brush >= profiles.size()) continue;
    const BrushProfile& pr = profiles[st.brush];
    const double opacity = st.opacity * pr.mean_alpha;
    if (!has_rim(pr, st)) {
      fill_rings(cr, stroke_outline(st, pr), painted(st, fill_tone(pr, st)), opacity);
      continue;
    }
    // The core, then the rim as the ring between the outline and the core (even-odd): two
    // fills that do not overlap, exact at any opacity without a transparency group per stroke
    // (and poppler draws it closer to the painting than the core over the whole outline).
    const std::vector<Ring> core = stroke_outline(st, pr, true);
    fill_rings(cr, core, painted(st, pr.core_tone), opacity);
    auto ring = [&](const BrushProfile& p, const std::vector<Ring>& inner, float tone) {
      add_rings(cr, stroke_outline(st, p));
      add_rings(cr, inner);
      cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
      const Rgb c = painted(st, tone);
      cairo_set_source_rgba(cr, c.r, c.g, c.b, opacity);
      cairo_fill(cr);
      cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
    };
    if (!has_lit_rim(pr, st)) {
      ring(pr, core, pr.rim_tone);
      continue;
    }
    // Each side's rim as its own ring: the halves meet on the core's centre line, inside it.
    const BrushProfile lit = half_profile(pr, st.lit_side > 0),
                       dark = half_profile(pr, st.lit_side < 0);
    ring(dark, stroke_outline(st, dark, true), pr.rim_tone);
    ring(lit, stroke_outline(st, lit, true), lit_rim_tone(pr, st));
  }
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
    CairoSurfacePtr ground = opaque_ground(p.sky, p.base);
    attach_jpeg(ground.get(), 95);
    set_source_pixels(cr, ground.get());
    cairo_paint(cr);
    // Water strokes, clipped to the water as the raster painter clips them.
    cairo_push_group(cr);
    for (const Stroke& st : p.water) fill_rings(cr, water_outline(st), painted(st, 1), st.opacity);
    cairo_pop_group_to_source(cr);
    CairoSurfacePtr mask = to_cairo_mask(p.water_mask);
    mask_pixels(cr, mask.get());
    strokes(cr, p.rock, p.rock_brushes);
    strokes(cr, p.snow, p.snow_brushes);
    if (p.trees_raster) paint_trees_image(cr, *p.trees_raster, ground.get());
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
