// Fall lines (paper §4.3, Algorithm 1): paths down the image-plane projected negative
// gradient, integrated with RK4, pruned to unique paths that cover each stroke pixel of their
// class exactly once, sorted longest first.
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/keys.h"
#include "render/gbuffer.h"

namespace panomap {

// The direction field the paths follow: the G-buffer's unit downhill directions, smoothed
// over about one DEM cell (notes §5.1), with the class and depth masks used for sampling.
struct FallField {
  int width = 0, height = 0;
  Image<std::array<int16_t, 2>> dir;  // unit direction x 32767, (0,0) where undefined
  // Class code per pixel (0 for sky), with kEdge set where an 8-neighbour lies across a
  // depth discontinuity: only there does sampling need the distance test (the hot path).
  // kClean is set where the 5x5 pixels around hold the same class, no edge and a defined
  // direction: every tap an RK4 step from there can reach is valid, so it needs no mask.
  Image<uint8_t> label;
  static constexpr uint8_t kEdge = 0x80, kClean = 0x40, kClass = 0x3f;
  Class class_at(size_t i) const { return Class(label[i] & kClass); }
  Vec2 direction(size_t i) const {
    return {float(dir[i][0]) * (1.0f / 32767), float(dir[i][1]) * (1.0f / 32767)};
  }
};
// Consumes the G-buffer's gradient channel (smoothed into the field); reads its distances and
// sky flags and the (smoothed) classes.
FallField fall_field(Image<Vec2> gradient, const GBuffer& g, const Image<Class>& classes,
                     int smoothing_radius);
// The field's class labels alone (no directions): what a window's statistics read, for a
// pre-pass or a coarse frame, which paint no strokes.
FallField fall_field_labels(const GBuffer& g, const Image<Class>& classes);

struct FallLineOptions {
  std::array<int, kClassCount> max_length{};  // path length cap per class, pixels; 0 = none
  int elevation_buckets = 1024;
  // Blocks of block_px x block_px picture pixels, on a grid fixed to the picture: each block is
  // traced on its own, in parallel (paths stop at its edge), and the paths are then joined
  // across the seams. Fixed to the picture, so the result depends neither on the threads nor
  // on the tiles (a tile's window is whole blocks, issue 18).
  int block_px = 128;
};

// Elevation range per class, which sets the buckets of the upstream order: the picture's, so
// that tiles share it (issue 18).
using ElevationRanges = std::array<std::pair<float, float>, kClassCount>;
ElevationRanges elevation_ranges(const FallField& field, const Image<float>& elevation);

// Paths as one flat pixel list: path k covers pixels[offset[k] .. offset[k+1]), from its
// origin downhill. ids (1-based) follow this order: longest first, ties by class then origin
// order. About 4 bytes per stroke pixel (notes §5.1 budget: <= 8).
struct FallLines {
  int width = 0, height = 0;
  std::vector<uint32_t, PixelAllocator<uint32_t>> pixels;  // written once, in parallel
  std::vector<uint32_t> offset{0};
  // Each path's class (its pixels' class), so that a pass over the paths of one class need
  // not read the picture at each path's origin, in an order that is random in space.
  std::vector<Class> cls;
  size_t count() const { return offset.size() - 1; }
  std::span<const uint32_t> path(size_t k) const {
    return std::span<const uint32_t>(pixels).subspan(offset[k], offset[k + 1] - offset[k]);
  }
  size_t length(size_t k) const { return offset[k + 1] - offset[k]; }
};

// Variant B of notes §5.1: stroke pixels are visited upstream first (descending elevation,
// bucketed; raster order within a bucket); each unclaimed pixel starts a path that claims
// pixels until it meets a claimed one, leaves its class or surface, stalls, or hits the cap.
// At a merge the path that arrived first (from higher ground) keeps the pixel: first arrival,
// not the paper's "most elements so far". It covers every pixel exactly once by
// construction, needs no uphill rule and is cache-friendly; the paper's rule needs stored raw
// paths (gigabytes) or an elevation-ordered sweep that is 3x slower (notes §4.3).
// For parallelism each class is traced in square blocks; a path that leaves its block is
// joined to the path that starts where it would have stepped, when that pixel starts one and
// the joined length fits the cap (so seams cut few paths, and coverage stays exact).
// Consumes the G-buffer's elevation channel (the upstream order); g supplies the depth
// continuity across edges.
FallLines fall_lines(const FallField& field, Image<float> elevation, const GBuffer& g,
                     const FallLineOptions& options, const ElevationRanges& ranges);
inline FallLines fall_lines(const FallField& field, Image<float> elevation, const GBuffer& g,
                            const FallLineOptions& options) {
  const ElevationRanges ranges = elevation_ranges(field, elevation);
  return fall_lines(field, std::move(elevation), g, options, ranges);
}

// One RK4 step on the masked field from `pos`, scaled so the dominant axis moves one pixel;
// returns false where the path must end (image edge, class or surface change, stall).
// g supplies the depth continuity where the field marks an edge.
bool advance(const FallField& field, const GBuffer& g, Class cls, Vec2& pos, int& px, int& py);

// advance() from four pixels at once, one in each lane, with the same float operations in the
// same order as one at a time: the same positions to the bit. A lane steps on its home
// pixel's class, masked where that pixel is not kClean. Returns the lanes that moved (bit l
// for lane l); a lane that did not keeps its position.
uint32_t advance_lanes(const FallField& field, const GBuffer& g, std::array<Vec2, 4>& pos,
                       std::array<int, 4>& px, std::array<int, 4>& py);

// The continuous positions along a path (re-traced from its origin; same steps as tracing).
std::vector<Vec2> path_positions(const FallField& field, const GBuffer& g,
                                 std::span<const uint32_t> path);

// The positions of the paths ids (indices into lines), each as path_positions() gives it,
// traced four at a time in lanes and in parallel.
std::vector<std::vector<Vec2>> path_positions(const FallField& field, const GBuffer& g,
                                              const FallLines& lines,
                                              std::span<const uint32_t> ids);

// Per-pixel path id (0 = none), for the fall_lines_id layer.
Image<uint32_t> path_ids(const FallLines& lines);

// Scene keys of the fall lines (fall_lines.*): the caps per class and the field smoothing.
void declare_fall_line_keys(Keys& keys, int& tree_length_px, int& cliff_length_px,
                            int& smoothing_px);

}  // namespace panomap
