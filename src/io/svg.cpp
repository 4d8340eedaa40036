// The painting as layered SVG (issue "Vector output"): Inkscape layers in painting order,
// continuous-tone layers as embedded PNGs, strokes as one path each, trees as symbols, names
// as text. Coordinates carry one decimal; what repeats goes in style classes.
#include <fmt/format.h>
#include <glib.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "io/image_io.h"
#include "io/vector.h"

namespace panomap {
namespace {

using Out = std::back_insert_iterator<std::string>;

// A PNG of the image as a data: URI (written through the fast PNG settings of image_io).
std::string png_data_uri(const Image<Rgba8>& img) {
  const std::filesystem::path tmp =
      std::filesystem::temp_directory_path() /
      fmt::format("panomap_svg_{}_{}.png", ::getpid(), reinterpret_cast<uintptr_t>(&img));
  write_rgba(tmp.string(), img, true);
  std::ifstream in(tmp, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  in.close();
  std::error_code ec;
  std::filesystem::remove(tmp, ec);
  gchar* b64 = g_base64_encode(reinterpret_cast<const guchar*>(bytes.data()), bytes.size());
  std::string uri = std::string("data:image/png;base64,") + b64;
  g_free(b64);
  return uri;
}

std::string escape(const std::string& s) {
  gchar* e = g_markup_escape_text(s.c_str(), gssize(s.size()));
  std::string out(e);
  g_free(e);
  return out;
}

void rings(Out out, const std::vector<Ring>& rs, bool closed = true) {
  for (const Ring& r : rs) {
    if (r.empty()) continue;
    fmt::format_to(out, "M{:.1f} {:.1f}", r[0].x, r[0].y);
    for (size_t i = 1; i < r.size(); ++i) fmt::format_to(out, " {:.1f} {:.1f}", r[i].x, r[i].y);
    if (closed) *out++ = 'Z';
  }
}

// A ring in a symbol's unit box: three decimals (the box is about one unit wide).
void unit_ring(Out out, const Ring& r) {
  if (r.empty()) return;
  fmt::format_to(out, "M{:.3f} {:.3f}", r[0].x, r[0].y);
  for (size_t i = 1; i < r.size(); ++i) fmt::format_to(out, " {:.3f} {:.3f}", r[i].x, r[i].y);
  *out++ = 'Z';
}

void open_layer(Out out, const char* name) {
  fmt::format_to(out, "<g id=\"{0}\" inkscape:groupmode=\"layer\" inkscape:label=\"{0}\">\n", name);
}

void image_layer(Out out, const char* name, const Image<Rgba8>& img, int w, int h) {
  open_layer(out, name);
  fmt::format_to(out,
                 "<image x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" preserveAspectRatio=\"none\" "
                 "href=\"{}\"/>\n</g>\n",
                 w, h, png_data_uri(img));
}

// Rock or snow strokes: one filled outline each (a group of rim and core where the brush has
// a rim), in its colour at the opacity that lays its brush's paint.
void stroke_layer(Out out, const char* name, const std::vector<Stroke>& strokes,
                  const std::vector<Brush>& brushes) {
  const std::vector<BrushProfile> profiles = brush_profiles(brushes);
  open_layer(out, name);
  for (const Stroke& st : strokes) {
    if (st.brush >= profiles.size()) continue;
    const BrushProfile& pr = profiles[st.brush];
    const float opacity = st.opacity * pr.mean_alpha;
    if (has_rim(pr, st)) {
      // One group at the stroke's opacity: the whole outline in the rim's tone, the core over
      // it. (The rim as a stroke under the core reached past the brush's tapered tips, and as
      // an even-odd ring beside the core it left an antialiased seam: 2.6 and 1.6 DN over
      // Niehues's stroke pixels at 1600.)
      fmt::format_to(out, "<g opacity=\"{:.2f}\"><path fill=\"{}\" d=\"", opacity,
                     to_hex(painted(st, pr.rim_tone)));
      rings(out, stroke_outline(st, pr));
      if (has_lit_rim(pr, st)) {  // the lit side's half: its rim shows beside the core over it
        fmt::format_to(out, "\"/><path fill=\"{}\" d=\"",
                       to_hex(painted(st, lit_rim_tone(pr, st))));
        rings(out, stroke_outline(st, half_profile(pr, st.lit_side > 0)));
      }
      fmt::format_to(out, "\"/><path fill=\"{}\" d=\"", to_hex(painted(st, pr.core_tone)));
      rings(out, stroke_outline(st, pr, true));
      fmt::format_to(out, "\"/></g>\n");
      continue;
    }
    fmt::format_to(out, "<path class=\"s\" fill=\"{}\" fill-opacity=\"{:.2f}\" d=\"",
                   to_hex(painted(st, fill_tone(pr, st))), opacity);
    rings(out, stroke_outline(st, pr));
    fmt::format_to(out, "\"/>\n");
  }
  fmt::format_to(out, "</g>\n");
}

void tree_symbols(Out out, const std::array<std::vector<Brush>, kClassCount>& brushes,
                  std::array<std::vector<TreeSymbol>, kClassCount>& symbols) {
  for (size_t k = 0; k < kClassCount; ++k)
    for (size_t b = 0; b < brushes[k].size(); ++b) {
      const TreeSymbol s = tree_symbol(brushes[k][b]);
      fmt::format_to(out,
                     "<symbol id=\"t{}_{}\" overflow=\"visible\"><path fill=\"currentColor\" "
                     "fill-opacity=\"{:.2f}\" d=\"",
                     k, b, s.fill_opacity);
      unit_ring(out, s.silhouette);
      fmt::format_to(out, "\"/><path fill-opacity=\"{:.2f}\" d=\"",
                     s.shade_opacity * s.fill_opacity);
      unit_ring(out, s.shade);
      fmt::format_to(out, "\"/></symbol>\n");
      symbols[k].push_back(s);
    }
}

void tree_layer(Out out, const VectorPainting& p,
                const std::array<std::vector<TreeSymbol>, kClassCount>& symbols) {
  open_layer(out, "trees");
  for (const Tree& t : p.trees) {
    const auto& set = symbols[size_t(t.cls)];
    if (t.brush >= set.size()) continue;
    const float aspect = p.tree_brushes[size_t(t.cls)][t.brush].aspect();
    const TreeSymbol& sym = set[t.brush];
    const Rgb c = (t.color * sym.mean_tone + t.lift) * (1.0f / std::max(0.05f, sym.darkening));
    // The symbol's unit box from the tree's left edge, or, mirrored, back from its right.
    const float sx = t.mirrored ? -t.width : t.width;
    fmt::format_to(out,
                   "<use href=\"#t{}_{}\" transform=\"matrix({:.2f} 0 0 {:.2f} {:.1f} {:.1f})\" "
                   "color=\"{}\"/>\n",
                   int(t.cls), t.brush, sx, t.width, t.x - sx / 2, t.y - t.width * aspect,
                   to_hex(Rgb{clamp01(c.r), clamp01(c.g), clamp01(c.b)}));
  }
  fmt::format_to(out, "</g>\n");
}

void label_layer(Out out, const std::vector<LabelRecord>& labels) {
  open_layer(out, "labels");
  for (const LabelRecord& r : labels) {
    double sx, sy, ex, ey;
    if (leader_segment(r, sx, sy, ex, ey)) {
      fmt::format_to(out,
                     "<path class=\"l\" d=\"M{:.1f} {:.1f}L{:.1f} {:.1f}\" stroke=\"{}\" "
                     "stroke-opacity=\"{:.2f}\" stroke-width=\"{:.1f}\"/>\n",
                     sx, sy, ex, ey, to_hex(r.halo_color), r.halo_opacity, leader_halo_px(r));
      fmt::format_to(out,
                     "<path class=\"l\" d=\"M{:.1f} {:.1f}L{:.1f} {:.1f}\" stroke=\"{}\" "
                     "stroke-width=\"{:.1f}\"/>\n",
                     sx, sy, ex, ey, to_hex(r.leader_color), r.leader_px);
    }
    const MarkShape m = mark_shape(r);
    if (!m.lines.empty()) {
      fmt::format_to(out,
                     "<path class=\"m\" fill=\"{}\" stroke=\"{}\" stroke-opacity=\"{:.2f}\" "
                     "stroke-width=\"{:.1f}\" d=\"",
                     m.filled ? to_hex(r.color) : "none", to_hex(r.halo_color), r.halo_opacity,
                     m.halo_width_px);
      rings(out, m.lines, m.filled);
      fmt::format_to(out, "\"/>\n");
      if (!m.filled) {
        fmt::format_to(out, "<path class=\"l\" stroke=\"{}\" stroke-width=\"{:.1f}\" d=\"",
                       to_hex(r.color), m.line_width_px);
        rings(out, m.lines, false);
        fmt::format_to(out, "\"/>\n");
      }
    }
    const double cx = (r.x0 + r.x1) / 2, top = r.y0 + r.halo_px;
    fmt::format_to(out,
                   "<text class=\"t\" x=\"{:.1f}\" y=\"{:.1f}\" font-family=\"{}\" "
                   "font-size=\"{:.1f}\"{} fill=\"{}\" stroke=\"{}\" stroke-opacity=\"{:.2f}\" "
                   "stroke-width=\"{:.1f}\">{}",
                   cx, top + r.baseline[0], escape(r.text.font), r.text.size_px,
                   r.text.italic ? " font-style=\"italic\"" : "", to_hex(r.color),
                   to_hex(r.halo_color), r.halo_opacity, 2 * r.halo_px, escape(r.text.name));
    if (!r.text.second.empty())
      fmt::format_to(out, "<tspan x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"{:.1f}\">{}</tspan>", cx,
                     top + r.baseline[1], r.text.second_size_px, escape(r.text.second));
    fmt::format_to(out, "</text>\n");
  }
  fmt::format_to(out, "</g>\n");
}

}  // namespace

void write_svg(const std::string& path, const VectorPainting& p) {
  std::string svg;
  Out out(svg);
  fmt::format_to(out,
                 "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                 "<svg xmlns=\"http://www.w3.org/2000/svg\" "
                 "xmlns:xlink=\"http://www.w3.org/1999/xlink\" "
                 "xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" "
                 "width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\">\n<defs>\n"
                 "<style>.s{{stroke:none}}"
                 ".l{{fill:none;stroke-linecap:round}}"
                 ".m{{stroke-linejoin:round;paint-order:stroke}}"
                 ".t{{text-anchor:middle;stroke-linejoin:round;paint-order:stroke}}</style>\n",
                 p.width, p.height);
  std::array<std::vector<TreeSymbol>, kClassCount> symbols;
  if (!p.trees_raster) tree_symbols(out, p.tree_brushes, symbols);
  // librsvg (rsvg-convert, GNOME's viewers) refuses files with more than 500 000 references.
  if (!p.trees_raster && p.trees.size() > 450'000)
    spdlog::warn(
        "{}: {} trees as <use> elements; Inkscape and Illustrator open it, librsvg "
        "refuses more than 500000 (--svg-trees raster embeds them as one image)",
        path, p.trees.size());
  // The water strokes are clipped to the water, as the raster painter clips them.
  Image<Rgba8> mask(p.width, p.height);
  for (size_t i = 0; i < mask.size(); ++i)
    if (p.water_mask[i]) mask[i] = {255, 255, 255, 255};
  fmt::format_to(
      out,
      "<mask id=\"water_mask\" maskUnits=\"userSpaceOnUse\" x=\"0\" y=\"0\" "
      "width=\"{}\" height=\"{}\"><image width=\"{}\" height=\"{}\" href=\"{}\"/></mask>\n"
      "</defs>\n",
      p.width, p.height, p.width, p.height, png_data_uri(mask));
  image_layer(out, "sky", p.sky, p.width, p.height);
  image_layer(out, "base", p.base, p.width, p.height);
  open_layer(out, "water");
  fmt::format_to(out, "<g mask=\"url(#water_mask)\">\n");
  for (const Stroke& st : p.water) {
    fmt::format_to(out, "<path class=\"s\" fill=\"{}\" fill-opacity=\"{:.2f}\" d=\"",
                   to_hex(painted(st, 1)), st.opacity);
    rings(out, water_outline(st));
    fmt::format_to(out, "\"/>\n");
  }
  fmt::format_to(out, "</g>\n</g>\n");
  stroke_layer(out, "rock", p.rock, p.rock_brushes);
  stroke_layer(out, "snow", p.snow, p.snow_brushes);
  if (p.trees_raster)
    image_layer(out, "trees", *p.trees_raster, p.width, p.height);
  else
    tree_layer(out, p, symbols);
  label_layer(out, p.labels);
  fmt::format_to(out, "</svg>\n");
  write_text(path, svg);
}

}  // namespace panomap
