// The labels stage (issue "Names on the map"): features (from files and from the DEM's own
// summits) in priority order, shaped, placed around their anchors and turned into records
// (text.h) that the raster and vector painters draw.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "core/keys.h"
#include "labels/anchors.h"
#include "labels/features.h"
#include "labels/placement.h"
#include "labels/text.h"
#include "terrain/terrain.h"

namespace panomap {

enum class ElevationUnit { m, ft };

struct LabelStyle {
  std::string font = "Noto Serif";  // fontconfig family; missing glyphs fall back (CJK too)
  // Text size per kind (peak, volcano, pass, lake, river, town, poi), in points on a
  // 5284-pixel-wide poster at 300 dpi; they scale with the output width.
  std::array<double, 7> size_pt{11, 12, 8.5, 9.5, 9, 10, 8};
  double min_size_px = 9;     // names stay readable on small pictures
  int major_count = 3;        // the first names of each kind, in priority order, are larger
                              // (spot heights only on a map with no names file)
  double major_scale = 1.25;  // by this factor
  bool elevation = true;      // a second line with the height, for summits and passes
  ElevationUnit unit = ElevationUnit::m;
  double elevation_scale = 0.78;  // its size, relative to the name's
  Rgb color{0.16f, 0.12f, 0.10f};
  Rgb water_color{0.10f, 0.24f, 0.48f};  // lakes and rivers, in italic
  Rgb halo_color{0.98f, 0.97f, 0.93f};
  double halo_pt = 1.1, halo_opacity = 0.8;
  Rgb leader_color{0.16f, 0.12f, 0.10f};
  double leader_pt = 0.5;
  double mark_pt = 4.5;  // the summit triangle, the town dot
};

struct AutoSummitOptions {
  double min_prominence_m = 300;  // the least prominence of a summit --labels auto names
  int max_count = 30;             // the most prominent this many
  double merge_m = 400;           // a named peak this close to an automatic summit replaces it
};

struct LabelOptions {
  LabelStyle style;
  AnchorOptions anchors;
  PlacementOptions placement;
  AutoSummitOptions automatic;
};

// --labels auto: the prominent summits as features named by their height.
std::vector<LabelFeature> automatic_summits(const Terrain& terrain, const AutoSummitOptions& o,
                                            ElevationUnit unit);

// Named features first, then the automatic summits no named peak or volcano replaces; a named
// peak takes the summit's prominence (and its height, if it has none).
std::vector<LabelFeature> merge_summits(std::vector<LabelFeature> named,
                                        const std::vector<LabelFeature>& automatic, double dx,
                                        double dy, double merge_m);

// Indices of the features in priority order: rank (lower first; none last), then kind
// (volcano, peak, town, lake, pass, river, poi), named before automatic, then prominence,
// then elevation, then file order.
std::vector<size_t> label_priority(const std::vector<LabelFeature>& features);

struct LabelResult {
  std::vector<LabelRecord> records;        // the placed labels, in priority order
  std::vector<LabelStatus> status;         // per feature
  std::vector<std::array<double, 4>> box;  // per feature: its block, when placed
};

// Shapes, sizes and places every candidate anchor's name. `px_per_pt` converts the style's
// points to the picture's pixels.
LabelResult place_names(const std::vector<LabelFeature>& features,
                        const std::vector<LabelAnchor>& anchors, const LabelOptions& o, int width,
                        int height, double px_per_pt);

// The height as a label writes it: "4392 m", "14411 ft".
std::string elevation_text(double metres, ElevationUnit unit);

void declare_keys(Keys& keys, LabelOptions& o);

}  // namespace panomap
