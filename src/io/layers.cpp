#include "io/layers.h"

#include <fmt/format.h>

#include <gdal_priv.h>

#include <array>
#include <filesystem>
#include <limits>

#include "compose/composite.h"
#include "core/check.h"
#include "core/hash.h"
#include "io/image_io.h"

namespace panomap {
namespace {

std::string in(const std::string& dir, const char* name) {
  return (std::filesystem::path(dir) / name).string();
}

Image<uint8_t> luminance8(const Image<float>& l) {
  Image<uint8_t> o(l.width(), l.height());
  for (size_t i = 0; i < l.size(); ++i) o[i] = to_u8(l[i]);
  return o;
}

// Each class's legible colour, for the class layer and landcover.tif's colour table.
constexpr std::array<Rgb, kClassCount> kLegend = {{{0, 0, 0},
                                                   {0.2f, 0.4f, 0.8f},
                                                   {0.95f, 0.95f, 1},
                                                   {0.55f, 0.45f, 0.4f},
                                                   {0.1f, 0.4f, 0.2f},
                                                   {0.45f, 0.65f, 0.25f},
                                                   {0.8f, 0.8f, 0.45f},
                                                   {0.8f, 0.7f, 0.45f},
                                                   {0.75f, 0.8f, 0.6f}}};

// A class map in legible colours, for the class layer.
Image<Rgba8> class_colors(const Image<Class>& c) {
  Image<Rgba8> o(c.width(), c.height());
  for (size_t i = 0; i < c.size(); ++i) o[i] = to_rgba8(kLegend[size_t(c[i])], 1);
  return o;
}

// The whole G-buffer as one multichannel EXR, for inspection in a compositor.
void write_exr(const std::string& path, const GBuffer& g, const Image<Vec3>& normal,
               const Image<Class>& classes) {
  const float inf = std::numeric_limits<float>::infinity();
  write_channels(path, g.width, g.height,
                 {{"Y", [&](size_t i) { return g.luminance[i]; }},
                  {"N.X", [&](size_t i) { return normal[i].x; }},
                  {"N.Y", [&](size_t i) { return normal[i].y; }},
                  {"N.Z", [&](size_t i) { return normal[i].z; }},
                  {"gradient.X", [&](size_t i) { return g.gradient[i].x; }},
                  {"gradient.Y", [&](size_t i) { return g.gradient[i].y; }},
                  {"Z", [&](size_t i) { return g.is_terrain(i) ? g.distance[i] : inf; }},
                  {"elevation", [&](size_t i) { return g.elevation[i]; }},
                  {"facing", [&](size_t i) { return g.facing[i]; }},
                  {"class", [&](size_t i) { return float(classes[i]); }},
                  {"shade", [&](size_t i) { return g.in_shade(i) ? 1.0f : 0.0f; }}});
}

}  // namespace

const std::vector<std::string>& layer_file_names() {
  static const std::vector<std::string> names = {"luminance.png",     "luminance.tif",
                                                 "normal.png",        "gradient.png",
                                                 "gradient.tif",      "depth.png",
                                                 "depth.tif",         "class.png",
                                                 "class.tif",         "shade.png",
                                                 "tone.png",          "facing.tif",
                                                 "gbuffer.exr",       "sky.png",
                                                 "base.png",          "water.png",
                                                 "rock.png",          "snow.png",
                                                 "trees.png",         "labels.png",
                                                 "final.png",         "fall_lines.png",
                                                 "fall_lines_id.tif", "tree_seeds.csv",
                                                 "landcover.tif",     "landcover.tif.aux.xml"};
  return names;
}

void write_gbuffer_layers(const std::string& dir, const GBuffer& g, Image<Vec3> normal,
                          const Image<Class>& classes, const Image<uint8_t>& tone,
                          const Image<float>& depth01) {
  const int W = g.width, H = g.height;
  write_gray8(in(dir, "luminance.png"), luminance8(g.luminance));
  write_float(in(dir, "luminance.tif"), g.luminance);
  Image<Rgba8> nrm(W, H), grad(W, H);
  Image<uint8_t> shade_img(W, H), tone_img(W, H), cls8(W, H);
  for (size_t i = 0; i < g.flags.size(); ++i) {
    const Vec3 n = normal[i];
    nrm[i] = g.is_terrain(i)
                 ? to_rgba8(Rgb{n.x * 0.5f + 0.5f, n.y * 0.5f + 0.5f, n.z * 0.5f + 0.5f}, 1)
                 : Rgba8{0, 0, 0, 255};
    const Vec2 d = g.gradient[i];
    grad[i] = to_rgba8(Rgb{d.x * 0.5f + 0.5f, d.y * 0.5f + 0.5f, g.is_terrain(i) ? 0.5f : 0.0f}, 1);
    shade_img[i] = g.is_terrain(i) ? (g.in_shade(i) ? 80 : 255) : 0;
    tone_img[i] = tone[i] == kNoTone ? 0 : uint8_t(230 - 90 * tone[i]);
    cls8[i] = uint8_t(classes[i]);
  }
  write_rgba(in(dir, "normal.png"), nrm, false);
  write_rgba(in(dir, "gradient.png"), grad, false);
  write_float2(in(dir, "gradient.tif"), g.gradient);
  Image<float> depth = g.distance;
  Image<uint8_t> depth8(W, H);
  for (size_t i = 0; i < depth.size(); ++i) {
    if (!g.is_terrain(i)) depth[i] = 0;
    depth8[i] = g.is_terrain(i) ? to_u8(1.0f - depth01[i]) : 0;
  }
  write_gray8(in(dir, "depth.png"), depth8);
  write_float(in(dir, "depth.tif"), depth);
  write_rgba(in(dir, "class.png"), class_colors(classes), false);
  write_gray8(in(dir, "class.tif"), cls8);
  write_gray8(in(dir, "shade.png"), shade_img);
  write_gray8(in(dir, "tone.png"), tone_img);
  write_float(in(dir, "facing.tif"), g.facing);
  write_exr(in(dir, "gbuffer.exr"), g, normal, classes);
}

void write_paint_layers(const std::string& dir, const std::vector<PaintLayer>& layers,
                        const Image<Rgba8>& final_image, const FallLines& lines,
                        const std::vector<TreeSeed>& seeds, uint64_t seed) {
  for (const PaintLayer& l : layers)
    write_rgba(in(dir, (std::string(l.name) + ".png").c_str()), *l.image, true);
  write_rgba(in(dir, "final.png"), final_image, false);
  // Fall lines drawn in colour over the sky and the base.
  Image<Rgba8> fl = composite({layers[0].image, layers[1].image});
  for (size_t k = 0; k < lines.count(); ++k) {
    const uint64_t h = hash(seed, k, 99);
    const Rgba8 col{uint8_t(h), uint8_t(h >> 8), uint8_t(h >> 16), 255};
    for (uint32_t q : lines.path(k)) fl[q] = col;
  }
  write_rgba(in(dir, "fall_lines.png"), fl, false);
  write_uint32(in(dir, "fall_lines_id.tif"), path_ids(lines));
  std::string csv = "x,y,distance,facing,class,size\n";
  for (const auto& t : seeds)
    csv += fmt::format("{:.1f},{:.1f},{:.2f},{:.4f},{},{:.4f}\n", t.x, t.y, t.distance, t.facing,
                       class_name(t.cls), t.scale);
  write_text(in(dir, "tree_seeds.csv"), csv);
}

void write_landcover_grid(const std::string& dir, const Terrain& t) {
  const std::string path = in(dir, "landcover.tif");
  const int w = t.classes.width(), h = t.classes.height();
  std::vector<uint8_t> codes(t.classes.size());
  for (size_t i = 0; i < codes.size(); ++i)
    codes[i] = t.state[i] == CellState::outside ? 0 : uint8_t(t.classes[i]);
  write_atomically(path, [&](const std::string& tmp) {
    // The category names live in GDAL's .aux.xml beside the TIFF, which panomap never writes
    // beside its inputs (gdal_init): on for this file only, on this thread.
    CPLSetThreadLocalConfigOption("GDAL_PAM_ENABLED", "YES");
    GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
    char** opts = CSLSetNameValue(nullptr, "COMPRESS", "DEFLATE");
    GDALDataset* ds = drv->Create(tmp.c_str(), w, h, 1, GDT_Byte, opts);
    CSLDestroy(opts);
    if (!ds) {
      CPLSetThreadLocalConfigOption("GDAL_PAM_ENABLED", nullptr);
      throw InputError("--layers " + path + ": cannot be written");
    }
    if (t.georef.has_crs) {
      double gt[6];
      std::copy(t.georef.geotransform.begin(), t.georef.geotransform.end(), gt);
      ds->SetGeoTransform(gt);
      ds->SetProjection(t.georef.crs_wkt.c_str());
    }
    GDALRasterBand* b = ds->GetRasterBand(1);
    GDALColorTable colours;
    char** names = nullptr;
    for (int k = 0; k < kClassCount; ++k) {
      const Rgba8 c = to_rgba8(kLegend[size_t(k)], k == 0 ? 0.0f : 1.0f);
      const GDALColorEntry e{c.r, c.g, c.b, c.a};
      colours.SetColorEntry(k, &e);
      names = CSLAddString(names, k == 0 ? "no data" : std::string(kClassNames[size_t(k)]).c_str());
    }
    b->SetColorTable(&colours);
    b->SetCategoryNames(names);
    CSLDestroy(names);
    b->SetNoDataValue(0);
    const CPLErr err =
        b->RasterIO(GF_Write, 0, 0, w, h, codes.data(), w, h, GDT_Byte, 0, 0, nullptr);
    GDALClose(ds);
    CPLSetThreadLocalConfigOption("GDAL_PAM_ENABLED", nullptr);
    if (err != CE_None) throw InputError("--layers " + path + ": could not be written");
    // GDAL keeps the category names beside the TIFF (its .aux.xml), under the name written.
    std::error_code ec;
    std::filesystem::rename(tmp + ".aux.xml", path + ".aux.xml", ec);
  });
}

}  // namespace panomap
