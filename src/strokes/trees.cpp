#include "strokes/trees.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numeric>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "core/hash.h"

namespace panomap {
namespace {

// A seed at pixel p of the G-buffer, its centre, of brush scale s and class cls.
TreeSeed seed_at(const GBuffer& g, const Image<uint8_t>& tone, size_t p, float s, Class cls) {
  TreeSeed t;
  t.x = float(p % size_t(g.width)) + 0.5f;
  t.y = float(p / size_t(g.width)) + 0.5f;
  t.distance = g.distance[p];
  t.facing = g.facing[p];
  t.scale = s;
  t.cls = cls;
  t.tone = tone[p] == kNoTone ? uint8_t(kMedium) : tone[p];
  t.shade = g.in_shade(p);
  t.id = g.picture_index(p);
  return t;
}

}  // namespace

std::vector<TreeSeed> tree_seeds(const FallLines& lines, const GBuffer& g,
                                 const Image<Class>& classes, const Image<uint8_t>& tone,
                                 const Image<float>& depth01, const TreeOptions& o) {
  const int W = g.width, H = g.height;
  Image<uint8_t> used(W, H, 0);
  std::vector<TreeSeed> seeds;
  // Open woodland (issue 40): shrub with a canopy cover under 100 % grows scattered trees,
  // drawn as evergreens, thinned to the cover afterwards (thin_by_tree_cover).
  auto sparse = [&](uint32_t p) {
    return classes[p] == Class::shrub && !g.tree_cover.empty() && g.tree_cover[p] > 0 &&
           g.tree_cover[p] < 100;
  };
  // Room for every seed at once: no seed lands on a used pixel, so there are at most as many as
  // the walked paths' pixels (or the picture's). Grown by doubling, the copies and the fresh
  // pages of each larger buffer had been most of the walk's time. Reserved, unused pages are
  // never touched.
  size_t bound = 0;
  for (size_t k = 0; k < lines.count(); ++k)
    if (is_forest(lines.cls[k]) || lines.cls[k] == Class::shrub) bound += lines.length(k);
  seeds.reserve(std::min(bound, size_t(W) * size_t(H)));
  for (size_t k = 0; k < lines.count(); ++k) {
    auto path = lines.path(k);
    const bool shrub = lines.cls[k] == Class::shrub && !g.tree_cover.empty();
    if (!is_forest(lines.cls[k]) && !shrub) continue;
    size_t len = 0;
    while (len < path.size()) {
      const uint32_t p = path[len];
      if (used[p] || (shrub && !sparse(p))) {  // CircleAvailable fails: the next element
        len += 1;
        continue;
      }
      const int x = int(p % uint32_t(W)), y = int(p / uint32_t(W));
      const float s = tree_scale(o, depth01[p]);
      const float r = tree_radius(o, s);
      TreeSeed t = seed_at(g, tone, p, s, shrub ? Class::evergreen : classes[p]);
      t.index = uint32_t(seeds.size());
      seeds.push_back(t);
      const float ry = tree_footprint_ry(o, r, g.facing[p]);
      const int ri = int(std::ceil(r)), rj = int(std::ceil(ry));
      for (int dy = -rj; dy <= rj; ++dy) {
        const int yy = y + dy;
        if (yy < 0 || yy >= H) continue;
        // The footprint's row is the run |dx| <= m, since the test grows with |dx|: marked as
        // one run, with the same test at each |dx| as pixel by pixel.
        const float fy = float(dy * dy) / (ry * ry);
        int m = -1;
        while (m < ri && !(float((m + 1) * (m + 1)) / (r * r) + fy > 1)) ++m;
        const int xa = std::max(0, x - m), xb = std::min(W - 1, x + m);
        if (m >= 0 && xa <= xb) std::fill_n(&used(xa, yy), xb - xa + 1, uint8_t(1));
      }
      len += size_t(tree_stride(o, s, g.facing[p]));
    }
  }
  return seeds;
}

std::vector<TreeSeed> bush_seeds(const GBuffer& g, const Image<Class>& classes,
                                 const Image<uint8_t>& tone, const Image<float>& depth01,
                                 const TreeOptions& o, uint64_t seed) {
  constexpr uint64_t kPlaceSalt = 0x706c616365000000;  // "place"
  const int W = g.width, H = g.height;
  std::vector<std::vector<TreeSeed>> rows(size_t(std::max(0, H)));
  tbb::parallel_for(0, H, [&](int y) {
    auto& row = rows[size_t(y)];
    for (int x = 0; x < W; ++x) {
      const size_t p = size_t(y) * size_t(W) + size_t(x);
      if (classes[p] != Class::shrub || !g.is_terrain(p)) continue;
      const float s = tree_scale(o, depth01[p]) * float(o.bush_scale);
      const float r = tree_radius(o, s), ry = tree_footprint_ry(o, r, g.facing[p]);
      // Algorithm 2 packs about one place per footprint; a pixel holds that share of one.
      const uint64_t id = g.picture_index(p);
      if (hash_float(seed, id, kPlaceSalt) * kBushPacking * r * ry >= 1) continue;
      // Thinned to bush_density here, by the rule thin_bushes keeps, so no place is made only
      // to be dropped (seven in ten at the default).
      if (!bush_kept(seed, id, o.bush_density)) continue;
      row.push_back(seed_at(g, tone, p, s, Class::shrub));
    }
  });
  std::vector<TreeSeed> seeds;
  for (auto& row : rows) seeds.insert(seeds.end(), row.begin(), row.end());
  return seeds;
}

namespace {
// A float's bits as an unsigned key that orders as the floats do (negatives below positives);
// -0 is taken as +0, which compares equal to it.
uint32_t ordered_bits(float f) {
  const uint32_t u = std::bit_cast<uint32_t>(f + 0.0f);
  return (u & 0x80000000u) ? ~u : (u | 0x80000000u);
}
}  // namespace

std::vector<Tree> tree_records(const std::vector<TreeSeed>& seeds, const Image<float>& depth01,
                               const std::array<size_t, kClassCount>& brush_counts,
                               const std::array<Palette, kClassCount>& colors, const TreeOptions& o,
                               const Haze& haze, uint64_t seed, Vec2 toward_light) {
  // Back to front: far trees first, so near ones overlap them (texel occlusion, principle 3).
  // Ids are unique, so the order is total and a parallel sort gives the one answer.
  // The keys sit beside the indices, so the sort reads no seed: a distance's bits, made to
  // order as the floats do and inverted (far first), then the id.
  struct Key {
    uint32_t far_first;
    uint32_t k;
    uint64_t id;
  };
  std::vector<Key> keys;
  keys.reserve(seeds.size());
  for (uint32_t k = 0; k < uint32_t(seeds.size()); ++k)
    if (brush_counts[size_t(seeds[k].cls)] > 0)
      keys.push_back({~ordered_bits(seeds[k].distance), k, seeds[k].id});
  tbb::parallel_sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    return a.far_first != b.far_first ? a.far_first < b.far_first : a.id < b.id;
  });
  std::vector<uint32_t> order(keys.size());
  for (size_t r = 0; r < keys.size(); ++r) order[r] = keys[r].k;
  // Its pages mapped by the threads first: a poster's 27 MB of records, value-initialised on
  // fresh pages, took one slow fault per 4 KB, serially.
  std::vector<Tree> trees;
  trees.reserve(order.size());
  prefault(trees.data(), order.size() * sizeof(Tree));
  trees.resize(order.size());
  auto record = [&](size_t r) {
    const TreeSeed& t = seeds[order[r]];
    const size_t n = brush_counts[size_t(t.cls)];
    const float d01 = depth01[depth01.index(int(t.x), int(t.y))];
    const Palette& pal = colors[size_t(t.cls)];
    Tree& tree = trees[r];
    tree.id = t.id;
    tree.x = t.x;
    tree.y = t.y;
    tree.width = std::max(1.0f, float(o.brush_width_px) * t.scale);
    tree.distance = t.distance;
    tree.cls = t.cls;
    tree.brush = uint16_t(std::min(n - 1, size_t(hash_float(seed, t.id, 1) * float(n))));
    tree.mirrored = toward_light.x > 0.3f * (hash_float(seed, t.id, 3) - 0.5f);
    const HazedColour c =
        aerial_split(mix(pal.at(t.shade, t.tone, d01), pal.next_darker(t.shade, t.tone, d01),
                         float(o.darken_max) * hash_float(seed, t.id, 2)),
                     d01, haze);
    tree.color = c.color;
    tree.lift = c.lift;
  };
  // In the painter's order the seeds, and their depths, are read scattered over megabytes:
  // each is asked for some records ahead, so the loads overlap instead of waiting in turn
  // (the records 0.033-0.044 -> 0.020-0.025 s at 960 x 540, issue 44).
  constexpr size_t kSeedAhead = 16, kDepthAhead = 8;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, order.size()),
                    [&](const tbb::blocked_range<size_t>& rows) {
                      for (size_t r = rows.begin(); r < rows.end(); ++r) {
                        if (r + kSeedAhead < order.size())
                          __builtin_prefetch(&seeds[order[r + kSeedAhead]]);
                        if (r + kDepthAhead < order.size()) {
                          const TreeSeed& a = seeds[order[r + kDepthAhead]];
                          __builtin_prefetch(&depth01[depth01.index(int(a.x), int(a.y))]);
                        }
                        record(r);
                      }
                    });
  return trees;
}

namespace {

bool counts_in_forest(const GBuffer& g, const Image<Class>& classes, size_t i) {
  return g.is_terrain(i) && is_forest(classes[i]) && g.facing[i] > 0;
}

int facing_bin(float f) {
  return std::min(ForestTally::kBins - 1, int(std::max(0.0f, f) * ForestTally::kBins));
}

// The forest pixels of `own` and the given tree pixels, binned by facing.
ForestTally tally(const std::vector<uint32_t>& trees, const std::vector<uint32_t>& jittered,
                  const GBuffer& g, const Image<Class>& classes, double focal_px, PixelWindow own) {
  ForestTally t;
  const double inv_f2 = 1.0 / (focal_px * focal_px);
  for (int y = own.y0; y < own.y1(); ++y)
    for (size_t i = g.flags.index(own.x0, y), e = i + size_t(own.width); i < e; ++i)
      if (counts_in_forest(g, classes, i)) {
        const size_t b = size_t(facing_bin(g.facing[i]));
        ++t.pixels[b];
        t.area[b] += double(g.distance[i]) * g.distance[i] * inv_f2 / std::max(0.02f, g.facing[i]);
      }
  for (uint32_t p : trees)
    if (g.facing[p] > 0) ++t.trees[size_t(facing_bin(g.facing[p]))];
  for (uint32_t p : jittered)
    if (g.facing[p] > 0) ++t.jittered[size_t(facing_bin(g.facing[p]))];
  return t;
}

// Trees per square metre across the deciles of facing: their coefficient of variation.
double decile_cv(const ForestTally& t, const std::vector<int64_t>& trees) {
  int64_t n_forest = 0;
  for (int64_t n : t.pixels) n_forest += n;
  int64_t n_trees = 0;
  for (int64_t n : trees) n_trees += n;
  if (n_forest < 10 || n_trees == 0) return 0;
  // Deciles of facing over forest pixels from the fine histogram (a sort of 12 M floats costs
  // a second at poster size).
  std::array<double, 10> area{}, count{};
  int64_t acc = 0;
  for (int b = 0; b < ForestTally::kBins; ++b) {
    const size_t d = size_t(std::min<int64_t>(9, acc * 10 / n_forest));
    acc += t.pixels[size_t(b)];
    area[d] += t.area[size_t(b)];
    count[d] += double(trees[size_t(b)]);
  }
  double mean = 0, sq = 0;
  int n = 0;
  for (int d = 0; d < 10; ++d) {
    if (area[size_t(d)] <= 0) continue;
    double dens = count[size_t(d)] / area[size_t(d)];
    mean += dens;
    sq += dens * dens;
    ++n;
  }
  if (n == 0 || mean <= 0) return 0;
  mean /= n;
  double var = std::max(0.0, sq / n - mean * mean);
  return std::sqrt(var) / mean;
}

}  // namespace

ForestTally& ForestTally::operator+=(const ForestTally& o) {
  for (int b = 0; b < kBins; ++b) {
    pixels[size_t(b)] += o.pixels[size_t(b)];
    area[size_t(b)] += o.area[size_t(b)];
    trees[size_t(b)] += o.trees[size_t(b)];
    jittered[size_t(b)] += o.jittered[size_t(b)];
  }
  return *this;
}

ForestStats ForestTally::stats() const {
  return {decile_cv(*this, trees), decile_cv(*this, jittered)};
}

double density_cv(const std::vector<uint32_t>& trees, const GBuffer& g, const Image<Class>& classes,
                  double focal_px) {
  const ForestTally t = tally(trees, {}, g, classes, focal_px, {0, 0, g.width, g.height});
  return decile_cv(t, t.trees);
}

ForestStats forest_stats(const std::vector<TreeSeed>& seeds, const GBuffer& g,
                         const Image<Class>& classes, double focal_px, uint64_t seed) {
  return forest_tally(seeds, g, classes, focal_px, seed, {0, 0, g.width, g.height}).stats();
}

ForestTally forest_tally(const std::vector<TreeSeed>& seeds, const GBuffer& g,
                         const Image<Class>& classes, double focal_px, uint64_t seed,
                         PixelWindow own) {
  std::vector<uint32_t> px;
  px.reserve(seeds.size());
  for (const auto& t : seeds)
    if (t.cls != Class::shrub &&  // a bush is no tree of the forest's evenness
        int(t.x) >= own.x0 && int(t.x) < own.x1() && int(t.y) >= own.y0 && int(t.y) < own.y1())
      px.push_back(uint32_t(g.flags.index(int(t.x), int(t.y))));
  const std::vector<uint32_t> jittered = jittered_tree_pixels(g, classes, px.size(), seed, own);
  return tally(px, jittered, g, classes, focal_px, own);
}

std::vector<uint32_t> jittered_tree_pixels(const GBuffer& g, const Image<Class>& classes,
                                           size_t count, uint64_t seed) {
  return jittered_tree_pixels(g, classes, count, seed, {0, 0, g.width, g.height});
}

std::vector<uint32_t> jittered_tree_pixels(const GBuffer& g, const Image<Class>& classes,
                                           size_t count, uint64_t seed, PixelWindow r) {
  std::vector<uint32_t> out;
  size_t forest = 0;
  for (int y = r.y0; y < r.y1(); ++y)
    for (size_t i = g.flags.index(r.x0, y), e = i + size_t(r.width); i < e; ++i)
      if (g.is_terrain(i) && is_forest(classes[i])) ++forest;
  if (forest == 0 || count == 0) return out;
  const double cell = std::sqrt(double(forest) / double(count));
  const int nx = std::max(1, int(r.width / cell)), ny = std::max(1, int(r.height / cell));
  const double cw = double(r.width) / nx, ch = double(r.height) / ny;
  // A region's strata are its own: keyed by its place in the picture as well.
  const uint64_t key =
      r.x0 == 0 && r.y0 == 0 ? seed : hash(seed, g.picture_index(g.flags.index(r.x0, r.y0)), 13);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      uint64_t id = uint64_t(j) * uint64_t(nx) + uint64_t(i);
      int x = r.x0 + std::min(r.width - 1, int((i + hash_float(key, id, 11)) * cw));
      int y = r.y0 + std::min(r.height - 1, int((j + hash_float(key, id, 12)) * ch));
      size_t p = g.flags.index(x, y);
      if (g.is_terrain(p) && is_forest(classes[p])) out.push_back(uint32_t(p));
    }
  return out;
}

TreeOptions at_least_wide(TreeOptions o) {
  if (!o.min_width_px || o.brush_width_px >= *o.min_width_px || o.brush_width_px <= 0) return o;
  const double k = *o.min_width_px / o.brush_width_px;
  o.brush_width_px *= k;
  o.pad_px *= k;
  o.spacing_px *= k;
  return o;
}

void declare_keys(Keys& keys, TreeOptions& o,
                  std::array<std::vector<std::string>, kClassCount>& brushes,
                  std::array<Palette, kClassCount>& colors) {
  // trees (§4.3, Algorithm 2)
  keys.pixels("trees.spacing_px", o.spacing_px, 0.5, 500, PixelScale::size, "4.3",
              "treeSpacing: stride after a seed on a surface facing the viewer");
  keys.pixels("trees.brush_width_px", o.brush_width_px, 0.5, 200, PixelScale::size, "4.3",
              "tree brush width in the foreground");
  keys.pixels("trees.pad_px", o.pad_px, 0, 100, PixelScale::offset, "5",
              "padding of the tree shape (paper: 3-4)");
  keys.real("trees.perspective", o.perspective, 0.05, 1, "", "4.3",
            "texel-size perspective factor: scale of the farthest trees");
  keys.real("trees.darken_max", o.darken_max, 0, 1, "", "4.3",
            "random blend towards the next darker colour (paper: 0-30 %)");
  keys.real_auto(
      "trees.min_width_px", o.min_width_px, 1, 100, "px", "-",
      "the narrowest a foreground tree is drawn, in output pixels, however small the "
      "picture: brush, padding and spacing grow together; auto = as scaled (animate: 4.5)");
  keys.real("trees.footprint_min_facing", o.footprint_min_facing, 0.05, 1, "", "4.3",
            "a tree's footprint is foreshortened by the facing, down to this, so the forest is "
            "even on the surface (1: an image-space disc)");
  for (Class k : {Class::evergreen, Class::deciduous}) {
    std::string n(class_name(k));
    keys.paths("trees." + n + "_brushes", brushes[size_t(k)], "4.3", n + " tree brushes");
    keys.palette("strokes." + n, colors[size_t(k)], n + " tree colours");
  }
  keys.paths("trees.shrub_brushes", brushes[size_t(Class::shrub)], "-",
             "bush brushes: a light stipple of bushes on shrub (none: the flat fill)");
  keys.palette("strokes.shrub", colors[size_t(Class::shrub)], "bush colours");
  keys.real("trees.bush_scale", o.bush_scale, 0.1, 1, "", "-",
            "a bush's size against a tree's at the same distance");
  keys.real("trees.bush_density", o.bush_density, 0, 1, "", "-",
            "share of Algorithm 2's places on shrub that hold a bush, where no --tree-cover is "
            "given (0: no bushes)");
}

bool bush_kept(uint64_t seed, uint64_t id, double density) {
  constexpr uint64_t kBushSalt = 0x6275736865730000;  // "bushes"
  return hash(seed, id, kBushSalt) % 10000 < uint64_t(std::clamp(density, 0.0, 1.0) * 10000);
}

void thin_bushes(std::vector<TreeSeed>& seeds, double density, uint64_t seed) {
  std::erase_if(seeds, [&](const TreeSeed& t) {
    return t.cls == Class::shrub && !bush_kept(seed, t.id, density);
  });
}

void thin_by_tree_cover(std::vector<TreeSeed>& seeds, const GBuffer& g, uint64_t seed) {
  if (g.tree_cover.empty()) return;
  constexpr uint64_t kCoverSalt = 0x74726565636f7672;  // "treecovr"
  std::erase_if(seeds, [&](const TreeSeed& t) {
    const int x = std::clamp(int(t.x), 0, g.width - 1), y = std::clamp(int(t.y), 0, g.height - 1);
    const int cover = g.tree_cover(x, y);
    return cover < 100 && int(hash(seed, t.id, kCoverSalt) % 100) >= cover;
  });
}

}  // namespace panomap
