// Automatic classification from the DEM alone, for when no land cover is given (or it
// covers only part of the DEM). Rules a panorama painter would use, with the climate's lines
// (issue 40): water in flat closed depressions and at sea level; snow above the glacier
// equilibrium line of the DEM's latitude, lower on slopes turned from the sun, never on
// cliffs; rock on steep slopes; above the treeline alpine meadow, or scree where steep;
// forest on moderate slopes below it; grass on valley floors and gentle slopes.
#include <ogr_spatialref.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <map>
#include <memory>
#include <utility>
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

// The change in height a least-squares plane through the cells predicts across their extent:
// a lake's surface is level, a flood plain slopes along its length.
double plane_drop(const std::vector<int>& cells, const Image<float>& z) {
  const int w = z.width();
  double n = 0, sx = 0, sy = 0, sz = 0, sxx = 0, syy = 0, sxy = 0, sxz = 0, syz = 0;
  int x0 = w, x1 = 0, y0 = z.height(), y1 = 0;
  for (int i : cells) {
    const double x = i % w, y = i / w, v = z[size_t(i)];
    n += 1, sx += x, sy += y, sz += v, sxx += x * x, syy += y * y, sxy += x * y;
    sxz += x * v, syz += y * v;
    x0 = std::min(x0, i % w), x1 = std::max(x1, i % w);
    y0 = std::min(y0, i / w), y1 = std::max(y1, i / w);
  }
  // Centred normal equations for the slopes (b, c) of z = a + b x + c y.
  const double cxx = sxx - sx * sx / n, cyy = syy - sy * sy / n, cxy = sxy - sx * sy / n;
  const double cxz = sxz - sx * sz / n, cyz = syz - sy * sz / n;
  const double det = cxx * cyy - cxy * cxy;
  if (std::abs(det) < 1e-9) return 0;
  const double b = (cxz * cyy - cyz * cxy) / det, c = (cyz * cxx - cxz * cxy) / det;
  return std::abs(b) * (x1 - x0) + std::abs(c) * (y1 - y0);
}

// How many flat cells (besides its own) are reached from a flat area through cells at most
// `rise` above its level: a lake's shore rises out of it, steep or noisy, so few; a valley floor
// cut into terraces of one height (an integer DEM's flood plain) goes on a metre higher,
// flat terrace after flat terrace.
int64_t flat_reach_above(const std::vector<int>& cells, const Terrain& t,
                         const Image<uint8_t>& flat, float level, float rise, int64_t stop) {
  const Image<float>& z = t.height;
  const int w = z.width();
  Image<uint8_t> seen(w, z.height(), 0);
  std::vector<int> stack(cells.begin(), cells.end());
  for (int i : cells) seen[size_t(i)] = 1;
  int64_t n = 0;
  while (!stack.empty() && n < stop) {
    const int i = stack.back();
    stack.pop_back();
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = i % w + dx, ny = i / w + dy;
        if (!z.contains(nx, ny) || seen(nx, ny) || t.state(nx, ny) == CellState::outside) continue;
        if (z(nx, ny) > level + rise) continue;
        seen(nx, ny) = 1;
        n += flat(nx, ny);
        stack.push_back(int(z.index(nx, ny)));
      }
  }
  return n;
}

// A flat area, at one level within the tolerance: its cells, and whether it drains (a lower
// neighbour inside the raster) or reaches the raster's edge or frame.
struct FlatArea {
  std::vector<int> cells;
  float level = 0;
  bool drains = false, at_edge = false;
};

FlatArea flat_area(const Terrain& t, const Image<uint8_t>& flat, Image<int32_t>& comp, int x, int y,
                   int id, float tol) {
  const Image<float>& z = t.height;
  const int w = z.width(), h = z.height();
  FlatArea a;
  a.level = z(x, y);
  std::vector<int> stack{int(z.index(x, y))};
  comp(x, y) = id;
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    a.cells.push_back(i);
    const int cx = i % w, cy = i / w;
    if (cx <= 1 || cy <= 1 || cx >= w - 2 || cy >= h - 2) a.at_edge = true;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = cx + dx, ny = cy + dy;
        if (!z.contains(nx, ny) || t.state(nx, ny) == CellState::outside) {
          a.at_edge = true;
          continue;
        }
        if (flat(nx, ny) && comp(nx, ny) < 0 && std::abs(z(nx, ny) - a.level) <= tol) {
          comp(nx, ny) = id;
          stack.push_back(int(z.index(nx, ny)));
        } else if (comp(nx, ny) != id && z(nx, ny) < a.level - tol) {
          a.drains = true;  // to lower ground
        } else if (comp(nx, ny) != id && !a.drains && z(nx, ny) <= a.level + tol) {
          // A rim cell at the area's own level (not flat, so not in it) drains it when lower
          // ground lies beyond: the next step down of an integer DEM's terraces.
          for (int ey = ny - 1; ey <= ny + 1; ++ey)
            for (int ex = nx - 1; ex <= nx + 1; ++ex)
              if (z.contains(ex, ey) && t.state(ex, ey) != CellState::outside &&
                  z(ex, ey) < a.level - tol)
                a.drains = true;
        }
      }
  }
  return a;
}

// Lakes: connected flat areas (every neighbour within the tolerance) of at least the minimum
// area, closed by higher ground, so rivers and terraces that drain are not lakes. A lake the
// raster's edge cuts (issue 40) is one too when it is level (a plane through it stays within
// the tolerance) and its shore rises out of it (it is no terrace of a valley floor).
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
  const int64_t min_cells = std::max<int64_t>(4, int64_t(o.lake_min_area_m2 / (t.dx * t.dy)));
  int id = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!flat(x, y) || comp(x, y) >= 0) continue;
      const FlatArea a = flat_area(t, flat, comp, x, y, id++, tol);
      if (a.drains || int64_t(a.cells.size()) < min_cells) continue;
      if (a.at_edge) {
        const int64_t n = int64_t(a.cells.size());
        if (plane_drop(a.cells, z) > tol) continue;
        if (flat_reach_above(a.cells, t, flat, a.level, 3 * std::max(tol, 1.0f), n / 2 + 1) > n / 2)
          continue;
      }
      for (int i : a.cells) {
        const int cx = i % w, cy = i / w;
        // include the shoreline ring, which is not flat by definition but is water
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            if (z.contains(cx + dx, cy + dy) && z(cx + dx, cy + dy) <= a.level + tol)
              water(cx + dx, cy + dy) = 1;
      }
    }
}

// The sea among the cells at or below sea level: a region of them (8-connected) that reaches
// the raster's edge, the frame or the nodata sea, and mostly lies within the flat tolerance
// below sea level, or mostly at one height (a sea stored as -1 or -10; a bathymetry's deeper
// sea is the sea with a larger classify.sea_flat_tolerance_m). A DEM wholly below sea level (the
// Dead Sea rift, Death Valley) or an inland depression is land; its flat closed floors can still be
// lakes (mark_lakes).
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
  // The most common height of each region: a sea stored as one negative value (-1, -10) is
  // flat at that value rather than at sea level.
  std::vector<std::map<float, int64_t>> heights(size_t(c.count));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int l = c.label(x, y);
      if (l < 0) continue;
      ++cells[size_t(l)];
      near_level[size_t(l)] += z(x, y) >= sea.level_m - sea.flat_tolerance_m;
      ++heights[size_t(l)][z(x, y)];
      bool edge = x == 0 || y == 0 || x == w - 1 || y == h - 1;
      for (int dy = -1; dy <= 1 && !edge; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if (t.state(x + dx, y + dy) == CellState::outside ||
              t.state(x + dx, y + dy) == CellState::sea)
            edge = true;
      if (edge) reaches[size_t(l)] = 1;
    }
  std::vector<uint8_t> flat(size_t(c.count), 0);
  for (size_t l = 0; l < flat.size(); ++l) {
    int64_t most = 0;
    for (const auto& [v, n] : heights[l]) most = std::max(most, n);
    flat[l] = 2 * most >= cells[l];
  }
  for (size_t i = 0; i < z.size(); ++i) {
    const int l = c.label[i];
    if (t.state[i] == CellState::sea ||
        (l >= 0 && reaches[size_t(l)] &&
         (2 * near_level[size_t(l)] >= cells[size_t(l)] || flat[size_t(l)])))
      water[i] = 1;
  }
}

}  // namespace

namespace {

// Linear between knots (latitude, height), flat beyond the first and the last.
double through_knots(double lat, std::initializer_list<std::pair<double, double>> knots) {
  const double a = std::abs(lat);
  auto prev = *knots.begin();
  if (a <= prev.first) return prev.second;
  for (const auto& k : knots) {
    if (a <= k.first)
      return prev.second + (a - prev.first) / (k.first - prev.first) * (k.second - prev.second);
    prev = k;
  }
  return prev.second;
}

// The rule relative to relief, for a raster with no georeference (its heights may be on any
// datum and its latitude is unknown): the snowline at half the relief above the lowest point,
// no lower than 2148 m (the rule of earlier releases: 0.8 x a rough snowline at 45 degrees),
// and the treeline below it.
ClassLines relief_lines(const Terrain& t, const ClassifyOptions& o) {
  const double relief = t.max_height - t.min_height;
  ClassLines l;
  l.rule = "relief";
  l.snowline_m =
      o.snowline_m.value_or(std::max(t.min_height + o.snowline_fraction * relief, 2148.0));
  l.treeline_m = o.treeline_m.value_or(l.snowline_m - o.treeline_below_snow_m);
  return l;
}

}  // namespace

double climatic_treeline(double lat) {
  // Körner & Paulsen (2004): the natural high-elevation treeline follows a growing-season mean
  // of about 6.4 degC, near 3500-4000 m from the tropics to about 25 degrees, 1900 m at 46.5
  // (between the central Alps' 2000-2300 and the maritime Cascades' 1700-1800), about 1000 m
  // at 60 degrees and at sea level near 70 (docs/classes.md).
  return through_knots(lat, {{25, 3800}, {46.5, 1900}, {60, 1000}, {70, 150}, {72, 0}});
}

double climatic_snowline(double lat) {
  // The glacier equilibrium-line altitude against latitude (docs/classes.md): about 4900 m at
  // the equator, 5300-5500 m in the dry subtropics and the Karakoram and Himalaya, 2700 m at
  // 47 degrees (between the Alps' 2900 and the maritime Cascades' 2200), 1300 m at 60 degrees
  // and a few hundred metres near 70.
  return through_knots(
      lat, {{0, 4900}, {25, 5400}, {36, 5300}, {47, 2700}, {60, 1300}, {70, 400}, {80, 150}});
}

// The latitude of the prepared grid's centre (a crop's, not the whole raster's), from its CRS;
// the raster's centre where the CRS cannot say.
double grid_latitude(const Terrain& t) {
  OGRSpatialReference grid, wgs;
  if (t.georef.crs_wkt.empty() || grid.importFromWkt(t.georef.crs_wkt.c_str()) != OGRERR_NONE)
    return t.georef.center_lat;
  wgs.SetWellKnownGeogCS("WGS84");
  grid.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  wgs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&grid, &wgs));
  const auto& g = t.georef.geotransform;
  double x = g[0] + g[1] * t.height.width() / 2.0, y = g[3] + g[5] * t.height.height() / 2.0;
  return ct && ct->Transform(1, &x, &y) ? y : t.georef.center_lat;
}

ClassLines class_lines(const Terrain& t, const ClassifyOptions& o) {
  if (!t.georef.has_crs) return relief_lines(t, o);
  const double lat = grid_latitude(t);
  ClassLines l;
  l.rule = "climate";
  l.snowline_m = o.snowline_m.value_or(climatic_snowline(lat));
  // Where the snowline is low (maritime polar coasts), trees stop below the ice.
  l.treeline_m = o.treeline_m.value_or(std::min(climatic_treeline(lat), l.snowline_m - 200));
  return l;
}

namespace {

// The heights lightly smoothed (3 x 3 box), so single noisy cells do not flip classes.
Image<float> smoothed(const Image<float>& z) {
  const int w = z.width(), h = z.height();
  Image<float> zs(w, h);
  tbb::parallel_for(0, h, [&](int y) {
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
  });
  return zs;
}

// How squarely each cell's downhill direction faces the pole (1: straight at it, -1: away):
// poleward slopes get less sun and hold snow lower, and their trees stop lower.
Image<float> facing_pole(const Image<float>& zs, double dx, double dy, double lat) {
  const int w = zs.width(), h = zs.height();
  const float pole = lat >= 0 ? 1.0f : -1.0f;  // +y is north
  Image<float> f(w, h, 0.0f);
  tbb::parallel_for(0, h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const int xa = std::max(0, x - 1), xb = std::min(w - 1, x + 1);
      const int ya = std::max(0, y - 1), yb = std::min(h - 1, y + 1);
      const float gx = float((zs(xb, y) - zs(xa, y)) / ((xb - xa) * dx));
      const float gy = float((zs(x, ya) - zs(x, yb)) / ((yb - ya) * dy));
      const float gl = std::hypot(gx, gy);
      f(x, y) = gl > 1e-4f ? (-gy / gl) * pole : 0.0f;  // downhill . poleward
    }
  });
  return f;
}

// One cell's class from the DEM alone: ice where the glaciers reach, rock on steep slopes,
// above the treeline alpine meadow or scree, below it grass on the flats and forest.
Class automatic_class(float hz, float s, bool ice, double local_tree, double deciduous_top,
                      const ClassifyOptions& o) {
  if (ice && s <= o.snow_max_slope_deg) return Class::snow;
  if (s >= o.rock_slope_deg) return Class::rock;
  if (hz >= local_tree) return s >= o.scree_slope_deg ? Class::rock : Class::alpine;
  if (s <= o.grass_slope_deg) return Class::grass;
  return hz <= deciduous_top ? Class::deciduous : Class::evergreen;
}

}  // namespace

void classify(Terrain& t, const ClassifyOptions& o) {
  const Image<float>& z = t.height;
  const int w = z.width(), h = z.height();
  const Image<float> zs = smoothed(z);
  const Image<float> slope = slope_degrees(zs, t.dx, t.dy);
  Image<uint8_t> water(w, h, 0);
  mark_lakes(t, o, water);
  mark_sea(t, o.sea, water);
  t.lines = class_lines(t, o);
  const double treeline = t.lines.treeline_m;
  const double floor = std::max(t.min_height, o.sea.level_m);
  const double deciduous_top = floor + o.deciduous_fraction * std::max(0.0, treeline - floor);
  const Image<float> pole = facing_pole(zs, t.dx, t.dy, t.georef.center_lat);
  Image<float> snowline(w, h);
  for (size_t i = 0; i < snowline.size(); ++i)
    snowline[i] = float(t.lines.snowline_m - o.snow_aspect_shift_m * pole[i]);
  const Image<uint8_t> ice = glacier_ice(t, zs, snowline, o.ablation_ratio);
  tbb::parallel_for(0, h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      if (t.state(x, y) == CellState::outside) continue;
      const float s = slope(x, y);
      if (t.state(x, y) == CellState::sea) {  // the sea is water, whatever the land cover says
        t.classes(x, y) = Class::water;
        continue;
      }
      if (Class& lc = t.classes(x, y); lc != Class::none) {
        if (lc != Class::water && s >= o.cliff_slope_deg) lc = Class::rock;
        continue;
      }
      t.classes(x, y) = water(x, y)
                            ? Class::water
                            : automatic_class(z(x, y), s, ice(x, y),
                                              treeline - o.treeline_aspect_shift_m * pole(x, y),
                                              deciduous_top, o);
    }
  });
}

void declare_keys(Keys& keys, ClassifyOptions& o) {
  // classifier
  keys.real_auto("classify.snowline_m", o.snowline_m, -500, 9000, "m", "-",
                 "snowline of the automatic classifier; auto = the glacier equilibrium line at "
                 "the DEM's latitude (docs/classes.md), or, with no georeference, min + "
                 "snowline_fraction x relief");
  keys.real_auto("classify.treeline_m", o.treeline_m, -500, 9000, "m", "-",
                 "treeline of the automatic classifier; auto = the climatic treeline at the "
                 "DEM's latitude (docs/classes.md), or, with no georeference, "
                 "treeline_below_snow_m under the snowline");
  keys.real("classify.snowline_fraction", o.snowline_fraction, 0, 1, "", "-",
            "with no georeference: the auto snowline as a share of the relief above the lowest "
            "point");
  keys.real("classify.snow_aspect_shift_m", o.snow_aspect_shift_m, 0, 2000, "m", "-",
            "how much lower snow lies on slopes turned away from the sun");
  keys.real("classify.snow_max_slope_deg", o.snow_max_slope_deg, 0, 90, "deg", "-",
            "steeper than this no snow holds: rock");
  keys.real("classify.ablation_ratio", o.ablation_ratio, 0.1, 20, "", "-",
            "how much faster ice melts below the snowline than it gathers above it: the "
            "glaciers' tongues are shorter the higher it is (docs/classes.md)");
  keys.real("classify.treeline_below_snow_m", o.treeline_below_snow_m, 0, 5000, "m", "-",
            "with no georeference: the auto treeline as a height below the snowline");
  keys.real("classify.treeline_aspect_shift_m", o.treeline_aspect_shift_m, 0, 1000, "m", "-",
            "how much lower the trees stop on slopes turned away from the sun");
  keys.real("classify.scree_slope_deg", o.scree_slope_deg, 0, 90, "deg", "-",
            "above the treeline, slopes steeper than this are scree (rock), gentler ones "
            "alpine meadow");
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
