// The --stats report and the `info` summary, built as data (nlohmann::ordered_json, keys in
// the order docs/stats.schema.json lists them). Numbers keep 6 significant digits.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "labels/labels.h"
#include "shade/local_colour.h"
#include "shade/tone.h"
#include "strokes/fall_lines.h"
#include "strokes/trees.h"
#include "terrain/terrain.h"
#include "view/camera.h"
#include "view/light.h"

namespace panomap {

using Json = nlohmann::ordered_json;

// input, classes, class_codes, camera and light: what `info` and `render` both report.
Json view_report(const Terrain& terrain, const Camera& camera, const Light& light,
                 double shade_fraction);
// Each class's palette mean (near, light and shade by the picture's shade share), and with
// --imagery the image's colour of the class, the palette mean leaning to it at the image's
// full weight, and the image's colour where the picture shows the class (issue 45), as hex,
// L*, hue and chroma.
Json palette_report(const std::array<Palette, kClassCount>& colors, const LocalColours& imagery,
                    double strength, const std::array<float, kClassCount>& shade_share,
                    const ClassColours& in_view = {});
// Per class, in light and in shade: pixels and the light/medium/dark shares.
Json tone_report(const ToneStats& stats);
Json fall_line_report(const FallLines& lines);
Json fall_line_report(int64_t count, int64_t total_length_px);
Json forest_report(size_t trees, const ForestStats& stats);
// count and coverage of one stroke layer
Json stroke_report(size_t count, double coverage, double mean_visible_length_px);
// One entry per input feature: where its name went, or why it did not.
Json label_report(const std::vector<LabelFeature>& features,
                  const std::vector<LabelAnchor>& anchors, const LabelResult& names);
Json timing_report(const std::vector<std::pair<std::string, double>>& stages, double total);

// The human summary `panomap info` prints.
std::string info_text(const Terrain& terrain, const Camera& camera, const Light& light,
                      double probe_shade);

// Share of the valid (not left-out) DEM cells in each class.
std::array<double, kClassCount> class_shares(const Terrain& terrain);

}  // namespace panomap
