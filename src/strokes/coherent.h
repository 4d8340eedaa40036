// Strokes that stay on the terrain (issue 19; the paper's own limit, §6): tree seeds and
// stroke origins are points on the terrain surface with stable ids, not choices made in each
// frame's image. Each frame projects them, culls the hidden ones with its depth, and runs the
// paper's occupancy tests in a fixed order, so the same seed wins the same conflict frame
// after frame; the trees and strokes are then the still's (Algorithm 2's footprints, §4.3's
// skeletal strokes, along the surface's own fall lines as this frame projects them), their
// colour, brush and width keyed to the seed's id.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "render/camera.h"
#include "render/gbuffer.h"
#include "shade/tone.h"
#include "strokes/fall_lines.h"
#include "strokes/records.h"
#include "strokes/skeletal_strokes.h"
#include "strokes/trees.h"
#include "terrain/surface.h"

namespace panomap {

// Surface seeds a frame takes per picture pixel of terrain: enough that the occupancy tests,
// not the seeds, set the density of trees and strokes.
constexpr double kSeedsPerPixel = 0.6;

// A surface seed seen in a frame.
struct SeenSeed {
  Vec2 pos;        // image position, pixels (pixel centres at +0.5)
  uint32_t pixel;  // G-buffer pixel under it
  uint64_t id;     // stable: the DEM cell and the seed's rank in it
  Vec3 world;      // the point on the surface
  Vec2 grid;       // and where it lies on the DEM grid (vertex coordinates)
  float distance;  // from the eye, metres
  Class cls;       // of its nearest DEM vertex: the seed's own, whatever pixel it falls in
};

// A seed's light or shade and tone from the G-buffer bilinear at its own position (over the
// neighbours on the same surface; shade where they mostly are), and the cuts: a seed that
// moves across pixels keeps its colour unless it crosses a cut or a shadow's edge itself,
// where the pixel's tone would flip with the pixel.
struct SeedTone {
  uint8_t tone = kMedium;
  bool shade = false;
};
SeedTone seed_tone(const SeenSeed& s, const GBuffer& g, const ToneCuts& cuts);

// The seeds painted in the last frame, each with the light or shade and tone it was painted
// in: under the same light a seed keeps them, as a point of the terrain does (a seed that
// moves across pixels would otherwise flip at shadow edges and cuts with the pixel grid).
struct SeedLooks {
  std::vector<std::pair<uint64_t, SeedTone>> looks;  // sorted by id
  std::vector<uint64_t> ids() const;
  const SeedTone* find(uint64_t id) const;
  void sort();
};

// The seeds a frame sees, highest priority first. Each DEM cell holds a sequence of points
// (a low-discrepancy sequence from a per-cell offset); a frame takes as many of them as the
// cell's projected area times `per_px`, so the density follows the frame's pixel footprint
// while a seed, once taken, keeps its place. Priority is the rank within the cell first: a
// seed added as the camera comes closer only fills gaps, never displaces one seen before.
// Hidden seeds (farther than the G-buffer's depth, by its continuity rule) are left out.
std::vector<SeenSeed> seen_seeds(const Surface& surface, const Camera& camera, const GBuffer& g,
                                 double per_px, uint64_t seed);

// The seeds that won in the previous frame go first, in their order, then the others: a seed
// keeps its tree or stroke until its own conflicts change, and a conflict that flips does not
// cascade down the order. `previous` holds sorted ids; with the previous frame's own winners
// the order gives that frame's set again, so a still camera repeats its frame exactly. Only
// the seeds whose class passes `of_class` (all, when it is empty). `winners`, when given, is
// set to how many of the returned seeds are in `previous` (they come first).
std::vector<SeenSeed> winners_first(const std::vector<SeenSeed>& seeds,
                                    const std::vector<uint64_t>& previous,
                                    const std::function<bool(Class)>& of_class = {},
                                    size_t* winners = nullptr);

// Algorithm 2's occupancy on seeds, in continuous image coordinates: in priority order
// (winners_first of `previous`, the last frame's trees), a seed whose own class is a forest
// (or shrub under a canopy cover below 100 %: open woodland's scattered trees, drawn as
// evergreens, as the still's tree_seeds grows them) and that lies in no earlier tree's footprint
// (tree_footprint_ry) becomes a tree. Between two of the last frame's trees the footprint is taken
// `keep` times as large (hysteresis): a tree that stood goes only when its neighbour has come
// clearly closer, not when a conflict wavers at the edge. A tree keeps the look it had
// (`previous`); its id keys its brush and colour (tree_records).
std::vector<TreeSeed> seeded_trees(const std::vector<SeenSeed>& seeds, const SeedLooks& previous,
                                   const GBuffer& g, const ToneCuts& cuts,
                                   const Image<float>& depth01, const TreeOptions& options,
                                   float keep = 0.8f);

// A fall line on the surface itself (§4.3's fall line, as a line of the terrain): from the
// DEM grid point `start`, down the exaggerated elevation's steepest descent (RK4, bilinear
// gradient), for `length_m` metres of map distance in steps of `step_m`, while it stays in
// class `cls` (nearest vertex) and on the terrain. Grid points (vertex coordinates), from the
// start. Its projection in any view runs along that view's projected gradient, the paper's
// image-space field, but it is the same line of the terrain in every frame.
std::vector<Vec2> surface_fall_line(const Surface& surface, Vec2 start, Class cls, double length_m,
                                    double step_m);

// The line's picture: its grid points on the surface projected by `camera`, up to the first
// one that leaves the picture or is hidden (farther than the G-buffer's depth by its
// continuity rule), resampled every pixel of arc length from the first, at most `cap_px`.
std::vector<Vec2> project_surface_line(const Surface& surface, const std::vector<Vec2>& line,
                                       const Camera& camera, const GBuffer& g, int cap_px);
// project_surface_line one point at a time: add() takes the next grid point and says whether
// the line goes on (false once a point is hidden or off the picture, or `pos` holds cap_px).
struct LineProjection {
  LineProjection(const Surface& surface, const Camera& camera, const GBuffer& gbuffer, int cap)
      : S(surface), cam(camera), g(gbuffer), cap_px(cap) {}
  const Surface& S;
  const Camera& cam;
  const GBuffer& g;
  int cap_px;
  std::vector<Vec2> pos;
  bool add(Vec2 grid);

 private:
  Vec2 last_{};
  float carry_ = 0;  // arc length past the last point kept
};

// Cliff or snow strokes from seeds (§4.3): from each seed of the class, in priority order
// (winners_first of `previous`), the surface fall line (surface_fall_line; long enough for
// `cap_px` at the seed's distance) projected into this frame; occupancy, specks and colours as
// in skeletal_strokes, keyed to the seed's id, but the footprints are discs in continuous
// image coordinates. A stroke so keeps its shape on the terrain as the camera moves, and its
// place while its own conflicts hold. `painted` gets the strokes' seeds and
// looks.
StrokeSet seeded_strokes(Class cls, const std::vector<SeenSeed>& seeds, const SeedLooks& previous,
                         SeedLooks& painted, const Surface& surface, const Camera& camera,
                         const FallField& field, const GBuffer& g, const Image<uint8_t>& tone,
                         const ToneCuts& cuts, const Image<float>& depth01, size_t brush_count,
                         const Palette& colors, const StrokeOptions& options, const Haze& haze,
                         uint64_t seed, int cap_px, const Image<uint8_t>* height = nullptr,
                         Vec2 toward_light = {});

// Water strokes from seeds (§4.3 "Water"): from each water seed, in priority order
// (winners_first of `previous`), a horizontal dash of the still's lengths centred on it, kept
// when no earlier dash lies within half a row spacing above or below along its length. Colour
// from the water's luminance there (water_tones); length keyed to the seed's id.
StrokeSet seeded_water(const std::vector<SeenSeed>& seeds, const std::vector<uint64_t>& previous,
                       const GBuffer& g, const WaterTones& tones, const WaterOptions& options,
                       uint64_t seed);

}  // namespace panomap
