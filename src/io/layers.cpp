#include "io/layers.h"

#include <fmt/format.h>

#include <filesystem>
#include <limits>

#include "compose/composite.h"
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

// A class map in legible colours, for the class layer.
Image<Rgba8> class_colors(const Image<Class>& c) {
  static const Rgb k[kClassCount] = {
      {0, 0, 0},          {0.2f, 0.4f, 0.8f},    {0.95f, 0.95f, 1},  {0.55f, 0.45f, 0.4f},
      {0.1f, 0.4f, 0.2f}, {0.45f, 0.65f, 0.25f}, {0.8f, 0.8f, 0.45f}};
  Image<Rgba8> o(c.width(), c.height());
  for (size_t i = 0; i < c.size(); ++i) o[i] = to_rgba8(k[size_t(c[i])], 1);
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
  static const std::vector<std::string> names = {
      "luminance.png", "luminance.tif",  "normal.png",        "gradient.png",  "gradient.tif",
      "depth.png",     "depth.tif",      "class.png",         "class.tif",     "shade.png",
      "tone.png",      "facing.tif",     "gbuffer.exr",       "sky.png",       "base.png",
      "water.png",     "rock.png",       "snow.png",          "trees.png",     "labels.png",
      "final.png",     "fall_lines.png", "fall_lines_id.tif", "tree_seeds.csv"};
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

}  // namespace panomap
