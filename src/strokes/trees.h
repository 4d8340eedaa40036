// Forest textures (paper §4.3 "Forest textures", Algorithm 2, Fig. 15).
#pragma once
#include <array>
#include <optional>
#include <vector>

#include "core/keys.h"
#include "render/gbuffer.h"
#include "shade/palette.h"
#include "strokes/fall_lines.h"
#include "strokes/records.h"

namespace panomap {

struct TreeOptions {
  double spacing_px = 8;      // treeSpacing: stride along a path on a surface facing the viewer
  double brush_width_px = 7;  // tree brush width at the near end
  double pad_px = 3;          // paper §5: "pad the shape by 3 pixels" to control spacing
  double perspective = 0.6;   // scale of the farthest trees (principle 1: not true perspective)
  double darken_max = 0.3;    // random blend towards the next darker colour, 0..this
  // A tree's ground footprint, seen on a slope turned away, is foreshortened up and down by
  // the surface's facing (down to this): trees stand closer there in the picture, so the forest
  // is even on the surface (Fig. 15), not in the image.
  double footprint_min_facing = 0.5;
  // The narrowest a foreground tree is drawn, in output pixels, however small the picture:
  // below it the brush, padding and spacing grow together (at_least_wide). Unset: as scaled.
  std::optional<double> min_width_px;
  // Bushes on shrub (issue 45: dry ground reads as ground, not a flat fill), where no canopy
  // cover is given (with one, shrub grows scattered trees instead): Algorithm 2's places on the
  // shrub, `bush_density` of them holding a bush `bush_scale` of a tree's size. Painted with
  // the shrub brushes (trees.shrub_brushes) in the shrub's stroke colours; none without them.
  double bush_scale = 0.55;
  double bush_density = 0.3;
};

// Options whose foreground brush is at least `min_width_px` wide: brush, padding and spacing
// scaled by one factor, so the forest keeps its proportions with fewer, larger trees. A tree
// two pixels wide is pixel noise, which in a fly-through shimmers as the camera moves.
TreeOptions at_least_wide(TreeOptions o);
// Whether shrub grows bushes where no canopy cover is given: the one test of stills, tiles and
// fly-throughs. A style without shrub brushes has its density set to 0 (at_output_size).
inline bool grows_bushes(const TreeOptions& o) {
  return o.bush_density > 0 && o.bush_scale > 0;
}

struct TreeSeed {
  float x = 0, y = 0;  // pixel position (the seed pixel's centre)
  float distance = 0;  // ray distance, metres
  float facing = 0;    // dot(-ray, n)
  float scale = 1;     // brush scale s(p)
  Class cls = Class::none;
  uint8_t tone = 0;
  bool shade = false;
  uint32_t index = 0;  // order of placement
  uint64_t id = 0;     // the seed pixel's picture index: the key of its random choices, the
                       // same in every tile (issue 18)
};

// Brush scale at normalised distance t: lerp(1, perspective, t) (notes A5).
inline float tree_scale(const TreeOptions& o, float t01) {
  return float(1.0 + (o.perspective - 1.0) * double(t01));
}
// Occupancy radius: half the brush width plus the pad, scaled with the tree (notes A4).
inline float tree_radius(const TreeOptions& o, float scale) {
  return float(o.brush_width_px / 2 + o.pad_px) * scale;
}
// The occupancy footprint's half height: the radius foreshortened by the facing.
inline float tree_footprint_ry(const TreeOptions& o, float radius, float facing) {
  return radius * std::clamp(facing, float(o.footprint_min_facing), 1.0f);
}
// Stride after a seed: max(1, round(spacing * s * clamp(facing, 0, 1))) (notes §1.6).
inline int tree_stride(const TreeOptions& o, float scale, float facing) {
  return std::max(1, int(std::lround(o.spacing_px * scale * clamp01(facing))));
}

// Algorithm 2. One availability mask shared by both forest classes, whose paths are walked
// together longest first. CircleAvailable is the *centre* test (notes §1.6 reading (b)): a
// seed may go where its centre pixel is forest and not yet USED; its footprint, the disc of
// radius r foreshortened up and down by the facing (tree_footprint_ry), is then marked USED.
// So no seed lies within an earlier seed's footprint.
std::vector<TreeSeed> tree_seeds(const FallLines& lines, const GBuffer& g,
                                 const Image<Class>& classes, const Image<uint8_t>& tone,
                                 const Image<float>& depth01, const TreeOptions& options);

// Bushes on shrub (issue 45), where no canopy cover is given: a stipple, as a painter dabs
// scrub, not a forest's rows, so no fall lines are traced for them. Each shrub pixel is a
// place with the chance hash(seed, its picture index) that Algorithm 2's packing gives a
// pixel: one over kBushPacking times r * ry, the footprint's half axes; of those, the ones
// bush_kept() keeps at options.bush_density. The same places in every tile.
constexpr float kBushPacking = 1.6f;
std::vector<TreeSeed> bush_seeds(const GBuffer& g, const Image<Class>& classes,
                                 const Image<uint8_t>& tone, const Image<float>& depth01,
                                 const TreeOptions& options, uint64_t seed);

// Open woodland (issue 40): with a canopy cover (g.tree_cover), each seed stays with the
// probability of its pixel's cover, hash(seed, its id): a forest of 30 % cover keeps about
// three trees in ten, the same ones in every tile and frame. Without one, all stay.
void thin_by_tree_cover(std::vector<TreeSeed>& seeds, const GBuffer& g, uint64_t seed);
// The bushes (class shrub) kept at `density`, each by its id: the same ones in every frame and
// tile (bush_kept: hash(seed, id) against the density).
bool bush_kept(uint64_t seed, uint64_t id, double density);
void thin_bushes(std::vector<TreeSeed>& seeds, double density, uint64_t seed);

// The trees to paint, back to front: per seed one of its class's brush_counts brushes and a
// colour from the class's 12 tree colours (darkened at random, faded by aerial perspective),
// each keyed to the seed's id (its picture pixel). Seeds of a class without brushes are left out.
// The brushes are drawn lit from the left: with `toward_light` (light_in_picture) pointing to
// the right a tree is mirrored, each at its own threshold within 0.15 of straight up or down,
// so that in a fly-through whose light swings across the picture the trees turn one by one.
std::vector<Tree> tree_records(const std::vector<TreeSeed>& seeds, const Image<float>& depth01,
                               const std::array<size_t, kClassCount>& brush_counts,
                               const std::array<Palette, kClassCount>& colors,
                               const TreeOptions& options, const Haze& haze, uint64_t seed,
                               Vec2 toward_light);

// Coefficient of variation of trees per square metre of rendered surface across the deciles
// of dot(-ray, n) over forest pixels (issue: density_cv; notes A15).
// A pixel's rendered surface area is t^2 / (focal^2 * facing).
double density_cv(const std::vector<uint32_t>& tree_pixels, const GBuffer& g,
                  const Image<Class>& classes, double focal_px);
// The forest's evenness on the surface (Fig. 15): density_cv of the seeds, and of image-space
// jittered samples of the same count (seeded by `seed`) for comparison.
struct ForestStats {
  double density_cv = 0, jittered_density_cv = 0;
};
ForestStats forest_stats(const std::vector<TreeSeed>& seeds, const GBuffer& g,
                         const Image<Class>& classes, double focal_px, uint64_t seed);

// What density_cv sums, per fine bin of facing, so that tiles can add theirs (issue 18): the
// deciles are found on the sum, as on the whole picture.
struct ForestTally {
  static constexpr int kBins = 4096;
  std::vector<int64_t> pixels = std::vector<int64_t>(kBins, 0);  // forest pixels facing > 0
  std::vector<double> area = std::vector<double>(kBins, 0.0);    // their surface, t^2/(f^2 facing)
  std::vector<int64_t> trees = std::vector<int64_t>(kBins, 0), jittered = trees;
  ForestTally& operator+=(const ForestTally& o);
  ForestStats stats() const;
};
// The tally of the forest pixels and seeds inside `own` (G-buffer pixels), with a jittered
// sample of as many trees as seeds there, stratified over `own`.
ForestTally forest_tally(const std::vector<TreeSeed>& seeds, const GBuffer& g,
                         const Image<Class>& classes, double focal_px, uint64_t seed,
                         PixelWindow own);

// Image-space stratified jittered sampling of the forest with about `count` trees, the
// paper's Fig. 15 comparison.
std::vector<uint32_t> jittered_tree_pixels(const GBuffer& g, const Image<Class>& classes,
                                           size_t count, uint64_t seed);
// The same, stratified over the pixels of `region` only.
std::vector<uint32_t> jittered_tree_pixels(const GBuffer& g, const Image<Class>& classes,
                                           size_t count, uint64_t seed, PixelWindow region);

// Scene keys of the forest (trees.*, and strokes.<forest class> colours).
void declare_keys(Keys& keys, TreeOptions& o,
                  std::array<std::vector<std::string>, kClassCount>& brushes,
                  std::array<Palette, kClassCount>& colors);

}  // namespace panomap
