// Scene and style configuration: every parameter the paper names, as a key with a default,
// a unit and the paper section it comes from. TOML files and --set overrides go through one
// registry, so a key that nothing reads is an error naming the file, line and key.
#pragma once
#include <array>
#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "compose/color_transfer.h"
#include "labels/labels.h"
#include "render/render.h"
#include "shade/base_color.h"
#include "strokes/fall_lines.h"
#include "strokes/skeletal_strokes.h"
#include "strokes/trees.h"
#include "terrain/surface.h"
#include "terrain/terrain.h"
#include "view/camera.h"
#include "view/light.h"

namespace panomap {

// Pixel-valued parameters are given for a painting this wide (the paper's 5284 px) and
// scaled with the output width, at least 1 px (notes A11).
constexpr double kReferenceWidth = 5284;

struct Config {
  SurfaceOptions surface;
  ClassifyOptions classify;
  LandcoverTable landcover = nlcd_table();
  ImageryOptions imagery;
  CameraOptions camera;
  std::optional<double> heading_deg;  // camera.heading_deg; unset = automatic
  LightOptions light;
  RenderOptions render;
  int smoothing_radius_px = -1;  // class boundary smoothing; -1 = auto (one DEM cell)
  BaseOptions base;
  int tree_length_px = 50;      // fall-line cap for forest classes (paper §5: 50)
  int cliff_length_px = 70;     // for rock and snow (paper §5: 70)
  int field_smoothing_px = -1;  // direction-field smoothing; -1 = auto (one DEM cell)
  TreeOptions trees;
  std::array<std::vector<std::string>, kClassCount> brushes;  // per class
  std::array<Palette, kClassCount> stroke_colors{};
  StrokeOptions rock, snow;
  WaterOptions water;
  TransferSpace transfer_space = TransferSpace::lab;
  std::string transfer_target;
  LabelOptions labels;
  int width = 1920, height = 1300;
  uint64_t seed = 1;
};

// The config at its output size: every pixel key, given at the reference width, scaled once
// to c.width by the rule its stage declares (notes A11). A type of its own, so that a config
// at the reference width can never reach a stage that paints pixels (issue 43), and none is
// scaled twice.
struct OutputConfig : Config {
 private:
  explicit OutputConfig(Config c) : Config(std::move(c)) {}
  friend OutputConfig at_output_size(Config c);
};
OutputConfig at_output_size(Config c);
OutputConfig at_output_size(const OutputConfig&) = delete;
// The fall-line caps per class (paper §5: 50 px for forest, 70 px for rock and snow);
// `shrub_trees`: shrub too, for the scattered trees of an open woodland (issue 40).
FallLineOptions fall_line_options(const Config& c, bool shrub_trees = false);

// One documented key.
struct KeyDoc {
  std::string key, type, unit, default_value, section, meaning;
  double min = std::nan(""), max = std::nan("");  // a number's range
};
std::vector<KeyDoc> documented_keys();
// The same as a JSON array of {key, type, unit, default, section, meaning, min, max} (`panomap keys
// --json`, panomap serve's /keys.json): for clients that must not repeat the table by hand.
std::string keys_json();
// docs/scene.md, generated from the registry (a test keeps the committed file in step).
std::string scene_markdown();

// Folder holding styles/ and brushes/ (PANOMAP_DATA_DIR, next to the binary, or the source).
std::string data_dir();

// Applies a TOML file (a style or scene). Style files may start from another with
// `base = "berann"`. Throws InputError "file:line: key: ...".
void apply_file(Config& config, const std::string& path);
// --set section.key=value
void apply_set(Config& config, const std::string& assignment);
// --style NAME|FILE.toml: the built-in styles live in data_dir()/styles.
std::string resolve_style(const std::string& name_or_path);
// The default style applied first (berann).
Config default_config();

}  // namespace panomap
