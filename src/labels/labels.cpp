#include "labels/labels.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

#include "labels/prominence.h"

namespace panomap {
namespace {

// Kinds in order of importance on a mountain panorama.
int kind_order(LabelKind k) {
  switch (k) {
    case LabelKind::volcano:
      return 0;
    case LabelKind::peak:
      return 1;
    case LabelKind::town:
      return 2;
    case LabelKind::lake:
      return 3;
    case LabelKind::pass:
      return 4;
    case LabelKind::river:
      return 5;
    case LabelKind::poi:
      return 6;
  }
  return 7;
}

LabelMark mark_of(LabelKind k) {
  switch (k) {
    case LabelKind::peak:
    case LabelKind::volcano:
      return LabelMark::triangle;
    case LabelKind::town:
    case LabelKind::poi:
      return LabelMark::dot;
    case LabelKind::pass:
      return LabelMark::pass;
    default:
      return LabelMark::none;
  }
}

bool is_summit(LabelKind k) {
  return k == LabelKind::peak || k == LabelKind::volcano;
}
bool is_water(LabelKind k) {
  return k == LabelKind::lake || k == LabelKind::river;
}

}  // namespace

std::string elevation_text(double metres, ElevationUnit unit) {
  return unit == ElevationUnit::ft ? fmt::format("{} ft", std::lround(metres / 0.3048))
                                   : fmt::format("{} m", std::lround(metres));
}

std::vector<LabelFeature> automatic_summits(const Terrain& t, const AutoSummitOptions& o,
                                            ElevationUnit unit) {
  std::vector<LabelFeature> out;
  for (const Summit& s : prominent_summits(t.height, t.state, o.min_prominence_m)) {
    if (int(out.size()) >= o.max_count) break;
    LabelFeature f;
    f.name = elevation_text(s.height_m, unit);
    f.kind = LabelKind::peak;
    f.ele_m = s.height_m;
    f.prominence_m = s.prominence_m;
    f.gx = s.x;
    f.gy = s.y;
    f.automatic = true;
    f.source = "auto";
    out.push_back(std::move(f));
  }
  return out;
}

std::vector<LabelFeature> merge_summits(std::vector<LabelFeature> named,
                                        const std::vector<LabelFeature>& automatic, double dx,
                                        double dy, double merge_m) {
  std::vector<bool> replaced(automatic.size(), false);
  for (LabelFeature& f : named) {
    if (!is_summit(f.kind)) continue;
    size_t best = automatic.size();
    double best_d = merge_m;
    for (size_t k = 0; k < automatic.size(); ++k) {
      const double d = std::hypot((automatic[k].gx - f.gx) * dx, (automatic[k].gy - f.gy) * dy);
      if (d <= best_d && !replaced[k]) best = k, best_d = d;
    }
    if (best == automatic.size()) continue;
    replaced[best] = true;
    f.prominence_m = automatic[best].prominence_m;
    if (!f.ele_m) f.ele_m = automatic[best].ele_m;
  }
  for (size_t k = 0; k < automatic.size(); ++k)
    if (!replaced[k]) named.push_back(automatic[k]);
  return named;
}

std::vector<size_t> label_priority(const std::vector<LabelFeature>& f) {
  std::vector<size_t> order(f.size());
  std::iota(order.begin(), order.end(), size_t(0));
  auto key = [&](size_t i) {
    const LabelFeature& a = f[i];
    return std::tuple(a.rank ? 0 : 1, a.rank.value_or(0), kind_order(a.kind), a.automatic ? 1 : 0,
                      -a.prominence_m, -a.ele_m.value_or(-1e9));
  };
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return key(a) < key(b); });
  return order;
}

LabelResult place_names(const std::vector<LabelFeature>& features,
                        const std::vector<LabelAnchor>& anchors, const LabelOptions& o, int width,
                        int height, double px_per_pt) {
  const LabelStyle& st = o.style;
  LabelResult out;
  out.status.resize(features.size());
  out.box.resize(features.size(), {0, 0, 0, 0});
  if (features.empty()) return out;  // no font map for a map without names
  TextShaper shaper;
  std::vector<size_t> order;  // the candidates, in priority order
  std::vector<LabelCandidate> cands;
  std::vector<LabelRecord> records;
  // Per kind; spot heights are drawn larger only on a map with no names file, so that no spot
  // height outranks a named peak.
  std::array<int, std::size(kLabelKindNames)> seen{};
  const bool any_named =
      std::any_of(features.begin(), features.end(), [](const auto& f) { return !f.automatic; });
  for (size_t i : label_priority(features)) {
    out.status[i] = anchors[i].status;
    if (anchors[i].status != LabelStatus::candidate) continue;
    const LabelFeature& f = features[i];
    const bool major = !(any_named && f.automatic) && seen[size_t(f.kind)]++ < st.major_count;
    LabelRecord r;
    r.feature = i;
    r.text.name = f.name;
    r.text.font = st.font;
    r.text.size_px = std::max(st.min_size_px, st.size_pt[size_t(f.kind)] * px_per_pt) *
                     (major ? st.major_scale : 1);
    r.text.second_size_px = std::max(0.8 * st.min_size_px, r.text.size_px * st.elevation_scale);
    if (st.elevation && f.ele_m && !f.automatic && (is_summit(f.kind) || f.kind == LabelKind::pass))
      r.text.second = elevation_text(*f.ele_m, st.unit);
    r.text.italic = is_water(f.kind);
    r.color = is_water(f.kind) ? st.water_color : st.color;
    r.halo_color = st.halo_color;
    r.halo_px = st.halo_pt * px_per_pt;
    r.halo_opacity = st.halo_opacity;
    r.leader_color = st.leader_color;
    r.leader_px = std::max(0.5, st.leader_pt * px_per_pt);
    r.mark = mark_of(f.kind);
    r.mark_px =
        r.mark == LabelMark::none ? 0 : std::max(0.5 * st.min_size_px, st.mark_pt * px_per_pt);
    r.ax = anchors[i].px;
    r.ay = anchors[i].py;
    const TextShaper::Extent e = shaper.measure(r.text);
    r.baseline[0] = e.baseline[0];
    r.baseline[1] = e.baseline[1];
    cands.push_back({r.ax, r.ay, e.width + 2 * r.halo_px, e.height + 2 * r.halo_px, r.mark_px,
                     is_water(f.kind), is_summit(f.kind) || f.kind == LabelKind::pass, f.name});
    order.push_back(i);
    records.push_back(std::move(r));
  }
  const std::vector<Placement> placed = place_labels(cands, width, height, o.placement);
  for (size_t k = 0; k < placed.size(); ++k) {
    const size_t i = order[k];
    out.status[i] = placed[k].status;
    if (placed[k].status != LabelStatus::placed) continue;
    LabelRecord& r = records[k];
    r.x0 = placed[k].x0, r.y0 = placed[k].y0, r.x1 = placed[k].x1, r.y1 = placed[k].y1;
    r.leader = placed[k].leader;
    out.box[i] = {r.x0, r.y0, r.x1, r.y1};
    out.records.push_back(std::move(r));
  }
  return out;
}

void declare_keys(Keys& keys, LabelOptions& o) {
  LabelStyle& s = o.style;
  keys.text("labels.font", s.font, "-",
            "font family of the names (fontconfig; glyphs it lacks come from other fonts)");
  for (size_t k = 0; k < std::size(kLabelKindNames); ++k)
    keys.real(
        fmt::format("labels.size_pt.{}", kLabelKindNames[k]), s.size_pt[k], 2, 200, "pt", "-",
        fmt::format("text size of a {} name, on a 5284 px poster at 300 dpi", kLabelKindNames[k]));
  keys.real("labels.min_size_px", s.min_size_px, 1, 200, "px", "-",
            "the smallest a name is drawn, however small the picture");
  keys.integer("labels.major_count", s.major_count, 0, 1000, "", "-",
               "the first names of each kind, in priority order, are drawn larger");
  keys.real("labels.major_scale", s.major_scale, 0.5, 4, "", "-", "by this factor");
  keys.boolean("labels.elevation", s.elevation, "-",
               "a second line with the height under summit and pass names");
  keys.choice("labels.elevation_unit", s.unit, {{"m", ElevationUnit::m}, {"ft", ElevationUnit::ft}},
              "-", "unit of the heights written on the map");
  keys.real("labels.elevation_scale", s.elevation_scale, 0.3, 1.5, "", "-",
            "size of the height line, relative to the name");
  keys.color("labels.color", s.color, "-", "colour of names and marks");
  keys.color("labels.water_color", s.water_color, "-", "colour of lake and river names (italic)");
  keys.color("labels.halo_color", s.halo_color, "-", "colour of the halo behind the text");
  keys.real("labels.halo_pt", s.halo_pt, 0, 20, "pt", "-", "halo width around each glyph");
  keys.real("labels.halo_opacity", s.halo_opacity, 0, 1, "", "-", "opacity of the halo");
  keys.color("labels.leader_color", s.leader_color, "-", "colour of leader lines");
  keys.real("labels.leader_pt", s.leader_pt, 0.05, 10, "pt", "-", "width of leader lines");
  keys.real("labels.mark_pt", s.mark_pt, 0, 50, "pt", "-", "size of the summit and town marks");
  declare_keys(keys, o.anchors);
  PlacementOptions& p = o.placement;
  keys.pixels("labels.gap_px", p.gap_px, 0, 500, PixelScale::offset, "-",
              "space between a mark and its name");
  keys.pixels("labels.leader_px", p.leader_px, 1, 2000, PixelScale::size, "-",
              "how far out a name moved from its place goes (with a leader)");
  keys.pixels("labels.margin_px", p.margin_px, 0, 500, PixelScale::offset, "-",
              "kept free of names along the picture's edges");
  keys.pixels("labels.duplicate_px", p.duplicate_px, 0, 500, PixelScale::size, "-",
              "anchors closer than this are one place: only the first is named");
  keys.pixels("labels.same_name_px", p.same_name_px, 0, 5000, PixelScale::size, "-",
              "the same name this close is one feature");
  AutoSummitOptions& a = o.automatic;
  keys.real("labels.auto.min_prominence_m", a.min_prominence_m, 0, 9000, "m", "-",
            "--labels auto: the least topographic prominence of a summit it names");
  keys.integer("labels.auto.max_count", a.max_count, 0, 100000, "", "-",
               "--labels auto: the most prominent this many summits");
  keys.real("labels.auto.merge_m", a.merge_m, 0, 10000, "m", "-",
            "a named peak this close to an automatic summit replaces it");
}

}  // namespace panomap
