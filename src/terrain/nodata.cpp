// Nodata in a DEM (paper §4.1 needs a closed surface): which missing cells are the raster's
// frame and which are voids, and the smooth fill of the voids.
#include "terrain/nodata.h"

#include <gdal_alg.h>
#include <gdal_priv.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/check.h"
#include "core/components.h"
#include "terrain/gdal_util.h"

namespace panomap {

namespace {

// The share of a nodata region's rim at sea level that makes it the sea when the region was
// stored at sea level itself: a fjord coast is mostly cliffs and ice fronts, but some of it is
// always beach or delta; a warp margin around a mountain is high all round.
constexpr double kCoastShareAtSeaLevel = 0.15;

// The extent of the valid cells' convex hull along each row: [lo, hi] in cell x (lo > hi where
// the hull misses the row).
std::vector<std::pair<double, double>> hull_rows(const Image<uint8_t>& valid) {
  const int w = valid.width(), h = valid.height();
  // Boundary points: the leftmost and rightmost valid cell of each row.
  std::vector<std::pair<double, double>> pts;
  for (int y = 0; y < h; ++y) {
    int l = -1, r = -1;
    for (int x = 0; x < w; ++x)
      if (valid(x, y)) {
        if (l < 0) l = x;
        r = x;
      }
    if (l >= 0) {
      pts.emplace_back(l - 0.5, y);
      pts.emplace_back(r + 0.5, y);
    }
  }
  // Andrew's monotone chain.
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  auto cross = [](auto o, auto a, auto b) {
    return (a.first - o.first) * (b.second - o.second) -
           (a.second - o.second) * (b.first - o.first);
  };
  std::vector<std::pair<double, double>> hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k > 0 ? k - 1 : 0);
  std::vector<std::pair<double, double>> rows(size_t(h), {1e300, -1e300});
  for (int y = 0; y < h; ++y) {
    auto& [lo, hi] = rows[size_t(y)];
    for (size_t i = 0; i < hull.size(); ++i) {
      auto a = hull[i], b = hull[(i + 1) % hull.size()];
      if ((a.second - y) * (b.second - y) > 0) continue;
      if (a.second == b.second) {
        lo = std::min({lo, a.first, b.first});
        hi = std::max({hi, a.first, b.first});
      } else {
        double x = a.first + (y - a.second) / (b.second - a.second) * (b.first - a.first);
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    }
  }
  return rows;
}

// Which nodata regions the sea is: those whose rim (the valid cells touching them) lies mostly
// within the tolerance of sea level. A coast borders the sea; a void on a mountain, or the
// margin of a warp around a mountain DEM, is bordered by high ground.
std::vector<uint8_t> sea_regions(const Components& nd, const Image<uint8_t>& valid,
                                 const Image<float>& z, const SeaRule& sea, double share) {
  std::vector<int64_t> rim(size_t(nd.count), 0), low(size_t(nd.count), 0);
  const int w = valid.width(), h = valid.height();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!valid(x, y)) continue;
      int seen[8], n = 0;  // the distinct regions this cell borders
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (!valid.contains(x + dx, y + dy)) continue;
          const int l = nd.label(x + dx, y + dy);
          if (l < 0 || std::find(seen, seen + n, l) != seen + n) continue;
          seen[n++] = l;
          ++rim[size_t(l)];
          low[size_t(l)] += std::abs(z(x, y) - sea.level_m) <= sea.rim_tolerance_m;
        }
    }
  std::vector<uint8_t> is_sea(size_t(nd.count), 0);
  for (size_t l = 0; l < is_sea.size(); ++l)
    is_sea[l] = rim[l] > 0 && double(low[l]) >= share * double(rim[l]);
  return is_sea;
}

}  // namespace

Image<CellState> classify_nodata(const Image<uint8_t>& valid, const Image<uint8_t>& covered,
                                 const Image<float>& z, const SeaRule& sea,
                                 std::optional<double> nodata_m) {
  const int w = valid.width(), h = valid.height();
  // The warp's margin, off the raster's footprint (covered 2), is the frame: no region of it.
  Image<uint8_t> missing(w, h);
  for (size_t i = 0; i < valid.size(); ++i) missing[i] = !valid[i] && covered[i] != 2;
  const Components nd = connected_components(missing);
  // A sea stored as 0 (or -1) is at sea level by its own value: a coast need only be low in
  // part, where a glacier front or cliffs stand in it (issue 40).
  const bool stored_at_sea_level =
      nodata_m && std::abs(*nodata_m - sea.level_m) <= sea.rim_tolerance_m;
  const std::vector<uint8_t> is_sea =
      sea_regions(nd, valid, z, sea, stored_at_sea_level ? kCoastShareAtSeaLevel : sea.rim_share);
  const auto rows = hull_rows(valid);
  Image<CellState> state(w, h, CellState::valid);
  for (int y = 0; y < h; ++y) {
    const auto [lo, hi] = rows[size_t(y)];
    for (int x = 0; x < w; ++x) {
      if (valid(x, y)) continue;
      if (covered(x, y) == 2)
        state(x, y) = CellState::outside;  // the warp's margin
      else if (is_sea[size_t(nd.label(x, y))])
        state(x, y) = CellState::sea;
      else if (!covered(x, y))
        state(x, y) = CellState::outside;  // a gap between tiles, inland
      else
        state(x, y) = (x >= lo - 0.01 && x <= hi + 0.01) ? CellState::filled : CellState::outside;
    }
  }
  return state;
}

void fill_nodata(Image<float>& zc, const Image<uint8_t>& valid, const Image<CellState>& state,
                 double sea_level_m) {
  // The sea is known: flat at sea level, and a void beside it fills towards it.
  Image<uint8_t> vc = valid;
  for (size_t i = 0; i < vc.size(); ++i)
    if (state[i] == CellState::sea) {
      vc[i] = 1;
      zc[i] = float(sea_level_m);
    }
  // Fill every nodata cell (voids and the excluded margin, whose heights only shape normals at
  // the edge) with GDAL's inverse-distance fill plus smoothing. Its cost grows with the search
  // distance, and only the margin's first few rings matter, so it searches kFillReach cells
  // unless a void holds a cell farther than that from data (then as far as it takes); margin
  // cells beyond the reach, never seen and never part of a normal, take the lowest height.
  const int cw = zc.width(), ch = zc.height();
  bool any_missing =
      std::any_of(vc.pixels().begin(), vc.pixels().end(), [](uint8_t v) { return v == 0; });
  if (any_missing) {
    constexpr int kFillReach = 64;
    // Chessboard distance to the nearest valid cell, capped (two-pass chamfer).
    constexpr int kFar = kFillReach + 1;
    Image<uint8_t> dist(cw, ch, uint8_t(kFar));
    for (size_t i = 0; i < vc.size(); ++i)
      if (vc[i]) dist[i] = 0;
    auto relax = [&](int x, int y, int dx, int dy) {
      if (!dist.contains(x + dx, y + dy)) return;
      dist(x, y) = uint8_t(std::min<int>(dist(x, y), dist(x + dx, y + dy) + 1));
    };
    for (int y = 0; y < ch; ++y)
      for (int x = 0; x < cw; ++x)
        for (auto [dx, dy] : {std::pair{-1, -1}, {0, -1}, {1, -1}, {-1, 0}}) relax(x, y, dx, dy);
    for (int y = ch - 1; y >= 0; --y)
      for (int x = cw - 1; x >= 0; --x)
        for (auto [dx, dy] : {std::pair{1, 1}, {0, 1}, {-1, 1}, {1, 0}}) relax(x, y, dx, dy);
    bool deep_void = false;
    for (size_t i = 0; i < dist.size() && !deep_void; ++i)
      deep_void = dist[i] >= kFar && state[i] == CellState::filled;
    float lowest = std::numeric_limits<float>::infinity();
    for (size_t i = 0; i < zc.size(); ++i)
      if (vc[i]) lowest = std::min(lowest, zc[i]);

    GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
    DatasetPtr tmp(mem->Create("", cw, ch, 2, GDT_Float32, nullptr));
    PANOMAP_CHECK(tmp != nullptr);
    GDALRasterBand* hb = tmp->GetRasterBand(1);
    GDALRasterBand* mb = tmp->GetRasterBand(2);
    for (size_t i = 0; i < zc.size(); ++i)
      if (!vc[i]) zc[i] = 0;
    Image<float> maskf(cw, ch);
    for (size_t i = 0; i < vc.size(); ++i) maskf[i] = vc[i] ? 1.0f : 0.0f;
    PANOMAP_CHECK(hb->RasterIO(GF_Write, 0, 0, cw, ch, zc.data(), cw, ch, GDT_Float32, 0, 0) ==
                  CE_None);
    PANOMAP_CHECK(mb->RasterIO(GF_Write, 0, 0, cw, ch, maskf.data(), cw, ch, GDT_Float32, 0, 0) ==
                  CE_None);
    // Work rasters in memory: by default GDAL puts them as files in the current folder.
    char** fill_opts = CSLSetNameValue(nullptr, "TEMP_FILE_DRIVER", "MEM");
    const double reach = deep_void ? double(std::max(cw, ch)) : double(kFillReach);
    CPLErr err = GDALFillNodata(GDALRasterBand::ToHandle(hb), GDALRasterBand::ToHandle(mb), reach,
                                0, 2, fill_opts, nullptr, nullptr);
    CSLDestroy(fill_opts);
    PANOMAP_CHECK_MSG(err == CE_None, last_gdal_error());
    PANOMAP_CHECK(hb->RasterIO(GF_Read, 0, 0, cw, ch, zc.data(), cw, ch, GDT_Float32, 0, 0) ==
                  CE_None);
    if (!deep_void)
      for (size_t i = 0; i < zc.size(); ++i)
        if (dist[i] >= kFar) zc[i] = lowest;
  }
}

}  // namespace panomap
