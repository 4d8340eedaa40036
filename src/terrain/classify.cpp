// Automatic classification from the DEM alone, for when no land cover is given (or it
// covers only part of the DEM). Rules a panorama painter would use: water in flat closed
// depressions and at sea level; snow above a relief-derived snowline, lower on slopes turned
// from the sun, never on cliffs; rock on steep slopes and above the treeline; forest on
// moderate slopes below it; grass on valley floors and gentle slopes.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/components.h"
#include "core/vec.h"
#include "terrain/terrain.h"

namespace panomap {

Image<float> slope_degrees(const Image<float>& z, double dx, double dy) {
  const int w = z.width(), h = z.height();
  Image<float> s(w, h);
  tbb::parallel_for(0, h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      int xa = std::max(0, x - 1), xb = std::min(w - 1, x + 1);
      int ya = std::max(0, y - 1), yb = std::min(h - 1, y + 1);
      double gx = (z(xb, y) - z(xa, y)) / ((xb - xa) * dx);
      double gy = (z(x, ya) - z(x, yb)) / ((yb - ya) * dy);
      s(x, y) = float(rad2deg(std::atan(std::hypot(gx, gy))));
    }
  });
  return s;
}

namespace {

// Lakes: connected flat areas (every neighbour within the tolerance) of at least the minimum
// area, closed all round by higher ground, so rivers and terraces that drain are not lakes.
void mark_lakes(const Terrain& t, const ClassifyOptions& o, Image<uint8_t>& water) {
  const Image<float>& z = t.height;
  const int w = z.width(), h = z.height();
  const float tol = float(o.lake_flat_tolerance_m);
  Image<uint8_t> flat(w, h, 0);
  for (int y = 1; y + 1 < h; ++y)
    for (int x = 1; x + 1 < w; ++x) {
      if (t.state(x, y) == CellState::outside) continue;
      bool f = true;
      for (int dy = -1; dy <= 1 && f; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (std::abs(z(x + dx, y + dy) - z(x, y)) > tol) {
            f = false;
            break;
          }
      flat(x, y) = f;
    }
  Image<int32_t> comp(w, h, -1);
  std::vector<int> stack, members;
  const int64_t min_cells = std::max<int64_t>(4, int64_t(o.lake_min_area_m2 / (t.dx * t.dy)));
  int id = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!flat(x, y) || comp(x, y) >= 0) continue;
      const float level = z(x, y);
      members.clear();
      stack.assign(1, int(z.index(x, y)));
      comp(x, y) = id;
      bool closed = true;
      while (!stack.empty()) {
        int i = stack.back();
        stack.pop_back();
        members.push_back(i);
        int cx = i % w, cy = i / w;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            int nx = cx + dx, ny = cy + dy;
            if (!z.contains(nx, ny)) {
              closed = false;
              continue;
            }
            if (t.state(nx, ny) == CellState::outside) {
              closed = false;
              continue;
            }
            if (flat(nx, ny) && comp(nx, ny) < 0 && std::abs(z(nx, ny) - level) <= tol) {
              comp(nx, ny) = id;
              stack.push_back(int(z.index(nx, ny)));
            } else if (comp(nx, ny) != id && z(nx, ny) < level - tol) {
              closed = false;  // drains to lower ground
            }
          }
      }
      ++id;
      // A flat area reaching the raster's edge may drain off the map: not a closed basin.
      for (int i : members) {
        int cx = i % w, cy = i / w;
        if (cx <= 1 || cy <= 1 || cx >= w - 2 || cy >= h - 2) {
          closed = false;
          break;
        }
      }
      if (!closed || int64_t(members.size()) < min_cells) continue;
      for (int i : members) {
        int cx = i % w, cy = i / w;
        // include the shoreline ring, which is not flat by definition but is water
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            if (z.contains(cx + dx, cy + dy) && z(cx + dx, cy + dy) <= level + tol)
              water(cx + dx, cy + dy) = 1;
      }
    }
}

// The sea among the cells at or below sea level: a region of them (8-connected) that reaches
// the raster's edge, the frame or the nodata sea, and mostly lies within the flat tolerance
// below sea level. A DEM wholly below sea level (the Dead Sea rift, Death Valley) or an inland
// depression is land; its flat closed floors can still be lakes (mark_lakes).
void mark_sea(const Terrain& t, const SeaRule& sea, Image<uint8_t>& water) {
  const Image<float>& z = t.height;
  const int w = z.width(), h = z.height();
  Image<uint8_t> low(w, h, 0);
  for (size_t i = 0; i < z.size(); ++i)
    low[i] =
        t.state[i] != CellState::outside && t.state[i] != CellState::sea && z[i] <= sea.level_m;
  const Components c = connected_components(low);
  std::vector<uint8_t> reaches(size_t(c.count), 0);
  std::vector<int64_t> cells(size_t(c.count), 0), near_level(size_t(c.count), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int l = c.label(x, y);
      if (l < 0) continue;
      ++cells[size_t(l)];
      near_level[size_t(l)] += z(x, y) >= sea.level_m - sea.flat_tolerance_m;
      bool edge = x == 0 || y == 0 || x == w - 1 || y == h - 1;
      for (int dy = -1; dy <= 1 && !edge; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (t.state(x + dx, y + dy) == CellState::outside ||
              t.state(x + dx, y + dy) == CellState::sea)
            edge = true;
      if (edge) reaches[size_t(l)] = 1;
    }
  for (size_t i = 0; i < z.size(); ++i) {
    const int l = c.label[i];
    if (t.state[i] == CellState::sea ||
        (l >= 0 && reaches[size_t(l)] && 2 * near_level[size_t(l)] >= cells[size_t(l)]))
      water[i] = 1;
  }
}

}  // namespace

double climatic_snowline(double lat) {
  // A rough fit of the permanent snowline against latitude: about 5000 m in the tropics,
  // 2500 m at 47 degrees (Alps, Cascades), 500 m at 70 degrees.
  const double a = std::abs(lat);
  if (a <= 20) return 5000;
  if (a <= 47) return 5000 - (a - 20) / 27 * 2500;
  return std::max(0.0, 2500 - (a - 47) / 23 * 2000);
}

void classify(Terrain& t, const ClassifyOptions& o) {
  const Image<float>& z = t.height;
  const int w = z.width(), h = z.height();
  // Slopes from a lightly smoothed surface, so single noisy cells do not flip classes.
  Image<float> zs(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float sum = 0;
      int n = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (z.contains(x + dx, y + dy)) {
            sum += z(x + dx, y + dy);
            ++n;
          }
      zs(x, y) = sum / float(n);
    }
  const Image<float> slope = slope_degrees(zs, t.dx, t.dy);
  Image<uint8_t> water(w, h, 0);
  mark_lakes(t, o, water);
  mark_sea(t, o.sea, water);

  const double relief = t.max_height - t.min_height;
  const double snowline = o.snowline_m.value_or(std::max(
      t.min_height + o.snowline_fraction * relief, 0.8 * climatic_snowline(t.georef.center_lat)));
  const double treeline = snowline - o.treeline_below_snow_m;
  const double deciduous_top = t.min_height + o.deciduous_fraction * (treeline - t.min_height);
  const float pole = t.georef.center_lat >= 0 ? 1.0f : -1.0f;  // +y is north

  tbb::parallel_for(0, h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      if (t.state(x, y) == CellState::outside) continue;
      const float hz = z(x, y), s = slope(x, y);
      if (t.state(x, y) == CellState::sea) {  // the sea is water, whatever the land cover says
        t.classes(x, y) = Class::water;
        continue;
      }
      if (Class& lc = t.classes(x, y); lc != Class::none) {
        if (lc != Class::water && s >= o.cliff_slope_deg) lc = Class::rock;
        continue;
      }
      Class c;
      if (water(x, y)) {
        c = Class::water;
      } else {
        // Downhill direction in plan; poleward-facing slopes get less sun and hold snow lower.
        int xa = std::max(0, x - 1), xb = std::min(w - 1, x + 1);
        int ya = std::max(0, y - 1), yb = std::min(h - 1, y + 1);
        float gx = float((zs(xb, y) - zs(xa, y)) / ((xb - xa) * t.dx));
        float gy = float((zs(x, ya) - zs(x, yb)) / ((yb - ya) * t.dy));
        float gl = std::hypot(gx, gy);
        float facing_pole = gl > 1e-4f ? (-gy / gl) * pole : 0.0f;  // downhill . poleward
        double local_snow = snowline - o.snow_aspect_shift_m * facing_pole;
        if (hz >= local_snow && s <= o.snow_max_slope_deg)
          c = Class::snow;
        else if (s >= o.rock_slope_deg || hz >= treeline)
          c = Class::rock;
        else if (s <= o.grass_slope_deg)
          c = Class::grass;
        else if (hz <= deciduous_top)
          c = Class::deciduous;
        else
          c = Class::evergreen;
      }
      t.classes(x, y) = c;
    }
  });
}

void declare_keys(Keys& keys, ClassifyOptions& o) {
  // classifier
  keys.real_auto(
      "classify.snowline_m", o.snowline_m, -500, 9000, "m", "-",
      "snowline of the automatic classifier; auto = the higher of min + fraction x relief "
      "and 0.8 x the climatic snowline at the DEM's latitude");
  keys.real("classify.snowline_fraction", o.snowline_fraction, 0, 1, "", "-",
            "auto snowline as a share of the relief above the lowest point");
  keys.real("classify.snow_aspect_shift_m", o.snow_aspect_shift_m, 0, 2000, "m", "-",
            "how much lower snow lies on slopes turned away from the sun");
  keys.real("classify.snow_max_slope_deg", o.snow_max_slope_deg, 0, 90, "deg", "-",
            "steeper than this no snow holds: rock");
  keys.real("classify.treeline_below_snow_m", o.treeline_below_snow_m, 0, 5000, "m", "-",
            "treeline as a height below the snowline");
  keys.real("classify.rock_slope_deg", o.rock_slope_deg, 0, 90, "deg", "-",
            "slopes steeper than this are rock (cliffs)");
  keys.real("classify.cliff_slope_deg", o.cliff_slope_deg, 0, 90, "deg", "-",
            "over a land cover: cells steeper than this are rock whatever their code; 90 = off");
  keys.real("classify.grass_slope_deg", o.grass_slope_deg, 0, 90, "deg", "-",
            "slopes gentler than this below the treeline are grass (valley floors)");
  keys.real("classify.deciduous_fraction", o.deciduous_fraction, 0, 1, "", "-",
            "lowest share of the forest belt that is deciduous");
  keys.real("classify.lake_min_area_m2", o.lake_min_area_m2, 0, 1e12, "m^2", "-",
            "smallest flat closed depression taken as a lake");
  keys.real("classify.lake_flat_tolerance_m", o.lake_flat_tolerance_m, 0, 50, "m", "-",
            "height tolerance within which a lake surface counts as flat");
  keys.real("classify.sea_level_m", o.sea.level_m, -500, 500, "m", "-",
            "sea level: flat water at or below it that reaches the edge or a coast is the sea");
  keys.real("classify.sea_rim_tolerance_m", o.sea.rim_tolerance_m, 0, 500, "m", "-",
            "a nodata region is sea when its rim lies within this of sea level (a coast)");
  keys.real("classify.sea_rim_share", o.sea.rim_share, 0, 1, "", "-",
            "the share of a nodata region's rim that must lie at sea level for it to be sea");
  keys.real("classify.sea_flat_tolerance_m", o.sea.flat_tolerance_m, 0, 100, "m", "-",
            "cells this far below sea level still count as the flat sea (deeper: a depression)");
}

}  // namespace panomap
