// Summits found in the DEM itself, for --labels auto (issue "Names on the map"): topographic
// prominence, the height of a summit above the highest saddle that joins it to higher ground.
#pragma once
#include <vector>

#include "core/image.h"
#include "terrain/terrain.h"

namespace panomap {

struct Summit {
  int x = 0, y = 0;  // cell
  double height_m = 0;
  double prominence_m = 0;  // the highest summit: its height above the lowest cell
};

// Every summit of at least `min_prominence_m`, most prominent first. Cells are merged from
// the highest down with union-find; where two regions meet, the lower summit's prominence is
// its height minus that saddle. O(N log N). Summits on the grid's edge or beside cells left
// out of the picture are not reported: their key saddle may lie beyond the data.
std::vector<Summit> prominent_summits(const Image<float>& height, const Image<CellState>& state,
                                      double min_prominence_m);

}  // namespace panomap
