#include "app/plan.h"

#include <cpl_string.h>
#include <fmt/format.h>
#include <gdal_priv.h>
#include <vrtdataset.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/check.h"
#include "io/image_io.h"
#include "io/tiled_output.h"
#include "terrain/gdal_util.h"

namespace panomap {
namespace fs = std::filesystem;
namespace {

constexpr int kPlanFormat = 1;

// Doubles and floats go through JSON exactly (nlohmann writes the shortest round-trip form),
// so a tile painted from the plan is painted from the very numbers of the plan's run.
// Non-finite numbers (a tone cut past every pixel is -inf) as the strings "inf", "-inf", "nan".
Json num(double v) {
  if (std::isfinite(v)) return v;
  return std::isnan(v) ? "nan" : v > 0 ? "inf" : "-inf";
}
double num_of(const Json& j) {
  if (!j.is_string()) return j.get<double>();
  const std::string s = j.get<std::string>();
  if (s == "inf") return std::numeric_limits<double>::infinity();
  if (s == "-inf") return -std::numeric_limits<double>::infinity();
  if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  throw InputError("a number was expected, got \"" + s + "\"");
}

Json vec(Vec3d v) {
  return Json::array({v.x, v.y, v.z});
}
Vec3d vec3d(const Json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

Json camera_json(const Camera& c) {
  return {{"width", c.width},
          {"height", c.height},
          {"eye", vec(c.eye)},
          {"forward", vec(c.forward)},
          {"right", vec(c.right)},
          {"up", vec(c.up)},
          {"focal_px", c.focal_px},
          {"cx", c.cx},
          {"cy", c.cy},
          {"heading_deg", c.heading_deg},
          {"tilt_deg", c.tilt_deg},
          {"distance_m", c.distance_m},
          {"fov_deg", c.fov_deg},
          {"target", vec(c.target)}};
}
Camera camera_of(const Json& j) {
  Camera c;
  c.width = j.at("width");
  c.height = j.at("height");
  c.eye = vec3d(j.at("eye"));
  c.forward = vec3d(j.at("forward"));
  c.right = vec3d(j.at("right"));
  c.up = vec3d(j.at("up"));
  c.focal_px = j.at("focal_px");
  c.cx = j.at("cx");
  c.cy = j.at("cy");
  c.heading_deg = j.at("heading_deg");
  c.tilt_deg = j.at("tilt_deg");
  c.distance_m = j.at("distance_m");
  c.fov_deg = j.at("fov_deg");
  c.target = vec3d(j.at("target"));
  return c;
}

Json stats_json(const PictureStats& s) {
  Json cuts = Json::array();
  for (const auto& cls : s.tone_cuts.cuts)
    for (const auto& set : cls)
      for (const ToneKey& k : set) cuts.push_back({num(k.luminance), num(k.distance), k.index});
  Json elev = Json::array();
  for (const auto& [lo, hi] : s.elevation) elev.push_back({num(lo), num(hi)});
  Json shade = Json::array();
  for (float f : s.shade_share) shade.push_back(num(f));
  return {{"tone_cuts", cuts},
          {"depth", {num(s.depth.lo), num(s.depth.hi), s.depth.any}},
          {"horizon_row", num(s.horizon_row)},
          {"elevation", elev},
          {"shade_share", shade}};
}
PictureStats stats_of(const Json& j) {
  PictureStats s;
  const Json& cuts = j.at("tone_cuts");
  if (cuts.size() != size_t(kClassCount) * 4)
    throw InputError(fmt::format("stats.tone_cuts has {} entries, expected {}", cuts.size(),
                                 size_t(kClassCount) * 4));
  size_t n = 0;
  for (auto& cls : s.tone_cuts.cuts)
    for (auto& set : cls)
      for (ToneKey& k : set) {
        const Json& c = cuts.at(n++);
        k = {float(num_of(c.at(0))), float(num_of(c.at(1))), c.at(2).get<uint64_t>()};
      }
  s.depth = {float(num_of(j.at("depth").at(0))), float(num_of(j.at("depth").at(1))),
             j.at("depth").at(2).get<bool>()};
  s.horizon_row = num_of(j.at("horizon_row"));
  for (size_t k = 0; k < s.elevation.size(); ++k)
    s.elevation[k] = {float(num_of(j.at("elevation").at(k).at(0))),
                      float(num_of(j.at("elevation").at(k).at(1)))};
  for (size_t k = 0; k < s.shade_share.size(); ++k)
    s.shade_share[k] = float(num_of(j.at("shade_share").at(k)));
  return s;
}

Json rgb(Rgb c) {
  return Json::array({c.r, c.g, c.b});
}
Rgb rgb_of(const Json& j) {
  return {j.at(0).get<float>(), j.at(1).get<float>(), j.at(2).get<float>()};
}

Json stroke_json(const Stroke& s) {
  Json path = Json::array(), runs = Json::array();
  for (Vec2 p : s.path) path.push_back({p.x, p.y});
  for (auto [a, b] : s.runs) runs.push_back({a, b});
  return {{"id", s.id},
          {"class", int(s.cls)},
          {"path", path},
          {"runs", runs},
          {"width", s.width},
          {"opacity", s.opacity},
          {"taper_px", s.taper_px},
          {"brush", s.brush},
          {"color", rgb(s.color)},
          {"lift", rgb(s.lift)},
          {"rimless", s.rimless},
          {"lit_side", s.lit_side}};
}
Stroke stroke_of(const Json& j) {
  Stroke s;
  s.id = j.at("id");
  s.cls = Class(j.at("class").get<int>());
  for (const Json& p : j.at("path")) s.path.push_back({p.at(0).get<float>(), p.at(1).get<float>()});
  for (const Json& r : j.at("runs")) s.runs.push_back({r.at(0), r.at(1)});
  s.width = j.at("width");
  s.opacity = j.at("opacity");
  s.taper_px = j.at("taper_px");
  s.brush = j.at("brush");
  s.color = rgb_of(j.at("color"));
  s.lift = rgb_of(j.at("lift"));
  s.rimless = j.at("rimless");
  s.lit_side = j.at("lit_side");
  return s;
}

Json label_json(const LabelRecord& r) {
  const LabelText& t = r.text;
  return {{"feature", r.feature},
          {"text", {t.name, t.second, t.font, t.size_px, t.second_size_px, t.italic, t.bold}},
          {"box", {r.x0, r.y0, r.x1, r.y1}},
          {"anchor", {r.ax, r.ay}},
          {"mark", int(r.mark)},
          {"mark_px", r.mark_px},
          {"leader", r.leader},
          {"baseline", {r.baseline[0], r.baseline[1]}},
          {"colors", {rgb(r.color), rgb(r.halo_color), rgb(r.leader_color)}},
          {"halo", {r.halo_px, r.halo_opacity, r.leader_px}}};
}
LabelRecord label_of(const Json& j) {
  LabelRecord r;
  r.feature = j.at("feature");
  const Json& t = j.at("text");
  r.text = {t.at(0), t.at(1), t.at(2), t.at(3), t.at(4), t.at(5), t.at(6)};
  const Json& b = j.at("box");
  r.x0 = b.at(0);
  r.y0 = b.at(1);
  r.x1 = b.at(2);
  r.y1 = b.at(3);
  r.ax = j.at("anchor").at(0);
  r.ay = j.at("anchor").at(1);
  r.mark = LabelMark(j.at("mark").get<int>());
  r.mark_px = j.at("mark_px");
  r.leader = j.at("leader");
  r.baseline[0] = j.at("baseline").at(0);
  r.baseline[1] = j.at("baseline").at(1);
  r.color = rgb_of(j.at("colors").at(0));
  r.halo_color = rgb_of(j.at("colors").at(1));
  r.leader_color = rgb_of(j.at("colors").at(2));
  r.halo_px = j.at("halo").at(0);
  r.halo_opacity = j.at("halo").at(1);
  r.leader_px = j.at("halo").at(2);
  return r;
}

// Beyond the terrain (pre-pass pixels) as runs of rows: [y, x0, x1) per run.
Json beyond_json(const Image<uint8_t>& b) {
  Json runs = Json::array();
  for (int y = 0; y < b.height(); ++y)
    for (int x = 0; x < b.width();) {
      if (!b(x, y)) {
        ++x;
        continue;
      }
      const int x0 = x;
      while (x < b.width() && b(x, y)) ++x;
      runs.push_back({y, x0, x});
    }
  return {{"width", b.width()}, {"height", b.height()}, {"runs", runs}};
}
Image<uint8_t> beyond_of(const Json& j) {
  if (j.is_null()) return {};
  const int w = j.at("width").get<int>(), h = j.at("height").get<int>();
  if (w < 1 || h < 1 || w > 30000 || h > 30000) throw InputError("its size is out of range");
  Image<uint8_t> b(w, h, 0);
  for (const Json& r : j.at("runs")) {
    const int y = r.at(0).get<int>(), x0 = r.at(1).get<int>(), x1 = r.at(2).get<int>();
    if (y < 0 || y >= h || x0 < 0 || x1 > w) throw InputError("a run lies outside it");
    for (int x = x0; x < x1; ++x) b(x, y) = 1;
  }
  return b;
}

}  // namespace

std::string plan_json(const Plan& p) {
  Json water = Json::array(), names = Json::array(), tiles = Json::array();
  for (const Stroke& s : p.shared.water) water.push_back(stroke_json(s));
  for (const LabelRecord& r : p.shared.names) names.push_back(label_json(r));
  for (const PixelWindow& t : p.grid.tiles) tiles.push_back({t.x0, t.y0, t.x1(), t.y1()});
  Json j = {
      {"panomap_plan", kPlanFormat},
      {"commit", p.commit},
      {"cwd", p.cwd},
      {"args", p.args},
      {"camera", camera_json(p.camera)},
      {"light", {{"azimuth_deg", p.light.azimuth_deg}, {"altitude_deg", p.light.altitude_deg}}},
      {"shade_fraction", p.shade_fraction},
      {"frame_filled", p.frame_filled},
      {"dpi", p.dpi},
      {"stats", stats_json(p.shared.stats)},
      {"pre_pass_scale", p.shared.scale},
      {"beyond", p.shared.beyond.empty() ? Json() : beyond_json(p.shared.beyond)},
      {"water", water},
      {"names", names},
      {"image", {{"width", p.grid.width}, {"height", p.grid.height}}},
      {"tile_size", p.grid.tile_size},
      {"tile_halo", p.grid.halo},
      {"block_px", p.grid.block},
      {"tiles", tiles}};
  return j.dump(1) + "\n";
}

Plan read_plan(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError("--plan " + path + ": file not found");
  Json j;
  try {
    j = Json::parse(f);
  } catch (const Json::exception& e) {
    throw InputError(fmt::format("--plan {}: not JSON ({})", path, e.what()));
  }
  if (!j.is_object() || !j.contains("panomap_plan") || j["panomap_plan"] != kPlanFormat)
    throw InputError(
        fmt::format("--plan {}: not a panomap plan (format {}); write one with "
                    "panomap plan",
                    path, kPlanFormat));
  // Each field is read under its name, so a damaged plan gets a line naming the field.
  std::string field;
  auto at = [&](const char* name) -> const Json& {
    field = name;
    return j.at(name);
  };
  try {
    Plan p;
    p.commit = at("commit");
    p.cwd = at("cwd");
    p.args = at("args").get<std::vector<std::string>>();
    p.camera = camera_of(at("camera"));
    p.light = {at("light").at("azimuth_deg"), at("light").at("altitude_deg")};
    p.shade_fraction = at("shade_fraction");
    p.frame_filled = at("frame_filled");
    p.dpi = at("dpi");
    p.shared.stats = stats_of(at("stats"));
    p.shared.scale = at("pre_pass_scale");
    p.shared.beyond = beyond_of(at("beyond"));
    for (const Json& s : at("water")) p.shared.water.push_back(stroke_of(s));
    for (const Json& r : at("names")) p.shared.names.push_back(label_of(r));
    const int width = at("image").at("width"), height = j.at("image").at("height");
    const int tile = at("tile_size"), halo = at("tile_halo"), block = at("block_px");
    field = "image";
    if (width < 16 || height < 16 || tile < 1 || halo < 0 || block < 1 || !(p.shared.scale > 0))
      throw InputError("sizes out of range");
    p.grid = tile_grid(width, height, tile, halo, block);
    if (p.grid.tiles.size() != at("tiles").size())
      throw InputError("the tiles do not match the tile size");
    return p;
  } catch (const std::exception& e) {
    if (!dynamic_cast<const Json::exception*>(&e) && !dynamic_cast<const InputError*>(&e)) throw;
    throw InputError(fmt::format(
        "--plan {}: field \"{}\" is broken ({}); write the plan again with panomap plan", path,
        field, e.what()));
  }
}

std::string tile_file(const std::string& dir, size_t k) {
  return (fs::path(dir) / fmt::format("tile_{}.tif", k)).string();
}

void write_tile(const std::string& path, const Image<Rgba8>& px, PixelWindow t) {
  gdal_init();
  write_atomically(path, [&](const std::string& tmp) {
    GDALDriver* gtiff = GetGDALDriverManager()->GetDriverByName("GTiff");
    CPLStringList opts;
    opts.SetNameValue("TILED", "YES");
    opts.SetNameValue("COMPRESS", "DEFLATE");
    DatasetPtr ds(gtiff->Create(tmp.c_str(), px.width(), px.height(), 3, GDT_Byte, opts.List()));
    if (!ds) throw InputError(fmt::format("-o {}: cannot write ({})", path, last_gdal_error()));
    ds->SetMetadataItem("PANOMAP_TILE",
                        fmt::format("{} {} {} {}", t.x0, t.y0, t.x1(), t.y1()).c_str());
    write_rgb(ds.get(), px, 0, 0, path);
  });
}

}  // namespace panomap

namespace panomap {

void assemble(const Plan& plan, const std::string& dir, const std::string& output, double dpi) {
  gdal_init();
  check_output_path(output);
  const TileGrid& g = plan.grid;
  std::vector<DatasetPtr> tiles;  // outlive the VRT that reads them
  GDALDriver* vrt = GetGDALDriverManager()->GetDriverByName("VRT");
  DatasetPtr mosaic(vrt->Create("", g.width, g.height, 3, GDT_Byte, nullptr));
  for (size_t k = 0; k < g.tiles.size(); ++k) {
    const PixelWindow t = g.tiles[k];
    const std::string path = tile_file(dir, k);
    if (!fs::exists(path))
      throw InputError(
          fmt::format("{}: tile {} is missing; paint it with panomap render --plan "
                      "PLAN --tile {} -o {}",
                      path, k, k, path));
    DatasetPtr ds = open_raster(path, "tile");
    const char* at = ds->GetMetadataItem("PANOMAP_TILE");
    const std::string want = fmt::format("{} {} {} {}", t.x0, t.y0, t.x1(), t.y1());
    if (!at || want != at || ds->GetRasterXSize() != t.width || ds->GetRasterYSize() != t.height ||
        ds->GetRasterCount() != 3)
      throw InputError(
          fmt::format("{}: not tile {} of this plan (it should cover {}); paint it "
                      "again with panomap render --plan PLAN --tile {}",
                      path, k, want, k));
    for (int b = 1; b <= 3; ++b) {
      auto* band = static_cast<VRTSourcedRasterBand*>(mosaic->GetRasterBand(b));
      band->AddSimpleSource(ds->GetRasterBand(b), 0, 0, t.width, t.height, t.x0, t.y0, t.width,
                            t.height);
    }
    tiles.push_back(std::move(ds));
  }
  write_poster(mosaic.get(), output, dpi);
}

}  // namespace panomap
