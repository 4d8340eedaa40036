// Label placement (issue "Names on the map"): greedy by priority, each name tried at the
// cartographers' positions around its anchor, then further out with a leader; the first box
// that stays in the picture and clear of every placed box and mark is taken (Imhof 1975; the
// same idea as a renderer's collision grid). Pure: boxes in, boxes out.
#pragma once
#include <string>
#include <vector>

#include "labels/anchors.h"

namespace panomap {

struct LabelCandidate {
  double ax = 0, ay = 0;     // anchor, px
  double w = 0, h = 0;       // the text block, halo included
  double mark_px = 0;        // the mark's size at the anchor (0: none)
  bool on_feature = false;   // lakes: the name goes on the water first
  bool above_first = false;  // summits: the name goes above the mark first
  std::string name;          // for duplicates
};

struct PlacementOptions {
  double gap_px = 3;         // between the mark and the text
  double leader_px = 24;     // how far out the leadered positions lie (the first ring)
  double margin_px = 2;      // kept clear along the picture's edges
  double duplicate_px = 6;   // anchors closer than this are one place
  double same_name_px = 60;  // the same name this close is one feature (a lake as a point
                             // and as a polygon)
};

struct Placement {
  LabelStatus status = LabelStatus::collision;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // the block, when placed
  bool leader = false;
};

// Places `candidates` in the order given (the priority order); one placement each.
std::vector<Placement> place_labels(const std::vector<LabelCandidate>& candidates, int width,
                                    int height, const PlacementOptions& options);

}  // namespace panomap
