// The colours of the place (issue 45, design notes §8): a satellite image's local colour per
// class, measured on the terrain's grid.
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>

#include "core/check.h"
#include "terrain/gdal_util.h"
#include "terrain/terrain.h"

namespace panomap {
namespace {

// The image's red, green and blue bands (1-based): imagery.bands, or by the bands' colour
// interpretation, or the first three of a three- or four-band image.
std::array<int, 3> rgb_bands(GDALDataset* ds, const std::string& text, const std::string& path) {
  const int n = ds->GetRasterCount();
  const std::string hint = fmt::format(
      "{}: set imagery.bands to its red, green and blue band numbers, as \"4,3,2\" for Landsat 8 "
      "or \"4,3,2\" for Sentinel-2 (the file has {} band{})",
      path, n, n == 1 ? "" : "s");
  std::array<int, 3> b{0, 0, 0};
  if (text == "auto") {
    for (int k = 1; k <= n; ++k) {
      const GDALColorInterp ci = ds->GetRasterBand(k)->GetColorInterpretation();
      if (ci == GCI_RedBand && !b[0]) b[0] = k;
      if (ci == GCI_GreenBand && !b[1]) b[1] = k;
      if (ci == GCI_BlueBand && !b[2]) b[2] = k;
    }
    if (b[0] && b[1] && b[2]) return b;
    if (n == 3 || n == 4) return {1, 2, 3};
    throw InputError(hint);
  }
  std::istringstream in(text);
  std::string part;
  int k = 0;
  while (std::getline(in, part, ',')) {
    char* end = nullptr;
    const long v = std::strtol(part.c_str(), &end, 10);
    if (k >= 3 || part.empty() || *end != '\0' || v < 1 || v > n)
      throw InputError(fmt::format("imagery.bands: \"{}\" is not three band numbers of 1-{}; {}",
                                   text, n, hint));
    b[size_t(k++)] = int(v);
  }
  if (k != 3)
    throw InputError(
        fmt::format("imagery.bands: \"{}\" is not three band numbers of 1-{}; {}", text, n, hint));
  return b;
}

// The q quantile of a band's cells with data (a sample of half a million at most).
float quantile(const std::vector<float>& v, double q) {
  std::vector<float> sample;
  const size_t stride = std::max<size_t>(1, v.size() / 500000);
  for (size_t i = 0; i < v.size(); i += stride)
    if (!std::isnan(v[i])) sample.push_back(v[i]);
  if (sample.empty()) return 0;
  const size_t k = size_t(q * double(sample.size() - 1));
  std::nth_element(sample.begin(), sample.begin() + long(k), sample.end());
  return sample[k];
}

// Stretches a band linearly from its `lo` to its `hi` quantile to 0-1.
void stretch(std::vector<float>& v, double lo_q, double hi_q) {
  const float lo = quantile(v, lo_q), hi = quantile(v, hi_q);
  const float inv = hi > lo ? 1.0f / (hi - lo) : 0.0f;
  for (float& x : v)
    if (!std::isnan(x)) x = std::clamp((x - lo) * inv, 0.0f, 1.0f);
}

}  // namespace

ImageOnGrid image_on_grid(const std::string& path, const Terrain& t, const ImageryOptions& o) {
  DatasetPtr src = open_raster(path, "imagery");
  if (!t.georef.has_crs)
    throw InputError(path + ": the DEM has no georeference, so an image cannot be placed on it");
  double gt[6];
  if (src->GetGeoTransform(gt) != CE_None || !src->GetSpatialRef())
    throw InputError(path + ": the image has no georeference; it needs a CRS (a GeoTIFF)");
  const std::array<int, 3> bands = rgb_bands(src.get(), o.bands, path);
  const bool eight_bit = src->GetRasterBand(bands[0])->GetRasterDataType() == GDT_Byte;
  DatasetPtr warped;
  try {
    warped = warp_to_memory(src.get(), onto_grid_args(t, "Float32", "average"), path);
  } catch (const InputError&) {
    throw InputError(path +
                     ": the image does not overlap the DEM; expected an image of the same "
                     "ground");
  }
  const int w = t.height.width(), h = t.height.height();
  ImageOnGrid g;
  g.path = path;
  g.stretch = eight_bit ? "8-bit, haze subtracted" : "2-98 %";
  for (size_t k = 0; k < 3; ++k) {
    g.band[k].resize(size_t(w) * size_t(h));
    if (warped->GetRasterBand(bands[k])->RasterIO(GF_Read, 0, 0, w, h, g.band[k].data(), w, h,
                                                  GDT_Float32, 0, 0) != CE_None)
      throw InputError(path + ": could not read the image (" + last_gdal_error() + ")");
  }
  for (size_t i = 0; i < g.band[0].size(); ++i) {
    const float r = g.band[0][i], gr = g.band[1][i], b = g.band[2][i];
    // -1 is the warp's no data; an 8-bit image's black is the scene's fill around its data.
    if (r < 0 || gr < 0 || b < 0 || (eight_bit && r + gr + b <= 0) ||
        t.state[i] == CellState::outside)
      g.band[0][i] = g.band[1][i] = g.band[2][i] = NAN;
  }
  // The haze of the image's own atmosphere is no colour of the ground: it adds about the same
  // light to every pixel of a band, most to the blue, and would turn a dark forest purple-grey.
  // Dark-object subtraction (Chavez 1988) takes each band's darkest 0.5 % as that haze. An
  // 8-bit image keeps its scale otherwise; reflectance is stretched 2-98 % per band, which takes
  // the offset out as well.
  if (!eight_bit) {
    for (auto& v : g.band) stretch(v, 0.02, 0.98);
    return g;
  }
  std::array<float, 3> haze{};
  for (size_t k = 0; k < 3; ++k) haze[k] = quantile(g.band[k], 0.005);
  // Only a dark object is the haze: where the darkest pixels are not dark (a desert with no
  // shadow nor water), their colour is the ground's own.
  if (to_lab({haze[0] / 255, haze[1] / 255, haze[2] / 255}).L > 35) {
    haze = {0, 0, 0};
    g.stretch = "8-bit";
  }
  for (size_t k = 0; k < 3; ++k)
    for (float& x : g.band[k])
      if (!std::isnan(x)) x = std::clamp((x - haze[k]) / 255.0f, 0.0f, 1.0f);
  return g;
}

namespace {

// The unit normal of cell (x, y) from central differences.
Vec3 cell_normal(const Terrain& t, int x, int y) {
  const int w = t.height.width(), h = t.height.height();
  const int x0 = std::max(0, x - 1), x1 = std::min(w - 1, x + 1);
  const int y0 = std::max(0, y - 1), y1 = std::min(h - 1, y + 1);
  const double gx = (t.height(x1, y) - t.height(x0, y)) / (double(x1 - x0) * t.dx);
  const double gy = (t.height(x, y1) - t.height(x, y0)) / (double(y1 - y0) * t.dy);
  return normalize(Vec3{float(-gx), float(-gy), 1.0f});
}

bool takes_imagery(Class k) {
  // Water, snow and ice keep the painter's colours: an image's water is the colour of its depth
  // and sediment, and its snow is white in any place.
  return k != Class::none && k != Class::water && k != Class::snow;
}

// Solves the n x n system A x = b in place (Gaussian elimination with partial pivoting);
// false when it is singular.
bool solve(std::vector<double>& A, std::vector<double>& b, size_t n) {
  for (size_t c = 0; c < n; ++c) {
    size_t p = c;
    for (size_t r = c + 1; r < n; ++r)
      if (std::abs(A[r * n + c]) > std::abs(A[p * n + c])) p = r;
    if (std::abs(A[p * n + c]) < 1e-9) return false;
    for (size_t k = 0; k < n; ++k) std::swap(A[c * n + k], A[p * n + k]);
    std::swap(b[c], b[p]);
    for (size_t r = c + 1; r < n; ++r) {
      const double f = A[r * n + c] / A[c * n + c];
      for (size_t k = c; k < n; ++k) A[r * n + k] -= f * A[c * n + k];
      b[r] -= f * b[c];
    }
  }
  for (size_t c = n; c-- > 0;) {
    for (size_t k = c + 1; k < n; ++k) b[c] -= A[c * n + k] * b[k];
    b[c] /= A[c * n + c];
  }
  return true;
}

// The image's sun, from its shading: L* = albedo of the class + s . (n_x, n_y), by least
// squares over the cells (one intercept per class, so a dark forest on the north slopes does
// not pass for shade; n_z, about 1 everywhere, goes into the intercepts). The sun's azimuth is
// s's direction; its elevation is taken as 45 degrees, a Landsat or Sentinel overpass's
// typical. nullopt when the image shows no shading worth the name.
std::optional<Vec3> image_sun(const std::vector<Lab>& lab, const std::vector<uint8_t>& valid,
                              const Terrain& t) {
  constexpr size_t n = 2 + kClassCount;
  std::vector<double> A(n * n, 0), b(n, 0);
  const size_t stride = std::max<size_t>(1, lab.size() / 400000);
  const int w = t.height.width();
  for (size_t i = 0; i < lab.size(); i += stride) {
    // A filled void's smooth surface has no shading to compare.
    if (!valid[i] || t.state[i] != CellState::valid) continue;
    const Vec3 nv = cell_normal(t, int(i % size_t(w)), int(i / size_t(w)));
    std::array<double, n> row{};
    row[0] = nv.x, row[1] = nv.y, row[2 + size_t(t.classes[i])] = 1;
    for (size_t r = 0; r < n; ++r) {
      if (row[r] == 0) continue;
      for (size_t c = 0; c < n; ++c) A[r * n + c] += row[r] * row[c];
      b[r] += row[r] * lab[i].L;
    }
  }
  for (size_t r = 2; r < n; ++r)
    if (A[r * n + r] == 0) A[r * n + r] = 1;  // a class with no cells: its intercept is free
  // A little ridge: relief that runs one way only (no slope across it) still solves.
  const double samples = A[0] + A[n + 1];
  A[0] += 1e-6 * samples + 1e-9, A[n + 1] += 1e-6 * samples + 1e-9;
  if (!solve(A, b, n)) return std::nullopt;
  // Under 10 L* between a 30-degree slope facing the sun and one facing away: no usable shading.
  const double h = std::hypot(b[0], b[1]);
  if (h < 20) return std::nullopt;
  const float c = std::sqrt(0.5f);
  return Vec3{float(b[0] / h) * c, float(b[1] / h) * c, c};
}

// Leaves out the cells in the image's shade: those turned from its sun by more than the flat
// ground's half, where its shading gives the sun; otherwise each class's darkest third, which
// holds its shade in any light. Returns the rule used.
std::string leave_out_shade(const std::vector<Lab>& lab, std::vector<uint8_t>& used,
                            const Terrain& t) {
  const int w = t.height.width();
  if (const std::optional<Vec3> sun = image_sun(lab, used, t)) {
    for (size_t i = 0; i < lab.size(); ++i)
      if (used[i] &&
          dot(cell_normal(t, int(i % size_t(w)), int(i / size_t(w))), *sun) < 0.5f * sun->z)
        used[i] = 0;
    return "the image's sun";
  }
  std::array<std::vector<float>, kClassCount> L;
  for (size_t i = 0; i < lab.size(); ++i)
    if (used[i]) L[size_t(t.classes[i])].push_back(lab[i].L);
  std::array<float, kClassCount> cut{};
  for (size_t k = 0; k < L.size(); ++k)
    if (!L[k].empty()) {
      auto third = L[k].begin() + long(L[k].size() / 3);
      std::nth_element(L[k].begin(), third, L[k].end());
      cut[k] = *third;
    }
  for (size_t i = 0; i < lab.size(); ++i)
    if (used[i] && lab[i].L < cut[size_t(t.classes[i])]) used[i] = 0;
  return "each class's darkest third";
}

// Sums of L*, a*, b* and a count over blocks of cells, per class, and the image's coverage.
struct BlockSums {
  int bw = 0, bh = 0, size = 1;              // blocks across and down, cells per block side
  std::vector<std::array<double, 4>> lab;    // [class][block]
  std::vector<std::array<double, 2>> cover;  // [block]: cells with the image, terrain cells
  std::array<double, 4>& at(size_t k, int bx, int by) {
    return lab[(k * size_t(bh) + size_t(by)) * size_t(bw) + size_t(bx)];
  }
};

// A (2r+1)^2 box over blocks: each block then holds its neighbourhood's sums, about
// scale_m across.
template <typename T>
std::vector<T> box(const std::vector<T>& in, int bw, int bh, size_t planes, int r) {
  std::vector<T> out(in.size());
  for (size_t k = 0; k < planes; ++k)
    for (int y = 0; y < bh; ++y)
      for (int x = 0; x < bw; ++x) {
        T s{};
        for (int yy = std::max(0, y - r); yy <= std::min(bh - 1, y + r); ++yy)
          for (int xx = std::max(0, x - r); xx <= std::min(bw - 1, x + r); ++xx) {
            const T& v = in[(k * size_t(bh) + size_t(yy)) * size_t(bw) + size_t(xx)];
            for (size_t c = 0; c < s.size(); ++c) s[c] += v[c];
          }
        out[(k * size_t(bh) + size_t(y)) * size_t(bw) + size_t(x)] = s;
      }
  return out;
}

// Block sums at a cell's centre, bilinear between the blocks' centres: the local colours vary
// smoothly, with no block edges.
template <typename T>
T bilinear(const std::vector<T>& v, int bw, int bh, size_t k, double fx, double fy) {
  fx = std::clamp(fx, 0.0, double(bw - 1));
  fy = std::clamp(fy, 0.0, double(bh - 1));
  const int x0 = std::min(bw - 1, int(fx)), y0 = std::min(bh - 1, int(fy));
  const int x1 = std::min(bw - 1, x0 + 1), y1 = std::min(bh - 1, y0 + 1);
  const double u = fx - x0, w = fy - y0;
  auto at = [&](int x, int y) { return v[(k * size_t(bh) + size_t(y)) * size_t(bw) + size_t(x)]; };
  T s{};
  const T a = at(x0, y0), b = at(x1, y0), c = at(x0, y1), d = at(x1, y1);
  for (size_t i = 0; i < s.size(); ++i)
    s[i] = (a[i] * (1 - u) + b[i] * u) * (1 - w) + (c[i] * (1 - u) + d[i] * u) * w;
  return s;
}

}  // namespace

namespace {

// Each cell's CIELAB colour in the image, whether the image has it, and whether it is the
// ground's own colour (of a class that takes one, not snow, not the deepest shadow).
struct CellColours {
  std::vector<Lab> lab;
  std::vector<uint8_t> has, used;
  int64_t terrain = 0, covered = 0;
};

CellColours cell_colours(const ImageOnGrid& img, const Terrain& t) {
  const size_t cells = t.state.size();
  CellColours c{std::vector<Lab>(cells), std::vector<uint8_t>(cells, 0),
                std::vector<uint8_t>(cells, 0)};
  for (size_t i = 0; i < cells; ++i) {
    if (t.state[i] == CellState::outside) continue;
    ++c.terrain;
    if (std::isnan(img.band[0][i])) continue;
    ++c.covered;
    c.has[i] = 1;
    const Lab l = c.lab[i] = to_lab({img.band[0][i], img.band[1][i], img.band[2][i]});
    // Not the ground's own colour: snow on a class that is not snow, in light (white) or in
    // shade (pale and blue: no ground is), and the deepest shadow.
    const bool snow = (l.L > 80 && std::hypot(l.a, l.b) < 12) || (l.L > 45 && l.b < -5);
    c.used[i] = takes_imagery(t.classes[i]) && !snow && l.L >= 15;
  }
  return c;
}

// The block sums of each class's used cells and of the image's coverage, and the classes'
// totals (their colour over the whole image).
BlockSums block_sums(const CellColours& c, const Terrain& t, double scale_m,
                     std::array<std::array<double, 4>, kClassCount>& total) {
  const int w = t.height.width(), h = t.height.height();
  BlockSums s;
  const double cell_m = std::sqrt(t.dx * t.dy);
  s.size = std::max(1, int(std::lround(scale_m / 4 / cell_m)));  // 5 blocks: ~1.25 scale_m
  s.bw = (w + s.size - 1) / s.size;
  s.bh = (h + s.size - 1) / s.size;
  s.lab.assign(size_t(kClassCount) * size_t(s.bw) * size_t(s.bh), {0, 0, 0, 0});
  s.cover.assign(size_t(s.bw) * size_t(s.bh), {0, 0});
  total = {};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = size_t(y) * size_t(w) + size_t(x);
      if (t.state[i] == CellState::outside) continue;
      auto& cv = s.cover[size_t(y / s.size) * size_t(s.bw) + size_t(x / s.size)];
      cv[0] += c.has[i], cv[1] += 1;
      if (!c.used[i]) continue;
      const size_t k = size_t(t.classes[i]);
      const std::array<double, 4> v{c.lab[i].L, c.lab[i].a, c.lab[i].b, 1};
      auto& b = s.at(k, x / s.size, y / s.size);
      for (size_t n = 0; n < 4; ++n) b[n] += v[n], total[k][n] += v[n];
    }
  return s;
}

}  // namespace

// Debris-covered ice (issue 40): snow in light is white (L* over 80 in an 8-bit image, less
// its haze) and snow in shade blue (b* under -5; cell_colours' test); a glacier's tongue under
// rubble is neither, a grey-brown about L* 40-60, as is a snowfield the image shows melted out.
// Deep shadow (L* under 25) tells nothing. A lone cell is left as it is: a cell of mixed
// pixels at the edge of an ice field is no tongue.
Image<uint8_t> debris_on_ice(const ImageOnGrid& img, const Terrain& t) {
  const int w = t.height.width(), h = t.height.height();
  Image<uint8_t> bare(w, h, 0);
  tbb::parallel_for(0, h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = size_t(y) * size_t(w) + size_t(x);
      if (t.classes[i] != Class::snow || t.state[i] == CellState::outside ||
          std::isnan(img.band[0][i]))
        continue;
      const Lab l = to_lab({img.band[0][i], img.band[1][i], img.band[2][i]});
      bare[i] = l.L >= 25 && l.L < 70 && l.b > -2;
    }
  });
  Image<uint8_t> debris(w, h, 0);
  tbb::parallel_for(0, h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      if (!bare(x, y)) continue;
      int n = 0;
      for (int yy = std::max(0, y - 1); yy <= std::min(h - 1, y + 1); ++yy)
        for (int xx = std::max(0, x - 1); xx <= std::min(w - 1, x + 1); ++xx) n += bare(xx, yy);
      debris(x, y) = n >= 4;  // itself and three neighbours
    }
  });
  return debris;
}

LocalColours local_colours(const ImageOnGrid& img, const Terrain& t, const ImageryOptions& o) {
  CellColours c = cell_colours(img, t);
  if (c.covered == 0)
    throw InputError(img.path +
                     ": the image has no data over the DEM; expected an image of the "
                     "same ground");
  LocalColours out;
  out.path = img.path;
  out.stretch = img.stretch;
  out.coverage = c.terrain ? double(c.covered) / double(c.terrain) : 0;
  out.shade_rule = leave_out_shade(c.lab, c.used, t);
  std::array<std::array<double, 4>, kClassCount> total{};
  const BlockSums s = block_sums(c, t, o.scale_m, total);
  std::array<Lab, kClassCount> regional{};
  for (size_t k = 0; k < size_t(kClassCount); ++k) {
    const double n = total[k][3];
    out.samples[k] = int64_t(n);
    if (n <= 0) continue;
    regional[k] = {float(total[k][0] / n), float(total[k][1] / n), float(total[k][2] / n)};
    out.regional[k] = from_lab(regional[k]);
  }
  const auto near = box(s.lab, s.bw, s.bh, size_t(kClassCount), 2);
  const auto cover = box(s.cover, s.bw, s.bh, 1, 2);
  // A class seen in only a few cells nearby leans on its colour over the whole image.
  const double prior = double(s.size) * s.size;
  const int w = t.height.width(), h = t.height.height();
  out.cells = Image<Rgba8>(w, h, Rgba8{0, 0, 0, 0});
  tbb::parallel_for(0, h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = size_t(y) * size_t(w) + size_t(x);
      const size_t k = size_t(t.classes[i]);
      if (t.state[i] == CellState::outside || out.samples[k] == 0) continue;
      const double fx = (x + 0.5) / s.size - 0.5, fy = (y + 0.5) / s.size - 0.5;
      const auto v = bilinear(near, s.bw, s.bh, k, fx, fy);
      const auto cv = bilinear(cover, s.bw, s.bh, 0, fx, fy);
      const double n = v[3] + prior;
      const Lab local{float((v[0] + prior * regional[k].L) / n),
                      float((v[1] + prior * regional[k].a) / n),
                      float((v[2] + prior * regional[k].b) / n)};
      out.cells[i] = to_rgba8(from_lab(local), cv[1] > 0 ? float(cv[0] / cv[1]) : 0.0f);
    }
  });
  return out;
}

LocalColours load_imagery(const std::string& path, const Terrain& t, const ImageryOptions& o) {
  return local_colours(image_on_grid(path, t, o), t, o);
}

void declare_keys(Keys& keys, ImageryOptions& o) {
  keys.text("imagery.bands", o.bands, "-",
            "the --imagery file's red, green and blue bands, as \"4,3,2\" (auto: by their colour "
            "interpretation, or the first three)");
  keys.real("imagery.scale_m", o.scale_m, 100, 20000, "m", "-",
            "--imagery: the regional scale of a class's local colour (its mean over cells of that "
            "class about this far across)");
  keys.boolean("imagery.debris_on_ice", o.debris_on_ice, "-",
               "--imagery: snow or glacier cells that the image shows as bare ground (rubble on a "
               "glacier's tongue, a melted-out snowfield) are painted as rock");
}

}  // namespace panomap
