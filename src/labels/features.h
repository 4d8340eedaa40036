// The features a map names (issue "Names on the map"): read from any vector file OGR opens,
// or found in the DEM itself (prominence.h), each placed on the DEM's grid. What they look
// like on the picture is anchors.h and placement.h.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "terrain/terrain.h"

namespace panomap {

enum class LabelKind { peak, volcano, pass, lake, river, town, poi };
inline constexpr const char* kLabelKindNames[] = {"peak",  "volcano", "pass", "lake",
                                                  "river", "town",    "poi"};
std::optional<LabelKind> label_kind_from_name(const std::string& name);

struct LabelFeature {
  std::string name;  // UTF-8, as the file gives it (or the elevation, for automatic summits)
  LabelKind kind = LabelKind::poi;
  std::optional<double> ele_m;  // metres
  std::optional<double> rank;   // priority: lower is more important
  double prominence_m = 0;      // automatic summits only
  double gx = 0, gy = 0;        // fractional cell coordinates on the terrain grid
  bool automatic = false;       // found by --labels auto
  std::string source;           // the file it came from ("auto")
};

// How to read a names file: the language asked for (--labels-lang) prefers `name:<lang>`.
struct LabelReadOptions {
  std::string lang;
};

// Every feature of every layer of `path`, in the grid of `georef` (width x height cells).
// Points at the point; lines at the middle of their longest part; polygons at a point on
// their surface. Fields: name (or name:<lang>), ele (metres, or "1234 ft"), kind (or the
// OSM tags natural/mountain_pass/place, also inside an OSM `tags` object or OGR's
// `other_tags`), rank. From OpenStreetMap (a .osm/.pbf export, or GeoJSON with OSM ids) only
// features of a kind a map names are kept: no roads or shops.
// Throws InputError naming the file when it does not open, has no name field, has no CRS,
// or has no feature inside the grid.
std::vector<LabelFeature> read_label_features(const std::string& path, const Georef& georef,
                                              int width, int height,
                                              const LabelReadOptions& options);

// A value of an `ele` field in metres: "4392", "4392 m", "14411 ft", "14,411'"; nullopt if
// it is not a height.
std::optional<double> parse_elevation(const std::string& text);

}  // namespace panomap
