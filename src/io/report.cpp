#include "io/report.h"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <string>

namespace panomap {
namespace {

// 6 significant digits, as the report has always carried (a whole number as an integer, as
// %g writes it); not finite -> null.
Json num(double v) {
  if (!std::isfinite(v)) return nullptr;
  const std::string s = fmt::format("{:.6g}", v);
  if (s.find_first_of(".e") == std::string::npos) return std::stoll(s);
  return std::stod(s);
}

Json vec3(Vec3d v) {
  return Json::array({num(v.x), num(v.y), num(v.z)});
}

// The mean canopy cover of the forest's cells (--tree-cover), percent.
double forest_cover_percent(const Terrain& t) {
  double sum = 0;
  int64_t n = 0;
  for (size_t i = 0; i < t.classes.size(); ++i)
    if (is_forest(t.classes[i]) && t.state[i] != CellState::outside) {
      sum += t.tree_cover.empty() ? 100 : t.tree_cover[i];
      ++n;
    }
  return n ? sum / double(n) : 0;
}

}  // namespace

std::array<double, kClassCount> class_shares(const Terrain& t) {
  std::array<double, kClassCount> n{};
  double total = 0;
  for (size_t i = 0; i < t.classes.size(); ++i)
    if (t.state[i] != CellState::outside) {
      n[size_t(t.classes[i])] += 1;
      total += 1;
    }
  for (double& v : n) v = total > 0 ? v / total : 0;
  return n;
}

Json view_report(const Terrain& t, const Camera& c, const Light& light, double shade_fraction) {
  Json j;
  j["input"] = {{"width", t.source_width},
                {"height", t.source_height},
                {"crs", t.source_crs_name},
                {"metres_per_pixel", num(std::sqrt(t.dx * t.dy))},
                {"grid_width", t.height.width()},
                {"grid_height", t.height.height()},
                {"elevation_min_m", num(t.min_height)},
                {"elevation_max_m", num(t.max_height)},
                {"nodata_fraction", num(t.nodata_fraction)},
                {"nodata",
                 {{"value", t.nodata_value},
                  {"sea", num(t.sea_fraction)},
                  {"void", num(t.void_fraction)},
                  {"frame", num(t.frame_fraction)}}}};
  const auto shares = class_shares(t);
  Json classes = Json::object(), codes = Json::object();
  for (int k = 1; k < kClassCount; ++k)
    classes[std::string(kClassNames[size_t(k)])] = num(shares[size_t(k)]);
  for (int k = 0; k < kClassCount; ++k) codes[std::string(kClassNames[size_t(k)])] = k;
  j["classes"] = classes;
  j["class_codes"] = codes;
  j["classify"] = {{"rule", t.lines.rule},
                   {"treeline_m", num(t.lines.treeline_m)},
                   {"snowline_m", num(t.lines.snowline_m)}};
  Json sources = Json::array();
  for (const LandcoverSource& src : t.sources)
    sources.push_back({{"path", src.path},
                       {"kind", src.kind},
                       {"legend", src.legend},
                       {"share", num(src.share)}});
  j["landcover"] = {{"sources", sources}, {"classifier_share", num(t.classifier_share)}};
  if (!t.tree_cover_path.empty())
    j["landcover"]["tree_cover"] = {{"path", t.tree_cover_path},
                                    {"forest_mean_percent", num(forest_cover_percent(t))}};
  j["camera"] = {{"heading_deg", num(c.heading_deg)},
                 {"tilt_deg", num(c.tilt_deg)},
                 {"fov_deg", num(c.fov_deg)},
                 {"distance_m", num(c.distance_m)},
                 {"eye", vec3(c.eye)},
                 {"target", vec3(c.target)}};
  j["light"] = {{"azimuth_deg", num(light.azimuth_deg)},
                {"altitude_deg", num(light.altitude_deg)},
                {"shade_fraction", num(shade_fraction)}};
  return j;
}

namespace {
Json colour_json(Rgb c) {
  const Lab l = to_lab(c);
  double hue = std::atan2(l.b, l.a) * 180 / M_PI;
  if (hue < 0) hue += 360;
  return {{"hex", to_hex(c)},
          {"L", num(l.L)},
          {"hue_deg", num(hue)},
          {"chroma", num(std::hypot(l.a, l.b))}};
}
}  // namespace

Json palette_report(const std::array<Palette, kClassCount>& colors, const LocalColours& imagery,
                    double strength, const std::array<float, kClassCount>& shade_share,
                    const ClassColours& in_view) {
  const PaletteShift s = palette_shift(colors, colors, shade_share, imagery, strength);
  Json classes = Json::object();
  for (int k = 1; k < kClassCount; ++k) {
    Json e = {{"palette", colour_json(palette_means(colors, shade_share).near[size_t(k)])}};
    if (s.any() && s.known[size_t(k)]) {
      e["image"] = colour_json(imagery.regional[size_t(k)]);
      e["image"]["cells"] = imagery.samples[size_t(k)];
      e["with_imagery"] = colour_json(shifted_mid(s, Class(k)));
      if (in_view.pixels[size_t(k)] > 0) {
        e["image_in_view"] = colour_json(from_lab(in_view.mean[size_t(k)]));
        e["image_in_view"]["pixels"] = in_view.pixels[size_t(k)];
      }
    }
    classes[std::string(kClassNames[size_t(k)])] = std::move(e);
  }
  Json j = {{"classes", classes}};
  if (!imagery.empty())
    j["imagery"] = {{"path", imagery.path},
                    {"stretch", imagery.stretch},
                    {"coverage", num(imagery.coverage)},
                    {"shade_left_out_by", imagery.shade_rule},
                    {"debris_share", num(imagery.debris_share)},
                    {"strength", num(strength)}};
  return j;
}

Json tone_report(const ToneStats& stats) {
  Json j = Json::object();
  for (int k = 1; k < kClassCount; ++k) {
    Json cls = Json::object();
    for (int sh = 0; sh < 2; ++sh) {
      const auto& st = stats.sets[size_t(k)][size_t(sh)];
      Json fractions = Json::array();
      for (double f : st.fractions) fractions.push_back(num(f));
      cls[sh ? "shade" : "light"] = {{"count", st.count}, {"fractions", fractions}};
    }
    j[std::string(kClassNames[size_t(k)])] = cls;
  }
  return j;
}

Json fall_line_report(const FallLines& lines) {
  size_t total = 0;
  for (size_t k = 0; k < lines.count(); ++k) total += lines.length(k);
  return fall_line_report(int64_t(lines.count()), int64_t(total));
}

Json fall_line_report(int64_t count, int64_t total) {
  return {{"count", count}, {"mean_length_px", num(count ? double(total) / double(count) : 0.0)}};
}

Json forest_report(size_t trees, const ForestStats& f) {
  return {{"count", int64_t(trees)},
          {"density_cv", num(f.density_cv)},
          {"jittered_density_cv", num(f.jittered_density_cv)}};
}

Json stroke_report(size_t count, double coverage, double mean_visible_length_px) {
  return {{"count", int64_t(count)},
          {"coverage", num(coverage)},
          {"mean_visible_length_px", num(mean_visible_length_px)}};
}

Json label_report(const std::vector<LabelFeature>& features,
                  const std::vector<LabelAnchor>& anchors, const LabelResult& names) {
  Json out = Json::array();
  for (size_t i = 0; i < features.size(); ++i) {
    const LabelFeature& f = features[i];
    const LabelAnchor& a = anchors[i];
    const LabelStatus st = names.status[i];
    const bool on_surface = a.distance_m > 0;
    Json j = {{"name", f.name},
              {"kind", kLabelKindNames[size_t(f.kind)]},
              {"source", f.source},
              {"anchor_px", on_surface ? Json::array({num(a.px), num(a.py)}) : Json(nullptr)},
              {"anchor_distance_m", on_surface ? num(a.distance_m) : Json(nullptr)},
              {"placed", st == LabelStatus::placed},
              {"reason", kLabelStatusNames[size_t(st)]}};
    const auto& b = names.box[i];
    j["box_px"] = st == LabelStatus::placed
                      ? Json::array({num(b[0]), num(b[1]), num(b[2]), num(b[3])})
                      : Json(nullptr);
    if (f.ele_m) j["ele_m"] = num(*f.ele_m);
    if (f.prominence_m > 0) j["prominence_m"] = num(f.prominence_m);
    out.push_back(std::move(j));
  }
  return out;
}

Json timing_report(const std::vector<std::pair<std::string, double>>& stages, double total) {
  Json j = Json::object();
  std::map<std::string, double> sum;  // a tiled render repeats its stages once a tile
  for (const auto& [name, sec] : stages) sum[name] += sec;
  for (const auto& [name, sec] : stages)
    if (!j.contains(name)) j[name] = num(sum[name]);
  j["total"] = num(total);
  return j;
}

std::string info_text(const Terrain& t, const Camera& c, const Light& light, double probe_shade) {
  std::string txt;
  txt += fmt::format("raster          {} x {} cells\n", t.source_width, t.source_height);
  txt += fmt::format("crs             {}\n", t.source_crs_name);
  txt += fmt::format("prepared grid   {} x {} cells, {:.2f} x {:.2f} m per cell ({})\n",
                     t.height.width(), t.height.height(), t.dx, t.dy,
                     t.georef.has_crs ? t.georef.crs_name : "no CRS");
  txt += fmt::format("heights         {}\n", t.height_units);
  txt += fmt::format("elevation       {:.1f} .. {:.1f} m\n", t.min_height, t.max_height);
  txt += fmt::format(
      "nodata          {:.2f} % ({}): sea {:.2f} %, voids filled {:.2f} %, frame "
      "left out {:.2f} % of the grid\n",
      100 * t.nodata_fraction, t.nodata_value, 100 * t.sea_fraction, 100 * t.void_fraction,
      100 * t.frame_fraction);
  const auto shares = class_shares(t);
  txt += "classes        ";
  for (int k = 1; k < kClassCount; ++k)
    txt += fmt::format(" {} {:.1f} %", kClassNames[size_t(k)], 100.0 * shares[size_t(k)]);
  txt += "\n";
  for (const LandcoverSource& src : t.sources)
    txt += fmt::format("land cover      {} ({} {}): {:.1f} % of the cells\n", src.path, src.kind,
                       src.legend, 100 * src.share);
  if (!t.tree_cover_path.empty())
    txt += fmt::format("tree cover      {}: {:.1f} % on average over the forest\n",
                       t.tree_cover_path, forest_cover_percent(t));
  if (!t.imagery.empty()) {
    std::string taken;
    for (int k = 1; k < kClassCount; ++k)
      if (t.imagery.samples[size_t(k)] > 0)
        taken += fmt::format("{}{} {}", taken.empty() ? "" : ", ", kClassNames[size_t(k)],
                             to_hex(t.imagery.regional[size_t(k)]));
    txt += fmt::format(
        "imagery         {} ({}): {:.1f} % of the cells; shade left out by {}; debris on ice "
        "{:.1f} % of the cells (rock); {}\n",
        t.imagery.path, t.imagery.stretch, 100 * t.imagery.coverage, t.imagery.shade_rule,
        100 * t.imagery.debris_share, taken.empty() ? "no class took a colour" : taken);
  }
  txt += fmt::format(
      "classifier      {:.1f} % of the cells, by the {} rule: treeline {:.0f} m, snowline "
      "{:.0f} m{}\n",
      100 * t.classifier_share, t.lines.rule, t.lines.treeline_m, t.lines.snowline_m,
      t.lines.rule == "relief" ? " (no georeference: from the DEM's relief)"
                               : " (from the climate at the DEM's latitude)");
  txt += fmt::format(
      "camera          heading {:.1f} deg, tilt {:.1f} deg, fov {:.2f} deg, distance {:.0f} m\n",
      c.heading_deg, c.tilt_deg, c.fov_deg, c.distance_m);
  txt += fmt::format(
      "light           azimuth {:.1f} deg, altitude {:.1f} deg, shade {:.1f} % (probe)\n",
      light.azimuth_deg, light.altitude_deg, 100 * probe_shade);
  return txt;
}

}  // namespace panomap
