// Vector output (issue "Vector output"): the SVG's layers and element counts against --stats,
// librsvg's rendering of it against the PNG painting, and the PDF's page and text.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "io/image_io.h"
#include "io/vector.h"
#include "labels/text.h"
#include "strokes/brush.h"
#include "strokes/painters.h"

namespace panomap {
using namespace test;

namespace {

std::string command_output(const std::string& cmd) {
  const std::string out = temp_dir() + "/cmd.txt";
  const int rc = std::system((cmd + " >" + out + " 2>&1").c_str());
  return rc == 0 ? slurp(out) : std::string();
}

double polygon_area(const Ring& r) {
  double a = 0;
  for (size_t i = 0; i < r.size(); ++i) {
    const Vec2 p = r[i], q = r[(i + 1) % r.size()];
    a += double(p.x) * q.y - double(q.x) * p.y;
  }
  return std::abs(a) / 2;
}

Brush solid_brush(int w, int h, bool lit_from_left) {
  Brush b;
  b.alpha = Image<float>(w, h, 1.0f);
  b.tone = Image<float>(w, h, 1.0f);
  if (lit_from_left)
    for (int y = 0; y < h; ++y)
      for (int x = w / 2; x < w; ++x) b.tone(x, y) = 0.5f;
  return b;
}

// Mean absolute difference over the RGB channels, overall and where `mask` holds.
std::pair<double, double> mean_difference(const Image<Rgba8>& a, const Image<Rgba8>& b,
                                          const std::vector<uint8_t>& mask) {
  double all = 0, in = 0;
  size_t n_in = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double d =
        (std::abs(a[i].r - b[i].r) + std::abs(a[i].g - b[i].g) + std::abs(a[i].b - b[i].b)) / 3.0;
    all += d;
    if (mask[i]) in += d, ++n_in;
  }
  return {all / double(a.size()), n_in ? in / double(n_in) : 0};
}

// A small painting of only `base`, `strokes` (as rock) and `labels`, written as SVG into `dir`
// and drawn by librsvg.
Image<Rgba8> svg_drawn(const std::string& dir, const Image<Rgba8>& base,
                       const std::vector<Stroke>& strokes, const std::vector<Brush>& brushes,
                       const std::vector<LabelRecord>& labels) {
  const int W = base.width(), H = base.height();
  const Image<Rgba8> sky(W, H, Rgba8{255, 255, 255, 255});
  const Image<uint8_t> water_mask(W, H, 0);
  const std::vector<Stroke> none;
  const std::vector<Tree> no_trees;
  const std::array<std::vector<Brush>, kClassCount> no_tree_brushes{};
  write_svg(dir + "/s.svg", {W, H, 0, sky, base, none, water_mask, strokes, brushes, none, brushes,
                             no_trees, no_tree_brushes, nullptr, labels});
  EXPECT_EQ(std::system(("rsvg-convert " + dir + "/s.svg -o " + dir + "/s.png").c_str()), 0);
  return read_rgba(dir + "/s.png");
}

}  // namespace

TEST(Vector, StrokeOutlineHasTheStrokesWidthAndOnlyItsVisibleRuns) {
  Stroke st;
  for (int k = 0; k <= 40; ++k) st.path.push_back({10.0f + k, 20.0f});
  st.width = 6;
  st.runs = {{0, 10}, {20, 41}};
  const BrushProfile full = brush_profile(solid_brush(32, 8, false));
  const std::vector<Ring> rings = stroke_outline(st, full);
  ASSERT_EQ(rings.size(), 2u);  // one ring per visible run
  // Each run covers its points and half a step on either side, at the full width.
  EXPECT_NEAR(polygon_area(rings[0]), 10 * 6, 3);
  EXPECT_NEAR(polygon_area(rings[1]), 21 * 6, 3);
  for (const Ring& r : rings)
    for (const Vec2& p : r) EXPECT_NEAR(std::abs(p.y - 20), 3, 0.3);
  // A brush a third as wide draws a third of the area.
  Brush thin = solid_brush(32, 9, false);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 32; ++x) thin.alpha(x, y) = y >= 3 && y < 6;
  EXPECT_NEAR(polygon_area(stroke_outline(st, brush_profile(thin))[1]), 21 * 2, 3);
}

// A shipped rock or snow brush's SVG stroke, drawn by librsvg, against the raster painter's,
// pixel by pixel over the stroke, down to the narrowest rimmed stroke (2.5 px), with and
// without a lit rim. A fixed
// quarter-pixel outline simplification narrowed a 2.5 px stroke's core by a third in its
// middle while its tapered ends kept the area: 7.7-11.5 DN at 2.5 px, 8.9 for Niehues' cliff
// brush at 8 px.
TEST(Vector, SvgStrokeMatchesTheRasterStroke) {
  const int W = 200, H = 60;
  const Image<Rgba8> base(W, H, Rgba8{90, 110, 80, 255});
  const std::string dir = fresh_dir("svg_stroke");
  for (const char* f : {"berann/cliff_1.png", "berann/cliff_3.png", "snow_1.png",
                        "niehues/cliff_1.png", "niehues/snow_2.png"}) {
    const std::vector<Brush> brushes{load_brush(std::string(PANOMAP_SOURCE_DIR) + "/brushes/" + f)};
    for (float w : {2.5f, 4.0f, 8.0f}) {
      std::vector<Stroke> strokes;  // a row of them, each at its own sub-pixel offset
      for (int k = 0; k < 12; ++k) {
        Stroke st;
        for (int i = 0; i < 30; ++i)
          st.path.push_back({10.5f + 15.37f * float(k) + 0.1f * float(i), 10.5f + 1.3f * float(i)});
        st.runs = {{0u, 30u}};
        st.width = w;
        st.color = {0.9f, 0.92f, 1.0f};
        if (k % 2) st.color = {0.45f, 0.46f, 0.5f}, st.lift = {0.4f, 0.42f, 0.45f};  // far: hazed
        if (k % 3 == 1) st.lit_side = k % 2 ? 1.8f : -1.8f;  // a lit rim, on either side
        strokes.push_back(std::move(st));
      }
      const Image<Rgba8> svg = svg_drawn(dir, base, strokes, brushes, {}),
                         layer = paint_strokes(strokes, brushes, W, H);
      Image<Rgba8> png = base;
      std::vector<uint8_t> mask(png.size());
      for (size_t i = 0; i < png.size(); ++i) {
        paint_over(png[i], Rgb{layer[i].r / 255.f, layer[i].g / 255.f, layer[i].b / 255.f},
                   layer[i].a / 255.f);
        mask[i] = layer[i].a > 0;
      }
      const double on = mean_difference(png, svg, mask).second;
      // The raster's splat softens a rim by about a pixel that librsvg draws crisp: the
      // wider a rimmed stroke, the more of that stays, as in the map (SvgLayersCountsAndFidelity).
      EXPECT_LE(on, w < 3 ? 7.5 : 8.5) << f << " at " << w << " px: mean DN over the stroke";
    }
  }
}

// A rimmed brush's profile: the core's tone, the rim's, and the mean over both that a rimless
// (narrow) stroke is filled with, as the raster painter paints it (Brush::tone_across).
TEST(Vector, BrushProfileHasTheMeanToneForRimlessStrokes) {
  Brush b = solid_brush(32, 8, false);
  for (int x = 0; x < 32; ++x) b.tone(x, 0) = b.tone(x, 7) = 0.5f;  // a rim of 1/8 each side
  const BrushProfile pr = brush_profile(b);
  EXPECT_GT(pr.rim, 0);
  EXPECT_GT(pr.core_tone, 0.95);  // the tone is sampled bilinearly, so a little blurred
  EXPECT_LT(pr.rim_tone, 0.6);
  EXPECT_NEAR(pr.mean_tone, 0.875, 0.01);
  EXPECT_NEAR(pr.mean_tone, b.tone_across(0.5f), 0.01);
}

// A brush opaque in its body with a soft edge: its half-alpha outline, filled opaque, lays the
// paint the raster painter lays (the edge's paint outside the outline balances what the outline
// lacks inside); the mean alpha within the outline would lay 8 % less.
TEST(Vector, BrushProfileOpacityKeepsTheBrushsPaint) {
  Brush b = solid_brush(32, 16, false);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 32; ++x) b.alpha(x, y) = b.alpha(x, 15 - y) = (float(y) + 0.5f) / 4;
  const BrushProfile pr = brush_profile(b);
  EXPECT_NEAR(pr.hi[12] - pr.lo[12], 0.75, 0.03);                    // rows 2-13 reach half alpha
  EXPECT_NEAR(pr.mean_alpha * (pr.hi[12] - pr.lo[12]), 0.75, 0.02);  // the paint: 12 rows of 16
  EXPECT_LE(pr.mean_alpha, 1);
}

TEST(Vector, TreeSymbolKeepsTheBrushesCoverageAndMeanTone) {
  const TreeSymbol s = tree_symbol(solid_brush(20, 40, true));
  EXPECT_NEAR(polygon_area(s.silhouette), 2.0, 0.05);  // unit width, aspect 2
  EXPECT_NEAR(polygon_area(s.shade), 1.0, 0.05);       // the darker half
  EXPECT_NEAR(s.mean_tone, 0.75, 0.02);
  EXPECT_NEAR(s.fill_opacity, 1, 1e-6);
  // Light half at full colour, dark half under the overlay: the mean is the brush's.
  EXPECT_NEAR(s.darkening * 1.0, s.mean_tone, 0.02);
  EXPECT_NEAR(s.shade_opacity, 0.5, 0.05);  // (1 - 0.75 / 1) / 0.5
}

// A tree lit from the right in the picture (Tree::mirrored) is drawn as the mirrored symbol:
// in librsvg's picture, as in the raster, its right half is the lighter one.
TEST(Vector, SvgMirroredTreeIsLitFromTheRight) {
  const int W = 80, H = 60;
  const Image<Rgba8> white(W, H, Rgba8{255, 255, 255, 255});
  const Image<uint8_t> water_mask(W, H, 0);
  const std::vector<Stroke> none;
  const std::vector<Brush> no_brushes;
  const std::vector<LabelRecord> no_labels;
  std::array<std::vector<Brush>, kClassCount> tree_brushes{};
  tree_brushes[size_t(Class::evergreen)] = {solid_brush(20, 40, true)};
  std::vector<Tree> trees(2);
  for (int k = 0; k < 2; ++k) {
    trees[size_t(k)].x = 20 + 40 * k;
    trees[size_t(k)].y = 50;
    trees[size_t(k)].width = 16;
    trees[size_t(k)].cls = Class::evergreen;
    trees[size_t(k)].color = {0.9f, 0.9f, 0.9f};
  }
  trees[1].mirrored = true;
  const std::string dir = fresh_dir("svg_mirrored_tree");
  write_svg(dir + "/t.svg", {W, H, 0, white, white, none, water_mask, none, no_brushes, none,
                             no_brushes, trees, tree_brushes, nullptr, no_labels});
  ASSERT_EQ(std::system(("rsvg-convert " + dir + "/t.svg -o " + dir + "/t.png").c_str()), 0);
  const Image<Rgba8> svg = read_rgba(dir + "/t.png");
  const Image<Rgba8> raster = paint_trees(trees, tree_brushes, W, H);
  for (int k = 0; k < 2; ++k) {
    const int cx = 20 + 40 * k;
    double svg_l = 0, svg_r = 0, ras_l = 0, ras_r = 0;
    for (int y = 20; y < 48; ++y)
      for (int d = 1; d < 7; ++d) {
        svg_l += svg(cx - d, y).g, svg_r += svg(cx + d - 1, y).g;
        ras_l += raster(cx - d, y).g, ras_r += raster(cx + d - 1, y).g;
      }
    if (k == 0) {
      EXPECT_GT(svg_l, svg_r * 1.3);
      EXPECT_GT(ras_l, ras_r * 1.3);
    } else {
      EXPECT_GT(svg_r, svg_l * 1.3);
      EXPECT_GT(ras_r, ras_l * 1.3);
    }
  }
}

// A summit mark is its colour on a halo, in the SVG as in the PNG (which strokes the halo
// first). Sizes are Niehues' at 1600 px, where a halo stroked over the fill left the triangle
// hollow.
TEST(Vector, SvgMarkIsFilledOverItsHalo) {
  const int W = 40, H = 40;
  LabelRecord r;
  r.text = {"", "", "Noto Sans", 10, 8};
  r.x0 = 2, r.y0 = 2, r.x1 = 4, r.y1 = 4;
  r.ax = 20, r.ay = 20;
  r.mark = LabelMark::triangle;
  r.mark_px = 6.3;
  r.color = {0.1f, 0.1f, 0.12f};
  r.halo_color = {1, 1, 1};
  r.halo_px = 1.64, r.halo_opacity = 1;
  const std::vector<LabelRecord> labels{r};
  const Image<Rgba8> svg = svg_drawn(fresh_dir("svg_mark"), Image<Rgba8>(W, H, {120, 160, 90, 255}),
                                     {}, {}, labels),
                     png = paint_labels(labels, W, H);
  // Pixels near the mark's colour (the base is lighter), in each.
  int dark_svg = 0, dark_png = 0;
  for (int y = 10; y < 30; ++y)
    for (int x = 10; x < 30; ++x) {
      const Rgba8 s = svg(x, y), p = png(x, y);
      dark_svg += s.r + s.g + s.b < 3 * 80;
      dark_png += p.a > 128 && p.r + p.g + p.b < 3 * 80;
    }
  EXPECT_GE(dark_png, 8);
  EXPECT_NEAR(dark_svg, dark_png, 0.25 * dark_png);
}

// Where the rock, snow or water layer of a run's --layers folder paints.
std::vector<uint8_t> stroke_pixels(const std::string& dir, size_t size) {
  std::vector<uint8_t> strokes(size, 0);
  for (const char* n : {"rock", "snow", "water"}) {
    const Image<Rgba8> l = read_rgba(dir + "/" + n + ".png");
    for (size_t i = 0; i < l.size(); ++i) strokes[i] |= l[i].a > 0;
  }
  return strokes;
}

// A vector file's rendering against the PNG painting (final.png) of the same run: the issue's
// bounds, a mean of 3 DN over the picture and 8 DN over stroke pixels.
void expect_matches_painting(const std::string& dir, const std::string& rendering) {
  const Image<Rgba8> png = read_rgba(dir + "/final.png"), other = read_rgba(rendering);
  ASSERT_EQ(other.width(), png.width());
  ASSERT_EQ(other.height(), png.height());
  const auto [all, on_strokes] = mean_difference(png, other, stroke_pixels(dir, png.size()));
  EXPECT_LE(all, 3) << rendering << ": mean DN";
  EXPECT_LE(on_strokes, 8) << rendering << ": mean DN over stroke pixels";
  const std::string name = rendering.substr(rendering.find_last_of('/') + 1);
  testing::Test::RecordProperty(name + " mean_dn", std::to_string(all));
  testing::Test::RecordProperty(name + " mean_dn_strokes", std::to_string(on_strokes));
}

// The SVG has the seven layers in painting order, one object per stroke, one <use> per tree, one
// <text> per placed name; librsvg draws it close to the PNG painting (at the 1600 x 1000).
TEST(Vector, SvgLayersCountsAndFidelity) {
  const std::string dir = fresh_dir("svg");
  const std::string args = "render " + repo_data("mt_rainier_srtm3.tif") +
                           " --size 1600x1000 --quiet --labels " +
                           repo_data("rainier_places.geojson");
  CliRun r = run(args + " -o " + dir + "/map.svg --layers " + dir + " --stats " + dir + "/s.json");
  ASSERT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
  const std::string listing = command_output("/usr/bin/python3 " + std::string(PANOMAP_SOURCE_DIR) +
                                             "/tests/tools/svg_layers.py " + dir + "/map.svg");
  ASSERT_FALSE(listing.empty()) << "the SVG does not parse";
  const nlohmann::json svg = nlohmann::json::parse(listing);
  const nlohmann::json stats = nlohmann::json::parse(slurp(dir + "/s.json"));
  std::vector<std::string> labels;
  for (const auto& l : svg["layers"]) labels.push_back(l["label"]);
  EXPECT_EQ(labels,
            (std::vector<std::string>{"sky", "base", "water", "rock", "snow", "trees", "labels"}));
  const auto& L = svg["layers"];
  EXPECT_EQ(L[0]["image"], 1);
  EXPECT_EQ(L[1]["image"], 1);
  EXPECT_EQ(L[2]["path"], stats["strokes"]["water"]["count"]);
  // One object per stroke: a path, or a group of the rim's path, the lit rim's (if it has
  // one) and the core's.
  EXPECT_EQ(L[3]["objects"], stats["strokes"]["rock"]["count"]);
  EXPECT_EQ(L[4]["objects"], stats["strokes"]["snow"]["count"]);
  EXPECT_GT(L[3]["objects"].get<int>(), 100);
  EXPECT_GE(L[3]["path"], L[3]["objects"]);
  EXPECT_LE(L[3]["path"], 3 * L[3]["objects"].get<int>());
  EXPECT_EQ(L[5]["use"], stats["trees"]["count"]);
  int placed = 0;
  for (const auto& l : stats["labels"]) placed += l["placed"].get<bool>();
  EXPECT_EQ(L[6]["text"], placed);
  EXPECT_GT(placed, 3);
  // librsvg's picture against the PNG painting (final.png of the same run).
  ASSERT_EQ(std::system(("rsvg-convert " + dir + "/map.svg -o " + dir + "/rsvg.png").c_str()), 0);
  expect_matches_painting(dir, dir + "/rsvg.png");
  // With the trees as one image, the rest matches as closely.
  ASSERT_EQ(run(args + " --svg-trees raster -o " + dir + "/raster_trees.svg").code, 0);
  ASSERT_EQ(
      std::system(("rsvg-convert " + dir + "/raster_trees.svg -o " + dir + "/rsvg2.png").c_str()),
      0);
  expect_matches_painting(dir, dir + "/rsvg2.png");
}

TEST(Vector, PdfHasThePrintPageSizeAndRealText) {
  const std::string dir = fresh_dir("pdf");
  CliRun r = run("render " + repo_data("mt_rainier_srtm3.tif") +
                 " --print 20x12.5cm --dpi 80 --quiet --labels " +
                 repo_data("rainier_places.geojson") + " -o " + dir + "/map.pdf");
  ASSERT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
  const std::string info = command_output("pdfinfo " + dir + "/map.pdf");
  ASSERT_FALSE(info.empty()) << "pdfinfo cannot open the PDF";
  // 20 x 12.5 cm = 566.9 x 354.3 pt (at 80 dpi: 630 x 394 px, so within a pixel's 0.9 pt).
  double w = 0, h = 0;
  const size_t at = info.find("Page size:");
  ASSERT_NE(at, std::string::npos) << info;
  ASSERT_EQ(std::sscanf(info.c_str() + at, "Page size: %lf x %lf", &w, &h), 2);
  EXPECT_NEAR(w, 566.9, 1);
  EXPECT_NEAR(h, 354.3, 1);
  // The names are text in the PDF, not pixels.
  EXPECT_NE(command_output("pdftotext " + dir + "/map.pdf -").find("Mount Rainier"),
            std::string::npos);
  EXPECT_NE(command_output("pdffonts " + dir + "/map.pdf").find("Noto"), std::string::npos);
}

// Niehues' crisper rims and brighter snow, in the SVG as in the PNG painting (the bounds of
// the vector output issue, which the test above holds Berann's style to).
TEST(Vector, NiehuesSvgMatchesThePainting) {
  const std::string dir = fresh_dir("svg_niehues");
  CliRun r =
      run("render " + repo_data("mt_rainier_srtm3.tif") +
          " --style niehues --size 1600x1000 --quiet -o " + dir + "/map.svg --layers " + dir);
  ASSERT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
  ASSERT_EQ(std::system(("rsvg-convert " + dir + "/map.svg -o " + dir + "/rsvg.png").c_str()), 0);
  expect_matches_painting(dir, dir + "/rsvg.png");
}

// The PDF shows the same picture: Cairo's own rasteriser (pdftocairo) draws it within the SVG's
// bounds of the PNG painting, with the trees as JPEG under their alpha. It renders at twice the
// resolution, averaged down: poppler widens strokes thinner than a device pixel (the rims of
// strokes 1-2 px wide at this size), which is the viewer's doing, not the file's.
TEST(Vector, PdfMatchesThePainting) {
  const std::string dir = fresh_dir("pdf_fidelity");
  CliRun r = run("render " + repo_data("mt_rainier_srtm3.tif") + " --size 1600x1000 --quiet -o " +
                 dir + "/map.pdf --layers " + dir);
  ASSERT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
  ASSERT_EQ(
      std::system(
          ("pdftocairo -r 600 -png -singlefile " + dir + "/map.pdf " + dir + "/pdf2").c_str()),
      0);
  const Image<Rgba8> big = read_rgba(dir + "/pdf2.png");
  ASSERT_EQ(big.width(), 3200);
  ASSERT_EQ(big.height(), 2000);
  Image<Rgba8> half(1600, 1000);
  for (int y = 0; y < 1000; ++y)
    for (int x = 0; x < 1600; ++x) {
      int c[3] = {0, 0, 0};
      for (int k = 0; k < 4; ++k) {
        const Rgba8 p = big(2 * x + k % 2, 2 * y + k / 2);
        c[0] += p.r, c[1] += p.g, c[2] += p.b;
      }
      half(x, y) = {uint8_t((c[0] + 2) / 4), uint8_t((c[1] + 2) / 4), uint8_t((c[2] + 2) / 4), 255};
    }
  write_rgba(dir + "/pdf.png", half, false);
  expect_matches_painting(dir, dir + "/pdf.png");
}

}  // namespace panomap
