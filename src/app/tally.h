// What a tiled painting reports of itself (issue 18: a tiled render passes the painting's own
// criteria): each tile counts over its own pixels (the halo belongs to its neighbours), and
// the counts add up to the whole picture's. Strokes, fall lines and trees are counted by the
// tile that holds their origin, as their ids are (so none is counted twice).
#pragma once
#include <cstdint>

#include "app/paint.h"
#include "app/window.h"
#include "core/image.h"
#include "io/report.h"
#include "shade/tone.h"
#include "strokes/trees.h"

namespace panomap {

struct PaintingTally {
  ToneStats tones;
  int64_t fall_lines = 0, fall_line_px = 0;
  int64_t trees = 0, bushes = 0;  // bushes: on shrub (issue 45), not trees
  ForestTally forest;
  struct Layer {
    int64_t count = 0, visible = 0;  // strokes; those with a visible run
    double visible_length_px = 0;    // summed over the visible ones
    int64_t class_px = 0, covered_px = 0;
  };
  Layer rock, snow, water;
  PaintingTally& operator+=(const PaintingTally& o);
};

// The tally of the pixels of `own` (G-buffer pixels), from one window's painting.
PaintingTally painting_tally(const PaintedWindow& p, double focal_px, uint64_t seed,
                             PixelWindow own);

// tones, fall_lines, trees and strokes in the report, as an untiled render writes them.
void add_tally_reports(Json& j, const PaintingTally& t);

}  // namespace panomap
