// One function paints a window of the picture (issue 43): a still, a tile of a poster, the
// pre-pass, a frame of a fly-through and a preview all call paint_window(); only their inputs
// differ. The sequence is the paper's (§4.1-§4.4): G-buffer, smoothed classes, fall field,
// tones, depth, base, sky, strokes, names; compose() stacks the layers.
#pragma once
#include <string>
#include <vector>

#include "app/config.h"
#include "app/paint.h"
#include "core/image.h"
#include "io/progress.h"
#include "labels/text.h"
#include "render/render.h"
#include "render/scene.h"
#include "view/camera.h"
#include "view/light.h"

namespace panomap {

// What every window of one view reads: built once (the terrain, its surface and BVH, the
// brushes), then seen through a camera and a light.
struct ViewScene {
  const TerrainScene* scene = nullptr;  // only window_buffers() traces rays
  const Surface& surface;
  Camera camera;  // the whole picture's
  Light light;
  bool frame_filled = false;  // cropped to the terrain: nothing lies beyond it
  double cell_m = 1;          // the DEM's cell size, for the automatic smoothing radii
  const Brushes& brushes;
  AmbientCache* ambient = nullptr;  // AO per DEM vertex kept across frames and previews
  // The primary hits of this camera, kept while only the light or the painting changes (panomap
  // serve); used by the window they were traced for, with the same values render() gives.
  const PrimaryHits* primary = nullptr;
  PrimaryHits* keep = nullptr;  // gets the hits of the whole picture's window, to be kept
};

// The picture pixels of a window as the G-buffer sees them, with the smoothed classes and the
// fall lines' direction field (§4.1, §4.3): what every later stage reads.
struct WindowBuffers {
  GBuffer g;  // the gradient is handed to the field; `keep_channels` keeps a copy
  Image<Class> classes;
  FallField field;
  bool keep_channels = false;
};
// `keep_channels`: the normals, gradient and elevation stay in the G-buffer for --layers.
// `directions`: the field's smoothed directions, which only the strokes follow; without them
// (a pre-pass, a coarse frame) the field holds the class labels the statistics read.
WindowBuffers window_buffers(const ViewScene& view, PixelWindow window, const OutputConfig& c,
                             bool keep_channels, Progress& progress, bool directions = true);

// What depends on the whole picture (design notes §7): the statistics, the water strokes
// (horizontal dashes, decided as coarsely as they are drawn) and, in a frame that is not
// filled, what lies beyond the terrain. From a pre-pass of at most kPrePassWidth pixels, so
// that a picture painted whole and the same picture painted in tiles take the very same
// values (issue 43: the choice never changes a pixel).
struct PrePass {
  PictureStats stats;
  std::vector<Stroke> water;       // picture pixels
  Image<uint8_t> beyond;           // pre-pass pixels; empty in a filled frame
  double scale = 1;                // picture pixels per pre-pass pixel
  std::vector<LabelRecord> names;  // placed on the whole picture
};
constexpr int kPrePassWidth = 1600;
// Whether a picture this wide takes its statistics from a pre-pass (wider than the pre-pass);
// otherwise it is its own pre-pass.
inline bool needs_pre_pass(int width) {
  return width > kPrePassWidth;
}

enum class WindowDepth {
  statistics,  // what a pre-pass measures: the statistics, sky and water strokes
  base,        // sky and base only: the coarse frame of a preview while dragging
  full,        // the painting
};
enum class StrokePlacement {
  image_space,  // the paper's: fall lines and occupancy in the picture (§4.3)
  seeded,       // seeds on the terrain surface, as a fly-through paints (issue 19)
};

struct WindowRequest {
  PixelWindow window;  // of the picture
  WindowDepth depth = WindowDepth::full;
  StrokePlacement placement = StrokePlacement::image_space;
  SeedWinners* winners = nullptr;  // seeded: the last frame's winners, replaced by this one's
  bool exact16 = false;            // also the unquantised base, for the 16-bit painting
  bool soften_base = false;        // a fly-through's base, softened by half a pixel
  bool own_horizon = false;        // a fly-through's sky follows its camera's horizon
  // The picture's statistics (a pre-pass's, or a fly-through's middle frame's); null: the
  // window is the whole picture and takes its own.
  const PictureStats* stats = nullptr;
  // The pre-pass's water strokes and what lies beyond the terrain; null: the window's own.
  const PrePass* shared = nullptr;
  const std::vector<LabelRecord>* names = nullptr;  // picture pixels; null: no names
};

struct PaintedWindow {
  GBuffer g;  // what the stages leave of it
  Image<Class> classes;
  PictureStats stats;  // what the window was painted with
  ToneResult tones;
  Image<float> depth01;
  PaletteShift shift;  // the palettes' lean to the place's colours (issue 45)
  PaintLayers paint;
  Image<RgbaF> exact;  // the unquantised base over the sky, for the 16-bit painting
  Strokes st;          // records (the layers are in `paint`)
  Image<uint8_t> beyond;
};

PaintedWindow paint_window(const ViewScene& view, WindowBuffers buffers, const WindowRequest& rq,
                           const OutputConfig& c, Progress& progress);
inline PaintedWindow paint_window(const ViewScene& view, const WindowRequest& rq,
                                  const OutputConfig& c, Progress& progress) {
  return paint_window(
      view, window_buffers(view, rq.window, c, false, progress, rq.depth == WindowDepth::full), rq,
      c, progress);
}

// The pre-pass: the view at kPrePassWidth (or its own width, if smaller), painted to its
// statistics; `request_config` is the request's, at the reference width.
PrePass pre_pass(const ViewScene& view, const Config& request_config,
                 std::vector<LabelRecord> names, Progress& progress);

}  // namespace panomap
